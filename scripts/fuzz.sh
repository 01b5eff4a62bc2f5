#!/usr/bin/env bash
# Fuzzes the score reader for a bounded time, seeded with a copy of the shared corpus.
#   scripts/fuzz.sh BUILD_DIR SECONDS
# BUILD_DIR is a configuration built with -DPH_FUZZ=ON (scripts/build.sh asan). Seeds and new
# inputs live in a temporary directory, never in the repository; a crash, leak, timeout or
# out-of-memory reproducer is saved under BUILD_DIR/fuzz-artifacts/ and the script exits
# non-zero. The corpus is $PH_CORPUS_DIR, else ../shared/corpus beside the repository.
set -euo pipefail
cd "$(dirname "$0")/.."

if [ $# -ne 2 ]; then
  echo "usage: scripts/fuzz.sh BUILD_DIR SECONDS" >&2
  exit 2
fi
build_dir=$1
seconds=$2

fuzzer=$build_dir/tests/scores/reader_fuzzer
if [ ! -x "$fuzzer" ]; then
  cmake --build "$build_dir" --target reader_fuzzer
fi
if [ ! -x "$fuzzer" ]; then
  echo "fuzz.sh: $fuzzer not built (configure $build_dir with -DPH_FUZZ=ON and clang)" >&2
  exit 2
fi

corpus=${PH_CORPUS_DIR:-../shared/corpus}
work=$(mktemp -d "${TMPDIR:-/tmp}/ph-fuzz.XXXXXX")
trap 'rm -rf "$work"' EXIT
mkdir -p "$work/new" "$work/seeds"
if [ -d "$corpus" ]; then
  # Flat copies with unique names: corpus files share names across folders.
  i=0
  while IFS= read -r -d '' f; do
    i=$((i + 1))
    cp "$f" "$work/seeds/$i-$(basename "$f" | tr -c 'A-Za-z0-9._-' '_')"
  done < <(find "$corpus" -type f \( -name '*.xml' -o -name '*.musicxml' -o -name '*.mxl' \) -print0)
  echo "fuzz.sh: $i seeds from $corpus"
else
  echo "fuzz.sh: no corpus at $corpus; fuzzing from the dictionary alone" >&2
fi

artifacts=$build_dir/fuzz-artifacts
mkdir -p "$artifacts"
status=0
"$fuzzer" -max_total_time="$seconds" -rss_limit_mb=2048 -timeout=10 \
  -dict=tests/scores/musicxml.dict -artifact_prefix="$artifacts/" -print_final_stats=1 \
  "$work/new" "$work/seeds" || status=$?
if [ "$status" -ne 0 ]; then
  echo "fuzz.sh: the fuzzer found a problem (exit $status); reproducers in $artifacts:" >&2
  ls -l "$artifacts" >&2
  echo "reproduce with: $fuzzer $artifacts/<file>" >&2
fi
exit "$status"

#!/usr/bin/env bash
# Prints the table of our score reader's agreement with MuseScore 3's MIDI export over the
# piano pieces of the shared corpus (Markdown, one row per score).
#   scripts/musescore_agreement.sh [BUILD_DIR] [--verbose]
# Piano pieces: everything under pianoplayer/, BeiwenLiu-MusicAlgorithms/ and music21/corpus/,
# and those osmd-test-data/ and partitura-tests/ files with a two-staff part or a piano named.
# Needs mscore3 on PATH; MuseScore's .mid files are cached in BUILD_DIR/musescore_midi.
set -euo pipefail
cd "$(dirname "$0")/.."

build_dir=${1:-build/release}
shift || true
corpus=${PH_CORPUS_DIR:-../shared/corpus}
if [ ! -d "$corpus" ]; then
  echo "musescore_agreement.sh: no corpus at $corpus (set PH_CORPUS_DIR)" >&2
  exit 2
fi
cmake --build "$build_dir" --target musescore_agreement_report >&2

list() {
  for dir in "$@"; do
    [ -d "$corpus/$dir" ] || continue
    find "$corpus/$dir" -type f \( -name '*.xml' -o -name '*.musicxml' -o -name '*.mxl' \) | sort
  done
}
mapfile -t piano < <(list pianoplayer BeiwenLiu-MusicAlgorithms music21/corpus)
mapfile -t maybe < <(list osmd-test-data partitura-tests)
"$build_dir/tests/scores/musescore_agreement_report" --base "$corpus" "$@" \
  "${piano[@]}" --if-piano "${maybe[@]}"

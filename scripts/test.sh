#!/usr/bin/env bash
# Sets up, builds and runs the whole test suite. Under CI=true it also builds and runs the
# suite with AddressSanitizer + UndefinedBehaviorSanitizer and runs the reader's fuzzer for a
# bounded time with the shared corpus as seed.
set -euo pipefail
cd "$(dirname "$0")/.."

bash scripts/setup.sh
jobs=$(nproc)

echo "== release build and tests"
bash scripts/build.sh release
ctest --test-dir build/release --output-on-failure -j "$jobs"

if [ "${CI:-}" = "true" ]; then
  echo "== ASan+UBSan build and tests"
  bash scripts/build.sh asan
  ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1 \
    ctest --test-dir build/asan --output-on-failure -j "$jobs" -LE slow
  if [ -x scripts/fuzz.sh ]; then
    echo "== fuzzing the score reader"
    bash scripts/fuzz.sh build/asan 60
  fi
fi

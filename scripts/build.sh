#!/usr/bin/env bash
# Configures and builds one configuration with Ninja: release (default) or asan.
#   scripts/build.sh [release|asan] [ninja targets...]
# release: GCC, optimised, benchmarks included. asan: clang-14 with AddressSanitizer and
# UndefinedBehaviorSanitizer, plus the libFuzzer targets.
set -euo pipefail
cd "$(dirname "$0")/.."

config=${1:-release}
shift || true
dir=build/$config
case "$config" in
  release)
    args=(-DCMAKE_BUILD_TYPE=Release)
    ;;
  asan)
    args=(-DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_C_COMPILER=clang-14
          -DCMAKE_CXX_COMPILER=clang++-14 -DPH_SANITIZE=ON -DPH_FUZZ=ON -DPH_BENCHMARKS=OFF)
    ;;
  *)
    echo "build.sh: unknown configuration '$config' (release or asan)" >&2
    exit 2
    ;;
esac

if [ ! -f "$dir/build.ninja" ]; then
  cmake -S . -B "$dir" -G Ninja "${args[@]}"
fi
cmake --build "$dir" -- "$@"

#!/usr/bin/env bash
# Re-renders the raytrace golden images in tests/raytrace/golden/ from the current renderer.
# Run only after checking that a change of the pictures is intended; review them, then commit.
# Usage: scripts/update_golden.sh [build-dir]   (default: build/release)
set -euo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${1:-$root/build/release}"

cmake --build "$build" --target raytrace_statistical_test
PH_UPDATE_GOLDEN=1 "$build/tests/raytrace/raytrace_statistical_test" --gtest_filter='Golden.*'
# Check the fresh references pass against themselves.
"$build/tests/raytrace/raytrace_statistical_test" --gtest_filter='Golden.*'
ls -l "$root/tests/raytrace/golden"

#!/usr/bin/env bash
# Re-renders the golden images (tests/raytrace/golden/, tests/scene/golden/) from the current
# renderer and scene. Run only after checking that a change of the pictures is intended; review
# them, then commit.
# Usage: scripts/update_golden.sh [build-dir]   (default: build/release)
set -euo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${1:-$root/build/release}"

cmake --build "$build" --target raytrace_statistical_test scene_golden_test
for test in "raytrace/raytrace_statistical_test --gtest_filter=Golden.*" \
            "scene/scene_golden_test"; do
  # shellcheck disable=SC2086
  PH_UPDATE_GOLDEN=1 "$build/tests/"$test
  # The fresh references must pass against themselves.
  # shellcheck disable=SC2086
  "$build/tests/"$test
done
ls -l "$root/tests/raytrace/golden" "$root/tests/scene/golden"

#!/usr/bin/env bash
# Exports a bundled score as .glb (and the --json table of the same motion), then checks the file
# with an outside tool: `validator` (the Khronos glTF validator under node: no errors) or
# `blender` (a headless import whose armatures' actions must reproduce the table's fingertips).
# Usage: gltf_tool_test.sh validator|blender PIANOHANDS SOURCE_DIR WORK_DIR
# Exits 77 (ctest's skip) when the tool is absent outside CI; under CI=true that is a failure.
set -euo pipefail
tool=$1 pianohands=$2 source_dir=$3 work=$4

skip() {
  if [ "${CI:-}" = "true" ]; then
    echo "FAIL: $1 (CI=true: scripts/setup.sh installs it)"
    exit 1
  fi
  echo "SKIP: $1 (scripts/setup.sh installs it)"
  exit 77
}

case "$tool" in
  validator)
    command -v node >/dev/null || skip "node is not installed"
    if ! node -e "require('gltf-validator')" 2>/dev/null &&
       ! [ -d "$(npm root -g 2>/dev/null)/gltf-validator" ]; then
      skip "the npm package gltf-validator is not installed"
    fi
    ;;
  blender)
    command -v blender >/dev/null || skip "blender is not installed"
    ;;
  *)
    echo "unknown tool $tool"
    exit 2
    ;;
esac

mkdir -p "$work"
glb="$work/scale_$tool.glb"
table="$work/scale_$tool.json"
"$pianohands" export "$source_dir/scores/library/c_major_scale.musicxml" --fps 30 \
  --gltf "$glb" --json "$table"

if [ "$tool" = validator ]; then
  node "$source_dir/tests/scene/gltf_validate.js" "$glb"
else
  blender -b --factory-startup --python-exit-code 1 \
    --python "$source_dir/tests/scene/gltf_blender_check.py" -- "$glb" "$table"
fi

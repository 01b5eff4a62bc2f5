#!/usr/bin/env bash
# Sets up, builds and runs the main job on the bundled default score.
set -euo pipefail
cd "$(dirname "$0")/.."

bash scripts/setup.sh
bash scripts/build.sh release pianohands
score=${1:-scores/library/fur_elise.musicxml}
build/release/apps/pianohands info "$score"

#!/usr/bin/env bash
# Sets up, builds and runs the main job on the bundled default score: read it, generate both
# arms' motion with the paper's prior IK and pre-keying (pattern Cb), and score that motion.
# (Rendering the movie comes with the scene and movie issues.) Outputs go to out/demo/.
set -euo pipefail
cd "$(dirname "$0")/.."

bash scripts/setup.sh
bash scripts/build.sh release pianohands
score=${1:-scores/library/fur_elise.musicxml}
name=$(basename "${score%.*}")
mkdir -p out/demo
ph=build/release/apps/pianohands
"$ph" info "$score"
"$ph" motion "$score" --method C --keyframes b -o "out/demo/$name.motion.json"
"$ph" metrics "out/demo/$name.motion.json"

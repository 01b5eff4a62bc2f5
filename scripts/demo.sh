#!/usr/bin/env bash
# Sets up, builds and runs the main job on the bundled default score: read it, generate both
# arms' motion with the paper's prior IK and pre-keying (pattern Cb), score that motion, render
# the frames at the preview preset (640×360, 30 fps) with 4 samples a pixel and the denoiser, and
# assemble out/demo/NAME.mp4 with sound.
#
#   scripts/demo.sh [SCORE] [--full]
#
# By default the render covers the first 8 s of the piece (240 frames at 30 fps), which fits
# in about a quarter of an hour on a 2-core machine with the build; --full renders all of it
# (about 1,300 frames of Für Elise: budget two hours there). A rerun resumes where it stopped.
set -euo pipefail
cd "$(dirname "$0")/.."

score=scores/library/fur_elise.musicxml
frames=1-240
for arg in "$@"; do
  case "$arg" in
    --full) frames="" ;;
    *) score=$arg ;;
  esac
done

bash scripts/setup.sh
bash scripts/build.sh release pianohands
name=$(basename "${score%.*}")
mkdir -p out/demo
ph=build/release/apps/pianohands
"$ph" info "$score"
"$ph" motion "$score" --method C --keyframes b -o "out/demo/$name.motion.json"
"$ph" metrics "out/demo/$name.motion.json"
"$ph" render "$score" --preset preview --spp 4 --method C --keyframes b --denoise \
  ${frames:+--frames "$frames"} --progress lines -o "out/demo/$name/beauty.%04d.exr"
bash scripts/make_movie.sh "out/demo/$name" -o "out/demo/$name.mp4"
echo "demo: the movie is out/demo/$name.mp4"

#!/usr/bin/env bash
# Sets up, builds and runs the main job on the bundled default score: read it, generate both
# arms' motion with the paper's prior IK and pre-keying (pattern Cb), score that motion, render
# every frame at the preview preset (config/render/presets.toml: 480×270, 30 fps, 2 samples a
# pixel and the denoiser, the surface skin) and assemble out/demo/NAME.mp4 with sound.
#
#   scripts/demo.sh [SCORE] [--frames LIST] [-- render options...]
#
# The whole of Für Elise (about 1,300 frames) takes about a quarter of an hour on a fresh 2-core
# machine: 1.5 min of packages, 3 of build, 9–10 of render at about 0.85 CPU-s a frame. --frames (e.g. 1-240) draws only those frames; what
# follows `--` goes to `pianohands render` (e.g. -- --preset film). A rerun resumes where it
# stopped and redraws nothing that is complete.
set -euo pipefail
cd "$(dirname "$0")/.."

score=scores/library/fur_elise.musicxml
render_args=()
while [ $# -gt 0 ]; do
  case "$1" in
    --frames)
      [ $# -ge 2 ] || { echo "demo: --frames needs a list, e.g. 1-240" >&2; exit 2; }
      render_args+=(--frames "$2")
      shift 2
      ;;
    --full) shift ;;  # the whole piece is the default now
    --)
      shift
      render_args+=("$@")
      break
      ;;
    -*)
      echo "demo: unknown option '$1' (render options go after --)" >&2
      exit 2
      ;;
    *)
      score=$1
      shift
      ;;
  esac
done

bash scripts/setup.sh --demo
bash scripts/build.sh release pianohands
name=$(basename "${score%.*}")
mkdir -p out/demo
ph=build/release/apps/pianohands
"$ph" info "$score"
"$ph" motion "$score" --method C --keyframes b -o "out/demo/$name.motion.json"
"$ph" metrics "out/demo/$name.motion.json"
"$ph" render "$score" --preset preview --method C --keyframes b --progress lines \
  ${render_args[@]+"${render_args[@]}"} -o "out/demo/$name/beauty.%04d.exr"
bash scripts/make_movie.sh "out/demo/$name" -o "out/demo/$name.mp4"
echo "demo: the movie is out/demo/$name.mp4"

#!/usr/bin/env bash
# Renders a score's movie on a Slurm cluster: the frames as an array job of chunks, then the
# movie (scripts/make_movie.sh) as a job that starts only when every chunk succeeded (afterok).
#
#   scripts/slurm_render.sh SCORE [--chunk N] [--cpus N] [--movie OUT.mp4] [--sbatch ARG]...
#                           [render options...]
#
# Render options (--preset, --frames, --output, --fps, ...) go to `pianohands render` unchanged.
# Task i of the array runs `pianohands render SCORE ... --chunk N` with SLURM_ARRAY_TASK_ID=i,
# which draws entries [i·N, (i+1)·N) of the frames (frames i·N+1 … (i+1)·N of the whole piece);
# a rerun of a task skips its complete frames. The output folder must be on storage every node
# shares. --cpus sets --cpus-per-task (the render uses $SLURM_CPUS_PER_TASK threads); --sbatch
# passes one more argument to both sbatch calls (e.g. --sbatch --partition=gpu). PH_PROGRAM
# names the program (default build/release/apps/pianohands). Prints the two job ids.
set -euo pipefail

die() {
  echo "slurm_render: $*" >&2
  exit 1
}

repo=$(cd "$(dirname "$0")/.." && pwd)
program=${PH_PROGRAM:-$repo/build/release/apps/pianohands}
chunk=24
cpus=""
movie=""
sbatch_args=()
render_args=()
score=""
while [ $# -gt 0 ]; do
  case "$1" in
    --chunk)
      [ $# -ge 2 ] || die "--chunk needs a number"
      chunk=$2
      shift 2
      ;;
    --cpus)
      [ $# -ge 2 ] || die "--cpus needs a number"
      cpus=$2
      shift 2
      ;;
    --movie)
      [ $# -ge 2 ] || die "--movie needs a file name"
      movie=$2
      shift 2
      ;;
    --sbatch)
      [ $# -ge 2 ] || die "--sbatch needs an argument"
      sbatch_args+=("$2")
      shift 2
      ;;
    -h | --help)
      sed -n '2,16p' "$0" | sed 's/^# \{0,1\}//'
      exit 0
      ;;
    *)
      if [ -z "$score" ] && [ "${1#-}" = "$1" ]; then
        score=$1
      else
        render_args+=("$1")
      fi
      shift
      ;;
  esac
done
[ -n "$score" ] || die "usage: slurm_render.sh SCORE [--chunk N] [render options]"
[ -f "$score" ] || die "$score: no such score"
[[ "$chunk" =~ ^[1-9][0-9]*$ ]] || die "--chunk: expected a positive integer, got '$chunk'"
[ -z "$cpus" ] || [[ "$cpus" =~ ^[1-9][0-9]*$ ]] || die "--cpus: expected a positive integer"
[ -x "$program" ] || die "$program: not found or not executable (build it, or set PH_PROGRAM)"
command -v sbatch > /dev/null || die "sbatch not found: is this a Slurm cluster?"
score=$(cd "$(dirname "$score")" && pwd)/$(basename "$score")

# How many frames, and where they go: the program plans without rendering.
plan=$("$program" render "$score" "${render_args[@]}" --plan) || die "the render options are bad"
frames=$(printf '%s\n' "$plan" | sed -nE 's/.*"frames": *([0-9]+).*/\1/p')
folder=$(printf '%s\n' "$plan" | sed -nE 's/.*"folder": *"([^"]*)".*/\1/p')
[ -n "$frames" ] && [ -n "$folder" ] || die "cannot read the plan: $plan"
[ "$frames" -gt 0 ] || die "no frames to render"
tasks=$(((frames + chunk - 1) / chunk))
case "$folder" in /*) ;; *) folder=$PWD/$folder ;; esac
mkdir -p "$folder/slurm" || die "$folder: cannot create the output folder"
[ -n "$movie" ] || movie=$folder/movie.mp4

quoted() { printf '%q ' "$@"; }
cpu_args=()
[ -z "$cpus" ] || cpu_args=(--cpus-per-task="$cpus")
render_cmd="$(quoted "$program" render "$score" "${render_args[@]}" --chunk "$chunk" --progress lines)"
array=$(sbatch --parsable --job-name=ph-render --array=0-$((tasks - 1)) "${cpu_args[@]}" \
  --output="$folder/slurm/render_%A_%a.log" "${sbatch_args[@]}" --chdir="$PWD" \
  --wrap="$render_cmd") || die "sbatch refused the render array"
array=${array%%;*}
encode_cmd="$(quoted bash "$repo/scripts/make_movie.sh" "$folder" -o "$movie")"
encode=$(sbatch --parsable --job-name=ph-movie --dependency=afterok:"$array" \
  --output="$folder/slurm/movie_%j.log" "${sbatch_args[@]}" --chdir="$PWD" \
  --wrap="$encode_cmd") || die "sbatch refused the movie job"
encode=${encode%%;*}
echo "slurm_render: $frames frames in $tasks tasks of $chunk: array job $array, movie job $encode -> $movie"
echo "array=$array"
echo "movie=$encode"

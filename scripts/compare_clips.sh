#!/usr/bin/env bash
# Assembles the movies of `pianohands compare`: one movie a pattern (scripts/make_movie.sh), a
# labelled 4 x 2 grid of all eight, a still contact sheet at chosen moments (the paper's
# Fig. 10: one row a pattern, one column a moment) and the side-by-side pair movies of
# pairs.csv for a paired-comparison study.
#
#   scripts/compare_clips.sh DIR [--moments 1.0,2.5,4.0] [--no-audio] [--no-pairs] [--crf N]
#                                [--sheet-only]
#
# DIR is the folder of `pianohands compare` (compare.json, pairs.csv, DIR/Aa ... DIR/Db). It
# writes DIR/Aa.mp4 ... DIR/Db.mp4, DIR/grid.mp4, DIR/contact_sheet.png and
# DIR/pairs/pair_NN.mp4, each under a temporary name renamed when complete. A moment is a time
# in the piece (s); it shows the rendered frame nearest to it. The pair movies carry no pattern
# names: judges see "pair N" only. --sheet-only makes the contact sheet alone, e.g. of a render
# of just the frames of the moments (--frames 22,37,52). Exit status 1 on any error.
set -euo pipefail

die() {
  echo "compare_clips: $*" >&2
  exit 1
}

dir=""
moments="1.0,2.5,4.0"
audio_flag=()
pairs=1
movies=1
crf=18
font=${PH_FONT:-/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf}
while [ $# -gt 0 ]; do
  case "$1" in
    --moments)
      [ $# -ge 2 ] || die "--moments needs a list of seconds, e.g. 1.0,2.5,4.0"
      moments=$2
      shift 2
      ;;
    --no-audio)
      audio_flag=(--no-audio)
      shift
      ;;
    --no-pairs)
      pairs=0
      shift
      ;;
    --sheet-only)
      movies=0
      pairs=0
      shift
      ;;
    --crf)
      [ $# -ge 2 ] || die "--crf needs a number"
      crf=$2
      shift 2
      ;;
    -h | --help)
      sed -n '2,16p' "$0" | sed 's/^# \{0,1\}//'
      exit 0
      ;;
    -*) die "unknown option '$1' (see --help)" ;;
    *)
      [ -z "$dir" ] || die "one DIR only (got '$dir' and '$1')"
      dir=$1
      shift
      ;;
  esac
done
[ -n "$dir" ] || die "usage: compare_clips.sh DIR [--moments 1.0,2.5,4.0] [--no-audio]"
[ -d "$dir" ] || die "$dir: no such folder"
for tool in ffmpeg ffprobe jq awk; do
  command -v "$tool" > /dev/null || die "$tool not found (scripts/setup.sh installs it)"
done
[ -f "$font" ] || die "$font: no font for the labels (fonts-dejavu-core; or PH_FONT)"
record="$dir/compare.json"
[ -f "$record" ] || die "$record: not found (run pianohands compare first)"
[ "$(jq -r '.rendered' "$record")" = "true" ] ||
  die "$record: rendered with --metrics-only; there are no frames"
mapfile -t patterns < <(jq -r '.patterns[]' "$record")
[ ${#patterns[@]} -eq 8 ] || die "$record: expected 8 patterns, found ${#patterns[@]}"
fps=$(jq -er '.frames_per_second' "$record") || die "$record: no frames_per_second"
t1=$(jq -er '.first_frame_time_s' "$record") || die "$record: no first_frame_time_s"
png=$(jq -er '.png_pattern' "$record") || die "$record: no png_pattern"
here=$(cd "$(dirname "$0")" && pwd)

work=$(mktemp -d "${TMPDIR:-/tmp}/compare_clips.XXXXXX")
trap 'rm -rf "$work"' EXIT
encode=(-c:v libx264 -preset medium -crf "$crf" -pix_fmt yuv420p -colorspace bt709
  -color_primaries bt709 -color_trc bt709 -color_range tv -movflags +faststart)

# Runs ffmpeg into a temporary beside $1 and renames it into place.
ffmpeg_to() {
  local out=$1
  shift
  local tmp
  tmp="$(dirname "$out")/.$(basename "${out%.*}").tmp$$.${out##*.}"
  if ! ffmpeg -nostdin -y -loglevel error "$@" "$tmp" 2> "$work/ffmpeg.log"; then
    rm -f "$tmp"
    die "ffmpeg failed for $out: $(tail -n 5 "$work/ffmpeg.log")"
  fi
  mv -f "$tmp" "$out"
}

# A label in the top-left corner of a tile of height $2.
label() {
  local size=$(($2 / 8))
  [ "$size" -ge 8 ] || size=8
  printf "drawtext=fontfile=%s:text='%s':x=%d:y=%d:fontsize=%d:fontcolor=white:box=1:boxcolor=black@0.5" \
    "$font" "$1" $((size / 3 + 1)) $((size / 3 + 1)) "$size"
}

# The frames rendered (those of the first pattern; compare renders the same for all).
mapfile -t numbers < <(ls -1 "$dir/${patterns[0]}" |
  sed -nE "s/^$(printf '%s' "$png" | sed -e 's/[.]/\\./g' -e 's/%0\{0,1\}[0-9]*d/([0-9]+)/')\$/\\1/p" |
  sed -E 's/^0+([0-9])/\1/' | sort -n)
[ ${#numbers[@]} -gt 0 ] || die "$dir/${patterns[0]}: no frames"
# shellcheck disable=SC2059 # the PNG pattern of compare.json is a printf format
first_png="$dir/${patterns[0]}/$(printf "$png" "${numbers[0]}")"
size=$(ffprobe -v error -select_streams v:0 -show_entries stream=width,height -of csv=p=0:s=x \
  "$first_png") || die "ffprobe cannot read $first_png"
w=${size%x*}
h=${size#*x}

# --- One movie a pattern.
if [ "$movies" = 1 ]; then
  for p in "${patterns[@]}"; do
    "$here/make_movie.sh" "$dir/$p" -o "$dir/$p.mp4" --crf "$crf" "${audio_flag[@]}" > /dev/null
  done

  # --- The grid: 4 columns x 2 rows in the order of compare.json, each tile named.
  inputs=()
  filter=""
  stack=""
  for i in "${!patterns[@]}"; do
    inputs+=(-i "$dir/${patterns[$i]}.mp4")
    filter+="[$i:v]$(label "${patterns[$i]}" "$h")[v$i];"
    stack+="[v$i]"
  done
  layout="0_0|w0_0|w0+w1_0|w0+w1+w2_0|0_h0|w4_h0|w4+w5_h0|w4+w5+w6_h0"
  ffmpeg_to "$dir/grid.mp4" "${inputs[@]}" -filter_complex "${filter}${stack}xstack=inputs=8:layout=${layout}[v]" \
    -map "[v]" -map "0:a?" -c:a copy "${encode[@]}"
fi

# --- The contact sheet: the frame nearest each moment, one row a pattern.
IFS=',' read -r -a times <<< "$moments"
[ ${#times[@]} -ge 1 ] || die "--moments: no moments"
inputs=()
filter=""
stack=""
layout=""
k=0
for r in "${!patterns[@]}"; do
  for c in "${!times[@]}"; do
    t=${times[$c]}
    [[ "$t" =~ ^[0-9]+([.][0-9]*)?$ ]] || die "--moments: '$t' is not a time in seconds"
    want=$(awk -v t="$t" -v t1="$t1" -v r="$fps" 'BEGIN { printf "%d", (t - t1) * r + 1.5 }')
    best=${numbers[0]}
    for n in "${numbers[@]}"; do
      d=$((n - want))
      b=$((best - want))
      [ "${d#-}" -lt "${b#-}" ] && best=$n
    done
    if [ "$r" -eq 0 ] && [ $((best - want)) -ne 0 ]; then
      echo "compare_clips: moment $t s is not rendered; showing frame $best instead of $want" >&2
    fi
    # shellcheck disable=SC2059 # the PNG pattern of compare.json is a printf format
    file="$dir/${patterns[$r]}/$(printf "$png" "$best")"
    [ -f "$file" ] || die "$file: missing (finish the render first)"
    inputs+=(-i "$file")
    filter+="[$k:v]$(label "${patterns[$r]} ${t} s" "$h")[v$k];"
    stack+="[v$k]"
    x="0"
    for ((j = 0; j < c; ++j)); do x+="+w0"; done
    y="0"
    for ((j = 0; j < r; ++j)); do y+="+h0"; done
    layout+="${layout:+|}${x}_${y}"
    k=$((k + 1))
  done
done
if [ "$k" -eq 1 ]; then
  sheet_filter="[0:v]$(label "${patterns[0]} ${times[0]} s" "$h")[v]"
else
  sheet_filter="${filter}${stack}xstack=inputs=$k:layout=${layout}[v]"
fi
ffmpeg_to "$dir/contact_sheet.png" "${inputs[@]}" -filter_complex "$sheet_filter" -map "[v]" \
  -frames:v 1

# --- The pair movies, blind: "pair N" only.
if [ "$pairs" = 1 ]; then
  [ -f "$dir/pairs.csv" ] || die "$dir/pairs.csv: not found"
  mkdir -p "$dir/pairs"
  tail -n +2 "$dir/pairs.csv" | while IFS=, read -r id left right; do
    if [ ! -f "$dir/$left.mp4" ] || [ ! -f "$dir/$right.mp4" ]; then
      die "pair $id: no movie of $left or $right"
    fi
    ffmpeg_to "$(printf '%s/pairs/pair_%02d.mp4' "$dir" "$id")" -i "$dir/$left.mp4" -i "$dir/$right.mp4" \
      -filter_complex "[0:v][1:v]hstack=inputs=2,$(label "pair $id" "$h")[v]" -map "[v]" \
      -map "0:a?" -c:a copy "${encode[@]}"
  done
fi
echo "compare_clips: ${#patterns[@]} movies, grid ${w}x${h} tiles, contact sheet of ${#times[@]} moments -> $dir"

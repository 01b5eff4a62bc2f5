#!/usr/bin/env bash
# Assembles the PNG frames of a render into an H.264 MP4 (yuv420p, BT.709 matrix and tags, even
# dimensions) with the performance's sound, rendered by fluidsynth and aligned to the frames.
#
#   scripts/make_movie.sh FRAMES_DIR [-o movie.mp4] [--no-audio] [--crf N]
#
# FRAMES_DIR holds the frames of `pianohands render` and its render.json, which gives the frame
# rate, the PNG names, the MIDI file (performance.mid) and audio_offset_s: the movie time at
# which the performance's t = 0 plays (the lead-in minus the motion's start), so that each note
# sounds on the frame where its key reaches the bottom. Without render.json, every *.png of the
# folder is taken in name order at --fps (default 30), without sound.
# The movie is written under a temporary name and renamed when complete. Exit status 1 on any
# error, with a message naming what is wrong.
set -euo pipefail

die() {
  echo "make_movie: $*" >&2
  exit 1
}

frames_dir=""
out=""
audio=1
crf=18
fps_flag=""
soundfont=${PH_SOUNDFONT:-/usr/share/sounds/sf2/FluidR3_GM.sf2}
while [ $# -gt 0 ]; do
  case "$1" in
    -o | --output)
      [ $# -ge 2 ] || die "$1 needs a file name"
      out=$2
      shift 2
      ;;
    --no-audio)
      audio=0
      shift
      ;;
    --crf)
      [ $# -ge 2 ] || die "--crf needs a number"
      crf=$2
      shift 2
      ;;
    --fps)
      [ $# -ge 2 ] || die "--fps needs a number"
      fps_flag=$2
      shift 2
      ;;
    -h | --help)
      sed -n '2,13p' "$0" | sed 's/^# \{0,1\}//'
      exit 0
      ;;
    -*) die "unknown option '$1' (see --help)" ;;
    *)
      [ -z "$frames_dir" ] || die "one FRAMES_DIR only (got '$frames_dir' and '$1')"
      frames_dir=$1
      shift
      ;;
  esac
done
[ -n "$frames_dir" ] || die "usage: make_movie.sh FRAMES_DIR [-o movie.mp4] [--no-audio]"
[ -d "$frames_dir" ] || die "$frames_dir: no such folder"
for tool in ffmpeg ffprobe; do
  command -v "$tool" > /dev/null || die "$tool not found (scripts/setup.sh installs it)"
done
[ -n "$out" ] || out="$frames_dir/movie.mp4"
out_dir=$(dirname "$out")
[ -d "$out_dir" ] || die "$out_dir: the movie's folder does not exist"
[ -w "$out_dir" ] || die "$out_dir: the movie's folder is not writable"

work=$(mktemp -d "${TMPDIR:-/tmp}/make_movie.XXXXXX")
tmp_movie="$out_dir/.$(basename "${out%.*}").tmp$$.mp4"
cleanup() {
  rm -rf "$work"
  rm -f "$tmp_movie"
}
trap cleanup EXIT

# --- What to assemble: render.json, or every PNG of the folder.
json="$frames_dir/render.json"
midi=""
offset_s=0
inputs=()
if [ -f "$json" ]; then
  command -v jq > /dev/null || die "jq not found (scripts/setup.sh installs it)"
  fps=$(jq -er '.frames_per_second' "$json") || die "$json: no frames_per_second"
  pattern=$(jq -er '.png_pattern' "$json") || die "$json: no png_pattern"
  offset_s=$(jq -er '.audio_offset_s // 0' "$json")
  midi_name=$(jq -r '.midi // empty' "$json")
  [ -z "$midi_name" ] || midi="$frames_dir/$midi_name"
  [ -z "$fps_flag" ] || fps=$fps_flag
  # The frame numbers present: the pattern's %0Nd as a regular expression.
  regex=$(printf '%s' "$pattern" | sed -e 's/[.[\*^$]/\\&/g' -e 's/%0\{0,1\}[0-9]*d/([0-9]+)/')
  mapfile -t numbers < <(ls -1 "$frames_dir" | sed -nE "s/^${regex}\$/\\1/p" |
    sed -E 's/^0+([0-9])/\1/' | sort -n)
  [ ${#numbers[@]} -gt 0 ] || die "$frames_dir: no frames matching $pattern"
  first=${numbers[0]}
  last=${numbers[${#numbers[@]} - 1]}
  count=$((last - first + 1))
  if [ "$count" -ne ${#numbers[@]} ]; then
    die "$frames_dir: frames $first-$last have $((count - ${#numbers[@]})) missing; finish the render first"
  fi
  # The movie starts at its first frame: the sound moves earlier by the frames before it.
  offset_s=$(awk -v o="$offset_s" -v f="$first" -v r="$fps" 'BEGIN { printf "%.6f", o - (f - 1) / r }')
  inputs=(-start_number "$first" -i "$frames_dir/$pattern")
else
  fps=${fps_flag:-30}
  count=$(find "$frames_dir" -maxdepth 1 -name '*.png' ! -name '.*' | wc -l)
  [ "$count" -gt 0 ] || die "$frames_dir: no frames (no render.json and no PNG files)"
  inputs=(-pattern_type glob -i "$frames_dir/[!.]*.png")
fi
duration_s=$(awk -v n="$count" -v r="$fps" 'BEGIN { printf "%.6f", n / r }')

# --- The sound: the MIDI through fluidsynth and a General MIDI piano, delayed to the frames.
audio_args=()
if [ "$audio" = 1 ] && [ -n "$midi" ]; then
  [ -f "$midi" ] || die "$midi: render.json names it but it does not exist (or use --no-audio)"
  command -v fluidsynth > /dev/null || die "fluidsynth not found (or use --no-audio)"
  [ -f "$soundfont" ] || die "$soundfont: no soundfont (fluid-soundfont-gm; or PH_SOUNDFONT)"
  fluidsynth -ni -g 0.6 -F "$work/sound.wav" -r 48000 "$soundfont" "$midi" > "$work/fluidsynth.log" 2>&1 ||
    die "fluidsynth failed on $midi: $(tail -n 3 "$work/fluidsynth.log")"
  [ -s "$work/sound.wav" ] || die "fluidsynth wrote no sound for $midi"
  filter=$(awk -v o="$offset_s" 'BEGIN {
    if (o >= 0) printf "adelay=delays=%d:all=1,apad", o * 1000 + 0.5;
    else printf "atrim=start=%.6f,asetpts=PTS-STARTPTS,apad", -o }')
  audio_args=(-i "$work/sound.wav" -map 0:v:0 -map 1:a:0 -af "$filter" -c:a aac -b:a 192k)
fi

# --- The picture: even dimensions, BT.709 matrix into limited-range 4:2:0, tagged as BT.709.
vf="scale=trunc(iw/2)*2:trunc(ih/2)*2:flags=bicubic:out_color_matrix=bt709:out_range=tv,format=yuv420p"
if ! ffmpeg -nostdin -y -loglevel error -xerror -framerate "$fps" "${inputs[@]}" "${audio_args[@]}" \
  -vf "$vf" -c:v libx264 -preset medium -crf "$crf" -pix_fmt yuv420p \
  -colorspace bt709 -color_primaries bt709 -color_trc bt709 -color_range tv \
  -r "$fps" -t "$duration_s" -movflags +faststart "$tmp_movie" 2> "$work/ffmpeg.log"; then
  die "ffmpeg failed: $(tail -n 5 "$work/ffmpeg.log")"
fi
# A frame ffmpeg could not read is skipped with only a message: count what was encoded.
encoded=$(ffprobe -v error -select_streams v:0 -count_packets -show_entries stream=nb_read_packets \
  -of csv=p=0 "$tmp_movie") || die "ffprobe cannot read the movie ffmpeg wrote"
[ "$encoded" = "$count" ] ||
  die "ffmpeg encoded $encoded of $count frames (an unreadable PNG?): $(tail -n 3 "$work/ffmpeg.log")"
mv -f "$tmp_movie" "$out"
sound="no sound"
[ ${#audio_args[@]} -eq 0 ] || sound="sound from $(basename "$midi") at ${offset_s} s"
echo "make_movie: $count frames at $fps fps, $sound -> $out"

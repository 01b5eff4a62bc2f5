#!/usr/bin/env bash
# scripts/make_movie.sh: the MP4's format and tags, the sound's alignment to the frames within
# one frame, and its errors (missing folder, no frames, gaps, a broken frame, ffmpeg failing).
set -euo pipefail
repo=$(cd "$(dirname "$0")/../.." && pwd)
movie="$repo/scripts/make_movie.sh"
work=$(mktemp -d "${TMPDIR:-/tmp}/make_movie_test.XXXXXX")
trap 'rm -rf "$work"' EXIT
failures=0
fail() {
  echo "FAIL: $*" >&2
  failures=$((failures + 1))
}

fps=30
offset_s=0.5
frames="$work/frames"
mkdir -p "$frames"
# 90 frames of an odd size (65x37): the movie must round it to even dimensions.
ffmpeg -nostdin -loglevel error -f lavfi -i "testsrc=s=65x37:r=$fps" -frames:v 90 \
  "$frames/beauty.%04d.png"
# A MIDI file (format 0, 480 ticks a quarter, 120 bpm) with one note on at tick 960 = 1.000 s.
printf 'MThd\x00\x00\x00\x06\x00\x00\x00\x01\x01\xe0MTrk\x00\x00\x00\x18' > "$frames/performance.mid"
printf '\x00\xff\x51\x03\x07\xa1\x20\x00\xc0\x00\x87\x40\x90\x3c\x64\x83\x60\x80\x3c\x40' \
  >> "$frames/performance.mid"
printf '\x00\xff\x2f\x00' >> "$frames/performance.mid"
cat > "$frames/render.json" << EOF
{"frames_per_second": $fps, "png_pattern": "beauty.%04d.png", "midi": "performance.mid",
 "audio_offset_s": $offset_s}
EOF

# The first sample above a threshold (about -40 dBFS), in seconds, of any file with sound.
onset_s() {
  ffmpeg -nostdin -loglevel error -i "$1" -vn -ac 1 -ar 48000 -f s16le - | od -An -v -td2 -w2 |
    awk '!found { v = $1 < 0 ? -$1 : $1; if (v > 300) { t = (NR - 1) / 48000; found = 1 } }
         END { if (found) printf "%.5f", t; else print "none" }'
}

# --- The movie and its tags.
out="$work/movie.mp4"
bash "$movie" "$frames" -o "$out" > "$work/log" 2>&1 || fail "make_movie failed: $(cat "$work/log")"
probe() { ffprobe -v error -select_streams "$1" -show_entries "stream=$2" -of csv=p=0 "$out"; }
[ "$(probe v:0 codec_name)" = h264 ] || fail "video codec $(probe v:0 codec_name), not h264"
[ "$(probe v:0 pix_fmt)" = yuv420p ] || fail "pixel format $(probe v:0 pix_fmt)"
[ "$(probe v:0 width,height)" = "64,36" ] || fail "size $(probe v:0 width,height), not 64,36"
[ "$(probe v:0 color_space,color_transfer,color_primaries)" = "bt709,bt709,bt709" ] ||
  fail "colour tags $(probe v:0 color_space,color_transfer,color_primaries)"
[ "$(probe v:0 r_frame_rate)" = "$fps/1" ] || fail "frame rate $(probe v:0 r_frame_rate)"
[ "$(probe v:0 nb_frames)" = 90 ] || fail "$(probe v:0 nb_frames) frames, not 90"
[ "$(probe a:0 codec_name)" = aac ] || fail "no AAC sound track"
ls -a "$work" | grep -q '\.tmp' && fail "a temporary movie was left behind"

# --- The sound: the note at 1.000 s of the performance sounds at offset + 1.000 s of the movie
# (plus fluidsynth's attack, measured on the MIDI rendered alone), within one frame.
fluidsynth -ni -g 0.6 -F "$work/direct.wav" -r 48000 /usr/share/sounds/sf2/FluidR3_GM.sf2 \
  "$frames/performance.mid" > /dev/null 2>&1
direct=$(onset_s "$work/direct.wav")
muxed=$(onset_s "$out")
echo "note at 1.000 s: fluidsynth sounds it at $direct s, the movie at $muxed s (offset $offset_s s)"
[ "$direct" != none ] && [ "$muxed" != none ] || fail "no sound found (direct $direct, movie $muxed)"
if [ "$direct" != none ] && [ "$muxed" != none ]; then
  awk -v d="$direct" -v f=$fps 'BEGIN { exit !(d - 1.0 >= 0 && d - 1.0 < 1 / f) }' ||
    fail "fluidsynth's attack $direct - 1.000 s is not within a frame"
  awk -v m="$muxed" -v d="$direct" -v o=$offset_s -v f=$fps \
    'BEGIN { e = m - (d + o); exit !(e > -1 / f && e < 1 / f) }' ||
    fail "the movie's note at $muxed s is more than a frame from $direct + $offset_s s"
fi

# --- A movie of frames 31-90 only starts a second later: its sound moves a second earlier.
part="$work/part"
mkdir -p "$part"
cp "$frames/render.json" "$frames/performance.mid" "$part/"
for n in $(seq 31 90); do cp "$frames/beauty.$(printf %04d "$n").png" "$part/"; done
bash "$movie" "$part" -o "$work/part.mp4" > "$work/log" 2>&1 || fail "partial movie: $(cat "$work/log")"
part_onset=$(onset_s "$work/part.mp4")
awk -v m="$part_onset" -v d="$direct" -v o=$offset_s -v f=$fps \
  'BEGIN { e = m - (d + o - 1); exit !(e > -1 / f && e < 1 / f) }' ||
  fail "frames 31-90: the note at $part_onset s, expected $direct + $offset_s - 1 s"

# --- Errors: a message and a non-zero exit, and never a movie.
expect_error() {
  local what=$1 pattern=$2
  shift 2
  if bash "$movie" "$@" > "$work/log" 2>&1; then
    fail "$what: exit status 0"
  elif ! grep -q "$pattern" "$work/log"; then
    fail "$what: message '$(cat "$work/log")' does not say '$pattern'"
  fi
}
expect_error "missing folder" "no such folder" "$work/nowhere" -o "$work/x.mp4"
mkdir -p "$work/empty"
echo '{"frames_per_second": 30, "png_pattern": "b.%04d.png"}' > "$work/empty/render.json"
expect_error "no frames" "no frames" "$work/empty" -o "$work/x.mp4"
rm "$work/empty/render.json"
expect_error "no frames, no render.json" "no frames" "$work/empty" -o "$work/x.mp4"
gap="$work/gap"
cp -r "$frames" "$gap"
rm "$gap/beauty.0040.png"
expect_error "a missing frame" "missing" "$gap" -o "$work/x.mp4"
cp "$frames/render.json" "$gap/beauty.0040.png"  # not a PNG
expect_error "an unreadable frame" "ffmpeg failed" "$gap" -o "$work/x.mp4"
expect_error "ffmpeg failing" "ffmpeg failed" "$frames" --crf nonsense -o "$work/x.mp4"
expect_error "bad option" "unknown option" "$frames" --bogus
[ ! -e "$work/x.mp4" ] || fail "a failed run left a movie"
ls -a "$work" | grep -q '\.tmp' && fail "a failed run left a temporary movie"

if [ "$failures" -gt 0 ]; then
  echo "make_movie_test: $failures failures" >&2
  exit 1
fi
echo "make_movie_test: all checks passed"

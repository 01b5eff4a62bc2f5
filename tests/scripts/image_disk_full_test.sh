#!/usr/bin/env bash
# raytrace's own image writers on a disk that fills up: `pianohands render-obj` writes an EXR
# that fits on a tiny tmpfs and then a PNG that does not. It must fail with a message naming the
# PNG, leave neither a PNG nor a temporary behind (OpenImageIO's PNG writer alone was seen to
# close a truncated file without an error), and the EXR must hold the clean run's pixels (not
# its bytes: its metadata holds the render time).
#   image_disk_full_test.sh PIANOHANDS SOURCE_DIR
# Exit status 77 (skipped) when a tmpfs cannot be mounted.
set -euo pipefail
ph=$1
src=$2
work=$(mktemp -d "${TMPDIR:-/tmp}/image_disk_full_test.XXXXXX")
mounted=0
cleanup() {
  [ "$mounted" = 0 ] || umount "$work/full"
  rm -rf "$work"
}
trap cleanup EXIT
skip() {
  echo "image_disk_full_test: skipped: $*"
  exit 77
}
fail() {
  echo "image_disk_full_test: FAIL: $*" >&2
  exit 1
}
[ "$(id -u)" -eq 0 ] || skip "needs root to mount a tmpfs"
mkdir -p "$work/full" "$work/clean"
args=(render-obj "$src/tests/raytrace/data/cornell_box.obj" --eye 0 1 3.5 --look-at 0 1 0
      --fov 40 --spp 4 --resolution 96x96 --threads 1)
"$ph" "${args[@]}" -o "$work/clean/b.png" > /dev/null || fail "the clean run failed"
exr_size=$(stat -c %s "$work/clean/b.exr")
png_size=$(stat -c %s "$work/clean/b.png")
# Room for the EXR and a page, not for the PNG as well.
pages=$(((exr_size + 4095) / 4096 + 1))
[ "$png_size" -gt 4096 ] || fail "the clean PNG ($png_size bytes) is too small to overflow a page"
mount -t tmpfs -o size=$((pages * 4096)) tmpfs "$work/full" 2> "$work/mount.log" ||
  skip "cannot mount a tmpfs: $(cat "$work/mount.log")"
mounted=1
if "$ph" "${args[@]}" -o "$work/full/b.png" > /dev/null 2> "$work/log"; then
  fail "the run on a full disk succeeded"
fi
grep -q "b.png" "$work/log" || fail "the message does not name the PNG: $(cat "$work/log")"
[ ! -e "$work/full/b.png" ] || fail "a PNG was left behind ($(stat -c %s "$work/full/b.png") bytes)"
idiff -q "$work/clean/b.exr" "$work/full/b.exr" > /dev/null || fail "the EXR does not read back as the clean run's pixels"
leftovers=$(find "$work/full" -name '.*' -type f | wc -l)
[ "$leftovers" -eq 0 ] || fail "$leftovers temporaries left behind: $(ls -a "$work/full")"
echo "image_disk_full_test: stopped with '$(cat "$work/log")'; the EXR is whole, no PNG left"

#!/usr/bin/env bash
# A disk that fills up during a render: a tiny tmpfs as the output folder. The job must stop
# with a message naming the frame and a non-zero exit, every file under a frame's own name must
# be complete (byte for byte a clean run's), and no temporary may be left behind.
#   disk_full_test.sh RENDER_JOB_DRIVER
# Exit status 77 (skipped) when a tmpfs cannot be mounted.
set -euo pipefail
driver=$1
work=$(mktemp -d "${TMPDIR:-/tmp}/disk_full_test.XXXXXX")
mounted=0
cleanup() {
  [ "$mounted" = 0 ] || umount "$work/full"
  rm -rf "$work"
}
trap cleanup EXIT
# Mounting needs root and a kernel that lets this container mount: skip where it cannot (the
# unit test RenderJob.AFailingFrameStops... covers the same logic with an injected writer).
skip() {
  echo "disk_full_test: skipped: $*"
  exit 77
}
fail() {
  echo "disk_full_test: FAIL: $*" >&2
  exit 1
}
mkdir -p "$work/full" "$work/clean"
[ "$(id -u)" -eq 0 ] || skip "needs root to mount a tmpfs"
mount -t tmpfs -o size=300k tmpfs "$work/full" 2> "$work/mount.log" ||
  skip "cannot mount a tmpfs: $(cat "$work/mount.log")"
mounted=1

args=(render tiny --frame-count 20 --resolution 160x90 --spp 1 --progress quiet)
"$driver" "${args[@]}" -o "$work/clean/b.%04d.exr" || fail "the clean run failed"
if "$driver" "${args[@]}" -o "$work/full/b.%04d.exr" 2> "$work/log"; then
  fail "the run on a full disk succeeded"
fi
grep -q "frame [0-9]* (t = " "$work/log" || fail "the message does not name the frame: $(cat "$work/log")"
complete=0
for f in "$work/full"/*; do
  name=$(basename "$f")
  cmp -s "$f" "$work/clean/$name" || fail "$name is truncated or differs from the clean run"
  complete=$((complete + 1))
done
leftovers=$(find "$work/full" -name '.*' -type f | wc -l)
[ "$leftovers" -eq 0 ] || fail "$leftovers temporaries left behind: $(ls -a "$work/full")"
echo "disk_full_test: stopped with '$(cat "$work/log")'; $complete complete files, none truncated"

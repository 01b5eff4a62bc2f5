#!/usr/bin/env bash
# scripts/slurm_render.sh on a real single-node Slurm: this script starts munged, slurmctld and
# slurmd as root with a minimal slurm.conf in a temporary folder, submits a tiny render through
# the array, checks that every frame arrived exactly once and the movie was made, and stops the
# daemons it started by their process ids.
#   slurm_test.sh PROGRAM FRAMES [render options...]
# PROGRAM is `pianohands` (or a program with the same `render` flags); FRAMES the frames the
# options select. Exit status 77 (skipped) when not root, outside CI.
set -euo pipefail
repo=$(cd "$(dirname "$0")/../.." && pwd)
program=$1
expected=$2
shift 2

skip() {
  if [ "${CI:-}" = "true" ]; then
    echo "slurm_test: FAIL (CI=true must not skip): $*" >&2
    exit 1
  fi
  echo "slurm_test: skipped: $*"
  exit 77
}
[ "$(id -u)" -eq 0 ] || skip "needs root to start the Slurm daemons"
for tool in munged slurmctld slurmd sbatch squeue sinfo ffmpeg; do
  command -v "$tool" > /dev/null || skip "$tool not found (scripts/setup.sh installs slurm-wlm and munge)"
done

work=$(mktemp -d "${TMPDIR:-/tmp}/slurm_test.XXXXXX")
chmod 755 "$work"
pids=()
stop_daemons() {
  # Only the daemons this script started, by their ids, newest first.
  for ((i = ${#pids[@]} - 1; i >= 0; i--)); do
    kill "${pids[$i]}" 2> /dev/null || true
  done
  for pid in "${pids[@]}"; do
    wait "$pid" 2> /dev/null || true
  done
  rm -rf "$work"
}
trap stop_daemons EXIT
fail() {
  echo "slurm_test: FAIL: $*" >&2
  for log in "$work"/*.log; do
    [ -f "$log" ] && { echo "--- $log" >&2; tail -n 20 "$log" >&2; }
  done
  exit 1
}
wait_for() {  # wait_for SECONDS WHAT COMMAND...: polls COMMAND every 0.2 s
  local seconds=$1 what=$2
  shift 2
  for ((i = 0; i < seconds * 5; i++)); do
    if "$@" > /dev/null 2>&1; then return 0; fi
    sleep 0.2
  done
  fail "timed out after $seconds s waiting for $what"
}

# --- munge, with its own key and socket.
mkdir -p "$work/munge"
chmod 755 "$work/munge"  # the socket's folder must be searchable by everyone
dd if=/dev/urandom of="$work/munge/munge.key" bs=1024 count=1 status=none
chmod 400 "$work/munge/munge.key"
socket=$work/munge/munge.socket
munged --foreground --force --key-file="$work/munge/munge.key" --socket="$socket" \
  --pid-file="$work/munge/munged.pid" --seed-file="$work/munge/seed" \
  --log-file="$work/munged.log" 2> "$work/munged.out.log" &
pids+=($!)
wait_for 10 "munged's socket" test -S "$socket"

# --- slurmctld and slurmd on this machine, on ports of their own.
host=$(hostname -s)
port=$((20000 + RANDOM % 20000))
mkdir -p "$work/state" "$work/spool"
cat > "$work/slurm.conf" << EOF
ClusterName=phtest
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=$port
SlurmdPort=$((port + 1))
AuthType=auth/munge
AuthInfo=socket=$socket
CredType=cred/munge
SlurmUser=root
SlurmdUser=root
StateSaveLocation=$work/state
SlurmdSpoolDir=$work/spool
SlurmctldPidFile=$work/slurmctld.pid
SlurmdPidFile=$work/slurmd.pid
SlurmctldLogFile=$work/slurmctld.log
SlurmdLogFile=$work/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
SchedulerType=sched/builtin
MpiDefault=none
ReturnToService=2
JobCompType=jobcomp/none
AccountingStorageType=accounting_storage/none
JobAcctGatherType=jobacct_gather/none
SlurmctldTimeout=30
SlurmdTimeout=30
InactiveLimit=0
MinJobAge=300
NodeName=$host NodeAddr=127.0.0.1 CPUs=2 RealMemory=1000 State=UNKNOWN
PartitionName=debug Nodes=$host Default=YES MaxTime=INFINITE State=UP
EOF
export SLURM_CONF=$work/slurm.conf
slurmctld -D -i -f "$SLURM_CONF" > "$work/slurmctld.out.log" 2>&1 &
pids+=($!)
slurmd -D -f "$SLURM_CONF" -N "$host" > "$work/slurmd.out.log" 2>&1 &
pids+=($!)
node_idle() { sinfo -h -n "$host" -o %T | grep -q '^idle'; }
wait_for 30 "the node to be idle" node_idle

# --- The render through the array: chunks of 2 frames, then the movie after all of them.
score=$repo/scores/library/c_major_scale.musicxml
out=$work/out
cd "$work"
PH_PROGRAM=$program bash "$repo/scripts/slurm_render.sh" "$score" --chunk 2 \
  --output "$out/beauty.%04d.exr" "$@" > "$work/submit.log" 2>&1 ||
  fail "slurm_render.sh failed: $(cat "$work/submit.log")"
cat "$work/submit.log"
array=$(sed -n 's/^array=//p' "$work/submit.log")
movie_job=$(sed -n 's/^movie=//p' "$work/submit.log")
[ -n "$array" ] && [ -n "$movie_job" ] || fail "no job ids in: $(cat "$work/submit.log")"
no_jobs() { [ -z "$(squeue -h -o %i)" ]; }
wait_for 90 "the jobs to finish" no_jobs

# --- Every frame exactly once, and the movie.
tasks=$(((expected + 1) / 2))
logs=("$out"/slurm/render_"${array}"_*.log)
[ ${#logs[@]} -eq "$tasks" ] || fail "${#logs[@]} task logs, expected $tasks"
exrs=$(find "$out" -maxdepth 1 -name 'beauty.*.exr' | wc -l)
pngs=$(find "$out" -maxdepth 1 -name 'beauty.*.png' | wc -l)
[ "$exrs" -eq "$expected" ] && [ "$pngs" -eq "$expected" ] ||
  fail "$exrs EXR and $pngs PNG frames, expected $expected of each"
for ((n = 1; n <= expected; n++)); do
  drawn=$(cat "${logs[@]}" | grep -c " frame $n (" || true)
  [ "$drawn" -eq 1 ] || fail "frame $n was drawn $drawn times (logs: $(cat "${logs[@]}"))"
done
[ -s "$out/movie.mp4" ] || fail "no movie (log: $(cat "$out"/slurm/movie_*.log))"
frames=$(ffprobe -v error -select_streams v:0 -show_entries stream=nb_frames -of csv=p=0 \
  "$out/movie.mp4")
[ "$frames" -eq "$expected" ] || fail "the movie has $frames frames, expected $expected"
echo "slurm_test: $expected frames in $tasks array tasks, each drawn once, movie of $frames frames"

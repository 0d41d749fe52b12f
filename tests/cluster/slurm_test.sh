#!/usr/bin/env bash
# `ltldmp slurm` against a real Slurm: starts a single-node cluster (munged, slurmctld, slurmd)
# with its configuration, state and logs in a temporary folder, then
#   1. runs experiments/paper/quick_one_shot.yaml as 4 shards, at most 2 at a time, and checks
#      that the merged results.csv equals a local `ltldmp run` of the same file (all columns but
#      the wall-time ones), that each task ran as many runs at a time as it has cores, and that
#      the merge waited for the array;
#   2. suspends one shard of a second sweep once it has recorded a run, cancels it (scancel),
#      checks that it kept exactly the runs recorded when it was suspended and that the merge
#      was cancelled with it, submits the same command again and checks that the table is then
#      complete, has no duplicate run, and that the runs recorded before were not rerun;
#   3. runs the robot kind (quick_pour without its video) through the same path and compares
#      it with a local run.
# Prints the cluster's start time and each sweep's time from submission to the merge's end.
# On any exit it cancels its jobs, stops the daemons it started (by PID), prints their logs if
# something failed, and removes the folder; a watchdog ends it after LTLDMP_CLUSTER_TIMEOUT
# seconds (default 600), so it never hangs CI.
#   bash tests/cluster/slurm_test.sh build/experiments/ltldmp
# Needs root (the daemons run as root, as in a container) and the Debian packages slurmctld,
# slurmd, slurm-client and munge (scripts/test.sh installs them).
set -euo pipefail

if (($# != 1)); then
  echo "usage: bash tests/cluster/slurm_test.sh PATH/TO/ltldmp" >&2
  exit 2
fi
ltldmp=$(realpath "$1")
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
limit=${LTLDMP_CLUSTER_TIMEOUT:-600}
start_time=$EPOCHREALTIME

fail() {
  echo "FAIL: $*" >&2
  exit 1
}
[[ -x $ltldmp ]] || fail "$ltldmp is not an executable (build the ltldmp target first)"
(($(id -u) == 0)) || fail "the cluster test starts munged, slurmctld and slurmd as root; run it as root"
for program in /usr/sbin/munged /usr/sbin/slurmctld /usr/sbin/slurmd; do
  [[ -x $program ]] || fail "$program is missing (apt-get install slurmctld slurmd munge)"
done
for program in sbatch squeue scontrol scancel sinfo munge unmunge python3; do
  command -v "$program" >/dev/null || fail "$program is not on PATH (apt-get install slurm-client munge)"
done

work=$(mktemp -d /tmp/ltldmp_slurm_test.XXXXXX)
export SLURM_CONF=$work/slurm.conf
ctld_pid=
slurmd_pid=
munged_pid=
watchdog_pid=

# Seconds since $1 (an $EPOCHREALTIME), with two decimals.
elapsed() { python3 -c "import sys; print(f'{float(sys.argv[2]) - float(sys.argv[1]):.2f}')" "$1" "$EPOCHREALTIME"; }

# Sends TERM to a process we started, waits up to 10 s, then KILL.
stop_pid() {
  local pid=$1 i
  [[ -n $pid ]] && kill -0 "$pid" 2>/dev/null || return 0
  kill -TERM "$pid" 2>/dev/null || true
  for ((i = 0; i < 100; ++i)); do
    kill -0 "$pid" 2>/dev/null || return 0
    sleep 0.1
  done
  kill -KILL "$pid" 2>/dev/null || true
}

cleanup() {
  local status=$?
  trap - EXIT INT TERM
  set +e
  if [[ -n $watchdog_pid ]]; then
    kill -TERM "$watchdog_pid" 2>/dev/null
    wait "$watchdog_pid" 2>/dev/null
  fi
  if [[ -n $ctld_pid ]] && kill -0 "$ctld_pid" 2>/dev/null; then
    # Jobs first, so that no slurmstepd outlives the daemons.
    local jobs
    jobs=$(squeue -h -o %A 2>/dev/null | sort -u | tr '\n' ' ')
    [[ -n ${jobs// /} ]] && scancel --quiet $jobs
    local i
    for ((i = 0; i < 150; ++i)); do
      [[ -z $(squeue -h -t PD,R,CG,CF,S -o %A 2>/dev/null) ]] && break
      sleep 0.2
    done
  fi
  stop_pid "$slurmd_pid"
  stop_pid "$ctld_pid"
  stop_pid "$munged_pid"
  if ((status != 0)); then
    echo "== the cluster test failed (exit $status); logs:" >&2
    local log
    for log in "$work"/slurmctld.log "$work"/slurmd.log "$work"/*.out "$work"/*/slurm/logs/*.out; do
      [[ -f $log ]] || continue
      echo "---- $log (last 40 lines)" >&2
      tail -n 40 "$log" >&2
    done
  fi
  rm -rf "$work"
  exit "$status"
}
trap cleanup EXIT
trap 'echo "FAIL: interrupted" >&2; exit 130' INT
trap 'echo "FAIL: the cluster test took longer than ${limit} s (LTLDMP_CLUSTER_TIMEOUT)" >&2; exit 124' TERM

# The watchdog ends the test with TERM (the trap above cleans up); its own TERM trap stops its
# sleep, so killing it leaves nothing behind.
(
  trap 'kill "$sleeper" 2>/dev/null; exit 0' TERM
  sleep "$limit" &
  sleeper=$!
  wait "$sleeper" && kill -TERM $$
) &
watchdog_pid=$!

# Waits until `$@` succeeds, at most $1 seconds (and within the test's limit).
wait_for() {
  local seconds=$1 what=$2
  shift 2
  local deadline=$((SECONDS + seconds))
  until "$@"; do
    ((SECONDS < deadline)) || fail "waited ${seconds} s for $what"
    sleep 0.1
  done
}

# ---- the cluster -------------------------------------------------------------------------
cluster_start=$EPOCHREALTIME
if munge -n </dev/null 2>/dev/null | unmunge >/dev/null 2>&1; then
  echo "== munged is running already; using it"
else
  if [[ ! -s /etc/munge/munge.key ]]; then
    echo "== creating /etc/munge/munge.key"
    mkdir -p /etc/munge
    dd if=/dev/urandom of=/etc/munge/munge.key bs=1024 count=1 status=none
    chown munge:munge /etc/munge/munge.key
    chmod 0400 /etc/munge/munge.key
  fi
  mkdir -p /run/munge
  chown munge:munge /run/munge
  /usr/sbin/munged --force >"$work/munged.out" 2>&1 || fail "munged did not start: $(cat "$work/munged.out")"
  munged_pid=$(cat /run/munge/munged.pid)
  wait_for 10 "munged to answer" bash -c 'munge -n </dev/null 2>/dev/null | unmunge >/dev/null 2>&1'
fi

port_free() { ! (exec 3<>"/dev/tcp/127.0.0.1/$1") 2>/dev/null; }
ctld_port=16817
while ! port_free "$ctld_port" || ! port_free $((ctld_port + 1)); do
  ctld_port=$((ctld_port + 2))
  ((ctld_port < 16900)) || fail "no free pair of ports in 16817-16900 for slurmctld and slurmd"
done
node=$(hostname -s)
memory_mib=$(awk '/^MemTotal:/ { m = int($2 / 1024) - 1024; print (m < 256 ? 256 : m) }' /proc/meminfo)
cpus=$(nproc)
mkdir -p "$work/state" "$work/spool"
cat >"$SLURM_CONF" <<EOF
ClusterName=ltldmp-test
SlurmctldHost=$node(127.0.0.1)
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
StateSaveLocation=$work/state
SlurmdSpoolDir=$work/spool
SlurmctldPidFile=$work/slurmctld.pid
SlurmdPidFile=$work/slurmd.pid
SlurmctldLogFile=$work/slurmctld.log
SlurmdLogFile=$work/slurmd.log
SlurmctldPort=$ctld_port
SlurmdPort=$((ctld_port + 1))
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
ReturnToService=2
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
MpiDefault=none
NodeName=$node NodeAddr=127.0.0.1 CPUs=$cpus RealMemory=$memory_mib State=UNKNOWN
PartitionName=debug Nodes=ALL Default=YES MaxTime=INFINITE State=UP
EOF
/usr/sbin/slurmctld -D -i -f "$SLURM_CONF" >"$work/slurmctld.out" 2>&1 &
ctld_pid=$!
/usr/sbin/slurmd -D -f "$SLURM_CONF" >"$work/slurmd.out" 2>&1 &
slurmd_pid=$!
node_idle() { [[ $(sinfo -h -o %T 2>/dev/null) == idle ]]; }
wait_for 60 "the node to be idle (sinfo -h -o %T)" node_idle
cluster_seconds=$(elapsed "$cluster_start")
echo "== cluster up: node $node, $cpus CPUs, ports $ctld_port-$((ctld_port + 1)), idle after $cluster_seconds s"

# ---- helpers for jobs ----------------------------------------------------------------------
# The states of a job's tasks (one per line), from slurmctld (no accounting here).
job_states() { scontrol -o show job "$1" | sed -n 's/.*JobState=\([A-Z_]*\).*/\1/p'; }
job_ended() { ! job_states "$1" | grep -qE '^(PENDING|RUNNING|CONFIGURING|COMPLETING|SUSPENDED|REQUEUED|RESIZING)$'; }
wait_job() { wait_for "$2" "job $1 to end" job_ended "$1"; }
expect_state() {
  local job=$1 expected=$2 states
  states=$(job_states "$job" | sort -u | tr '\n' ' ')
  [[ $states == "$expected " ]] || fail "job $job: expected state $expected, got: $states"
}
# `ltldmp slurm ...`, with the job ids it printed in $array_id and $merge_id.
submit() {
  local printed
  printed=$("$ltldmp" slurm "$@") || fail "ltldmp slurm $* exited $?"
  echo "$printed" | sed 's/^/  | /'
  array_id=$(sed -n 's/^array job \([0-9][0-9]*\):.*/\1/p' <<<"$printed")
  merge_id=$(sed -n 's/^merge job \([0-9][0-9]*\):.*/\1/p' <<<"$printed")
  [[ -n $array_id && -n $merge_id ]] || fail "ltldmp slurm printed no array and merge job ids"
}
# Compares two results.csv files without the columns that hold wall time.
same_results() {
  python3 - "$1" "$2" <<'EOF'
import csv, sys
wall = {"seconds", "train_seconds", "refine_seconds", "sim_wall_seconds", "realtime_factor"}
def table(path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    keep = [i for i, name in enumerate(rows[0]) if name not in wall]
    return [[row[i] for i in keep] for row in rows]
a, b = table(sys.argv[1]), table(sys.argv[2])
if len(a) < 2:
    sys.exit(f"{sys.argv[1]} has no rows")
if a != b:
    for i, (x, y) in enumerate(zip(a, b)):
        if x != y:
            sys.exit(f"row {i} differs:\n  {x}\n  {y}")
    sys.exit(f"{len(a)} rows vs {len(b)} rows")
print(f"  same {len(a) - 1} rows x {len(a[0])} columns (without {', '.join(sorted(wall & set(csv.reader(open(sys.argv[1])).__next__())))})")
EOF
}
# Checks results.csv: $2 data rows, each run once, every status ok.
complete_results() {
  python3 - "$1" "$2" <<'EOF'
import csv, sys
with open(sys.argv[1], newline="") as f:
    rows = list(csv.DictReader(f))
ids = [row["run"] for row in rows]
if len(ids) != int(sys.argv[2]):
    sys.exit(f"expected {sys.argv[2]} rows, got {len(ids)}")
if len(set(ids)) != len(ids):
    sys.exit(f"duplicate runs: {sorted(i for i in set(ids) if ids.count(i) > 1)}")
bad = [row["run"] for row in rows if row["status"] != "ok"]
if bad:
    sys.exit(f"runs not ok: {bad}")
print(f"  {len(ids)} runs, each once, all ok")
EOF
}

# ---- 1. quick_one_shot as 4 shards, 2 at a time --------------------------------------------
echo "== 1. quick_one_shot: 4 shards, at most 2 at a time"
file=$root/experiments/paper/quick_one_shot.yaml
sweep_start=$EPOCHREALTIME
# A folder name with a space and a quote: the scripts' #SBATCH lines and commands must hold it.
one_shot=$work/"one shot's results"
# The comment (an --sbatch-arg with a space) must reach Slurm as one value.
submit "$file" --out "$one_shot" --shards 4 --parallel 2 "--sbatch-arg=--comment=cluster test"
comment=$(scontrol -o show job "$merge_id" | grep -o 'Comment=.* [A-Z][A-Za-z]*=' || true)
[[ $comment == "Comment=cluster test "* ]] || fail "job $merge_id: expected Comment=cluster test, got '$comment'"
throttle=$(scontrol -o show job "$array_id" | grep -o 'ArrayTaskThrottle=[0-9]*' | sort -u)
[[ $throttle == ArrayTaskThrottle=2 ]] || fail "array $array_id: expected ArrayTaskThrottle=2, got '$throttle'"
wait_job "$merge_id" 180
sweep_seconds=$(elapsed "$sweep_start")
expect_state "$array_id" COMPLETED
expect_state "$merge_id" COMPLETED
echo "  4-shard sweep, submission to merged table: $sweep_seconds s; per job (slurmctld's times, 1 s resolution):"
for job in "$array_id" "$merge_id"; do scontrol -o show job "$job"; done | python3 -c '
import sys
jobs = [dict(w.split("=", 1) for w in line.split() if "=" in w) for line in sys.stdin]
for f in sorted(jobs, key=lambda f: int(f.get("ArrayTaskId", 1 << 30))):
    what = "shard " + f["ArrayTaskId"] if "ArrayTaskId" in f else "merge  "
    times = [f.get(key, "?")[11:] for key in ("SubmitTime", "StartTime", "EndTime")]
    print("    %s: submitted %s, ran %s to %s" % (what, *times))
'
local_start=$EPOCHREALTIME
"$ltldmp" run "$file" --out "$work/one_shot_local" --jobs 2 >/dev/null 2>"$work/local1.out"
echo "  the same sweep run locally on 2 threads: $(elapsed "$local_start") s"
same_results "$one_shot/results.csv" "$work/one_shot_local/results.csv" || fail "the cluster's results.csv differs from the local run's"
logs=$one_shot/slurm/logs
for shard in 1 2 3 4; do
  log=$logs/array-${array_id}_$shard.out
  grep -q "shard $shard/4 has 6; 0 done before, 6 to run on 1 thread" "$log" ||
    fail "$log: expected shard $shard/4 with 6 runs on 1 thread (the task's one CPU):
$(cat "$log")"
done
# The merge started after the last shard ended: its log holds the whole table.
grep -q "merged 24 of 24 runs" "$logs/merge-$merge_id.out" || fail "the merge did not merge 24 runs"
echo "  4 shards of 6 runs, each on 1 thread (its CPU), merged after the array"

# ---- 2. one shard suspended mid-run and cancelled, then the same command again ------------
echo "== 2. a shard suspended mid-run and cancelled (scancel), then resubmitted"
# Slower runs (more epochs), so that shard 1 still has runs to do when it is suspended after
# its first (checked below, not assumed).
slow=$work/one_shot_slow.yaml
sed -e 's/^name: quick_one_shot$/name: quick_one_shot_slow/' -e 's/^  epochs: 200$/  epochs: 1000/' "$file" >"$slow"
grep -q 'epochs: 1000' "$slow" || fail "could not derive $slow"
out=$work/cancelled
args=("$slow" --out "$out" --shards 4 --parallel 2)
submit "${args[@]}"
first_array=$array_id
first_merge=$merge_id
# Shard 1 counts: "6 runs in shard 1/4 of 24: D done, F failed, P pending".
shard1_progress() {
  local line
  line=$("$ltldmp" run "$slow" --out "$out" --list --shard 1/4 2>/dev/null | tail -n 1)
  [[ $line =~ :\ ([0-9]+)\ done,\ [0-9]+\ failed,\ ([0-9]+)\ pending ]] || return 1
  done_runs=${BASH_REMATCH[1]}
  pending_runs=${BASH_REMATCH[2]}
}
# Once shard 1 has recorded a run it is suspended (slurmd stops its processes) and its records
# are counted while it cannot run; then it is cancelled. Slurm kills a suspended job without
# resuming it, so the cancel lands with exactly the runs counted, however the machine is loaded.
recorded_one() { shard1_progress && ((done_runs >= 1)); }
wait_for 120 "shard 1 to record a run" recorded_one
shard1_job=$(scontrol -o show job "${first_array}_1" | sed -n 's/^JobId=\([0-9]*\) .*/\1/p')
[[ -n $shard1_job ]] || fail "no job id for shard 1 (${first_array}_1)"
scontrol suspend "$shard1_job" || fail "scontrol suspend $shard1_job (shard 1) failed"
# Every process of the job is stopped (ps state T).
shard1_stopped() {
  local pids pid
  pids=$(scontrol listpids "$shard1_job" 2>/dev/null | awk 'NR > 1 { print $1 }')
  [[ -n $pids ]] || return 1
  for pid in $pids; do
    [[ $(ps -o stat= -p "$pid") == T* ]] || return 1
  done
}
wait_for 30 "the processes of shard 1 (job $shard1_job) to stop" shard1_stopped
shard1_progress || fail "cannot list shard 1"
kept=$done_runs
((pending_runs >= 1)) || fail "shard 1 recorded all its runs before it was suspended (runs too short)"
scancel "${first_array}_1"
echo "  suspended shard 1 (job ${first_array}_1) after $kept of its 6 runs, then cancelled it"
wait_job "$first_merge" 60
expect_state "$first_merge" CANCELLED
[[ ! -e $out/slurm/logs/merge-$first_merge.out ]] || fail "the merge ran although a shard was cancelled"
wait_job "$first_array" 180
[[ $(scontrol -o show job "${first_array}_1" | sed -n 's/.*JobState=\([A-Z]*\).*/\1/p') == CANCELLED ]] ||
  fail "shard 1 was not cancelled"
echo "  the merge was cancelled with the shard"
shard1_progress || fail "cannot list shard 1"
((done_runs == kept)) || fail "shard 1 holds $done_runs records after the cancel, $kept while suspended"
before=$(cd "$out/runs" && stat -c '%n %i %Y' -- *.csv | sort)
resume_start=$EPOCHREALTIME
submit "${args[@]}"
wait_job "$merge_id" 180
expect_state "$array_id" COMPLETED
expect_state "$merge_id" COMPLETED
echo "  resubmission to merged table: $(elapsed "$resume_start") s"
complete_results "$out/results.csv" 24 || fail "the resumed table is incomplete or has duplicates"
grep -q "shard 1/4 has 6; $kept done before, $((6 - kept)) to run" "$out/slurm/logs/array-${array_id}_1.out" ||
  fail "the resubmitted shard 1 did not skip its $kept recorded runs: $(cat "$out/slurm/logs/array-${array_id}_1.out")"
for shard in 2 3 4; do
  grep -q "nothing to run, 6 of 6 runs had results already" "$out/slurm/logs/array-${array_id}_$shard.out" ||
    fail "the resubmitted shard $shard reran runs"
done
after=$(cd "$out/runs" && stat -c '%n %i %Y' -- *.csv | sort)
missing=$(comm -23 <(echo "$before") <(echo "$after"))
[[ -z $missing ]] || fail "records written before the resubmission were rewritten: $missing"
[[ $(ls "$out/runs" | wc -l) == 24 ]] || fail "expected 24 run records, got $(ls "$out/runs" | wc -l)"
echo "  only the $((6 - kept)) unrecorded runs of shard 1 ran again; the other $((24 - 6 + kept)) records untouched"

# ---- 3. the robot kind ---------------------------------------------------------------------
echo "== 3. the robot kind: quick_pour (without its video)"
pour=$work/quick_pour_cluster.yaml
# Rendering the video takes most of a run's time and is not what is tested here.
sed -e 's/^name: quick_pour$/name: quick_pour_cluster/' -e 's/^  video_seeds: "0"$/  video_seeds: ""/' \
  "$root/experiments/robot/quick_pour.yaml" >"$pour"
grep -q 'video_seeds: ""' "$pour" || fail "could not derive $pour"
robot_start=$EPOCHREALTIME
submit "$pour" --out "$work/pour" --shards 3 --parallel 2
wait_job "$merge_id" 240
expect_state "$array_id" COMPLETED
expect_state "$merge_id" COMPLETED
echo "  3-shard robot sweep, submission to merged table: $(elapsed "$robot_start") s"
"$ltldmp" run "$pour" --out "$work/pour_local" --jobs 2 >/dev/null 2>"$work/local3.out"
same_results "$work/pour/results.csv" "$work/pour_local/results.csv" || fail "the cluster's pour results differ from the local run's"

echo "== cluster test passed in $(elapsed "$start_time") s (cluster start $cluster_seconds s, 4-shard quick_one_shot $sweep_seconds s)"

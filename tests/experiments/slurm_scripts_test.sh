#!/usr/bin/env bash
# The batch scripts of `ltldmp slurm`, run without Slurm: `--dry-run` writes them for a folder
# whose name has a space and a quote, bash runs array.sbatch once per task with the variables
# Slurm sets in an array task, then merge.sbatch; the merged results.csv must equal a local
# `ltldmp run` (but for the seconds column), and each task must run its shard on the task's
# one CPU; a task whose shard has a failed run must exit 3, which stops an afterok merge.
# (tests/cluster/ runs the scripts under a real Slurm, as root.)
#   bash slurm_scripts_test.sh PATH/TO/ltldmp experiments/runner/examples/demo.yaml SCRATCH_DIR
set -euo pipefail
ltldmp=$1
yaml=$2
work=$3
fail() {
  echo "FAIL: $*" >&2
  exit 1
}
rm -rf "$work"
mkdir -p "$work"
# The demo's learning rate 1.5 diverges on purpose (failed runs); without it every run is ok.
grep -q '^  learning_rate: \[0.05, 0.3, 1.5\]$' "$yaml" || fail "$yaml: expected learning_rate: [0.05, 0.3, 1.5]"
sed 's/^  learning_rate: \[0.05, 0.3, 1.5\]$/  learning_rate: [0.05, 0.3]/' "$yaml" >"$work/demo_ok.yaml"
with_failures=$yaml
yaml=$work/demo_ok.yaml
out="$work/it's a folder"
"$ltldmp" slurm "$yaml" --out "$out" --shards 3 --dry-run >"$work/slurm.out" ||
  fail "ltldmp slurm --dry-run exited $?: $(cat "$work/slurm.out")"
runs=$("$ltldmp" run "$yaml" --out "$work/list" --list | tail -n 1 | sed -n 's/^\([0-9]*\) runs of.*/\1/p')
[[ -n $runs ]] || fail "cannot count the runs of $yaml"
for task in 1 2 3; do
  log=$work/task$task.out
  env SLURM_JOB_ID=$((100 + task)) SLURM_ARRAY_JOB_ID=100 SLURM_ARRAY_TASK_ID=$task \
    SLURM_ARRAY_TASK_MIN=1 SLURM_ARRAY_TASK_COUNT=3 SLURM_CPUS_PER_TASK=1 \
    bash "$out/slurm/array.sbatch" >"$log" 2>&1 || fail "array task $task exited $?: $(cat "$log")"
  grep -q "shard $task/3 has .* to run on 1 thread into $out" "$log" ||
    fail "array task $task did not run shard $task/3 on 1 thread: $(cat "$log")"
done
bash "$out/slurm/merge.sbatch" >"$work/merge.out" 2>&1 || fail "the merge exited $?: $(cat "$work/merge.out")"
grep -q "merged $runs of $runs runs" "$work/merge.out" || fail "the merge did not merge $runs runs: $(cat "$work/merge.out")"
env -u SLURM_JOB_ID "$ltldmp" run "$yaml" --out "$work/local" >/dev/null 2>"$work/local.out" ||
  fail "the local run exited $?: $(cat "$work/local.out")"
python3 - "$out/results.csv" "$work/local/results.csv" <<'PY' || fail "the merged results.csv differs from the local run's"
import csv, sys
def rows(path):
    with open(path, newline="") as f:
        table = list(csv.reader(f))
    seconds = table[0].index("seconds")
    return [row[:seconds] + row[seconds + 1:] for row in table]
a, b = rows(sys.argv[1]), rows(sys.argv[2])
if a != b or len(a) < 2:
    sys.exit(f"{len(a)} rows vs {len(b)} rows, first difference: "
             f"{next((x, y) for x, y in zip(a, b) if x != y) if a != b else 'none'}")
PY

# A shard with a failed run: the task records everything and exits 3.
"$ltldmp" slurm "$with_failures" --out "$work/failures" --shards 3 --dry-run >/dev/null
set +e
env SLURM_JOB_ID=200 SLURM_ARRAY_TASK_ID=1 SLURM_ARRAY_TASK_MIN=1 SLURM_ARRAY_TASK_COUNT=3 \
  bash "$work/failures/slurm/array.sbatch" >"$work/failures.out" 2>&1
status=$?
set -e
((status == 3)) || fail "a task with a failed run exited $status, expected 3: $(cat "$work/failures.out")"
grep -q "runs in .* 1 failed" "$work/failures.out" || fail "the task did not report its failed run"
echo "3 array tasks and the merge reproduced the local run's $runs runs; a task with a failed run exited 3"

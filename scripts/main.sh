#!/usr/bin/env bash
# The main job, from a fresh clone: installs missing Debian packages, builds ltldmp (Release),
# checks the paper's four 2-D specifications (avoid, patrol, steady, slow) on the example
# traces of experiments/examples/, then runs a short one-shot elaboration (Table I's setting,
# 2 repeats: train a network on one demonstration per task, unconstrained, constrained, and
# constrained + Ceres refinement) and prints its table, and ends with one simulated pour on the
# PR-2 in MuJoCo (the early-tipping demonstration executed as it is, then networks trained on
# it without and with "don't tip the cup until over the container") printing the spill counts,
# with a video of each and two figures. It builds only what it runs: the ltldmp program and the
# Python package (test.sh builds the tests). Results: results/quick_one_shot/,
# results/quick_pour/; the last lines name the files to open.
#   bash scripts/main.sh
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/common.sh"
root=$(ltldmp_root)
cd "$root"
ltldmp_ensure_packages "${LTLDMP_PACKAGES[@]}"
# Tests and benchmarks off: the main job needs none of the test packages (scripts/test.sh
# configures the same folder with them on).
LTLDMP_TARGETS="ltldmp ltldmp_python" ltldmp_build build -DCMAKE_BUILD_TYPE=Release \
  -DLTLDMP_BUILD_TESTS=OFF -DLTLDMP_BUILD_BENCHMARKS=OFF
ltldmp=build/experiments/ltldmp
examples=experiments/examples
# The interpreter the Python package is built for (CMakeLists.txt prefers Debian's).
python=python3
[[ -x /usr/bin/python3 ]] && python=/usr/bin/python3

# name | formula | constants | trace
checks=(
  "avoid|G(norm(p - o2)^2 >= 0.1)|--let o2=0.5,0.5|avoid_demo.csv"
  "avoid|G(norm(p - o2)^2 >= 0.1)|--let o2=0.5,0.5|avoid_detour.csv"
  "patrol|F(p == o2) & F(p == o3)|--let o2=0.252525,0.552487 --let o3=0.747475,0.447513|patrol_demo.csv"
  "steady|G(p[1] >= 0.25 & p[1] <= 0.75)||steady_demo.csv"
  "steady|G(p[1] >= 0.25 & p[1] <= 0.75)||slow_demo.csv"
  "slow|G(norm(d(p)) <= 0.015)||slow_demo.csv"
  "slow|G(norm(d(p)) <= 0.015)||avoid_demo.csv"
)

echo
echo "## The paper's 2-D specifications on example traces (gamma 0.005, soft mean)"
echo
echo "| spec | formula | trace | soft loss | exact loss | satisfied |"
echo "|---|---|---|---|---|---|"
for entry in "${checks[@]}"; do
  IFS='|' read -r name formula constants trace <<<"$entry"
  # shellcheck disable=SC2086  # $constants holds zero or more --let options
  json=$("$ltldmp" check --formula "$formula" $constants --trace "$examples/$trace" --json)
  loss=$(sed -E 's/.*"loss":([^,]*).*/\1/' <<<"$json")
  exact=$(sed -E 's/.*"exact_loss":([^,]*).*/\1/' <<<"$json")
  satisfied=$(sed -E 's/.*"satisfied":(true|false).*/\1/' <<<"$json")
  printf '| %s | `%s` | %s | %.4f | %.4f | %s |\n' "$name" "$formula" "$trace" "$loss" "$exact" "$satisfied"
done
echo
echo "The same loss from Python (the ltldmp package in build/python/), with its gradient:"
echo
PYTHONPATH=build/python "$python" - "$examples/avoid_demo.csv" <<'PY'
import sys
import numpy as np
import ltldmp
p = np.loadtxt(sys.argv[1], delimiter=",", skiprows=1)
f = ltldmp.Formula("G(norm(p - o2)^2 >= 0.1)", signals={"p": 2}, constants={"o2": 2})
r = f.evaluate(p=p, o2=[0.5, 0.5], gamma=0.005, soft="mean", grad=True)
print(f"    avoid_demo.csv: soft loss {float(r.loss):.4f}, exact loss {float(r.exact_loss):.4f}, "
      f"satisfied {bool(r.satisfied)}, largest |d loss / d p| {np.abs(r.grad['p']).max():.4f}")
PY
echo
echo "One full report (the formula, its negation normal form, the options):"
echo
"$ltldmp" check --formula 'G(norm(p - o2)^2 >= 0.1)' --let o2=0.5,0.5 --trace "$examples/avoid_demo.csv"

echo
echo "## One-shot elaboration (paper Table I setting, 2 repeats): results/quick_one_shot/"
echo
rm -rf results/quick_one_shot
"$ltldmp" run experiments/paper/quick_one_shot.yaml --out results/quick_one_shot

echo
echo "## One simulated pour on the PR-2 (100 balls), with videos and figures: results/quick_pour/"
echo
rm -rf results/quick_pour
"$ltldmp" figures experiments/robot/quick_pour_figures.yaml --out results/quick_pour --jobs "$(nproc)"
pour=results/quick_pour/results/quick_pour
echo
cat "$pour/table.md"

echo
echo "## Files to open"
echo
for file in "$pour/files/mode=demo/episode.mp4" "$pour/files/mode=constrained/episode.mp4" \
  results/quick_pour/pour_spill_chart.png results/quick_pour/pour_pose.png; do
  [[ -s "$file" ]] || { echo "error: the run did not write $file" >&2; exit 1; }
done
echo "- $pour/files/mode=demo/episode.mp4: the demonstration as it was given (tips the cup early, spills)"
echo "- $pour/files/mode=constrained/episode.mp4: the network trained with the pour specification"
echo "- results/quick_pour/pour_spill_chart.png: where the 100 balls ended, per mode"
echo "- results/quick_pour/pour_pose.png: the six pose dimensions, demonstration vs constrained network"
echo "- results/quick_one_shot/table.md, $pour/table.md: the two tables above"

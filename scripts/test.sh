#!/usr/bin/env bash
# Runs the whole test suite from a fresh clone: checks that no file names a path outside the
# repository (scripts/check_standalone.sh), installs missing Debian packages, builds
# with warnings as errors, runs every test, runs sweeps through `ltldmp slurm` on a real
# single-node Slurm cluster (tests/cluster/, as root), runs the learn tests again under
# AddressSanitizer and UndefinedBehaviorSanitizer, and fuzzes the formula parser for 60 seconds.
#   bash scripts/test.sh            everything
#   FUZZ_SECONDS=10 bash scripts/test.sh
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/common.sh"
root=$(ltldmp_root)
cd "$root"
bash scripts/check_standalone.sh
ltldmp_ensure_packages "${LTLDMP_PACKAGES[@]}" "${LTLDMP_TEST_PACKAGES[@]}" \
  "${LTLDMP_CLUSTER_PACKAGES[@]}"

echo "== 1/4 build and test (Release, -Werror)"
ltldmp_build build -DCMAKE_BUILD_TYPE=Release -DLTLDMP_WERROR=ON
ctest --test-dir build --output-on-failure -j "$(nproc)"

echo "== 2/4 ltldmp slurm on a single-node Slurm cluster"
if [[ $(id -u) -eq 0 ]]; then
  bash tests/cluster/slurm_test.sh build/experiments/ltldmp
else
  echo "== skipped: the cluster test starts munged, slurmctld and slurmd as root (CI runs as root)"
fi

echo "== 3/4 learn tests under address;undefined sanitizers"
ltldmp_build build-asan -DCMAKE_BUILD_TYPE=RelWithDebInfo -DLTLDMP_WERROR=ON \
  -DLTLDMP_ONLY_LEARN=ON -DLTLDMP_BUILD_BENCHMARKS=OFF -DLTLDMP_SANITIZE="address;undefined"
ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
  ctest --test-dir build-asan --output-on-failure -j "$(nproc)"

echo "== 4/4 fuzzing the formula parser"
bash scripts/fuzz.sh "${FUZZ_SECONDS:-60}"
echo "== all tests passed"

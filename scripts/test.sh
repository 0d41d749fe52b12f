#!/usr/bin/env bash
# Runs the whole test suite from a fresh clone: checks that no file names a path outside the
# repository (scripts/check_standalone.sh), installs missing Debian packages, builds
# with warnings as errors, runs every test, runs sweeps through `ltldmp slurm` on a real
# single-node Slurm cluster (tests/cluster/, as root), runs the learn tests again under
# AddressSanitizer and UndefinedBehaviorSanitizer, fuzzes the formula parser for 60 seconds,
# and runs the main job on a new, bare Debian 12 root file system (scripts/check_bare_machine.sh,
# as root).
#   bash scripts/test.sh            everything
#   FUZZ_SECONDS=10 bash scripts/test.sh
#   LTLDMP_SKIP_BARE_MACHINE=1 bash scripts/test.sh     without stage 5
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/common.sh"
root=$(ltldmp_root)
cd "$root"
bash scripts/check_standalone.sh
ltldmp_ensure_packages "${LTLDMP_PACKAGES[@]}" "${LTLDMP_TEST_PACKAGES[@]}" \
  "${LTLDMP_CLUSTER_PACKAGES[@]}"
# The decimal-comma locale the locale tests run under (they skip, saying so, without it).
if ! locale -a 2>/dev/null | grep -qix 'de_DE.utf8'; then
  echo "== generating the locale de_DE.UTF-8 for the locale tests"
  localedef -i de_DE -f UTF-8 de_DE.UTF-8
fi

echo "== 1/5 build and test (Release, -Werror)"
# Tests and benchmarks on explicitly: scripts/main.sh configures the same folder with them off.
ltldmp_build build -DCMAKE_BUILD_TYPE=Release -DLTLDMP_WERROR=ON -DLTLDMP_BUILD_TESTS=ON \
  -DLTLDMP_BUILD_BENCHMARKS=ON
ctest --test-dir build --output-on-failure -j "$(nproc)"

echo "== 2/5 ltldmp slurm on a single-node Slurm cluster"
if [[ $(id -u) -eq 0 ]]; then
  bash tests/cluster/slurm_test.sh build/experiments/ltldmp
else
  echo "== skipped: the cluster test starts munged, slurmctld and slurmd as root (CI runs as root)"
fi

echo "== 3/5 learn tests under address;undefined sanitizers"
ltldmp_build build-asan -DCMAKE_BUILD_TYPE=RelWithDebInfo -DLTLDMP_WERROR=ON \
  -DLTLDMP_ONLY_LEARN=ON -DLTLDMP_BUILD_BENCHMARKS=OFF -DLTLDMP_SANITIZE="address;undefined"
ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
  ctest --test-dir build-asan --output-on-failure -j "$(nproc)"

echo "== 4/5 fuzzing the formula parser"
bash scripts/fuzz.sh "${FUZZ_SECONDS:-60}"

echo "== 5/5 the main job and an install on a bare Debian 12"
if [[ -n "${LTLDMP_SKIP_BARE_MACHINE:-}" ]]; then
  echo "== skipped: LTLDMP_SKIP_BARE_MACHINE is set (e.g. when this script itself runs on a bare root)"
elif [[ $(id -u) -eq 0 ]]; then
  bash scripts/check_bare_machine.sh
else
  echo "== skipped: the bare-machine check makes a root file system and a chroot as root (CI runs as root)"
fi
echo "== all tests passed"

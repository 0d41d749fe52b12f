#!/usr/bin/env bash
# Runs the whole test suite from a fresh clone: checks that no file names a path outside the
# repository (scripts/check_standalone.sh), installs missing Debian packages, builds
# with warnings as errors, runs every test, runs the learn tests again under AddressSanitizer
# and UndefinedBehaviorSanitizer, and fuzzes the formula parser for 60 seconds.
#   bash scripts/test.sh            everything
#   FUZZ_SECONDS=10 bash scripts/test.sh
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/common.sh"
root=$(ltldmp_root)
cd "$root"
bash scripts/check_standalone.sh
ltldmp_ensure_packages "${LTLDMP_PACKAGES[@]}" "${LTLDMP_TEST_PACKAGES[@]}"

echo "== 1/3 build and test (Release, -Werror)"
ltldmp_build build -DCMAKE_BUILD_TYPE=Release -DLTLDMP_WERROR=ON
ctest --test-dir build --output-on-failure -j "$(nproc)"

echo "== 2/3 learn tests under address;undefined sanitizers"
ltldmp_build build-asan -DCMAKE_BUILD_TYPE=RelWithDebInfo -DLTLDMP_WERROR=ON \
  -DLTLDMP_ONLY_LEARN=ON -DLTLDMP_BUILD_BENCHMARKS=OFF -DLTLDMP_SANITIZE="address;undefined"
ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
  ctest --test-dir build-asan --output-on-failure -j "$(nproc)"

echo "== 3/3 fuzzing the formula parser"
bash scripts/fuzz.sh "${FUZZ_SECONDS:-60}"
echo "== all tests passed"

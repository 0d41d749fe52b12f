#!/usr/bin/env bash
# Builds the libFuzzer targets with clang-14 in a separate build directory and fuzzes the LTL
# parser/compiler/evaluator for a while.
#   bash scripts/fuzz.sh [SECONDS]     (default 60)
# Exits non-zero when the fuzzer finds a crash, a sanitizer report or a failed check; the
# input is then in build-fuzz/fuzz-artifacts/. Does not install anything: it needs the Debian
# packages clang-14 and libclang-rt-14-dev (plus the usual build dependencies of learn/).
# Environment: LTLDMP_FUZZ_BUILD_DIR (default <repo>/build-fuzz), LTLDMP_FUZZ_JOBS (build -j).
set -euo pipefail

duration="${1:-60}"
if ! [[ "${duration}" =~ ^[0-9]+$ ]] || [[ "${duration}" -lt 1 ]]; then
  echo "error: SECONDS must be a positive integer, got '${duration}'" >&2
  echo "usage: bash scripts/fuzz.sh [SECONDS]" >&2
  exit 2
fi

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${LTLDMP_FUZZ_BUILD_DIR:-${root}/build-fuzz}"
jobs="${LTLDMP_FUZZ_JOBS:-$(nproc 2>/dev/null || echo 2)}"

for tool in clang-14 clang++-14 cmake; do
  if ! command -v "${tool}" >/dev/null 2>&1; then
    echo "error: ${tool} not found on PATH." >&2
    echo "  On Debian 12 install: apt-get install clang-14 libclang-rt-14-dev cmake" >&2
    exit 1
  fi
done

# clang-14 without libclang-rt-14-dev compiles but cannot link -fsanitize=fuzzer.
probe="$(mktemp -d)"
trap 'rm -rf "${probe}"' EXIT
printf 'extern "C" int LLVMFuzzerTestOneInput(const unsigned char*, unsigned long) { return 0; }\n' \
  >"${probe}/probe.cc"
if ! clang++-14 -fsanitize=fuzzer,address,undefined "${probe}/probe.cc" -o "${probe}/probe" \
  >"${probe}/log" 2>&1; then
  echo "error: clang++-14 cannot link a libFuzzer binary (-fsanitize=fuzzer,address,undefined):" >&2
  sed 's/^/  /' "${probe}/log" >&2
  echo "  On Debian 12 install: apt-get install libclang-rt-14-dev" >&2
  exit 1
fi

echo "==> configuring ${build} (clang-14, LTLDMP_ONLY_LEARN, LTLDMP_BUILD_FUZZERS)"
CC=clang-14 CXX=clang++-14 cmake -S "${root}" -B "${build}" \
  -DCMAKE_CXX_COMPILER=clang++-14 \
  -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DLTLDMP_ONLY_LEARN=ON \
  -DLTLDMP_BUILD_FUZZERS=ON \
  -DLTLDMP_BUILD_TESTS=OFF \
  -DLTLDMP_BUILD_BENCHMARKS=OFF

echo "==> building ltl_parser_fuzz (-j${jobs})"
cmake --build "${build}" --target ltl_parser_fuzz -j "${jobs}"

fuzzer="${build}/tests/fuzz/ltl_parser_fuzz"
corpus="${build}/fuzz-corpus/ltl_parser"
artifacts="${build}/fuzz-artifacts/"
echo "==> fresh scratch corpus ${corpus} from tests/fuzz/corpus"
rm -rf "${corpus}"
mkdir -p "${corpus}" "${artifacts}"
cp "${root}"/tests/fuzz/corpus/* "${corpus}/"

# UBSan reports are fatal (the library is built with recoverable UBSan checks).
export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1:${UBSAN_OPTIONS:-}"
export ASAN_OPTIONS="abort_on_error=0:detect_leaks=1:${ASAN_OPTIONS:-}"

cmd=("${fuzzer}" "-max_total_time=${duration}" -max_len=256 -timeout=10
     "-dict=${root}/tests/fuzz/ltl.dict" "-artifact_prefix=${artifacts}"
     -print_final_stats=1 "${corpus}")
echo "==> ${cmd[*]}"
status=0
"${cmd[@]}" || status=$?

if [[ "${status}" -ne 0 ]]; then
  echo "==> FAILED: ltl_parser_fuzz exited with ${status}; inputs in ${artifacts}:" >&2
  ls -l "${artifacts}" >&2 || true
  echo "    replay one with: ${fuzzer} <file>" >&2
  exit "${status}"
fi
echo "==> OK: no crash in ${duration} s"

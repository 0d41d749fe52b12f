# Shared by the set-up scripts: install what is missing from Debian 12, then build.
# Sourced, not run.

# Debian packages the main job (scripts/main.sh) builds and runs with: the ltldmp program and
# the Python package, nothing of the tests.
LTLDMP_PACKAGES=(
  build-essential cmake pkg-config
  libeigen3-dev libceres-dev libyaml-cpp-dev libcli11-dev
  libmujoco-dev liburdfdom-dev libosmesa6-dev
  libcairo2-dev libpng-dev ffmpeg
  libqhull-dev libhdf5-dev
  python3-dev pybind11-dev python3-numpy
)
# Only the test script needs these: GoogleTest and Google Benchmark; libFuzzer comes with
# clang's runtime; pytest and PyTorch run the Python package's tests (the package itself needs
# neither), h5py reads and writes HDF5 files there independently of ltldmp's own HDF5 code;
# qemu-user starts the binary on an emulated older CPU (the CPU baseline test); locales
# generates the decimal-comma locale the locale tests run under; mmdebstrap makes the bare
# Debian 12 root of scripts/check_bare_machine.sh.
LTLDMP_TEST_PACKAGES=(
  libgtest-dev libgmock-dev libbenchmark-dev
  clang-14 libclang-rt-14-dev python3-pytest python3-torch python3-h5py qemu-user locales mmdebstrap
)
# The cluster test (tests/cluster/) starts a single-node Slurm: its controller, node daemon,
# client commands (sbatch, squeue, ...) and the munge authentication daemon.
LTLDMP_CLUSTER_PACKAGES=(slurmctld slurmd slurm-client munge)

ltldmp_root() { cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd; }

# Installs those of the named Debian packages that are not installed yet.
ltldmp_ensure_packages() {
  local missing=()
  local package
  for package in "$@"; do
    if ! dpkg-query -W -f='${Status}' "$package" 2>/dev/null | grep -q "install ok installed"; then
      missing+=("$package")
    fi
  done
  if ((${#missing[@]} == 0)); then
    echo "== all ${#} required Debian packages are installed"
    return 0
  fi
  echo "== installing missing Debian packages: ${missing[*]}"
  local sudo=()
  if [[ $(id -u) -ne 0 ]]; then
    command -v sudo >/dev/null || { echo "error: need root or sudo to install ${missing[*]}" >&2; return 1; }
    sudo=(sudo)
  fi
  "${sudo[@]}" apt-get update -qq
  DEBIAN_FRONTEND=noninteractive "${sudo[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
}

# Configures and builds into $1 with the extra CMake arguments that follow; builds everything
# unless LTLDMP_TARGETS names the targets to build (space-separated), e.g. LTLDMP_TARGETS=ltldmp.
ltldmp_build() {
  local build_dir=$1
  shift
  local root
  root=$(ltldmp_root)
  echo "== configuring $build_dir"
  cmake -S "$root" -B "$build_dir" "$@" >"$build_dir.configure.log" 2>&1 || {
    cat "$build_dir.configure.log" >&2
    return 1
  }
  local targets=()
  local target
  for target in ${LTLDMP_TARGETS:-}; do
    targets+=(--target "$target")
  done
  echo "== building $build_dir${LTLDMP_TARGETS:+ (${LTLDMP_TARGETS})}"
  cmake --build "$build_dir" -j "$(nproc)" "${targets[@]}"
}

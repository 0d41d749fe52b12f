#!/usr/bin/env bash
# Proves that an installed ltldmp stands alone: installs a build folder to a staging prefix
# (`cmake --install --prefix`), moves the prefix elsewhere, moves this checkout away, and runs
# the installed `ltldmp demo` and `ltldmp sim` on the pour and the installed Python package's
# `ltldmp.sim.run_episode` from a folder outside both, checking that both count all 100 balls
# and agree. The checkout is moved back on every exit. scripts/check_bare_machine.sh runs it on
# a bare Debian 12 after the main job; it needs a build folder with the program and the package.
#   bash scripts/check_install.sh [BUILD_DIR]     (default: build)
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/common.sh"
root=$(ltldmp_root)
build=$(cd "$root" && realpath "${1:-build}")
[[ -x "$build/experiments/ltldmp" ]] ||
  { echo "error: $build has no ltldmp program; build it first (bash scripts/main.sh)" >&2; exit 1; }

work=$(mktemp -d "${TMPDIR:-/tmp}/ltldmp-install.XXXXXX")
away="$root.moved-away"
[[ ! -e "$away" ]] || { echo "error: $away exists; move it out of the way first" >&2; exit 1; }
restore() {
  local status=$?
  [[ -d "$away" && ! -e "$root" ]] && mv "$away" "$root"
  rm -rf -- "$work"
  exit "$status"
}
trap restore EXIT
trap 'exit 130' INT TERM

echo "== install: cmake --install $build --prefix $work/stage"
cmake --install "$build" --prefix "$work/stage" >"$work/install.log" ||
  { cat "$work/install.log" >&2; exit 1; }
prefix="$work/moved/ltldmp"
mkdir -p "$work/moved" "$work/run"
mv "$work/stage" "$prefix"
package_init=$(find "$prefix" -path '*/ltldmp/__init__.py' -print -quit)
[[ -n "$package_init" ]] || { echo "error: the install has no Python package ltldmp" >&2; exit 1; }
site=$(dirname "$(dirname "$package_init")")
scene="$prefix/share/ltldmp/scenes/pour.yaml"
[[ -s "$scene" ]] || { echo "error: the install has no $scene" >&2; exit 1; }
echo "== install: prefix moved to $prefix; the checkout moved to $away"
mv "$root" "$away"
cd "$work/run"

python=python3
[[ -x /usr/bin/python3 ]] && python=/usr/bin/python3
"$prefix/bin/ltldmp" demo --scene "$scene" --seed 3 --out demo.csv
cli=$("$prefix/bin/ltldmp" sim --scene "$scene" --seed 3 --trajectory demo.csv --json)
PYTHONPATH="$site" "$python" - "$prefix" "$cli" <<'PY'
import json, pathlib, sys
import ltldmp
prefix = pathlib.Path(sys.argv[1]).resolve()
cli = json.loads(sys.argv[2])
where = pathlib.Path(ltldmp.__file__).resolve()
assert prefix in where.parents, f"ltldmp imported from {where}, not from the install {prefix}"
assert pathlib.Path(ltldmp.sim.data_dir()).resolve() == prefix / "share" / "ltldmp", ltldmp.sim.data_dir()
r = ltldmp.sim.run_episode("scenes/pour.yaml", "demo.csv", seed=3)
counts = [r[k] for k in ("balls_spilled", "balls_in_container", "balls_in_cup")]
cli_counts = [cli[k] for k in ("balls_spilled", "balls_in_container", "balls_in_cup")]
assert sum(counts) == 100, f"run_episode counted {counts} (spilled, poured, left), not 100 balls"
assert counts == cli_counts, f"run_episode {counts} differs from ltldmp sim {cli_counts}"
print(f"== install: the installed program and package agree: spilled {counts[0]}, "
      f"poured {counts[1]}, left {counts[2]} (seed 3)")
PY
echo "== install: stands alone (program, package and data from the moved prefix, no checkout)"

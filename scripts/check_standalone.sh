#!/usr/bin/env bash
# Fails, listing the offending files and lines, when a file of the repository names something
# outside it: the team's folder beside the clone, an absolute path of a development machine, or
# a number in the team's issue tracker. Users clone this repository alone, so such a name is a
# test or a link that breaks for them, or a reference they cannot follow (comments say why,
# not which ticket).
# Checks the files git tracks; in a tree without git metadata (an unpacked archive) every file
# except build folders. scripts/test.sh runs it before building.
#   bash scripts/check_standalone.sh
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/common.sh"
root=$(ltldmp_root)
cd "$root"

# Built from pieces so that this line does not match itself.
beside='shared'
pattern="(\.\./${beside}|/(work|home)/)"

files=()
if [[ "$(git rev-parse --show-toplevel 2>/dev/null)" == "$root" ]]; then
  while IFS= read -r -d '' file; do
    [[ -f "$file" ]] && files+=("$file")
  done < <(git ls-files -z)
else
  while IFS= read -r -d '' file; do
    files+=("${file#./}")
  done < <(find . \( -path './.git' -o -path './build*' \) -prune -o -type f -print0)
fi

# -I skips binary files (images); -n and -H give file:line for the message.
if offending=$(printf '%s\0' "${files[@]}" | xargs -0 grep -InHE "$pattern" --); then
  {
    echo "error: these files name paths outside the repository (pattern $pattern):"
    echo "$offending" | sed 's/^/  /'
    echo "The repository must stand alone: keep data it needs inside it (e.g. a test fixture"
    echo "with the script that made it) and describe outside sources in words."
  } >&2
  exit 1
fi
# Tracker references: the word for a ticket followed by its number, with or without a hash.
tracker='[Ii]ssues? #?[0-9]+\b'
if offending=$(printf '%s\0' "${files[@]}" | xargs -0 grep -InHE "$tracker" --); then
  {
    echo "error: these files cite the issue tracker (pattern $tracker):"
    echo "$offending" | sed 's/^/  /'
    echo "Say in the comment why the code is as it is; the tracker is not part of the repository."
  } >&2
  exit 1
fi
echo "== standalone: ${#files[@]} files name nothing outside the repository"

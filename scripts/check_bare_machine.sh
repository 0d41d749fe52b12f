#!/usr/bin/env bash
# Proves the README's set-up on a machine where nothing is installed: makes a minimal Debian 12
# root file system with mmdebstrap from this machine's own apt sources, clones this repository's
# committed HEAD into it, and runs a command there in a chroot, inside private PID and mount
# namespaces. Without a command it runs `bash scripts/main.sh` (the main job) and checks what
# the README promises of it: exit 0, the spill table, the four files its last lines name
# (non-empty; the two videos decode), and then an install that stands alone: `cmake --install`
# to a prefix, the prefix moved elsewhere and the checkout moved away, and the installed
# `ltldmp sim` and Python package run a pour from there. scripts/test.sh runs it as a stage.
# Nothing is cached between runs: every run starts from a new root, as a new machine would.
# Needs root (chroot, mounts); installs mmdebstrap if it is missing.
#   bash scripts/check_bare_machine.sh                      the main job and the install
#   bash scripts/check_bare_machine.sh bash scripts/test.sh  any command, run in the clone
# Environment: LTLDMP_BARE_TIMEOUT (seconds, default 3600): the watchdog ends the command after
# that long; LTLDMP_BARE_DIR (default /var/tmp): where the root is made (needs ~3 GB).
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/common.sh"
root=$(ltldmp_root)

if [[ $(id -u) -ne 0 ]]; then
  echo "error: the bare-machine check needs root (mmdebstrap, chroot, mounts)" >&2
  exit 1
fi
ltldmp_ensure_packages mmdebstrap
timeout_s=${LTLDMP_BARE_TIMEOUT:-3600}
[[ "$timeout_s" =~ ^[1-9][0-9]*$ ]] || {
  echo "error: LTLDMP_BARE_TIMEOUT='$timeout_s': expected a whole number of seconds" >&2
  exit 2
}
commit=$(git -C "$root" rev-parse --short=12 HEAD)
if [[ -n "$(git -C "$root" status --porcelain --untracked-files=no)" ]]; then
  echo "== note: the working tree has uncommitted changes; the check runs commit $commit without them"
fi

work=$(mktemp -d "${LTLDMP_BARE_DIR:-/var/tmp}/ltldmp-bare.XXXXXX")
rootfs="$work/root"

# Mount points at or below the root, deepest first, as /proc/mounts lists them (octal escapes
# such as \040 for a space are compared as they stand, since mktemp's names have none).
mounts_inside() {
  awk -v r="$rootfs" '$2 == r || index($2, r "/") == 1 { print $2 }' /proc/mounts | sort -r
}

# The chroot runs in its own mount namespace, so its mounts vanish with its last process and
# the host never sees them; this still unmounts anything found (recursively, lazily if busy)
# and refuses to delete while a mount remains: a recursive delete through a bound /dev or /sys
# would destroy the host's.
cleanup() {
  local status=$?
  trap - EXIT INT TERM
  if [[ -n "${child:-}" ]]; then
    kill -TERM "$child" 2>/dev/null || true
    wait "$child" 2>/dev/null || true
  fi
  local mount_point
  for mount_point in $(mounts_inside); do
    umount -R "$mount_point" 2>/dev/null || umount -R -l "$mount_point" 2>/dev/null || true
  done
  if [[ -n "$(mounts_inside)" ]]; then
    echo "error: still mounted under $rootfs, left in place (unmount, then delete $work):" >&2
    mounts_inside >&2
    exit 1
  fi
  rm -rf --one-file-system -- "$work"
  exit "$status"
}
trap cleanup EXIT
trap 'echo "error: interrupted" >&2; exit 130' INT TERM

# This machine's enabled apt sources (deb822 .sources files and one-line .list files), so the
# root installs from the same archive and snapshot as the host.
sources=()
for file in /etc/apt/sources.list /etc/apt/sources.list.d/*.list /etc/apt/sources.list.d/*.sources; do
  [[ -f "$file" && -s "$file" ]] && grep -qv '^\s*\(#\|$\)' "$file" && sources+=("$file")
done
((${#sources[@]} > 0)) || { echo "error: no apt sources found in /etc/apt" >&2; exit 1; }

start=$SECONDS
echo "== bare machine: making a minimal Debian 12 root in $rootfs (mmdebstrap --variant=apt)"
mmdebstrap --quiet --variant=apt --include=ca-certificates bookworm "$rootfs" "${sources[@]}" ||
  { echo "error: mmdebstrap failed" >&2; exit 1; }
echo "== bare machine: root made in $((SECONDS - start)) s; cloning commit $commit"
git clone --quiet --no-hardlinks "$root" "$rootfs/root/ltldmp"
cp /etc/resolv.conf "$rootfs/etc/resolv.conf"

# Runs "$@" in the clone inside the root, its output also appended to the file $log.
# unshare --pid --fork --kill-child: when the command ends, or the watchdog or an interrupt ends
# unshare, the namespace's first process is killed and every process it started ends with it;
# --mount: the bind mounts below are private to that namespace. The command runs in the
# background and the script waits for it, so that INT and TERM reach the trap at once.
child=""
in_root() {
  local script='
    set -e
    mount -t proc proc "$1/proc"
    mount --rbind /sys "$1/sys"
    mount --rbind /dev "$1/dev"
    root=$1
    shift
    exec chroot "$root" /usr/bin/env -i HOME=/root LANG=C.UTF-8 TERM=dumb \
      PATH=/usr/local/sbin:/usr/local/bin:/usr/sbin:/usr/bin:/sbin:/bin \
      bash -c "cd /root/ltldmp && \"\$@\"" bash "$@"'
  timeout --kill-after=30 "$timeout_s" \
    unshare --pid --fork --kill-child --mount --propagation private \
    sh -c "$script" sh "$rootfs" "$@" </dev/null > >(tee -a "$log") 2>&1 &
  child=$!
  local status=0
  wait "$child" || status=$?
  child=""
  ((status != 124)) || echo "error: the watchdog ended '$*' after $timeout_s s" >&2
  return "$status"
}
log="$work/run.log"

if (($# > 0)); then
  echo "== bare machine: running: $*"
  status=0
  in_root "$@" || status=$?
  echo "== bare machine: '$*' exited $status after $((SECONDS - start)) s"
  exit "$status"
fi

echo "== bare machine: running bash scripts/main.sh"
status=0
in_root bash scripts/main.sh || status=$?
echo "== bare machine: main.sh exited $status after $((SECONDS - start)) s"
((status == 0)) || { echo "error: scripts/main.sh failed on a bare Debian 12 (exit $status)" >&2; exit 1; }

failures=0
fail() { echo "error: $*" >&2; failures=$((failures + 1)); }
grep -q '^| mode | .*spilled' "$log" || fail "main.sh printed no spill table"
pour=results/quick_pour/results/quick_pour
for file in "$pour/files/mode=demo/episode.mp4" "$pour/files/mode=constrained/episode.mp4" \
  results/quick_pour/pour_spill_chart.png results/quick_pour/pour_pose.png; do
  grep -qF -- "- $file:" "$log" || fail "main.sh's last lines do not name $file"
  [[ -s "$rootfs/root/ltldmp/$file" ]] || fail "$file is missing or empty"
done
for video in "$pour/files/mode=demo/episode.mp4" "$pour/files/mode=constrained/episode.mp4"; do
  frames=$(log=/dev/null in_root ffprobe -v error -count_frames -select_streams v:0 \
    -show_entries stream=codec_name,nb_read_frames -of csv=p=0 "$video" 2>&1) ||
    fail "ffprobe cannot decode $video: $frames"
  [[ "$frames" =~ ^h264,[1-9][0-9]*$ ]] || fail "$video: expected an H.264 stream with frames, ffprobe says '$frames'"
  echo "== bare machine: $video decodes: $frames (codec, frames)"
done

echo "== bare machine: an install that stands alone"
install_status=0
in_root bash scripts/check_install.sh build || install_status=$?
((install_status == 0)) || fail "the relocated install failed (exit $install_status)"

((failures == 0)) || { echo "error: the bare-machine check found $failures problems" >&2; exit 1; }
echo "== bare machine: passed in $((SECONDS - start)) s (main.sh, its files, the relocated install)"

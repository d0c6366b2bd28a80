#!/usr/bin/env bash
# screenshot_refused.sh FROND: frond view --screenshot under Xvfb (issue 22), where the run would
# otherwise succeed: /dev/full and a symlink to a file are refused before the window opens, and
# a screenshot the disk cannot hold (a 4 KB tmpfs in a mount namespace of its own, or where no
# mount is possible a 4 KB file size limit with SIGXFSZ ignored) fails its write. Each: exit 1,
# one line on stderr naming --screenshot and the path, no "screenshot" line on stdout, what was
# there left as it was, no file and no *.tmp left. HOSTILE_DISK=ulimit forces the file size limit.
set -u
frond=$1
command -v xvfb-run >/dev/null || { echo "FAIL: xvfb-run not installed (tools/setup installs xvfb)"; exit 1; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
export FROND_VALIDATION=1
view=(view --frames 10 --size 320x240)  # a 320x240 screenshot is over 10 KB
what=
fail() { echo "FAIL ($what): $*"; echo "--- stderr:"; cat "$work/stderr"; exit 1; }
# The X authority file in $work (-f): left to itself, xvfb-run makes a folder for it in /tmp and
# exits 5 when its `rm -r` of that folder fails, as it once did here after frond had exited 1.
xvfb() { xvfb-run -a -f "$work/Xauthority" -s "-screen 0 1280x720x24" "$@" >"$work/stdout" 2>"$work/stderr"; }
check() {
  local path=$1 text=$2
  [ "$rc" -eq 1 ] || fail "exit code $rc, expected 1"
  [ "$(wc -l <"$work/stderr")" -eq 1 ] || fail "expected exactly one line on stderr"
  grep -qF -- "frond view: --screenshot $path: $text" "$work/stderr" || fail "stderr does not say '$text'"
  ! grep -q "screenshot" "$work/stdout" || fail "a screenshot line on stdout"
  [ -z "$(find "$work" /dev -maxdepth 2 -name '*.tmp' 2>/dev/null)" ] || fail "a temporary was left"
  echo "ok ($what): $(cat "$work/stderr")"
}

what="/dev/full"
xvfb "$frond" "${view[@]}" --screenshot /dev/full
rc=$?
check /dev/full "is a character device"
[ -c /dev/full ] && [ "$(stat -c %t,%T /dev/full)" = "1,7" ] || fail "/dev/full was replaced"

what="symlink"
echo kept >"$work/kept"
ln -s "$work/kept" "$work/shot.png"
xvfb "$frond" "${view[@]}" --screenshot "$work/shot.png"
rc=$?
check "$work/shot.png" "is a symbolic link"
[ "$(readlink "$work/shot.png")" = "$work/kept" ] && [ "$(cat "$work/kept")" = kept ] || fail "link or target changed"

what="full disk"
disk=$work/disk
mkdir "$disk"
if [ "${HOSTILE_DISK:-tmpfs}" = tmpfs ] && unshare -m sh -c "mount -t tmpfs -o size=4k tmpfs '$disk'" 2>/dev/null; then
  what="full disk: tmpfs" full="No space left on device"
  xvfb unshare -m bash -c 'mount -t tmpfs -o size=4k tmpfs "$1" || exit 125; disk=$1; shift
    "$@"; rc=$?; find "$disk" -mindepth 1 >"$disk.left"; exit $rc' _ "$disk" "$frond" "${view[@]}" \
    --screenshot "$disk/shot.png"
  rc=$?
else
  what="full disk: ulimit" full="File too large"
  xvfb bash -c 'trap "" XFSZ; ulimit -f 4; exec "$@"' _ "$frond" "${view[@]}" --screenshot "$disk/shot.png"
  rc=$?
  find "$disk" -mindepth 1 >"$disk.left"
fi
check "$disk/shot.png" "cannot write ($full)"
[ -f "$disk.left" ] && [ ! -s "$disk.left" ] || fail "left on the disk: $(cat "$disk.left" 2>/dev/null)"

#!/usr/bin/env bash
# no_display.sh FROND: without a display frond view says so in one line on stderr, suggests
# frond render, writes nothing on stdout and exits 2; both when DISPLAY is unset and when it
# names a display that cannot be opened.
set -u
frond=$1
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
check() {
  local what=$1 rc=$2
  fail() { echo "FAIL ($what): $*"; echo "--- stderr:"; cat "$work/stderr"; exit 1; }
  [ "$rc" -eq 2 ] || fail "exit code $rc, expected 2"
  [ "$(wc -l <"$work/stderr")" -eq 1 ] || fail "expected exactly one line on stderr"
  grep -q "^frond view: no display (.*); use frond render for offscreen frames$" "$work/stderr" ||
    fail "stderr does not say 'no display'"
  [ ! -s "$work/stdout" ] || fail "output on stdout"
  echo "ok ($what): $(cat "$work/stderr")"
}
env -u DISPLAY -u WAYLAND_DISPLAY "$frond" view >"$work/stdout" 2>"$work/stderr"
check "DISPLAY unset" $?
grep -qF "(DISPLAY is not set)" "$work/stderr" || { echo "FAIL: does not name DISPLAY"; exit 1; }
env -u WAYLAND_DISPLAY DISPLAY=:9873 "$frond" view >"$work/stdout" 2>"$work/stderr"
check "DISPLAY=:9873 cannot be opened" $?

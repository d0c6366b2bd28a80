#!/usr/bin/env bash
# view_ok.sh FROND WxH [ARGS...]: frond view under Xvfb with the validation layer on runs 60
# frames, is resized to WxH at frame 20 (the swapchain is re-created mid-run), exits 0 (3 would
# mean the layer spoke) and writes a screenshot of WxH that shows the plant and the panel.
set -u
frond=$1 size=$2
shift 2
here=$(cd "$(dirname "$0")" && pwd)
command -v xvfb-run >/dev/null || { echo "FAIL: xvfb-run not installed (tools/setup installs xvfb)"; exit 1; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
FROND_VALIDATION=1 xvfb-run -a -f "$work/Xauthority" -s "-screen 0 1280x720x24" \
  "$frond" view --frames 60 --resize-at 20 "$size" --screenshot "$work/shot.png" "$@" \
  >"$work/stdout" 2>"$work/stderr"
rc=$?
cat "$work/stdout"
fail() { echo "FAIL: $*"; echo "--- stderr:"; cat "$work/stderr"; exit 1; }
[ "$rc" -eq 0 ] || fail "exit code $rc, expected 0"
[ ! -s "$work/stderr" ] || fail "unexpected output on stderr"
grep -q "^frond view: screenshot $work/shot.png" "$work/stdout" || fail "no screenshot line"
python3 "$here/png_check.py" "$work/shot.png" "${size%x*}" "${size#*x}" || fail "screenshot check"
echo ok

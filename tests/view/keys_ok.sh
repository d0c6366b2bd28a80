#!/usr/bin/env bash
# keys_ok.sh FROND: the key map drives the viewer (pressed through --press-at, the same handler
# the window's key callback calls) under Xvfb with the validation layer on: X three times
# raises the wind, = doubles the plants and ] the segments (the stage is rebuilt and re-tagged
# live), C cuts the wind to zero, after which segment-axes are in restoration or oscillation;
# Space pauses and N steps while paused; L twice takes the level of detail from auto through
# off to 1 and K turns culling off. The run must exit 0 and print its summary line.
set -u
frond=$1
command -v xvfb-run >/dev/null || { echo "FAIL: xvfb-run not installed (tools/setup installs xvfb)"; exit 1; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
FROND_VALIDATION=1 xvfb-run -a -f "$work/Xauthority" -s "-screen 0 1280x720x24" \
  "$frond" view --frames 32 --size 400x300 \
  --press-at 3 x --press-at 3 x --press-at 3 x --press-at 8 = --press-at 10 ] \
  --press-at 14 [ --press-at 16 shift+y --press-at 22 space --press-at 23 n --press-at 24 space \
  --press-at 26 c --press-at 27 l --press-at 28 l --press-at 28 k >"$work/stdout" 2>"$work/stderr"
rc=$?
cat "$work/stdout"
fail() { echo "FAIL: $*"; echo "--- stderr:"; cat "$work/stderr"; exit 1; }
[ "$rc" -eq 0 ] || fail "exit code $rc, expected 0"
[ ! -s "$work/stderr" ] || fail "unexpected output on stderr"
line=$(grep '^frond view: 32 frames 400x300 on ' "$work/stdout") || fail "no summary line"
echo "$line" | grep -q ', 2 plants, ' || fail "= did not double the plants"
echo "$line" | grep -q ', wind 0.00 0.00 0.00, ' || fail "C did not cut the wind"
echo "$line" | grep -q ', lod 1, cull off, shadows off, 2 drawn, ' || fail "L, L and K did not set lod 1 and culling off"
modes=$(echo "$line" | sed -E 's/.* ([0-9]+) restoring, ([0-9]+) oscillating.*/\1 \2/')
read -r restoring oscillating <<<"$modes"
[ $((restoring + oscillating)) -gt 0 ] || fail "no restoration or oscillation after the cut"
echo ok

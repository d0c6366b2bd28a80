#!/usr/bin/env bash
# forces_ok.sh FROND: the viewer's sphere and rain under Xvfb with the validation layer on
# (pressed through --press-at, the handler the key callback calls): O puts a sphere at the
# plant's left, twenty presses of the right arrow move it 20 thirds of its radius through the
# plant, W turns rain on; F1 shows the key map. The summary line must show the sphere moved,
# rain falling and landing, and no point of a segment more than 5 mm inside the sphere. The
# viewer steps by real time: 120 frames are over a second even on an idle machine, where at
# 12 ms a frame 40 were half a second and often no drop had landed yet.
set -u
frond=$1
command -v xvfb-run >/dev/null || { echo "FAIL: xvfb-run not installed (tools/setup installs xvfb)"; exit 1; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
presses=(--press-at 2 o --press-at 2 w --press-at 3 f1)
for f in $(seq 4 23); do presses+=(--press-at "$f" right); done
FROND_VALIDATION=1 xvfb-run -a -f "$work/Xauthority" -s "-screen 0 1280x720x24" \
  "$frond" view --frames 120 --size 400x300 --wind 0,0,0 "${presses[@]}" >"$work/stdout" 2>"$work/stderr"
rc=$?
cat "$work/stdout"
fail() { echo "FAIL: $*"; echo "--- stderr:"; cat "$work/stderr"; exit 1; }
[ "$rc" -eq 0 ] || fail "exit code $rc, expected 0"
[ ! -s "$work/stderr" ] || fail "unexpected output on stderr"
line=$(grep '^frond view: 120 frames 400x300 on ' "$work/stdout") || fail "no summary line"
echo "$line" | grep -q ', 1 spheres, sphere at ' || fail "O did not add a sphere"
echo "$line" | grep -q ', rain 800, ' || fail "W did not turn the rain on"
python3 - "$line" <<'PY' || fail "the sphere, the rain or the contact is not as expected"
import re, sys
line = sys.argv[1]
x = float(re.search(r"sphere at (-?[0-9.]+) ", line).group(1))
deepest = float(re.search(r"deepest ([0-9.]+) mm", line).group(1))
drops = int(re.search(r"([0-9]+) drops", line).group(1))
# The plant's rest bounds start at about x = -0.16 m: the sphere started left of them and
# moved right by 20 steps of radius / 3 (radius 0.08 x the plant's height, about 0.032 m).
assert x > -0.05, f"the sphere is still at x = {x}"
assert deepest <= 5.0, f"a segment is {deepest} mm inside the sphere"
assert drops > 0, "no drop landed"
print(f"ok: sphere at x = {x}, deepest {deepest} mm, {drops} drops")
PY
echo ok

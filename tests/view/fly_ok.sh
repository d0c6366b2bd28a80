#!/usr/bin/env bash
# fly_ok.sh FROND: the viewer's fly mode (issue 20 part 6) under Xvfb with validation on: V turns
# it on (the summary line says "(flying)") and the eye stays where the framed camera stood; four
# presses of W (a quarter second each at the fly speed, a quarter of the camera's distance per
# second) carry the eye toward the field twice as far as two presses of D carry it sideways,
# level; V again returns to the framed orbit camera.
set -u
frond=$1
command -v xvfb-run >/dev/null || { echo "FAIL: xvfb-run not installed (tools/setup installs xvfb)"; exit 1; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
view() {  # NAME PRESSES...: the summary line of a 12-frame run into $work/NAME
  local name=$1
  shift
  FROND_VALIDATION=1 xvfb-run -a -f "$work/Xauthority" -s "-screen 0 1280x720x24" "$frond" view --frames 12 --size 320x240 --wind 0,0,0 \
    "$@" >"$work/$name.out" 2>"$work/$name.err" || { echo "FAIL: $name: exit $?"; cat "$work/$name.err"; exit 1; }
  [ ! -s "$work/$name.err" ] || { echo "FAIL: $name: stderr:"; cat "$work/$name.err"; exit 1; }
  grep '^frond view: ' "$work/$name.out" >"$work/$name" || { echo "FAIL: $name: no summary line"; exit 1; }
}
view framed
view on --press-at 2 v
view forward --press-at 2 v --press-at 3 w --press-at 4 w --press-at 5 w --press-at 6 w
view side --press-at 2 v --press-at 3 d --press-at 4 d
view back --press-at 2 v --press-at 3 w --press-at 5 v
python3 - "$work" <<'PY'
import math, re, sys
work = sys.argv[1]
def eye(name):
    line = open(f"{work}/{name}").read()
    m = re.search(r"camera at (\S+) (\S+) (\S+)( \(flying\))?", line)
    assert m, f"{name}: no camera in {line!r}"
    return [float(m.group(i)) for i in (1, 2, 3)], bool(m.group(4))
framed, f0 = eye("framed"); on, f1 = eye("on"); fwd, f2 = eye("forward"); side, f3 = eye("side"); back, f4 = eye("back")
assert not f0 and f1 and f2 and f3 and not f4, "the (flying) flag does not follow V"
d = lambda a, b: math.dist(a, b)
assert d(on, framed) < 0.011, f"turning fly mode on moved the eye: {on} vs {framed}"
# The summary rounds to 1 cm; the framed camera looks at the field's centre from `dist` away.
dist = math.dist(framed, [0, 0, 0])
moved = d(fwd, on)
assert moved > 0.05, f"W did not fly: {moved:.3f} m"
# Each press flies a quarter second at one speed: four of W go twice as far as two of D (the
# summary rounds each coordinate to 1 cm, hence the 3 cm).
assert abs(moved - 2 * d(side, on)) < 0.03, f"W x 4 flew {moved:.3f} m, D x 2 {d(side, on):.3f} m"
closer = math.dist(fwd, [0, 0.2, 0]) < math.dist(on, [0, 0.2, 0])
assert closer, f"W flew away from the field: {fwd} from {on}"
assert d(side, on) > 0.02 and abs(side[1] - on[1]) < 0.011, f"D should move level: {side} from {on}"
assert d(back, framed) < 0.011, f"V again should reframe: {back} vs {framed}"
print(f"ok: W flew {moved:.2f} m toward the field, D {d(side, on):.2f} m level, V returns to {back}")
PY

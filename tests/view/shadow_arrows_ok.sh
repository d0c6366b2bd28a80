#!/usr/bin/env bash
# shadow_arrows_ok.sh FROND: U turns the sun's shadows off and on in the viewer (the renderer is
# made anew with the other choice, the motion carried over, on the CPU and the compute path),
# and B draws the wind's arrows; under Xvfb with the validation layer on, on a scene with a
# ground (shadows on by default) and a wind field. Each run must exit 0 with a clean stderr and
# a summary line that says what the keys left.
set -u
frond=$1
scene=$2
command -v xvfb-run >/dev/null || { echo "FAIL: xvfb-run not installed (tools/setup installs xvfb)"; exit 1; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
run() {  # run NAME EXPECTED FLAGS...: the summary line must contain EXPECTED
  local name=$1 expected=$2
  shift 2
  FROND_VALIDATION=1 xvfb-run -a -f "$work/Xauthority" -s "-screen 0 1280x720x24" \
    "$frond" view --scene "$scene" --plants 4 --frames 12 --size 320x240 "$@" >"$work/$name.out" 2>"$work/$name.err"
  local rc=$?
  cat "$work/$name.out"
  [ "$rc" -eq 0 ] || { echo "FAIL ($name): exit code $rc"; cat "$work/$name.err"; exit 1; }
  [ ! -s "$work/$name.err" ] || { echo "FAIL ($name): unexpected output on stderr"; cat "$work/$name.err"; exit 1; }
  grep -q "^frond view: 12 frames .*$expected" "$work/$name.out" || { echo "FAIL ($name): summary lacks '$expected'"; exit 1; }
}
run default ', shadows on, [0-9]* drawn, '
run off_arrows ', shadows off, wind arrows, ' --press-at 3 u --press-at 5 b
run gpu_off_on ', shadows on, [0-9]* drawn, ' --sim gpu --press-at 3 u --press-at 7 u
grep -q ', gpu sim, ' "$work/gpu_off_on.out" || { echo "FAIL: the compute path did not survive the new renderers"; exit 1; }
echo ok

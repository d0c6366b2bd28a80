#!/usr/bin/env bash
# sim_gpu_ok.sh FROND: frond view --sim gpu under Xvfb with the validation layer on
# (synchronization included): the compute pass steps the field while = doubles the plants and
# ] the segments (the pass is re-made for the new stage), M switches the simulation to the CPU
# and back (the state read back and sent again), G asks for CPU skinning (which takes the
# simulation to the CPU) and M takes both back; C cuts the wind, after which the device's
# state, read back for the summary, has segment-axes in restoration or oscillation.
set -u
frond=$1
command -v xvfb-run >/dev/null || { echo "FAIL: xvfb-run not installed (tools/setup installs xvfb)"; exit 1; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
FROND_VALIDATION=1 xvfb-run -a -f "$work/Xauthority" -s "-screen 0 1280x720x24" \
  "$frond" view --sim gpu --frames 40 --size 400x300 \
  --press-at 3 x --press-at 3 x --press-at 6 = --press-at 9 ] --press-at 12 m --press-at 15 m \
  --press-at 18 g --press-at 21 m --press-at 30 c >"$work/stdout" 2>"$work/stderr"
rc=$?
cat "$work/stdout"
fail() { echo "FAIL: $*"; echo "--- stderr:"; cat "$work/stderr"; exit 1; }
[ "$rc" -eq 0 ] || fail "exit code $rc, expected 0"
[ ! -s "$work/stderr" ] || fail "unexpected output on stderr"
line=$(grep '^frond view: 40 frames 400x300 on ' "$work/stdout") || fail "no summary line"
echo "$line" | grep -q ', gpu skinning, gpu sim, 2 plants, ' || fail "not back on the compute path with 2 plants"
modes=$(echo "$line" | sed -E 's/.* ([0-9]+) restoring, ([0-9]+) oscillating.*/\1 \2/')
read -r restoring oscillating <<<"$modes"
[ $((restoring + oscillating)) -gt 0 ] || fail "no restoration or oscillation after the cut"
echo ok

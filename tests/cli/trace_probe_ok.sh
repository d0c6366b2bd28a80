#!/usr/bin/env bash
# trace_probe_ok.sh FROND: --probe appends probe_x,y,z and probe_mode_x,y,z after the other 21
# columns; after a cut the stem tip's x axis goes 0 (following) -> 1 (restoration) -> 2
# (oscillation) -> 0, its deflection moves back through its rest value; --svg plots it.
set -eu
frond=$1
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
"$frond" trace --seconds 6 --wind 1,0,0 --cut-at 1 --probe stem-tip --csv "$work/t.csv" --svg "$work/t.svg" >/dev/null
header="$(head -1 "$work/t.csv")"
case "$header" in
  *,restoring,oscillating,push_fx,push_fy,push_fz,max_penetration,max_penetration_after,rain_hits,probe_x,probe_y,probe_z,probe_mode_x,probe_mode_y,probe_mode_z) ;;
  *) fail "header: $header" ;;
esac
bad=$(awk -F, 'NF != 27' "$work/t.csv" | wc -l)
[ "$bad" -eq 0 ] || fail "$bad lines without 27 columns"
modes=$(awk -F, 'BEGIN { last = "none" } NR > 1 { if ($25 "" != last) { printf "%s", $25; last = $25 } }' "$work/t.csv")
[ "$modes" = "0120" ] || fail "stem tip x modes ran $modes, expected 0120"
awk -F, 'NR > 1 && ($25 > 2 || $26 > 2 || $27 != 0) { exit 1 }' "$work/t.csv" || fail "a stem has a roll mode or a mode > 2"
# Bent toward +x by the wind, then past its rest value (row 2 is the first step) after the cut.
awk -F, 'NR == 2 { r = $22 } $1 > 0.9 && $1 < 1.0 { b = $22 } $1 > 1 && $22 < m { m = $22 }
         END { if (!(b > r + 0.01 && m < r)) exit 1 }' "$work/t.csv" || fail "no swing past rest"
grep -qF 'from rest (mrad)' "$work/t.svg" || fail "no probe panel in the plot"
# A segment by index.
"$frond" trace --seconds 0.1 --probe 5 --csv "$work/i.csv" >/dev/null
[ "$(awk -F, 'NR > 1 && NF != 27' "$work/i.csv" | wc -l)" -eq 0 ] || fail "--probe 5 columns"
echo ok

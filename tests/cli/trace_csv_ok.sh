#!/usr/bin/env bash
# trace_csv_ok.sh FROND: frond trace writes the documented header, 21 columns on every row (the
# 15 of the motion, then push_fx,push_fy,push_fz,max_penetration,max_penetration_after,rain_hits,
# zero here), and
# ceil(seconds / dt) + 1 rows (the rest pose at t = 0, then one per step), for a dt that divides
# the time and one that does not; t runs from 0 in steps of dt.
set -eu
frond=$1
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
header='t,wind_x,wind_y,wind_z,stem_tip_x,stem_tip_y,stem_tip_z,leaf_tip_x,leaf_tip_y,leaf_tip_z,leaf_normal_x,leaf_normal_y,leaf_normal_z,restoring,oscillating,push_fx,push_fy,push_fz,max_penetration,max_penetration_after,rain_hits'
check() {  # seconds dt expected_rows
  "$frond" trace --seconds "$1" --dt "$2" --wind 0.8,0,0 --cut-at 0.5 --csv "$work/t.csv" >"$work/stdout"
  cat "$work/stdout"
  [ "$(head -1 "$work/t.csv")" = "$header" ] || fail "header: $(head -1 "$work/t.csv")"
  rows=$(($(wc -l <"$work/t.csv") - 1))
  [ "$rows" -eq "$3" ] || fail "--seconds $1 --dt $2: $rows rows, expected $3"
  bad=$(awk -F, 'NF != 21' "$work/t.csv" | wc -l)
  [ "$bad" -eq 0 ] || fail "$bad lines without 21 columns"
  nonzero=$(awk -F, 'NR > 1 && ($16 != 0 || $17 != 0 || $18 != 0 || $19 != 0 || $20 != 0 || $21 != 0)' "$work/t.csv" | wc -l)
  [ "$nonzero" -eq 0 ] || fail "$nonzero rows with a push, a collider or rain that was not asked for"
  awk -F, -v dt="$2" 'NR > 1 { d = $1 - (NR - 2) * dt; if (d > 1e-6 || d < -1e-6) { print "t " $1 " at row " NR - 1; exit 1 } }' \
    "$work/t.csv" || fail "t is not step * dt"
  [ -z "$(ls "$work" | grep '\.tmp$')" ] || fail "a .tmp file was left behind"
}
check 1 0.03 35           # ceil(33.33) = 34 steps
check 0.5 0.008333333 61  # 1/120: 60 steps
check 2 0.01 201          # 2 / 0.01 = 200 steps
# A row's wind is that of the step that ended at t: 0.8 along x for steps that start before the
# cut at 0.5 s, then 0; the stem tip moves toward +x in the wind.
awk -F, 'NR > 1 && $1 < 0.5 && $2 != 0.800000012 { exit 1 }' "$work/t.csv" || fail "wind before the cut"
awk -F, 'NR > 1 && $1 > 0.515 && $2 != 0 { exit 1 }' "$work/t.csv" || fail "wind after the cut"
awk -F, 'NR == 2 { x0 = $5 } NR == 52 { if (!($5 > x0 + 0.01)) exit 1 }' "$work/t.csv" ||
  fail "the stem tip did not move toward +x"
echo ok

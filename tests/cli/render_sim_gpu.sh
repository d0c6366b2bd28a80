#!/usr/bin/env bash
# render_sim_gpu.sh FROND: `render --sim gpu` steps the motion model in the compute pass and
# draws every frame from its matrices (validation layer on, synchronization included): the
# frames are written and the plant moves between them; `trace --sim gpu` writes its rows and
# `export --sim gpu --bake` its clip.
set -eu
frond=$1
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
FROND_VALIDATION=1 "$frond" render --sim gpu --frames 6 --size 160x120 --wind 1.2,0,0.4 --out "$work/out" >"$work/stdout"
cat "$work/stdout"
[ "$(ls "$work/out" | wc -l)" -eq 6 ] || { echo "FAIL: expected 6 files"; ls "$work/out"; exit 1; }
grep -Eq '^frond render: 6 frames 160x120 on .+, gpu skinning' "$work/stdout" || { echo "FAIL: summary line"; exit 1; }
if cmp -s "$work/out/frame_00000.png" "$work/out/frame_00005.png"; then
  echo "FAIL: frame 5 is frame 0: the compute pass did not move the plant"; exit 1
fi
FROND_VALIDATION=1 "$frond" trace --sim gpu --seconds 0.5 --csv "$work/trace.csv" >"$work/trace.out"
cat "$work/trace.out"
[ "$(wc -l <"$work/trace.csv")" -eq 62 ] || { echo "FAIL: expected a header and 61 rows"; exit 1; }
FROND_VALIDATION=1 "$frond" export --sim gpu --bake 0.5 --fps 24 --out "$work/plant.glb" >"$work/export.out"
cat "$work/export.out"
grep -q ', 13 frames at 24 fps -> ' "$work/export.out" || { echo "FAIL: export summary"; exit 1; }
[ -s "$work/plant.glb" ] || { echo "FAIL: no plant.glb"; exit 1; }

#!/usr/bin/env bash
# scenes_load.sh FROND SCENES_DIR: every scene in scenes/ loads and renders one small frame,
# and traces for a second, with exit 0.
set -eu
frond=$1 dir=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
n=0
for scene in "$dir"/*.json; do
  "$frond" render --scene "$scene" --frames 1 --size 64x48 --out "$work/out" >/dev/null ||
    { echo "FAIL: render --scene $scene"; exit 1; }
  "$frond" trace --scene "$scene" --seconds 1 --csv "$work/t.csv" >/dev/null ||
    { echo "FAIL: trace --scene $scene"; exit 1; }
  echo "ok: $scene"
  n=$((n + 1))
done
[ "$n" -ge 6 ] || { echo "FAIL: $n scenes in $dir, expected at least 6"; exit 1; }

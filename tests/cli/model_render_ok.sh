#!/usr/bin/env bash
# model_render_ok.sh FROND MODELS_DIR: `frond render --model` renders each external model in
# wind (the frames asked for, PNG), and `frond trace --model` traces it: a model without a stem
# (the grass) has its stem columns at zero, one with a stem has them non-zero, and the leaf tip
# moves in the wind.
set -eu
frond=$1 models=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
for m in google_poly_flower/Flower.glb kenney_grass/grass.glb kenney_tree_detailed_fall/tree_detailed_fall.glb; do
  name=$(basename "$m" .glb)
  FROND_VALIDATION=1 "$frond" render --model "$models/$m" --wind 1,0,0.3 --frames 3 --size 96x72 \
    --out "$work/$name" >"$work/stdout"
  cat "$work/stdout"
  [ "$(ls "$work/$name" | wc -l)" -eq 3 ] || fail "$name: expected 3 frames"
  grep -Eq '^frond render: 3 frames 96x72 on .+, gpu skinning' "$work/stdout" || fail "$name: summary line"
  "$frond" trace --model "$models/$m" --seconds 1 --wind 1,0,0 --csv "$work/$name.csv" >/dev/null
  # Row 2 is t = 0 (the rest pose), the last row t = 1 s.
  stem=$(awk -F, 'NR == 2 { print ($5 != 0 || $6 != 0 || $7 != 0) }' "$work/$name.csv")
  moved=$(awk -F, 'NR == 2 { x = $8; y = $9; z = $10 } END { d = ($8-x)^2 + ($9-y)^2 + ($10-z)^2; print (d > 1e-8) }' "$work/$name.csv")
  [ "$moved" -eq 1 ] || fail "$name: the leaf tip did not move"
  if [ "$name" = grass ]; then
    [ "$stem" -eq 0 ] || fail "grass has no stem: its stem columns must be 0"
  else
    [ "$stem" -eq 1 ] || fail "$name: the stem tip is at the origin"
  fi
done
echo ok

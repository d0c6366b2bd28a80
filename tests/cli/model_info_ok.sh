#!/usr/bin/env bash
# model_info_ok.sh FROND MODELS_DIR: `frond info` on each external model prints its summary
# (parts by kind), one table row per part with where it hangs from and why it got its kind,
# the materials, the levels of detail and the warnings; --json says the same; --segments
# changes the segment count.
set -eu
frond=$1 models=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*"; cat "$work/out"; exit 1; }
check() {  # file summary-text part-rows [grep pattern for a row]...
  local file=$models/$1 summary=$2 rows=$3
  shift 3
  "$frond" info "$file" >"$work/out" 2>"$work/err" || fail "$1: exit $?: $(cat "$work/err")"
  [ ! -s "$work/err" ] || fail "$file: stderr: $(cat "$work/err")"
  head -1 "$work/out" | grep -qF "$summary" || fail "$file: summary is not '$summary'"
  grep -q '^bounds: (' "$work/out" || fail "$file: no bounds line"
  n=$(grep -cE '^ +[0-9]+  (stem|leaf|static) ' "$work/out")
  [ "$n" -eq "$rows" ] || fail "$file: $n part rows, expected $rows"
  for pattern in "$@"; do grep -qE "$pattern" "$work/out" || fail "$file: no line matching '$pattern'"; done
  grep -qE '^[0-9]+ warning\(s\)' "$work/out" || fail "$file: no warnings line"
  grep -qF 'Segments are numbered from 1' "$work/out" || fail "$file: no line on segment numbering"
  "$frond" info --json "$file" >"$work/json"
  python3 -c "import json,sys; d=json.load(open(sys.argv[1])); assert len(d['parts'])==$rows, len(d['parts'])" \
    "$work/json" || fail "$file: --json"
  # Four levels of detail, level 0 the model's own triangles, none with more than the one before
  # (a low-poly model with hard edges may keep them all: the grass; engine/plant/lod.h).
  grep -qE '^levels of detail .* 0: [0-9]+ .* 3: [0-9]+ ' "$work/out" || fail "$file: no levels-of-detail line"
  python3 -c "
import json, sys
d = json.load(open(sys.argv[1])); t = [l['triangles'] for l in d['lod']]
assert len(t) == 4 and t[0] == d['triangles'] and t == sorted(t, reverse=True), t
assert all(l['error_m'] >= 0 for l in d['lod']), d['lod']" "$work/json" || fail "$file: --json lod"
  cat "$work/out"
}
check google_poly_flower/Flower.glb "4 parts (1 stem, 3 leaf, 0 static)" 4 \
  '^ +2  stem .* anchor ' '^ +0  leaf .*part 2 seg [0-9]+/20 ' 'blinn2SG +1.000 0.830 0.040'
check kenney_grass/grass.glb "9 parts (0 stem, 9 leaf, 0 static)" 9 '^ +8  leaf .* anchor '
check kenney_tree_detailed_fall/tree_detailed_fall.glb "5 parts (1 stem, 4 leaf, 0 static)" 5 \
  "^ +3  stem .*name: material 'woodBirch'" '^ +1  leaf .*part 3 seg [0-9]+/20 '
"$frond" info --segments 5 "$models/google_poly_flower/Flower.glb" | grep -qE 'part 2 seg [0-9]/5 ' ||
  fail "--segments 5"
echo ok

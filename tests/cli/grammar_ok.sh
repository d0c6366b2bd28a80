#!/usr/bin/env bash
# grammar_ok.sh FROND VALIDATE_MJS GRAMMAR_DIR PLANTS_DIR
# A grammar file is a plant like any other (issue 19): for the test grammar and every species of
# PLANTS_DIR, `frond info` prints the derivation and a part table where every stem and leaf part
# has segments, --json adds the derivation and each part's depth, --string prints one line that
# --seed changes for a stochastic grammar and keeps for the same seed; render, trace and export
# (with --bake) take --model FILE.lsys, and the exported files pass the Khronos glTF Validator;
# bench --paths grow writes its figures.
set -eu
frond=$1 validate=$2 grammars=$3 plants=$4
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*"; [ -f "$work/err" ] && cat "$work/err"; exit 1; }

info_ok() {  # file
  local file=$1
  "$frond" info "$file" >"$work/out" 2>"$work/err" || fail "info $file: exit $?"
  [ ! -s "$work/err" ] || fail "info $file: stderr"
  head -1 "$work/out" | grep -qE "^$file: grammar, seed 1: [0-9]+ steps, [0-9]+ modules, [0-9]+ segments; derived in [0-9.]+ ms, meshed in [0-9.]+ ms, cut in [0-9.]+ ms" ||
    fail "info $file: first line is '$(head -1 "$work/out")'"
  grep -qE '^parts by branch depth \(stems, leaves\): 0: ' "$work/out" || fail "info $file: no parts-by-depth line"
  "$frond" info --json "$file" >"$work/json" || fail "info --json $file"
  python3 - "$work/json" <<'EOF' || fail "info --json $file"
import json, sys
d = json.load(open(sys.argv[1]))
g = d["grammar"]
assert g["modules"] > 0 and g["derive_ms"] >= 0 and g["mesh_ms"] >= 0 and g["cut_ms"] >= 0, g
moving = [p for p in d["parts"] if p["kind"] in ("stem", "leaf")]
assert moving and all(p["segments"] == d["segments_per_part"] for p in moving), "a part without segments"
assert g["segments"] == len(moving) * d["segments_per_part"], (g["segments"], len(moving))
assert all(isinstance(p["depth"], int) and p["depth"] >= 0 for p in d["parts"])
assert any(p["depth"] == 0 for p in d["parts"])
# Levels of detail like every plant's: four, level 0 the mesh as grown, each no larger than the last.
t = [l["triangles"] for l in d["lod"]]
assert len(t) == 4 and t[0] == d["triangles"] and t == sorted(t, reverse=True) and t[3] < t[0], t
EOF
}

info_ok "$grammars/bush.lsys"
n=0
for species in "$plants"/*.lsys; do
  info_ok "$species"
  n=$((n + 1))
done
[ "$n" -ge 6 ] || fail "$plants holds $n grammar plants, expected at least 6"

# --string: one line; the same seed gives the same string, another seed another (bush is stochastic).
"$frond" info --string "$grammars/bush.lsys" >"$work/s1"
"$frond" info --string --seed 1 "$grammars/bush.lsys" >"$work/s1b"
"$frond" info --string --seed 2 "$grammars/bush.lsys" >"$work/s2"
[ "$(wc -l <"$work/s1")" -eq 1 ] || fail "--string printed $(wc -l <"$work/s1") lines"
grep -qE '^!\(0.8\)F' "$work/s1" || fail "--string does not start with the axiom's expansion: $(head -c 80 "$work/s1")"
cmp -s "$work/s1" "$work/s1b" || fail "the same seed gave two strings"
! cmp -s "$work/s1" "$work/s2" || fail "seeds 1 and 2 gave the same string of a stochastic grammar"
"$frond" info --string --json "$grammars/bush.lsys" |
  python3 -c "import json,sys; d=json.load(sys.stdin); assert d['string'] == open('$work/s1').read().strip() and d['seed'] == 1" ||
  fail "--string --json"

# Everywhere a plant goes.
"$frond" render --model "$grammars/bush.lsys" --frames 3 --size 160x120 --plants 4 --out "$work/frames" \
  --sheet "$work/sheet.png" >/dev/null 2>"$work/err" || fail "render --model bush.lsys"
[ -s "$work/frames/frame_00002.png" ] && [ -s "$work/sheet.png" ] || fail "render wrote no frames"
"$frond" trace --model "$grammars/bush.lsys" --seconds 1 --csv "$work/trace.csv" >/dev/null 2>"$work/err" ||
  fail "trace --model bush.lsys"
[ "$(wc -l <"$work/trace.csv")" -gt 100 ] || fail "trace wrote $(wc -l <"$work/trace.csv") lines"
files=()
for species in "$grammars/bush.lsys" "$plants"/*.lsys; do
  name=$(basename "${species%.lsys}")
  "$frond" export --model "$species" --out "$work/$name.glb" >/dev/null 2>"$work/err" || fail "export $species"
  "$frond" export --model "$species" --bake 0.5 --wind 0.8,0,0 --out "$work/${name}_baked.gltf" >/dev/null \
    2>"$work/err" || fail "export --bake $species"
  files+=("$work/$name.glb" "$work/${name}_baked.gltf")
done
node "$validate" "${files[@]}" || fail "the glTF Validator reported errors"

"$frond" bench --paths grow --model "$grammars/bush.lsys" --plants 1,20 --repeats 2 --json "$work/bench.json" \
  >"$work/out" 2>"$work/err" || fail "bench --paths grow"
python3 - "$work/bench.json" <<'EOF' || fail "bench --paths grow --json"
import json, sys
d = json.load(open(sys.argv[1]))
assert d["simd_target"] and len(d["runs"]) == 2, d
one, field = d["runs"]
assert one["variants"] == 1 and field["variants"] == 16, (one["variants"], field["variants"])
for run in d["runs"]:
    for key in ("derive_ms", "mesh_ms", "cut_ms", "field_ms", "motion_start_ms"):
        lo, mid, hi = run[key]
        assert 0 <= lo <= mid <= hi, (key, run[key])
assert field["field_segments"] > one["plant_segments"] * 10, field
EOF
echo "ok: $n species and the test grammar"

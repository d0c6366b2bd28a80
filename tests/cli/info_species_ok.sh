#!/usr/bin/env bash
# info_species_ok.sh FROND DATA: frond info lists each plant's species for a field of species
# (issue 20 part 2; tests/cli/data/species_mixed.json: 60 plants of weights 3, 2, 1): the
# species by name, each plant's species and variant within that species' run, the counts
# 30 / 20 / 10 (largest remainder of 60 x weight / 6), no two plants of a species closer than
# its spacing, none of two species closer than half the smaller spacing, scales in range; and
# scenes/meadow.json (issue 20 part 7): at least 2,000 plants of at least four species, every
# species planted, every root on the ground's square within its heights.
set -eu
frond=$1 data=$2 scenes=$3
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
"$frond" info --scene "$data/species_mixed.json" --json >"$work/mixed.json"
"$frond" info --scene "$data/species_mixed.json" >"$work/mixed.txt"
"$frond" info --scene "$scenes/meadow.json" --json >"$work/meadow.json"
grep -q "60 plant(s) of 12 variant(s) (3 species)" "$work/mixed.txt" || { echo "FAIL: table: $(head -1 "$work/mixed.txt")"; exit 1; }
grep -q "species 1: grass.lsys" "$work/mixed.txt" || { echo "FAIL: table lists no grass"; exit 1; }
python3 - "$work" <<'PY'
import json, math, sys
d = json.load(open(f"{sys.argv[1]}/mixed.json"))
assert d["species"] == ["generated", "grass.lsys", "generated"], d["species"]
assert d["variants"] == 12, d["variants"]  # 8 (auto) + 2 + 2
runs = [range(0, 8), range(8, 10), range(10, 12)]
spacing = [0.3, 0.2, 0.4]
scale = [(0.9, 1.1), (0.85, 1.15), (0.85, 1.15)]  # the last two: 1 -/+ the field's scale_jitter
plants = d["plants"]
counts = [sum(1 for p in plants if p["species"] == s) for s in range(3)]
assert counts == [30, 20, 10], counts
for p in plants:
    s = p["species"]
    assert p["variant"] in runs[s], p
    assert scale[s][0] - 1e-6 <= p["scale"] <= scale[s][1] + 1e-6, p
rounding = 1e-5  # float positions of a few metres, compared in float by the scatter
for i, a in enumerate(plants):
    for b in plants[i + 1:]:
        dist = math.dist((a["position"][0], a["position"][2]), (b["position"][0], b["position"][2]))
        sa, sb = a["species"], b["species"]
        least = spacing[sa] if sa == sb else 0.5 * min(spacing[sa], spacing[sb])
        assert dist >= least * (1 - rounding), (a, b, dist, least)
meadow = json.load(open(f"{sys.argv[1]}/meadow.json"))
g = meadow["ground"]
species = set(p["species"] for p in meadow["plants"])
assert len(meadow["plants"]) >= 2000 and len(meadow["species"]) >= 4, (len(meadow["plants"]), meadow["species"])
assert species == set(range(len(meadow["species"]))), species
for p in meadow["plants"]:
    x, y, z = p["position"]
    assert abs(x) <= g["size"] / 2 and abs(z) <= g["size"] / 2, p
    assert g["min_height"] - 1e-6 <= y <= g["max_height"] + 1e-6, p
print("ok: 60 plants, species counts", counts, "; the meadow", len(meadow["plants"]), "plants of", meadow["species"])
PY

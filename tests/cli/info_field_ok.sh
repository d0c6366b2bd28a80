#!/usr/bin/env bash
# info_field_ok.sh FROND SCENES: frond info lists a scene's field (issue 20 part 8): for
# scenes/hills.json (no model.file, so the field is the default) every one of its 100 plants
# with a root on the ground's square, a turn in [0, 360) and a scale within field.scale_jitter
# of 1 (0.15 by default), the ground's size and heights; --field --plants 4 without a scene: 4
# plants, no ground, the table names the plants.
set -eu
frond=$1 scenes=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
"$frond" info --scene "$scenes/hills.json" --json >"$work/hills.json"
"$frond" info --field --plants 4 --json >"$work/four.json"
"$frond" info --field --plants 4 >"$work/four.txt"
grep -q "4 plant(s)" "$work/four.txt" || { echo "FAIL: table: $(head -2 "$work/four.txt")"; exit 1; }
python3 - "$work" <<'PY'
import json, sys
work = sys.argv[1]
hills = json.load(open(f"{work}/hills.json"))
g = hills["ground"]
assert g and g["size"] > 0 and g["min_height"] < g["max_height"], g
assert len(hills["plants"]) == 100, len(hills["plants"])
ys = set()
for i, p in enumerate(hills["plants"]):
    assert p["index"] == i
    x, y, z = p["position"]
    assert abs(x) <= g["size"] / 2 and abs(z) <= g["size"] / 2, p
    assert g["min_height"] - 1e-6 <= y <= g["max_height"] + 1e-6, p
    assert 0 <= p["yaw_degrees"] < 360 and abs(p["scale"] - 1) <= 0.15 + 1e-6, p
    assert 0 <= p["variant"] < hills["variants"], p
    ys.add(round(y, 4))
assert len(ys) > 10, "the roots do not follow the ground"
four = json.load(open(f"{work}/four.json"))
assert len(four["plants"]) == 4 and four["ground"] is None, four
print("ok: hills 100 plants on a", round(g["size"], 2), "m ground; 4 plants without one")
PY

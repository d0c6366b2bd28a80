#!/usr/bin/env bash
# bench_ok.sh FROND: a tiny bench (two plant counts, few frames) exits 0 and writes JSON with
# every documented key. It asserts the report's shape, never its speed.
set -eu
frond=$1
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
FROND_VALIDATION=1 "$frond" bench --plants 1,3 --frames 3 --warmup 1 --size 96x64 --repeats 2 \
  --samples 4 --json "$work/bench.json" >"$work/stdout"
cat "$work/stdout"
python3 - "$work/bench.json" <<'PY'
import json, sys
doc = json.load(open(sys.argv[1]))
for key in ("device", "size", "commit", "runs", "repeats"):
    assert key in doc, f"missing top-level key {key}"
assert doc["size"] == [96, 64], doc["size"]
assert doc["repeats"] == 2, doc["repeats"]
figures = ("fps", "frame_ms", "sim_ms", "skin_ms", "app_cpu_ms", "gpu_ms")
assert [r["plants"] for r in doc["runs"]] == [1, 3], doc["runs"]
for run in doc["runs"]:
    for key in ("plants", "vertices", "segments", "gpu", "cpu", "static", "gpu_over_cpu"):
        assert key in run, f"run lacks {key}"
    assert run["vertices"] > 0 and run["segments"] > 0
    for path in ("gpu", "cpu", "static"):
        p = run[path]
        for key in figures + ("samples", "lod", "cull", "shadows", "plants_drawn", "triangles_drawn", "repeats", "spread"):
            assert key in p, f"{path} lacks {key}"
        assert p["fps"] > 0, f"{path} fps {p['fps']}"
        assert p["repeats"] == 2, p["repeats"]
        # --samples 4 asked; the device may clamp it, never raise it.
        assert p["samples"] in (1, 2, 4), p["samples"]
        assert p["app_cpu_ms"] >= 0, p["app_cpu_ms"]
        assert p["lod"] == "auto" and p["cull"] is True, (p["lod"], p["cull"])
        assert p["shadows"] is False, p["shadows"]  # the default scene has no ground to shadow
        assert p["plants_drawn"] == run["plants"], p["plants_drawn"]  # the default camera frames them all
        assert p["triangles_drawn"] > 0, p["triangles_drawn"]
        # By level (0 to 3, then the cards), adding up to the totals.
        lv = p["levels"]
        assert all(len(lv[k]) == 5 for k in ("plants", "triangles", "casters")), lv
        assert sum(lv["plants"]) == p["plants_drawn"] and sum(lv["triangles"]) == p["triangles_drawn"], (path, lv, p)
        assert sum(lv["casters"]) == p["casters_drawn"] == 0, (path, lv)  # no ground, no shadow
        for key in figures:
            assert key in p["spread"], f"{path} spread lacks {key}"
            s = p["spread"][key]
            if s is None:
                assert p[key] is None, f"{path} {key}: a figure without a spread"
                continue
            assert len(s) == 3 and s[0] <= s[1] <= s[2], f"{path} {key} spread {s}"
            assert s[1] == p[key], f"{path} {key}: {p[key]} is not the spread's median {s[1]}"
    assert run["gpu_over_cpu"] > 0
assert doc["runs"][1]["vertices"] > doc["runs"][0]["vertices"], "three plants have more vertices than one"
print("ok: every documented key present")
PY
# --samples passes through to the renderer: one sample asked, one sample used.
FROND_VALIDATION=1 "$frond" bench --plants 1 --frames 2 --warmup 0 --size 32x32 --repeats 1 --paths gpu \
  --samples 1 --json "$work/one.json" >/dev/null
python3 -c 'import json,sys; s=json.load(open(sys.argv[1]))["runs"][0]["gpu"]["samples"]; assert s == 1, s; print("ok: --samples 1 used 1 sample")' "$work/one.json"
# --paths motion: the simulation alone, per sim path (gpu: the compute pass alone, under
# validation); every key and a per-segment-step figure. --sim gpu on the gpu path: the step is
# inside the frame's device time, so no per-segment-step figure of the CPU's share.
FROND_VALIDATION=1 "$frond" bench --plants 1,20 --frames 3 --warmup 1 --repeats 2 --paths motion --sim gpu \
  --json "$work/motion-gpu.json" >/dev/null
for sim in cpu scalar; do
  "$frond" bench --plants 1,20 --frames 3 --warmup 1 --repeats 2 --paths motion --sim "$sim" \
    --json "$work/motion-$sim.json" >/dev/null
done
FROND_VALIDATION=1 "$frond" bench --plants 2 --frames 3 --warmup 1 --repeats 1 --size 32x32 --samples 1 \
  --paths gpu,cpu --sim gpu --json "$work/compute.json" >/dev/null
python3 - "$work" <<'PY'
import json, os, sys
work = sys.argv[1]
for sim in ("cpu", "scalar", "gpu"):
    doc = json.load(open(os.path.join(work, f"motion-{sim}.json")))
    assert doc["sim"] == sim, doc["sim"]
    assert doc["simd_target"], doc
    for run in doc["runs"]:
        m = run["motion"]
        assert m["sim_ns_per_segment_step"] > 0, m
        assert m["steps_per_frame"] >= 1, m
        lo, med, hi = m["spread"]["sim_ns_per_segment_step"]
        assert lo <= med <= hi, m["spread"]
doc = json.load(open(os.path.join(work, "compute.json")))
assert doc["sim"] == "gpu", doc["sim"]
run = doc["runs"][0]
assert run["gpu"]["fps"] > 0 and run["gpu"]["steps_per_frame"] >= 1, run["gpu"]
assert run["gpu"]["sim_ns_per_segment_step"] is None, run["gpu"]  # stepped on the device
assert run["cpu"]["sim_ns_per_segment_step"] > 0, run["cpu"]      # stepped on the CPU
print("ok: --paths motion and --sim gpu figures")
PY
# --lod and --cull pass through: every plant at level 3 draws fewer triangles than level 0, on
# each path, and both count every plant.
for lod in off 3; do
  FROND_VALIDATION=1 "$frond" bench --plants 3 --frames 2 --warmup 0 --size 64x48 --repeats 1 --samples 1 \
    --lod "$lod" --cull off --json "$work/lod-$lod.json" >/dev/null
done
python3 - "$work" <<'PY'
import json, os, sys
off, coarse = (json.load(open(os.path.join(sys.argv[1], f"lod-{l}.json")))["runs"][0] for l in ("off", "3"))
for path in ("gpu", "cpu", "static"):
    assert off[path]["lod"] == "off" and coarse[path]["lod"] == "3", (off[path]["lod"], coarse[path]["lod"])
    assert off[path]["cull"] is False, off[path]["cull"]
    assert off[path]["plants_drawn"] == coarse[path]["plants_drawn"] == 3
    assert coarse[path]["triangles_drawn"] < off[path]["triangles_drawn"], (path, coarse[path], off[path])
    assert off[path]["levels"]["plants"] == [3, 0, 0, 0, 0], (path, off[path]["levels"])
    assert coarse[path]["levels"]["plants"] == [0, 0, 0, 3, 0], (path, coarse[path]["levels"])
    assert coarse[path]["levels"]["triangles"][3] == coarse[path]["triangles_drawn"], (path, coarse[path])
assert off["gpu"]["triangles_drawn"] == off["cpu"]["triangles_drawn"] == off["static"]["triangles_drawn"]
print("ok: --lod and --cull reach every path, and the levels drawn are counted there")
PY
# --shadows reaches the JSON: asked for on, every path reports the shadow map drawn (the default
# scene above, without a ground, reports none). The device time by pass: one timed frame, so each
# pass's figure is that frame's and they add up to its gpu_ms; the shadow pass is timed where it
# runs, and without a shadow map (one.json above) the same interval holds only two timestamps.
FROND_VALIDATION=1 "$frond" bench --plants 1 --frames 1 --warmup 1 --size 64x48 --repeats 1 --samples 1 \
  --shadows on --json "$work/shadows.json" >/dev/null
python3 - "$work/shadows.json" "$work/one.json" <<'PY'
import json, sys
doc = json.load(open(sys.argv[1]))
run = doc["runs"][0]
passes = ("gpu_sim_ms", "cull_ms", "shadow_ms", "view_ms")
if "llvmpipe" in doc["device"]:  # lavapipe has timestamps: a missing stamp leaves them all null
    assert run["gpu"]["gpu_ms"] is not None, run["gpu"]
for path in ("gpu", "cpu", "static"):
    p = run[path]
    assert p["shadows"] is True, (path, p["shadows"])
    if p["gpu_ms"] is None:  # a device without timestamps: no pass is timed either
        assert all(p[k] is None for k in passes), (path, p)
        continue
    assert all(p[k] >= 0 for k in passes), (path, p)
    total = sum(p[k] for k in passes)
    assert abs(total - p["gpu_ms"]) <= 1e-3 * p["gpu_ms"] + 1e-6, (path, total, p["gpu_ms"])
    unshadowed = json.load(open(sys.argv[2]))["runs"][0]["gpu"]
    assert unshadowed["shadows"] is False and unshadowed["shadow_ms"] < p["shadow_ms"], (unshadowed, p)
print("ok: --shadows on is reported on every path; the passes' device times add up to gpu_ms")
PY
# --impostors on: with a threshold no plant's cards exceed, every plant is drawn as its impostor,
# 32 triangles each (engine/gpu/impostor.h, kImpostorTriangles); without, as its mesh, many more. With shadows every
# plant casts (the default camera frames them all), as its cards with impostors (shadow.h).
for imp in on off; do
  FROND_VALIDATION=1 "$frond" bench --plants 20 --frames 2 --warmup 1 --repeats 1 --size 64x48 --samples 1 \
    --paths gpu --impostors "$imp" --impostor-pixels 1000 --json "$work/impostors-$imp.json" >/dev/null
  FROND_VALIDATION=1 "$frond" bench --plants 20 --frames 2 --warmup 1 --repeats 1 --size 64x48 --samples 1 \
    --paths gpu --impostors "$imp" --shadows on --json "$work/casters-$imp.json" >/dev/null
done
python3 - "$work" <<'PY'
import json, os, sys
on, off = (json.load(open(os.path.join(sys.argv[1], f"impostors-{i}.json")))["runs"][0]["gpu"] for i in ("on", "off"))
assert on["impostors"] is True and off["impostors"] is False, (on["impostors"], off["impostors"])
assert on["impostors_drawn"] == on["plants_drawn"] == 20, on
assert on["triangles_drawn"] == 32 * 20, on["triangles_drawn"]
assert on["levels"]["plants"] == [0, 0, 0, 0, 20] and on["levels"]["triangles"][4] == 640, on["levels"]
assert off["impostors_drawn"] == 0 and off["plants_drawn"] == 20, off
assert off["triangles_drawn"] > 4 * on["triangles_drawn"], off["triangles_drawn"]  # 4,477 against 640
assert on["casters_drawn"] == off["casters_drawn"] == 0, (on, off)  # the default scene: no ground, no shadow
triangles = (on["triangles_drawn"], off["triangles_drawn"])
on, off = (json.load(open(os.path.join(sys.argv[1], f"casters-{i}.json")))["runs"][0]["gpu"] for i in ("on", "off"))
# 64x48 pixels: every plant is drawn at level 2 or 3 and casts its cards, or its mesh without them
assert on["casters_drawn"] == off["casters_drawn"] == 20, (on, off)
assert on["casters_as_cards"] == 20 and off["casters_as_cards"] == 0, (on, off)
assert on["levels"]["casters"][4] == 20 and off["levels"]["casters"][4] == 0, (on["levels"], off["levels"])
assert sum(off["levels"]["casters"][2:4]) == 20, off["levels"]  # a level coarser than the view's 2 or 3
print(f"ok: impostors draw 20 plants in {triangles[0]} triangles against {triangles[1]}, and cast as cards")
PY

#!/usr/bin/env bash
# bench_ok.sh FROND: a tiny bench (two plant counts, few frames) exits 0 and writes JSON with
# every documented key. It asserts the report's shape, never its speed.
set -eu
frond=$1
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
FROND_VALIDATION=1 "$frond" bench --plants 1,3 --frames 3 --warmup 1 --size 96x64 \
  --json "$work/bench.json" >"$work/stdout"
cat "$work/stdout"
python3 - "$work/bench.json" <<'PY'
import json, sys
doc = json.load(open(sys.argv[1]))
for key in ("device", "size", "commit", "runs"):
    assert key in doc, f"missing top-level key {key}"
assert doc["size"] == [96, 64], doc["size"]
assert [r["plants"] for r in doc["runs"]] == [1, 3], doc["runs"]
for run in doc["runs"]:
    for key in ("plants", "vertices", "segments", "gpu", "cpu", "static", "gpu_over_cpu"):
        assert key in run, f"run lacks {key}"
    assert run["vertices"] > 0 and run["segments"] > 0
    for path in ("gpu", "cpu", "static"):
        for key in ("fps", "sim_ms", "skin_ms", "gpu_ms"):
            assert key in run[path], f"{path} lacks {key}"
        assert run[path]["fps"] > 0, f"{path} fps {run[path]['fps']}"
    assert run["gpu_over_cpu"] > 0
assert doc["runs"][1]["vertices"] > doc["runs"][0]["vertices"], "three plants have more vertices than one"
print("ok: every documented key present")
PY

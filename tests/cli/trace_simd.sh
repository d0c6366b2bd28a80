#!/usr/bin/env bash
# trace_simd.sh FROND: every instruction set --simd offers on this machine steps the same law:
# a 5 s trace of the default plant in the default breeze on each agrees with --simd best to
# 1e-5 in every column (tips in metres, the leaf normal's components). The targets differ only
# in rounding (Highway's sine and cosine fuse multiply-adds where the target has them: 1.8e-7
# in the leaf normal between AVX3 and SSE4 here), while a law that differed would move a tip by
# millimetres. Each is the one bench reports using (its header names the target), and an
# unknown name is refused, naming the choices.
set -eu
frond=$1
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
if "$frond" trace --simd no-such-target --seconds 0.1 --csv "$work/x.csv" 2>"$work/err"; then
  echo "FAIL: --simd no-such-target accepted"; exit 1
fi
grep -q -- "--simd: this CPU and build run best, " "$work/err" || { echo "FAIL: stderr: $(cat "$work/err")"; exit 1; }
[ ! -e "$work/x.csv" ] || { echo "FAIL: a CSV was written for a refused --simd"; exit 1; }
targets=$(sed -e 's/.*run best, //' -e 's/; got.*//' -e 's/,//g' "$work/err")
"$frond" trace --simd best --seconds 5 --csv "$work/best.csv" >/dev/null 2>&1
for t in $targets; do
  "$frond" trace --simd "$t" --seconds 5 --csv "$work/$t.csv" >/dev/null 2>&1
  "$frond" bench --paths motion --simd "$t" --plants 1 --frames 1 --warmup 0 --repeats 1 >"$work/bench" 2>&1
  upper=$(echo "$t" | tr a-z A-Z)
  grep -q -- "--sim cpu ($upper)" "$work/bench" || { echo "FAIL: bench --simd $t: $(head -1 "$work/bench")"; exit 1; }
done
python3 - "$work" $targets <<'PY'
import csv, sys
work, targets = sys.argv[1], sys.argv[2:]
best = list(csv.DictReader(open(f"{work}/best.csv")))
assert len(targets) >= 1, "no target listed"
for t in targets:
    rows = list(csv.DictReader(open(f"{work}/{t}.csv")))
    assert len(rows) == len(best), f"{t}: {len(rows)} rows, best has {len(best)}"
    worst = max(abs(float(a[k]) - float(b[k])) for a, b in zip(rows, best) for k in a if k not in ("restoring", "oscillating"))
    assert worst <= 1e-5, f"--simd {t} differs from best by {worst}"
    print(f"ok: --simd {t}: at most {worst:.2g} from best")
PY

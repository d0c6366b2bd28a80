#!/usr/bin/env bash
# trace_seed.sh FROND: the trace is deterministic: the same flags and seed give byte-identical
# CSV and SVG files, and a different --seed with --random-wind gives a different trace.
set -eu
frond=$1
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
run() { "$frond" trace --seconds 3 --random-wind --wind 0.5,0.1,0 --seed "$1" --csv "$2.csv" --svg "$2.svg" >/dev/null; }
run 7 "$work/a"
run 7 "$work/b"
run 8 "$work/c"
cmp -s "$work/a.csv" "$work/b.csv" || fail "same seed, different CSV"
cmp -s "$work/a.svg" "$work/b.svg" || fail "same seed, different SVG"
! cmp -s "$work/a.csv" "$work/c.csv" || fail "--seed 7 and --seed 8 give the same CSV"
# --wind-seed is the same seed by another name.
"$frond" trace --seconds 3 --random-wind --wind 0.5,0.1,0 --wind-seed 7 --csv "$work/d.csv" >/dev/null
cmp -s "$work/a.csv" "$work/d.csv" || fail "--wind-seed 7 differs from --seed 7"
echo ok

#!/usr/bin/env bash
# trace_seed.sh FROND: the trace is deterministic: the same flags and seeds give byte-identical
# CSV and SVG files; a different --wind-seed with --random-wind gives a different wind, and a
# different --seed (the generated plant's, as in every command) a different plant.
set -eu
frond=$1
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
run() { "$frond" trace --seconds 3 --random-wind --wind 0.5,0.1,0 "$@" >/dev/null; }
run --wind-seed 7 --csv "$work/a.csv" --svg "$work/a.svg"
run --wind-seed 7 --csv "$work/b.csv" --svg "$work/b.svg"
run --wind-seed 8 --csv "$work/c.csv"
cmp -s "$work/a.csv" "$work/b.csv" || fail "same seed, different CSV"
cmp -s "$work/a.svg" "$work/b.svg" || fail "same seed, different SVG"
! cmp -s "$work/a.csv" "$work/c.csv" || fail "--wind-seed 7 and --wind-seed 8 give the same CSV"
# The wind columns (2-4) differ between wind seeds; between plant seeds only the plant does.
[ "$(cut -d, -f2-4 "$work/a.csv" | md5sum)" != "$(cut -d, -f2-4 "$work/c.csv" | md5sum)" ] ||
  fail "--wind-seed did not change the wind"
run --wind-seed 7 --seed 2 --csv "$work/d.csv"
[ "$(cut -d, -f2-4 "$work/a.csv" | md5sum)" = "$(cut -d, -f2-4 "$work/d.csv" | md5sum)" ] ||
  fail "--seed (the plant's) changed the wind"
[ "$(cut -d, -f8-10 "$work/a.csv" | md5sum)" != "$(cut -d, -f8-10 "$work/d.csv" | md5sum)" ] ||
  fail "--seed 2 gives the same leaf tip as the default plant"
echo ok

#!/usr/bin/env bash
# trace_svg_ok.sh FROND: --svg writes one SVG document (well-formed XML when python3 is there)
# with the tip traces as polylines, axis labels, a legend and the cut marked.
set -eu
frond=$1
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
"$frond" trace --seconds 6 --wind 1,0,0 --cut-at 2 --csv "$work/t.csv" --svg "$work/t.svg" >/dev/null
svg="$work/t.svg"
head -c 4 "$svg" | grep -q '^<svg' || fail "does not start with <svg"
tail -1 "$svg" | grep -q '</svg>' || fail "does not end with </svg>"
[ "$(grep -c '<polyline' "$svg")" -ge 5 ] || fail "fewer than 5 traces"
for text in 'stem tip' 'leaf 0 tip' 'time (s)' 'tip displacement (mm)' 'wind cut' 'restoring' 'oscillating'; do
  grep -qF "$text" "$svg" || fail "no '$text'"
done
if command -v python3 >/dev/null; then
  python3 -c 'import sys, xml.dom.minidom as m; m.parse(sys.argv[1])' "$svg" || fail "not well-formed XML"
fi
# An hour-long trace still makes a small plot: long series are reduced per pixel column.
"$frond" trace --seconds 600 --dt 0.02 --random-wind --csv "$work/long.csv" --svg "$work/long.svg" >/dev/null
size=$(wc -c <"$work/long.svg")
[ "$size" -lt 600000 ] || fail "a 600 s plot is $size bytes"
echo ok

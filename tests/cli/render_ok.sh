#!/usr/bin/env bash
# render_ok.sh FROND: a small render writes exactly the frames asked for, a contact sheet, and
# one summary line naming frames, size, device and time per frame; the validation layer is on.
set -eu
frond=$1
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
FROND_VALIDATION=1 "$frond" render --frames 3 --size 160x120 --out "$work/out" \
  --sheet "$work/sheet.png" >"$work/stdout"
cat "$work/stdout"
[ "$(ls "$work/out" | wc -l)" -eq 3 ] || { echo "FAIL: expected 3 files"; ls "$work/out"; exit 1; }
for f in frame_00000.png frame_00001.png frame_00002.png; do
  [ -s "$work/out/$f" ] || { echo "FAIL: missing $f"; exit 1; }
  head -c 8 "$work/out/$f" | od -An -tx1 | grep -q '89 50 4e 47' || { echo "FAIL: $f is not PNG"; exit 1; }
done
[ -s "$work/sheet.png" ] || { echo "FAIL: no contact sheet"; exit 1; }
grep -Eq '^frond render: 3 frames 160x120 on .+, gpu skinning, [0-9.]+ ms/frame' "$work/stdout" ||
  { echo "FAIL: summary line"; exit 1; }

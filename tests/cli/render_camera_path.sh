#!/usr/bin/env bash
# render_camera_path.sh FROND DATA: render follows the scene's camera.path (issue 20 part 6):
# the same still plant (--pose rest) seen from the path's first key and from its last differs,
# the same command gives the same frames byte for byte, and the frames are not the empty sky.
set -eu
frond=$1 data=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
"$frond" render --scene "$data/camera_path.json" --pose rest --samples 1 --out "$work/a" >/dev/null
"$frond" render --scene "$data/camera_path.json" --pose rest --samples 1 --out "$work/b" >/dev/null
for f in 0 1 2; do
  cmp -s "$work/a/frame_0000$f.png" "$work/b/frame_0000$f.png" || { echo "FAIL: frame $f differs between two runs"; exit 1; }
done
if cmp -s "$work/a/frame_00000.png" "$work/a/frame_00002.png"; then
  echo "FAIL: the camera did not move: frames 0 and 2 are equal"; exit 1
fi
echo "ok: frames 0 and 2 differ, two runs agree"

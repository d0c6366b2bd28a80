#!/usr/bin/env bash
# render_forces_ok.sh FROND: a sphere and rain are drawn (the frame differs from the same frame
# without them) with the validation layer silent, on GPU and CPU skinning and the scalar path.
set -eu
frond=$1
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
common=(--wind 0,0,0 --frames 3 --size 160x120 --validate)
for extra in "--skinning gpu" "--skinning cpu" "--sim scalar"; do
  # shellcheck disable=SC2086
  "$frond" render "${common[@]}" $extra --out "$work/plain" >/dev/null
  # shellcheck disable=SC2086
  "$frond" render "${common[@]}" $extra --sphere 0,-0.08,0.3,0.1,1,0.08,0.3,0.1,0.05 --rain 3000 --out "$work/forces" >/dev/null
  cmp -s "$work/plain/frame_00002.png" "$work/forces/frame_00002.png" && fail "$extra: the sphere and rain are not drawn"
  echo "ok: $extra"
done

#!/usr/bin/env bash
# export_ok.sh FROND VALIDATE_MJS EXTERNAL_DIR TEXTURED_GLTF
# frond export writes .gltf (one file, buffer embedded) and .glb of the generated plant, of
# every external model (EXTERNAL_DIR/*/ with its SOURCE.txt) and of a small textured model,
# with and without --bake; each exits 0 and leaves no .tmp, and the Khronos glTF Validator
# (tools/gltf-validate.mjs, installed by tools/setup) reports no errors on any of them.
set -eu
frond=$1 validate=$2 external=$3 textured=$4
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
command -v node >/dev/null || fail "node is not installed (tools/setup installs it)"

files=()
export_both() {  # name, then frond export flags
  local name=$1
  shift
  for ext in gltf glb; do
    for bake in "" "--bake 1"; do
      local out="$work/$name${bake:+_baked}.$ext"
      # shellcheck disable=SC2086
      "$frond" export "$@" $bake --wind 0.8,0,0 --cut-at 0.5 --out "$out" >"$work/stdout" ||
        fail "frond export $* $bake --out $out"
      cat "$work/stdout"
      [ -s "$out" ] || fail "$out was not written"
      files+=("$out")
    done
  done
}

export_both plant --segments 20
for dir in "$external"/*/; do
  [ -f "$dir/SOURCE.txt" ] || fail "$dir has no SOURCE.txt"
  for model in "$dir"*.glb "$dir"*.gltf; do
    [ -f "$model" ] || continue
    export_both "$(basename "${model%.*}")" --model "$model"
  done
done
export_both textured --model "$textured" --segments 4
((${#files[@]} >= 20)) || fail "only ${#files[@]} files exported"

[ -z "$(find "$work" -name '*.tmp')" ] || fail "a .tmp file was left behind"
for f in "$work"/*.gltf; do
  grep -q '"uri": "data:application/octet-stream;base64,' "$f" || fail "$f: buffer not embedded"
done
for f in "$work"/*_baked.*; do
  grep -aq '"animations"' "$f" || fail "$f has no animation"
done
grep -aq '"TEXCOORD_0"' "$work/textured.glb" || fail "textured.glb lost its texture coordinates"
grep -aq '"image/png"' "$work/textured.glb" || fail "textured.glb lost its texture"
node "$validate" "${files[@]}" || fail "the glTF Validator reported errors"
echo "ok: ${#files[@]} files valid"

#!/usr/bin/env bash
# model_bad_input.sh FROND MODELS_DIR KIND COMMAND: COMMAND (render, view, trace, bench, info)
# given a bad --model of KIND (missing, truncated: the first 5000 bytes of a real .glb, made
# here with head -c; garbage: a .gltf that is not JSON; empty: a 0-byte .glb) keeps the
# bad-input contract: exit 2, one line on stderr naming the file, nothing written.
set -u
frond=$1 models=$2 kind=$3 cmd=$4
here=$(cd "$(dirname "$0")" && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
case $kind in
  missing) model="$work/no-such-model.glb" ;;
  truncated) model="$work/truncated.glb"
             head -c 5000 "$models/kenney_tree_detailed_fall/tree_detailed_fall.glb" >"$model" ;;
  garbage) model="$work/garbage.gltf"; echo 'this is not a glTF file' >"$model" ;;
  empty) model="$work/empty.glb"; : >"$model" ;;
  *) echo "FAIL: unknown kind $kind"; exit 1 ;;
esac
case $cmd in
  render) args=(render --model "$model" --frames 2 --size 64x48 --out @OUT@/frames) ;;
  view) args=(view --model "$model" --frames 2) ;;
  trace) args=(trace --model "$model" --csv @OUT@/t.csv --svg @OUT@/t.svg) ;;
  bench) args=(bench --model "$model" --plants 1 --frames 1 --warmup 0 --json @OUT@/b.json) ;;
  info) args=(info "$model") ;;
  *) echo "FAIL: unknown command $cmd"; exit 1 ;;
esac
"$here/trace_expect_error.sh" "$frond" 2 "$(basename "$model")" -- "${args[@]}"

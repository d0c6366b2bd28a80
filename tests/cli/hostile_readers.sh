#!/usr/bin/env bash
# hostile_readers.sh FROND CASE: the readers of scenes and models given what a hostile user
# would give them (issue 22) keep the bad-input contract: exit 2, exactly one line on stderr
# naming what was wrong, no crash, no hang (each run under `timeout 20`), nothing written, and
# nothing outside a model's folder opened (checked with strace where it is installed).
#   deep_scene_COMMAND   a scene of 60,000 nested arrays, for trace, render, export, bench, view
#   deep_extras_info     info on a .gltf whose extras nest 60,000 deep
#   fifo_scene_COMMAND   a FIFO as --scene (trace, render); fifo_model_info: as info's model
#   dev_zero_scene       /dev/zero as --scene, refused from stat, before any byte is read
#   directory_scene      a directory as --scene
#   wrong_type_12mb      a 12 MB array where a number belongs: the message is a short prefix
#   wrong_type_20mb      a 20 MB one, over the 16 MiB limit: refused by its size
#   uri_parent_buffer, uri_percent_buffer, uri_absolute_buffer, uri_file_buffer,
#   uri_parent_image     buffer or image URIs that lead to a valid file outside the folder
#   uri_inside           URIs inside the folder and data: URIs load (and strace sees the open)
#   node_chain_gltf, node_chain_glb   nodes in a 100,000-deep chain: info in a few seconds
set -u
frond=$1 case=$2
here=$(cd "$(dirname "$0")" && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
mkdir "$work/out"
fail() { echo "FAIL ($case): $*"; [ -f "$work/stderr" ] && { echo "--- stderr:"; head -c 2000 "$work/stderr"; }; exit 1; }

# run ARGS...: frond ARGS in $dir under timeout 20 (and strace when $trace is set), with no
# display (view must refuse its scene before it needs one); sets rc and elapsed (milliseconds).
trace=""
dir=$work
run() {
  local start wrap=()
  start=$(date +%s%N)
  [ -n "$trace" ] && wrap=(strace -f -qq -e trace=open,openat -o "$work/strace.log")
  (cd "$dir" && timeout 20 env -u DISPLAY -u WAYLAND_DISPLAY "${wrap[@]}" "$frond" "$@") >"$work/stdout" 2>"$work/stderr"
  rc=$?
  elapsed=$(( ($(date +%s%N) - start) / 1000000 ))
  [ "$rc" -ne 124 ] || fail "still running after 20 s: $*"
}
# expect_error TEXT ARGS...: exit 2, one line on stderr containing TEXT, nothing in $work/out.
expect_error() {
  local text=$1
  shift
  run "$@"
  [ "$rc" -eq 2 ] || fail "exit code $rc, expected 2: $*"
  [ "$(wc -l <"$work/stderr")" -eq 1 ] || fail "$(wc -l <"$work/stderr") lines on stderr, expected 1"
  grep -qF -- "$text" "$work/stderr" || fail "stderr does not mention '$text'"
  [ -z "$(ls -A "$work/out")" ] || fail "output written: $(ls -A "$work/out" | head -3)"
  echo "ok (${elapsed} ms): $(head -c 300 "$work/stderr")"
}
# Sets args to COMMAND in a form that would write into $work/out, to be given a scene after.
command_args() {
  case $1 in
    trace) args=(trace --csv "$work/out/t.csv" --seconds 0.1) ;;
    render) args=(render --frames 1 --size 64x48 --out "$work/out/frames") ;;
    export) args=(export --out "$work/out/p.glb") ;;
    bench) args=(bench --plants 1 --frames 1 --warmup 0 --json "$work/out/b.json") ;;
    view) args=(view --frames 1) ;;
    *) fail "unknown command $1" ;;
  esac
}
# nested N: N opening brackets, then N closing ones.
nested() { head -c "$1" /dev/zero | tr '\0' '['; head -c "$1" /dev/zero | tr '\0' ']'; }

# The models: copies of a real one (a leaf with a texture, its buffer and image as data: URIs)
# in $work/a/b/model, whose buffer or image is moved to a file. The files outside the folder
# ($work/outside.*) hold the very bytes the model needs, so a reader that opened them would
# load the model and exit 0: only a refusal passes.
models=$work/a/b/model
make_models() {
  mkdir -p "$models/sub"
  python3 - "$work" "$here/data/textured_leaf.gltf" <<'PY' || fail "could not write the test models"
import base64, json, struct, sys
work, source = sys.argv[1], sys.argv[2]
leaf = json.load(open(source))
data = base64.b64decode(leaf["buffers"][0]["uri"].split(",", 1)[1])
view = leaf["bufferViews"][leaf["images"][0]["bufferView"]]
png = data[view["byteOffset"]:view["byteOffset"] + view["byteLength"]]
models = work + "/a/b/model/"
for folder in (work + "/outside", models + "inside"):
    open(folder + ".bin", "wb").write(data)
    open(folder + ".png", "wb").write(png)
def write(name, model):
    json.dump(model, open(models + name, "w"))
def with_uris(buffer=None, image=None):
    model = json.loads(json.dumps(leaf))
    if buffer: model["buffers"][0]["uri"] = buffer
    if image: model["images"] = [{"uri": image}]
    return model
write("parent_buffer.gltf", with_uris(buffer="../../../outside.bin"))
write("percent_buffer.gltf", with_uris(buffer="%2e%2e/%2E%2e/%2e%2e/outside.bin"))
write("absolute_buffer.gltf", with_uris(buffer=work + "/outside.bin"))
write("file_buffer.gltf", with_uris(buffer="file://" + work + "/outside.bin"))
write("parent_image.gltf", with_uris(image="../../../outside.png"))
write("inside.gltf", with_uris(buffer="inside.bin", image="sub/../inside.png"))
deep = json.loads(json.dumps(leaf))
deep["nodes"][0]["extras"] = "@DEEP@"
open(models + "deep_extras.gltf", "w").write(json.dumps(deep).replace('"@DEEP@"', "[" * 60000 + "]" * 60000))
# 100,000 nodes, each the only child of the one before; the last holds the leaf's mesh.
chain = json.loads(json.dumps(leaf))
n = 100000
chain["nodes"] = [{"children": [i + 1], "translation": [0, 1e-6, 0]} for i in range(n - 1)] + [{"name": "leaf", "mesh": 0}]
chain["scenes"] = [{"nodes": [0]}]
text = json.dumps(chain, separators=(",", ":")).encode()
open(models + "chain.gltf", "wb").write(text)
text += b" " * (-len(text) % 4)
open(models + "chain.glb", "wb").write(b"glTF" + struct.pack("<III", 2, 20 + len(text), len(text)) + b"JSON" + text)
PY
}

# expect_refused_uri MODEL TEXT: info MODEL exits 2 naming the URI (TEXT), and opens nothing
# outside its folder.
expect_refused_uri() {
  make_models
  dir=$models
  if strace -o /dev/null true 2>/dev/null; then trace=1; else echo "note: strace cannot run here; opens not checked"; fi
  expect_error "URI \"$2\"" info "$1"
  if [ -n "$trace" ] && grep -q "outside" "$work/strace.log"; then
    fail "tried to open a file outside the folder: $(grep outside "$work/strace.log" | head -2)"
  fi
  return 0
}

case $case in
  deep_scene_*)
    nested 60000 >"$work/deep.json"
    command_args "${case#deep_scene_}"
    expect_error "deep.json: nested deeper than 256 levels" "${args[@]}" --scene "$work/deep.json"
    [ "$elapsed" -lt 5000 ] || fail "took $elapsed ms to refuse it"
    ;;
  deep_extras_info)
    make_models
    expect_error "deep_extras.gltf: nested deeper than 256 levels" info "$models/deep_extras.gltf"
    ;;
  fifo_scene_*)
    mkfifo "$work/scene.json"
    command_args "${case#fifo_scene_}"
    expect_error "scene.json: cannot read scene file: it is a FIFO" "${args[@]}" --scene "$work/scene.json"
    ;;
  fifo_model_info)
    mkfifo "$work/model.gltf"
    expect_error "model.gltf: cannot read model: it is a FIFO" info "$work/model.gltf"
    ;;
  dev_zero_scene)
    # Refused from stat: reading it first would take seconds and gigabytes before any message.
    command_args trace
    expect_error "/dev/zero: cannot read scene file: it is a character device" "${args[@]}" --scene /dev/zero
    [ "$elapsed" -lt 5000 ] || fail "took $elapsed ms to refuse it"
    ;;
  directory_scene)
    mkdir "$work/scene.json"
    command_args render
    expect_error "scene.json: cannot read scene file: it is a directory" "${args[@]}" --scene "$work/scene.json"
    ;;
  wrong_type_12mb | wrong_type_20mb)
    count=$(( ${case//[^0-9]/} * 1000000 / 2 ))  # "1," per element
    { printf '{"plant": {"leaves": ['; head -c "$count" /dev/zero | tr '\0' '1' | sed 's/1/1,/g'; printf '1]}}'; } >"$work/big.json"
    if [ "$case" = wrong_type_12mb ]; then text="big.json: plant.leaves: expected an integer, got [1,1,1"; else text="more than the limit of 16777216"; fi
    command_args trace
    expect_error "$text" "${args[@]}" --scene "$work/big.json"
    [ "$(wc -c <"$work/stderr")" -lt 300 ] || fail "$(wc -c <"$work/stderr") bytes on stderr, expected under 300"
    ;;
  uri_parent_buffer) expect_refused_uri parent_buffer.gltf "../../../outside.bin" ;;
  # The URI is named as tinygltf hands it over, percent-decoded.
  uri_percent_buffer) expect_refused_uri percent_buffer.gltf "../../../outside.bin" ;;
  uri_absolute_buffer) expect_refused_uri absolute_buffer.gltf "$work/outside.bin" ;;
  uri_file_buffer) expect_refused_uri file_buffer.gltf "file://$work/outside.bin" ;;
  uri_parent_image) expect_refused_uri parent_image.gltf "../../../outside.png" ;;
  uri_inside)
    # The control for the cases above: the same model with its files inside the folder loads,
    # and strace does see those files opened (so its silence above means something).
    make_models
    dir=$models
    strace -o /dev/null true 2>/dev/null && trace=1
    run info inside.gltf
    [ "$rc" -eq 0 ] || fail "exit code $rc, expected 0"
    grep -q "image 0 (2x2)" "$work/stdout" || fail "the image inside the folder was not read: $(cat "$work/stdout")"
    if [ -n "$trace" ]; then
      grep -q 'inside\.bin' "$work/strace.log" || fail "strace did not see inside.bin opened"
      grep -q 'inside\.png' "$work/strace.log" || fail "strace did not see inside.png opened"
    else
      echo "note: strace cannot run here; opens not checked"
    fi
    trace=""
    run info "$here/data/textured_leaf.gltf"
    [ "$rc" -eq 0 ] || fail "the data: URI model: exit code $rc, expected 0"
    echo "ok: inside.bin, sub/../inside.png and data: URIs load"
    ;;
  node_chain_gltf | node_chain_glb)
    make_models
    # Linear work in the depth: 0.5 s here; the quadratic walk it replaced took 101 s.
    run info "$models/chain.${case#node_chain_}"
    [ "$rc" -eq 0 ] || fail "exit code $rc, expected 0"
    grep -q "leaf" "$work/stdout" || fail "info does not list the leaf at the chain's end"
    [ "$elapsed" -lt 10000 ] || fail "took $elapsed ms, expected under 10 s"
    echo "ok: ${elapsed} ms"
    ;;
  *) fail "unknown case" ;;
esac

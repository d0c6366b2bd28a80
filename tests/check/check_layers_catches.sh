#!/usr/bin/env bash
# check_layers_catches.sh ROOT: tools/check-layers passes on the repository, and fails, naming
# each, on a tree with an upward include, a vk* call outside engine/gpu, a Vulkan include, an
# unknown room, a command file over 200 lines and a function over 60.
set -eu
root=$1
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
"$root/tools/check-layers" "$root" || fail "the repository itself does not pass"
mkdir -p "$work/docs" "$work/engine/base" "$work/engine/plant" "$work/engine/extra" "$work/tools/frond" "$work/tests"
cp "$root/docs/architecture.md" "$work/docs/"
echo '#include "engine/plant/plant.h"' >"$work/engine/base/up.h"
echo '#include "engine/base/result.h"' >"$work/engine/plant/down.h"
echo 'void g() { vkCmdDraw(cmd, 3, 1, 0, 0); }' >"$work/tools/frond/draws.cpp"
echo '#include <vulkan/vulkan.h>' >"$work/tests/t.cpp"
{ echo 'int longFunction() {'; for i in $(seq 70); do echo "    step();"; done; echo '}'; } >"$work/tools/frond/long.cpp"
for i in $(seq 201); do echo "// $i"; done >"$work/tools/frond/big.cpp"
if "$root/tools/check-layers" "$work" 2>"$work/stderr"; then fail "a tree full of violations passed"; fi
cat "$work/stderr"
for expected in "engine/base includes engine/plant" "calls vkCmdDraw" "tests/t.cpp:1: includes Vulkan" \
                "engine/extra/: not a room" "longFunction is 72 lines" "big.cpp: 201 lines"; do
  grep -q "$expected" "$work/stderr" || fail "not reported: $expected"
done
! grep -q "down.h" "$work/stderr" || fail "a downward include was reported"
echo ok

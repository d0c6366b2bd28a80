#!/usr/bin/env bash
# bundle_ok.sh BUNDLE FROND: tools/bundle makes a folder that runs frond from its own libraries:
# every library the program loads beyond the C and C++ runtimes resolves inside the folder, the
# bundled frond runs in an empty environment (a bench frame on the device, validation on) with
# the bundle's own validation layer, and bad arguments exit 2 having written nothing.
set -eu
bundle=$1 frond=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
"$bundle" "$work/b" "$frond" 2>"$work/err" || fail "tools/bundle failed: $(cat "$work/err")"
[ -x "$work/b/frond" ] && [ -x "$work/b/bin/frond" ] || fail "no launcher or program in the bundle"
# Each library of the program's closure, other than the runtimes', comes from the bundle.
runtime='^(/lib64/ld-linux|ld-linux|linux-vdso\.|(libc|libm|libdl|libpthread|librt|libresolv|libutil|libstdc\+\+|libgcc_s)\.)'
n=0
while read -r lib _ path _; do
  [[ "$lib" =~ $runtime ]] && continue
  case "$path" in "$work/b/lib/"*) n=$((n + 1)) ;; *) fail "$lib resolves to '$path', outside the bundle" ;; esac
done < <(LD_LIBRARY_PATH="$work/b/lib" ldd "$work/b/bin/frond")
[ "$n" -ge 5 ] || fail "only $n libraries in the bundle (Vulkan, GLFW, Highway, meshoptimizer, stb at least)"
env -i PATH=/usr/bin:/bin HOME="$work" FROND_DEVICE="${FROND_DEVICE:-llvmpipe}" VK_LOADER_DEBUG=layer \
  "$work/b/frond" bench --paths gpu --plants 1 --frames 2 --warmup 1 --size 64x36 --samples 1 --validate \
  >"$work/out" 2>&1 || fail "the bundled frond failed: $(tail -3 "$work/out")"
grep -q "Loading layer library $work/b/layers/" "$work/out" || fail "the validation layer was not the bundle's"
grep -q '^  gpu ' "$work/out" || fail "no gpu row in the bundled bench's table"
# Bad arguments: one line, exit 2, nothing written.
for args in "" "$work/b" "$work/c README.md" "$work/d /nonexistent/frond"; do
  set +e
  # shellcheck disable=SC2086
  "$bundle" $args >/dev/null 2>"$work/err"
  rc=$?
  set -e
  [ "$rc" = 2 ] || fail "tools/bundle $args: exit $rc, want 2"
  [ "$(wc -l <"$work/err")" = 1 ] || fail "tools/bundle $args: not one line: $(cat "$work/err")"
done
[ ! -e "$work/c" ] && [ ! -e "$work/d" ] || fail "a refused bundle left its folder"
echo ok

#!/usr/bin/env bash
# The installed package as a host uses it (issue 21 part 7): `cmake --install` of the build tree
# into a fresh prefix holds no path of the build tree; examples/cpp_host and examples/c_host,
# each configured against that prefix alone in a fresh build folder, build and print the same
# numbers to the bit, equal to `frond trace --plant 4`'s row at 2 s; frond_VERSION is
# `frond --version`'s; under AddressSanitizer, tests/install/bad_input gets an error for every
# bad call (null handles, a missing file, NaN winds, short arrays) and c_host one line for a
# missing file and a NaN wind; examples/vulkan_host draws the plants it skins with frond's
# matrices where the CPU skins them, with no validation message; examples/render_host draws a
# frame with frond::renderer (find_package COMPONENTS renderer) under validation; a prefix of
# the motion component alone configures a motion host and refuses COMPONENTS renderer.
#   install_ok.sh BUILD_DIR SOURCE_DIR FROND_BIN
set -euo pipefail
build=$(cd "$1" && pwd)
source=$(cd "$2" && pwd)
frond=$3
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
prefix=$work/prefix

cmake --install "$build" --prefix "$prefix" >/dev/null
if leaks=$(grep -rlF "$build" "$prefix"); then
    echo "FAIL: installed files name the build tree $build:"; echo "$leaks"; exit 1
fi
for f in include/frond/frond.h include/frond/frond.hpp include/frond/renderer.hpp lib/cmake/frond/frondConfig.cmake \
         lib/cmake/frond/frondConfigVersion.cmake lib/cmake/frond/frondTargets.cmake \
         lib/cmake/frond/frondRendererTargets.cmake; do
    [[ -f $prefix/$f ]] || { echo "FAIL: $f not installed"; exit 1; }
done

# A consumer configured with nothing but the prefix: no package registry, no frond source.
consumer() {  # NAME SOURCE [cmake arguments]
    local name=$1 dir=$2; shift 2
    if ! cmake -S "$dir" -B "$work/$name" -G Ninja -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH="$prefix" \
            -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF "$@" >"$work/$name.log" 2>&1 ||
       ! cmake --build "$work/$name" >>"$work/$name.log" 2>&1; then
        echo "FAIL: $name did not configure and build against $prefix:"; cat "$work/$name.log"; exit 1
    fi
}
# The public headers compile clean under strict warnings: C99 pedantic, C++17 with frond's own.
consumer cpp_host "$source/examples/cpp_host" -DCMAKE_CXX_FLAGS="-Wall -Wextra -Wpedantic -Wshadow -Wconversion -Werror"
consumer c_host "$source/examples/c_host" -DCMAKE_C_FLAGS="-Wall -Wextra -Wpedantic -Werror"
asan=(-DCMAKE_C_FLAGS="-fsanitize=address -fno-omit-frame-pointer" -DCMAKE_EXE_LINKER_FLAGS=-fsanitize=address)
consumer c_host_asan "$source/examples/c_host" "${asan[@]}"
consumer bad_input "$source/tests/install/bad_input" "${asan[@]}"
consumer vulkan_host "$source/examples/vulkan_host"
consumer render_host "$source/examples/render_host" -DCMAKE_CXX_FLAGS="-Wall -Wextra -Wpedantic -Wshadow -Wconversion -Werror"

version=$(sed -n 's/^-- frond_VERSION=//p' "$work/bad_input.log")
expected=$("$frond" --version | awk '{print $2}')
[[ $version == "$expected" ]] || { echo "FAIL: frond_VERSION '$version', frond --version '$expected'"; exit 1; }

wind=(0.6 0.1 -0.4)
"$work/cpp_host/cpp_host" "${wind[@]}" >"$work/cpp.txt"
"$work/c_host/c_host" "${wind[@]}" >"$work/c.txt"
if ! cmp -s "$work/cpp.txt" "$work/c.txt"; then
    echo "FAIL: the C and C++ hosts differ:"; diff "$work/cpp.txt" "$work/c.txt"; exit 1
fi
"$frond" trace --plants 9 --plant 4 --wind 0.6,0.1,-0.4 --seconds 2 --csv "$work/trace.csv" >/dev/null
# t and the stem and leaf tips (columns 1 and 5 to 10) of the last row, as the hosts print them.
want=$(tail -1 "$work/trace.csv" | awk -F, '{print "plant 4 t " $1 " stem_tip " $5 " " $6 " " $7 " leaf_tip " $8 " " $9 " " $10}')
got=$(sed -n 2p "$work/cpp.txt")
[[ $got == "$want" ]] || { echo "FAIL: the hosts print"; echo "  $got"; echo "frond trace --plant 4 writes"; echo "  $want"; exit 1; }
grep -q "^frond $expected: 9 plants, [0-9]* segments, 240 steps$" "$work/cpp.txt" ||
    { echo "FAIL: the hosts' first line:"; head -1 "$work/cpp.txt"; exit 1; }

# examples/vulkan_host checks its own frame: the drawn pixels' box is the CPU-skinned vertices'.
if ! FROND_VALIDATION=1 "$work/vulkan_host/vulkan_host" "$work/vulkan_host.ppm" >"$work/vulkan.txt" 2>&1; then
    echo "FAIL: vulkan_host:"; cat "$work/vulkan.txt"; exit 1
fi

# examples/render_host checks its own frame: the plant's share of the pixels, no validation message.
if ! FROND_VALIDATION=1 "$work/render_host/render_host" "$work/render_host.png" >"$work/render.txt" 2>&1; then
    echo "FAIL: render_host:"; cat "$work/render.txt"; exit 1
fi
[[ -s $work/render_host.png ]] || { echo "FAIL: render_host wrote no PNG"; exit 1; }

# The motion component alone: a motion host configures against it; COMPONENTS renderer is refused.
cmake --install "$build" --prefix "$work/motion_only" --component motion >/dev/null
[[ ! -e $work/motion_only/include/frond/renderer.hpp ]] || { echo "FAIL: --component motion installed renderer.hpp"; exit 1; }
cmake -S "$source/examples/cpp_host" -B "$work/motion_only_cpp" -G Ninja -DCMAKE_PREFIX_PATH="$work/motion_only" \
      -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF >"$work/motion_only.log" 2>&1 ||
    { echo "FAIL: cpp_host did not configure against the motion component alone:"; cat "$work/motion_only.log"; exit 1; }
if cmake -S "$source/examples/render_host" -B "$work/motion_only_render" -G Ninja -DCMAKE_PREFIX_PATH="$work/motion_only" \
      -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF >"$work/motion_only.log" 2>&1; then
    echo "FAIL: COMPONENTS renderer configured against a prefix without it"; exit 1
fi

export ASAN_OPTIONS=detect_leaks=1:abort_on_error=0
"$work/bad_input/bad_input" || { echo "FAIL: bad_input (above)"; exit 1; }
expect_refusal() {  # TEXT ARGS...: c_host under ASan exits 2 with one line on stderr naming TEXT
    local text=$1; shift
    local code=0
    "$work/c_host_asan/c_host" "$@" >"$work/out.txt" 2>"$work/err.txt" || code=$?
    if [[ $code != 2 || $(wc -l <"$work/err.txt") != 1 ]] || ! grep -qF -- "$text" "$work/err.txt"; then
        echo "FAIL: c_host $* exited $code with stderr:"; cat "$work/err.txt"; exit 1
    fi
}
expect_refusal "$work/no-such-plant.glb" 0.5 0 0 "$work/no-such-plant.glb"
expect_refusal "wind.vector.x" nan 0 0
echo "install_ok: the installed package builds every host; the C and C++ ones agree with frond trace to the bit"

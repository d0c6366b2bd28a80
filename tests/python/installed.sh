#!/usr/bin/env bash
# The Python module as a user installs it: cmake --install of the motion and python components
# into a fresh prefix, then the Figure 13 example run from that prefix alone (PYTHONPATH the
# prefix's dist-packages, the module finding libfrond_motion through its RPATH), and no path of
# the build tree in what was installed.
#   installed.sh BUILD_DIR PYTHON EXAMPLE
set -euo pipefail
build=$1 python=$2 example=$3
prefix=$(mktemp -d)
trap 'rm -rf "$prefix"' EXIT
for component in motion python; do
  cmake --install "$build" --component "$component" --prefix "$prefix" >/dev/null
done
module=$(find "$prefix" -name 'frond*.so' -path '*dist-packages*')
[ -n "$module" ] || { echo "FAIL: no frond module under $prefix"; exit 1; }
if grep -rl --binary-files=text "$(cd "$build" && pwd)" "$prefix" >/dev/null; then
  echo "FAIL: the install names the build tree: $(grep -rl --binary-files=text "$(cd "$build" && pwd)" "$prefix")"
  exit 1
fi
cd "$prefix"  # nothing of the source or build tree on the way
PYTHONPATH="$(dirname "$module")" "$python" -c 'import frond, sys; sys.exit(0 if frond.__file__.startswith(sys.argv[1]) else 1)' "$prefix"
PYTHONPATH="$(dirname "$module")" "$python" "$example"
echo "OK: the installed module runs the example"

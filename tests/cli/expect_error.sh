#!/usr/bin/env bash
# expect_error.sh FROND EXPECTED_CODE EXPECTED_TEXT -- ARGS...
# Runs FROND ARGS with --out pointing into a fresh directory and checks the contract for bad
# input: the expected exit code, exactly one line on stderr containing EXPECTED_TEXT, no crash,
# and no frames written.
set -u
frond=$1 code=$2 text=$3
shift 4
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
out="$work/out"
args=()
for a in "$@"; do args+=("${a//@WORK@/$work}"); done
"$frond" "${args[@]}" --out "$out" >"$work/stdout" 2>"$work/stderr"
rc=$?
fail() { echo "FAIL: $*"; echo "--- stderr:"; cat "$work/stderr"; exit 1; }
[ "$rc" -eq "$code" ] || fail "exit code $rc, expected $code"
lines=$(wc -l <"$work/stderr")
[ "$lines" -eq 1 ] || fail "$lines lines on stderr, expected 1"
grep -qF -- "$text" "$work/stderr" || fail "stderr does not mention '$text'"
if [ -d "$out" ] && [ -n "$(ls -A "$out")" ]; then fail "output written: $(ls "$out" | head -3)"; fi
echo "ok: $(cat "$work/stderr")"

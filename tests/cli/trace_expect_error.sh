#!/usr/bin/env bash
# trace_expect_error.sh FROND EXPECTED_CODE EXPECTED_TEXT -- ARGS...
# The bad-input contract for commands that write files named by their flags (frond trace):
# ARGS may name files under @OUT@, a fresh empty directory, and @WORK@, its parent; the command
# must exit with the expected code, print exactly one line on stderr containing EXPECTED_TEXT,
# and leave @OUT@ empty (no CSV, no SVG, no .tmp).
set -u
frond=$1 code=$2 text=$3
shift 4
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
out="$work/out"
mkdir "$out"
args=()
for a in "$@"; do a="${a//@OUT@/$out}"; args+=("${a//@WORK@/$work}"); done
"$frond" "${args[@]}" >"$work/stdout" 2>"$work/stderr"
rc=$?
fail() { echo "FAIL: $*"; echo "--- stderr:"; cat "$work/stderr"; exit 1; }
[ "$rc" -eq "$code" ] || fail "exit code $rc, expected $code"
lines=$(wc -l <"$work/stderr")
[ "$lines" -eq 1 ] || fail "$lines lines on stderr, expected 1"
grep -qF -- "$text" "$work/stderr" || fail "stderr does not mention '$text'"
[ -z "$(ls -A "$out")" ] || fail "output written: $(ls -A "$out" | head -3)"
echo "ok: $(cat "$work/stderr")"

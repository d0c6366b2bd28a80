#!/usr/bin/env bash
# help_ok.sh FROND: --help of frond and of every subcommand exits 0 and describes every flag.
set -eu
frond=$1
"$frond" --help | grep -q "render" || { echo "FAIL: frond --help does not list render"; exit 1; }
help=$("$frond" render --help)
for flag in --scene --frames --fps --size --out --skinning --segments --seed --device --validate; do
  echo "$help" | grep -q -- "$flag" || { echo "FAIL: render --help lacks $flag"; exit 1; }
done
echo ok

#!/bin/sh
# The int8 export of each shipped policy, as a user makes it (calibration from the deployed eval, the
# default scheme), flies the square in SITL with no failsafe and hovers smoothly (issue 11's int8 bar:
# motor-command std while holding <= 0.02). TFLite's one-range scheme chattered at 0.14 here.
# usage: int8_flight_test.sh NNFC SOURCE_DIR
set -eu
nnfc=$1 src=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }
field() { grep -o "\"$1\": *[-0-9.eE+a-z]*" "$2" | head -1 | sed 's/.*: *//'; }

for case in "x500_ppo x500 position" "lmf_ppo lmf position_lmf"; do
  set -- $case
  policy=$src/models/$1.tflite robot=$src/configs/robots/$2.yaml task=$src/configs/tasks/$3.yaml
  # Exit 2: below the quality bar (the shipped policies are); only the calibration set is wanted here.
  rc=0
  "$nnfc" eval --robot "$robot" --task "$task" --policy "$policy" --starts 30 --observations-csv "$tmp/cal.csv" \
    >"$tmp/eval.txt" 2>&1 || rc=$?
  [ "$rc" = 0 ] || [ "$rc" = 2 ] || fail "$1: eval: exit status $rc: $(cat "$tmp/eval.txt")"
  "$nnfc" export "$policy" --int8 --calibration "$tmp/cal.csv" --out "$tmp/$1_int8.tflite" >"$tmp/export.txt" 2>&1 ||
    fail "$1: export: $(cat "$tmp/export.txt")"
  grep -q "hybrid: 1 float layer" "$tmp/export.txt" || fail "$1: not the hybrid scheme: $(cat "$tmp/export.txt")"
  "$nnfc" fly --robot "$robot" --policy "$tmp/$1_int8.tflite" --seed 1 --json >"$tmp/fly.json" 2>"$tmp/fly.err" ||
    fail "$1 int8: fly: $(cat "$tmp/fly.err")"
  std=$(field hold_std "$tmp/fly.json") failsafes=$(field failsafes "$tmp/fly.json") crashed=$(field crashed "$tmp/fly.json")
  echo "$1 int8 (hybrid): hold std $std, failsafes $failsafes, crashed $crashed"
  [ "$failsafes" = 0 ] || fail "$1 int8: $failsafes failsafes"
  [ "$crashed" = false ] || fail "$1 int8: crashed"
  awk -v s="$std" 'BEGIN { exit !(s != "" && s + 0 <= 0.02) }' || fail "$1 int8: hold std $std > 0.02"
done

#!/bin/sh
# `nnfc fly` as a user runs it: from a folder outside the source tree (the default robot, parameter and
# mission files resolve from the tree, or from P/share/nnfc once installed), the same command twice gives
# the same flight CSV byte for byte, a robot file alone flies (its vehicle parameters come from it), and a
# parameter file contradicting the robot is an error naming both files.
# usage: fly_cli_test.sh NNFC CMAKE BUILD_DIR SOURCE_DIR
set -eu
nnfc=$1 cmake=$2 build=$3 src=$4
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cd "$tmp"
fail() { echo "FAIL: $*" >&2; exit 1; }
# The main job's flight, twice, from another folder (its inference budget judged on the modeled target
# time, so host timing cannot change it).
"$nnfc" fly --csv a.csv >out_a.txt 2>&1 || fail "nnfc fly from $tmp: $(cat out_a.txt)"
"$nnfc" fly --csv b.csv >out_b.txt 2>&1 || fail "second nnfc fly: $(cat out_b.txt)"
[ "$(wc -l <a.csv)" -gt 1000 ] || fail "a.csv has $(wc -l <a.csv) lines"
cmp a.csv b.csv || fail "the same nnfc fly command gave two different flight CSVs"

# A copy of the robot file alone: no configs/params beside it.
cp "$src/configs/robots/x500.yaml" robot.yaml
"$nnfc" fly --robot robot.yaml --controller classical --csv c.csv >out_c.txt 2>&1 || fail "robot file alone: $(cat out_c.txt)"

# A parameter file that contradicts the robot's thrust curve.
printf 'THR_MDL_FAC: 0.5\n' >bad.yaml
if "$nnfc" fly --robot robot.yaml --params bad.yaml --csv "" >out_bad.txt 2>&1; then fail "bad.yaml was accepted"; fi
grep -q "bad.yaml: THR_MDL_FAC = 0.5 contradicts the robot file robot.yaml" out_bad.txt || fail "message: $(cat out_bad.txt)"

# Installed: P/bin/nnfc reads P/share/nnfc, from any folder; the same flight as the robot file alone.
"$cmake" --install "$build" --prefix "$tmp/prefix" >/dev/null || fail "cmake --install"
[ -x prefix/bin/nnfc ] && [ -f prefix/share/nnfc/configs/robots/x500.yaml ] && [ -f prefix/share/nnfc/models/x500_ppo.tflite ] ||
  fail "install layout: $(find prefix | head -20)"
mkdir elsewhere
cd elsewhere
"$tmp/prefix/bin/nnfc" params >params.txt 2>&1 || fail "installed nnfc params: $(cat params.txt)"
grep -q "$tmp/prefix/share/nnfc/configs/robots/x500.yaml" params.txt || fail "installed defaults: $(tail -1 params.txt)"
"$tmp/prefix/bin/nnfc" fly --controller classical --csv d.csv >out_d.txt 2>&1 || fail "installed nnfc fly: $(cat out_d.txt)"
cmp d.csv ../c.csv || fail "the installed default flight differs from the robot file alone's"
echo "fly_cli_test: ok"

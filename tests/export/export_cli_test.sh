#!/bin/sh
# `nnfc export` end to end: PX4's X500 policy read back, re-exported as float32 (must give the golden
# outputs in real TFLite) and as int8 (must load and give actions near the float ones), with C arrays,
# and clear errors on bad input.   usage: export_cli_test.sh NNFC NODE SOURCE_DIR TESTDATA
set -eu
nnfc=$1 node=$2 src=$3 data=$4
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
run() { "$node" "$src/tests/oracles/tflite_run.js" "$@" 2>/dev/null; }
fail() { echo "FAIL: $*" >&2; exit 1; }

"$nnfc" export "$data/tflite/px4_x500_e2e_15088.tflite" --out "$tmp/x500.tflite" --policy-spec x500 --c-array "$tmp/x500.c"
ramp=0,0.1,0.2,0.3,0.4,0.5,0.6,0.7,0.8,0.9,1,1.1,1.2,1.3,1.4
out=$(run "$tmp/x500.tflite" --input $ramp)
# policy_golden.json, ramp_0.1i: 0.5657656788825989, -1.0253891944885254, 0.44990718364715576, -3.882127285003662
echo "$out" | awk -F, '{ g[1]=0.5657656788825989; g[2]=-1.0253891944885254; g[3]=0.44990718364715576; g[4]=-3.882127285003662;
  for (i = 1; i <= 4; i++) { d = $i - g[i]; if (d < 0) d = -d; if (d > 1e-5) exit 1 } }' || fail "float re-export: $out"
grep -q 'alignas(16) const unsigned char x500_tflite\[\] = {' "$tmp/x500.c" || fail "C array declaration"
grep -q 'extern const unsigned int x500_tflite_len;' "$tmp/x500.h" || fail "C header"

# int8: calibration from a few observations; the actions must stay within 0.25 of the float ones here.
printf '# pos_err rot6d vel rates\n' > "$tmp/cal.csv"
for p in -1 -0.5 0 0.5 1; do
  for v in -1 0 1; do echo "$p,$v,0.2,1,0,0,0,1,0,$v,0.1,-0.2,0.3,$p,0"; done
done >> "$tmp/cal.csv"
"$nnfc" export "$data/tflite/px4_x500_e2e_15088.tflite" --out "$tmp/x500_int8.tflite" --int8 --calibration "$tmp/cal.csv" >/dev/null
obs=0.5,0,0.2,1,0,0,0,1,0,0,0.1,-0.2,0.3,0.5,0
f=$(run "$tmp/x500.tflite" --input $obs)
q=$(run "$tmp/x500_int8.tflite" --input $obs)
printf '%s\n%s\n' "$f" "$q" | awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) f[i] = $i }
  NR == 2 { for (i = 1; i <= NF; i++) { d = $i - f[i]; if (d < 0) d = -d; if (d > 0.25) exit 1 } }' || fail "int8: $f vs $q"

# --px4: the files PX4's mc_nn_control takes, named as it expects, and the action-mapping parameters.
"$nnfc" export "$data/tflite/px4_x500_e2e_15088.tflite" --policy-spec x500 --px4 "$tmp/px4" \
  --robot "$src/configs/robots/x500.yaml" > "$tmp/px4.out"
[ "$(LC_ALL=C ls "$tmp/px4" | tr '\n' ' ')" = "README.md control_net.cpp control_net.hpp nnfc_policy.params " ] ||
  fail "--px4 wrote: $(ls "$tmp/px4")"
grep -q "^wrote $tmp/px4/{control_net.cpp,control_net.hpp,nnfc_policy.params,README.md}: " "$tmp/px4.out" ||
  fail "--px4 summary: $(cat "$tmp/px4.out")"
grep -q '^alignas(16) const unsigned char control_net_tflite\[\] = {' "$tmp/px4/control_net.cpp" || fail "control_net.cpp"
size=$(grep -o '0x[0-9a-f][0-9a-f]' "$tmp/px4/control_net.cpp" | wc -l | tr -d ' ')  # the array's bytes
grep -q "^constexpr unsigned int control_net_tflite_size = $size;" "$tmp/px4/control_net.hpp" || fail "control_net.hpp: $size"
for p in MC_NN_THRST_COEF MC_NN_MIN_RPM MC_NN_MAX_RPM THR_MDL_FAC; do
  grep -q "^1	1	$p	[0-9.]*	[69]\$" "$tmp/px4/nnfc_policy.params" || fail "nnfc_policy.params: no $p"
done
grep -q "^1	1	THR_MDL_FAC	0.8000	9\$" "$tmp/px4/nnfc_policy.params" || fail "THR_MDL_FAC: $(cat "$tmp/px4/nnfc_policy.params")"
grep -q 'THR_MDL_FAC 0.8000 reproduce$' "$tmp/px4/README.md" && grep -q 'within 0.0000 N per motor at worst' "$tmp/px4/README.md" ||
  fail "README.md: no residual"

# Bad input: a clear message naming the file, non-zero exit.
printf 'format: nnfc-weights\nversion: 1\nlayers: []\n' > "$tmp/bad.yaml"
if "$nnfc" export "$tmp/bad.yaml" --out "$tmp/bad.tflite" 2>"$tmp/err"; then fail "accepted an empty layer list"; fi
grep -q "bad.yaml: 'layers' must be a non-empty list" "$tmp/err" || fail "message: $(cat "$tmp/err")"
echo "1,2" > "$tmp/short.csv"
if "$nnfc" export "$data/tflite/px4_x500_e2e_15088.tflite" --out "$tmp/b.tflite" --int8 --calibration "$tmp/short.csv" 2>"$tmp/err"; then
  fail "accepted a short calibration row"
fi
grep -q "short.csv:1: 2 values, the network takes 15" "$tmp/err" || fail "message: $(cat "$tmp/err")"
echo "export_cli_test: ok"

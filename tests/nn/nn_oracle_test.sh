#!/bin/sh
# nnfc infer against the real TFLite interpreter (tests/oracles/tflite_run.js) on int8 models.
# ADD/SUB/TANH/LOGISTIC must be equal; MUL within 1 LSB (TFLite's reference MUL rounds twice in fixed
# point, as we do; the WASM TFLite runs XNNPACK, which rounds once).
# usage: nn_oracle_test.sh NNFC ORACLE_MODELS_EXE NODE TFLITE_RUN_JS WORKDIR
set -eu
nnfc=$1 make=$2 node=$3 run=$4 dir=$5
mkdir -p "$dir"
"$make" "$dir"
inputs="-128,-90,-55,-20,-7,0,13,40,77,100,127,-1,2,-3,60,-61 5,6,7,8,-9,-10,-11,-12,120,-120,33,-33,1,0,-2,3"
for spec in add8:0 sub8:0 mul8:1 tanh8:0 logistic8:0; do
  m=${spec%:*} tol=${spec#*:}
  for x in $inputs; do
    ours=$("$nnfc" infer "$dir/$m.tflite" --input "$x")
    theirs=$("$node" "$run" "$dir/$m.tflite" --input "$x" 2>/dev/null)
    worst=$(echo "$ours;$theirs" | awk -F';' '{n = split($1, a, ","); k = split($2, b, ","); if (n != k) { print 999; exit }
      w = 0; for (i = 1; i <= n; ++i) { d = a[i] - b[i]; if (d < 0) d = -d; if (d > w) w = d } print w }')
    if [ "$worst" -gt "$tol" ]; then
      echo "$m input $x: nnfc $ours, TFLite $theirs (differ by $worst)"
      exit 1
    fi
  done
  echo "$m: agrees with TFLite (tolerance $tol)"
done

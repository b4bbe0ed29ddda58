#!/bin/sh
# Exit status of `nnfc fly`: 0 a flown mission, 2 a failed flight (here a takeoff that never reaches its
# altitude), non-zero with the reason for a garbage policy (its `nnfc eval`: 2, below the quality bar); the
# figures of a flight that was never scored are null in JSON and "n/a" in text, never 0.000. `nnfc train`
# off a terminal logs lines, not a bar, and exits 2 below the quality bar (its files written).
# usage: cli_flight_status_test.sh NNFC SOURCE_DIR
set -eu
nnfc=$1 src=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cd "$tmp"
fail() { echo "FAIL: $*" >&2; exit 1; }
run() {  # run NAME ARGS...: NAME.out (stdout), NAME.err, NAME.rc
  name=$1
  shift
  set +e
  timeout 120 "$nnfc" "$@" >"$name.out" 2>"$name.err"
  echo $? >"$name.rc"
  set -e
}

# A takeoff to 200 m is not reached within 20 s: a failed flight.
run alt fly --controller classical --takeoff-alt 200 --csv "" --json
[ "$(cat alt.rc)" = 2 ] || fail "failed takeoff: exit status $(cat alt.rc): $(cat alt.err)"
grep -q "takeoff did not reach" alt.err || fail "failed takeoff: no reason on stderr: $(cat alt.err)"
grep -Eq '"rmse_m": ?null' alt.out || fail "failed takeoff: rmse_m is not null: $(cat alt.out)"
grep -Eq '"hold_std": ?null' alt.out || fail "failed takeoff: hold_std is not null: $(cat alt.out)"
grep -Eq '"reach_time_s": ?\[null, ?null' alt.out || fail "failed takeoff: reach times are not null: $(cat alt.out)"
grep -Eq '"completed": ?false' alt.out || fail "failed takeoff: completed: $(cat alt.out)"
run alt_text fly --controller classical --takeoff-alt 200 --csv ""
[ "$(cat alt_text.rc)" = 2 ] || fail "failed takeoff (text): exit status $(cat alt_text.rc)"
grep -q "FAILED: takeoff" alt_text.out || fail "failed takeoff (text): $(cat alt_text.out)"
grep -q "position RMSE n/a m" alt_text.out || fail "failed takeoff (text): RMSE is not n/a: $(cat alt_text.out)"
if grep -q "0\.000" alt_text.out; then fail "failed takeoff (text): a figure printed as 0.000: $(cat alt_text.out)"; fi

# A garbage policy (constant roll and pitch command, no feedback): never a success.
cat >garbage.yaml <<'YAML'
format: nnfc-weights
version: 1
layers:
  - in: 15
    out: 4
    activation: none
    weights: [[0,0,0,0,0,0,0,0,0,0,0,0,0,0,0], [0,0,0,0,0,0,0,0,0,0,0,0,0,0,0],
              [0,0,0,0,0,0,0,0,0,0,0,0,0,0,0], [0,0,0,0,0,0,0,0,0,0,0,0,0,0,0]]
    bias: [1, 1, -1, -1]
YAML
"$nnfc" export garbage.yaml --policy-spec x500 -o garbage.tflite >export.txt 2>&1 || fail "export garbage: $(cat export.txt)"
run garbage fly --policy garbage.tflite --csv ""
rc=$(cat garbage.rc)
[ "$rc" = 2 ] || [ "$rc" = 3 ] || fail "garbage policy: exit status $rc: $(cat garbage.out) $(cat garbage.err)"
grep -Eq "failed|failsafe" garbage.err || fail "garbage policy: no reason on stderr: $(cat garbage.err)"
# Its eval fails every start: exit 2 with the reason, in text and in JSON.
run garbage_eval eval --policy garbage.tflite --starts 4
[ "$(cat garbage_eval.rc)" = 2 ] || fail "garbage eval: exit status $(cat garbage_eval.rc): $(cat garbage_eval.err)"
grep -q "below the quality bar: success 0/4" garbage_eval.err || fail "garbage eval: no reason on stderr: $(cat garbage_eval.err)"
grep -q "quality bar .*: not met" garbage_eval.out || fail "garbage eval: $(cat garbage_eval.out)"
run garbage_eval_json eval --policy garbage.tflite --starts 4 --json
[ "$(cat garbage_eval_json.rc)" = 2 ] || fail "garbage eval --json: exit status $(cat garbage_eval_json.rc)"
grep -Eq '"meets_quality_bar": ?false' garbage_eval_json.out || fail "garbage eval --json: $(cat garbage_eval_json.out)"

# The shipped cascade flies: 0, and its JSON parses as numbers.
run ok fly --controller classical --csv "" --json
[ "$(cat ok.rc)" = 0 ] || fail "classical: exit status $(cat ok.rc): $(cat ok.err)"
grep -Eq '"rmse_m": ?0\.[0-9]' ok.out || fail "classical: rmse_m: $(cat ok.out)"

# train off a terminal: no carriage-return bar, a line per evaluation.
run train train --robot "$src/configs/robots/x500.yaml" --task "$src/configs/tasks/position.yaml" -o train --steps 1 --eval-every 1
# One iteration trains nothing: the files are written, and the run exits 2 (below the quality bar).
[ "$(cat train.rc)" = 2 ] || fail "train --steps 1: exit status $(cat train.rc), want 2: $(cat train.err)"
grep -q "not reached" train.out || fail "train --steps 1: no 'not reached': $(cat train.out)"
[ -n "$(ls train/*.tflite 2>/dev/null)" ] || fail "train --steps 1 wrote no .tflite"
if tr '\r' '@' <train.err | grep -q @; then fail "train drew its progress bar into a file: $(cat train.err)"; fi
grep -q "^nnfc train: .*eval success" train.err || fail "train: no progress line: $(cat train.err)"
grep -Eq '"final_eval": ?\{"starts"' train/summary.json || fail "train: summary.json: $(cat train/summary.json)"
# Its checkpoint flies in eval (--checkpoint; --policy is the deployed .tflite), below the bar: 2.
run ckpt eval --checkpoint train/checkpoint.ckpt --starts 2
[ "$(cat ckpt.rc)" = 2 ] || fail "eval --checkpoint: exit status $(cat ckpt.rc): $(cat ckpt.err)"
grep -q "train/checkpoint.ckpt on x500" ckpt.out || fail "eval --checkpoint: $(cat ckpt.out)"
echo "cli_flight_status_test: ok"

#!/bin/sh
# Bad input to `nnfc`, as issue 13 lists it: every error names the option or file at fault, exits 1 (not
# a crash, not a hang, not success) and writes no file; the top-level help lists every command.
# usage: cli_errors_test.sh NNFC SOURCE_DIR
set -eu
nnfc=$1 src=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cd "$tmp"
fail() { echo "FAIL: $*" >&2; exit 1; }
robot=$src/configs/robots/x500.yaml task=$src/configs/tasks/position.yaml policy=$src/models/x500_ppo.tflite

# expect_error NAME PATTERN -- ARGS...: exit status 1 and PATTERN (grep -E) in the output.
expect_error() {
  name=$1 pattern=$2
  shift 3
  set +e
  timeout 60 "$nnfc" "$@" >"$name.out" 2>&1
  rc=$?
  set -e
  [ "$rc" = 1 ] || fail "$name: nnfc $*: exit status $rc, want 1: $(cat "$name.out")"
  grep -Eq -- "$pattern" "$name.out" || fail "$name: nnfc $*: no '$pattern' in: $(cat "$name.out")"
}

expect_error train_steps0 "--steps" -- train --robot "$robot" --task "$task" -o out --steps 0
expect_error train_minutes0 "--max-time-s" -- train --robot "$robot" --task "$task" -o out --max-time-s 0
mkdir -p a/b
expect_error train_name_up "--name" -- train --robot "$robot" --task "$task" -o a/b/out --name ../../x --steps 1
expect_error train_name_dir "--name" -- train --robot "$robot" --task "$task" -o a/b/out --name sub/x --steps 1
[ ! -e x.tflite ] && [ ! -e a/x.tflite ] && [ ! -e a/b/out ] || fail "train --name wrote: $(find . -newer train_steps0.out)"

expect_error eval_rate0 "--rate" -- eval --policy "$policy" --ideal --rate 0
expect_error eval_rate_huge "--rate" -- eval --policy "$policy" --ideal --rate 1e9
expect_error eval_rate_deployed "--rate" -- eval --policy "$policy" --rate 50
expect_error eval_no_envelope_ideal "--no-envelope" -- eval --policy "$policy" --ideal --no-envelope
expect_error eval_starts0 "--starts" -- eval --policy "$policy" --starts 0
expect_error eval_policy_dir "--policy" -- eval --policy "$src/models"
expect_error eval_no_policy "--policy F.tflite \\(or --checkpoint F.ckpt\\) is required" -- eval
expect_error eval_both "excludes" -- eval --policy "$policy" --checkpoint "$policy"
expect_error eval_checkpoint_missing "--checkpoint nope.ckpt: no such file" -- eval --checkpoint nope.ckpt
expect_error eval_task_dir "$src/configs" -- eval --policy "$policy" --task "$src/configs"

# Files that are folders, missing or empty: the error names the file and what it is for.
mkdir -p adir
: >empty.yaml
for opt in mission robot params; do
  case $opt in mission) what="mission file" ;; robot) what="robot config file" ;; params) what="parameter file" ;; esac
  expect_error "fly_${opt}_dir" "^nnfc: error: adir: $what: is a directory\$" -- fly --$opt adir -o ""
  expect_error "fly_${opt}_missing" "^nnfc: error: nope.yaml: $what: does not exist\$" -- fly --$opt nope.yaml -o ""
done
expect_error fly_mission_empty "empty.yaml: mission file: is empty" -- fly --mission empty.yaml -o ""
expect_error fly_robot_empty "empty.yaml: robot config file: is empty" -- fly --robot empty.yaml -o ""
expect_error eval_task_missing "nope.yaml: task config file: does not exist" -- eval --policy "$policy" --task nope.yaml

expect_error fly_alt "--takeoff-alt" -- fly --takeoff-alt -1
expect_error fly_mass "--mass-scale" -- fly --mass-scale 0
expect_error fly_latency "--latency-s" -- fly --latency-s -1

# bench m7 without the m7 build: the error names the folder it looked in and how to make it.
expect_error bench_m7_nobuild "the Cortex-M7 build $tmp/no_m7 does not exist.*cmake --preset m7.*--build-dir" -- bench m7 --build-dir "$tmp/no_m7"
mkdir -p part_m7/bench/m7
expect_error bench_m7_partial "part_m7 is missing 9 of the 9 files it needs \\(bench/m7/m7_policy_bench_m7.elf, " -- bench m7 --build-dir part_m7

# robustness: an entry's fields after the policy are NAME=VALUE parameters, nothing else.
expect_error robustness_entry_field "'extra' after the policy is not a NAME=VALUE parameter" -- robustness --entry "a,$robot,neural,$policy,extra"

# export: every option is checked before any file is written.
expect_error export_cdir "--c-array" -- export "$policy" -o m.tflite --c-array nodir/m.c
expect_error export_robot "missing.yaml" -- export "$policy" -o m.tflite --px4 px4 --robot missing.yaml
printf '0,0,0,0,0,0,0,0,0,0,0,0,0,0,0\n' >cal.csv
expect_error export_task "missing_task.yaml" -- export "$policy" -o m.tflite --int8 --calibration cal.csv --robot "$robot" --task missing_task.yaml
expect_error export_name "--name" -- export "$policy" -o m.tflite --c-array m.c --name 9bad
expect_error export_out_dir "--out" -- export "$policy" -o a
expect_error export_policy_renamed "--policy" -- export "$policy" -o m.tflite --policy x500
[ ! -e m.tflite ] && [ ! -e m.c ] && [ ! -e px4 ] || fail "export wrote before its checks: $(ls)"

# The top-level help: every command the cli/ folder registers, with its description.
set +e
"$nnfc" --help >help.txt 2>&1
rc=$?
"$nnfc" >none.txt 2>&1
rc_none=$?
set -e
[ "$rc" = 0 ] || fail "nnfc --help: exit status $rc"
[ "$rc_none" = 1 ] || fail "nnfc without a command: exit status $rc_none"
for f in "$src"/cli/cmd_*.cpp; do
  name=$(sed -n 's/^RegisterCommand reg *{ *"\([a-z0-9_-]*\)".*/\1/p' "$f")
  [ -z "$name" ] && continue
  grep -Eq "^ +$name +[A-Z]" help.txt || fail "nnfc --help does not list '$name' with its description: $(cat help.txt)"
  grep -Eq "^ +$name " none.txt || fail "nnfc without a command does not list '$name'"
done
echo "cli_errors_test: ok"

#!/usr/bin/env bash
# Sets up a fresh machine and runs every test: host release build, ASan+UBSan build (with the bounded
# libFuzzer runs), and the Cortex-M7 cross build whose tests run under QEMU.
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/setup.sh
jobs=$(nproc)
for preset in release asan m7; do
  echo "=== $preset: configure and build"
  cmake --preset "$preset" >/dev/null
  cmake --build --preset "$preset" -j "$jobs"
done
for preset in release asan m7; do
  echo "=== $preset: tests"
  ctest --preset "$preset" -j "$jobs" --timeout 600
done
# Without ../shared/testdata (PX4's and TFLM's files) the tests that need it are not registered: name them.
skipped=""
for preset in release asan m7; do
  f=build/$preset/skipped_tests.txt
  if [[ -s $f ]]; then skipped+="${skipped:+; }$preset: $(cat "$f")"; fi
done
if [[ -n $skipped ]]; then echo "Not registered (no ../shared/testdata beside the clone): $skipped"; fi

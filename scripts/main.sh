#!/usr/bin/env bash
# Sets up a fresh machine, builds nnfc and runs the main job.
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/setup.sh
cmake --preset release >/dev/null
cmake --build --preset release -j "$(nproc)"
./build/release/nnfc sim --robot configs/robots/x500.yaml --csv build/sim_demo.csv

#!/usr/bin/env bash
# Sets up a fresh machine, builds nnfc and runs the main job.
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/setup.sh
cmake --preset release >/dev/null
cmake --build --preset release -j "$(nproc)"
# The paper's experiment: x500, take off in position mode, fly the square in the neural mode, land.
# Writes runs/fly.ulg (ULog), runs/fly.csv and runs/fly.png (the figure) and prints the summary.
./build/release/nnfc fly

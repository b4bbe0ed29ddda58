#!/usr/bin/env bash
# Installs everything nnfc needs on a fresh Debian 12 machine (run as root): Debian packages, and the
# pinned npm packages of the oracle tests. Safe to run again.
# Figures: Cairo draws PNG, SVG and PDF; its text comes from fontconfig, which needs a font installed
# (DejaVu Sans; a minimal Debian 12 has none).
set -euo pipefail
cd "$(dirname "$0")/.."
PACKAGES=(
  build-essential cmake ninja-build git pkg-config
  libeigen3-dev libgtest-dev libgmock-dev libbenchmark-dev libcli11-dev libyaml-cpp-dev nlohmann-json3-dev
  libflatbuffers-dev flatbuffers-compiler
  libcairo2-dev fonts-dejavu-core
  clang libclang-rt-14-dev clang-format
  gcc-arm-none-eabi binutils-arm-none-eabi libnewlib-arm-none-eabi libstdc++-arm-none-eabi-dev qemu-system-arm
  xxd
)
# Node.js runs the oracle tests; machines of this kind ship Node 20 with npm 11 outside dpkg, so
# Debian's nodejs/npm are only installed where no node is found (they conflict with that install).
command -v node >/dev/null 2>&1 || PACKAGES+=(nodejs)
command -v npm >/dev/null 2>&1 || PACKAGES+=(npm)
missing=()
for p in "${PACKAGES[@]}"; do
  dpkg -s "$p" >/dev/null 2>&1 || missing+=("$p")
done
if ((${#missing[@]})); then
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -q
  apt-get install -y -q --no-install-recommends "${missing[@]}"
fi
# Again when the lockfile is newer than the install (a package was added since, e.g. node-mavlink).
if [[ -f tests/oracles/package-lock.json && ( ! -d tests/oracles/node_modules ||
      tests/oracles/package-lock.json -nt tests/oracles/node_modules/.package-lock.json ) ]]; then
  (cd tests/oracles && npm ci --no-audit --no-fund)
fi

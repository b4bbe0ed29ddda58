#!/usr/bin/env bash
# Rewrites the C/C++ sources to .clang-format: the files the `format` test checks, its fixtures left alone.
set -euo pipefail
cd "$(dirname "$0")/.."
exec cmake -DROOT="$PWD" -DCLANG_FORMAT="$(command -v clang-format-14 || command -v clang-format)" -DFIX=ON \
  "-DEXCLUDE=$PWD/tests/format/unformatted;$PWD/tests/boundary/bad_firmware" -P tests/format/check_format.cmake

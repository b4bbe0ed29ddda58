#!/bin/sh
# `nnfc sitl` names its output as `nnfc fly` does: -o BASE writes BASE.ulg (its folder made), --ulog FILE
# overrides it ("" for none), and with neither no file is written.
# usage: sitl_out_test.sh NNFC
set -eu
nnfc=$1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cd "$tmp"
fail() { echo "FAIL: $*" >&2; exit 1; }
# A free local port and a ground station nobody listens on: the vehicle only sends.
run() { timeout 60 "$nnfc" sitl --duration-s 0.5 --speed 0 --quiet --mavlink udp:127.0.0.1:9 "$@" 2>sitl.err || fail "nnfc sitl $*: $(cat sitl.err)"; }

run -o runs/a
[ -s runs/a.ulg ] || fail "-o runs/a: no runs/a.ulg: $(find . -type f)"
run -o runs/b --ulog other.ulg
[ -s other.ulg ] && [ ! -e runs/b.ulg ] || fail "--ulog did not override -o: $(find . -type f)"
run --out runs/c --ulog ""
[ ! -e runs/c.ulg ] || fail "--ulog \"\" still wrote runs/c.ulg"
before=$(find . -type f | sort)
run
[ "$(find . -type f | sort)" = "$before" ] || fail "no -o and no --ulog wrote a file"
echo "sitl_out_test: ok"

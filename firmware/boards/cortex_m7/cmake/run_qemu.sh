#!/bin/sh
# usage: run_qemu.sh TIMEOUT_S EXPECTED_STATUS FIRMWARE.elf
# Runs a Cortex-M7 image on QEMU mps2-an500 with semihosting; passes when the firmware's exit status
# (SYS_EXIT_EXTENDED) equals EXPECTED_STATUS. A hang is killed after TIMEOUT_S and fails.
timeout_s=$1; expect=$2; elf=$3
timeout "$timeout_s" qemu-system-arm -M mps2-an500 -nographic -no-reboot \
  -semihosting-config enable=on,target=native -kernel "$elf" </dev/null
rc=$?
if [ "$rc" -eq 124 ]; then echo "run_qemu: $elf timed out after ${timeout_s}s" >&2; exit 1; fi
if [ "$rc" -ne "$expect" ]; then echo "run_qemu: $elf exited with $rc, expected $expect" >&2; exit 1; fi
echo "run_qemu: $elf exited with $rc as expected"

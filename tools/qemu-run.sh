#!/usr/bin/env bash
# Runs a Cortex-M4F image on QEMU mps2-an386 exactly as docs/benchmarks.md
# describes: -icount shift=0 (SysTick: one tick per 40 instructions),
# semihosting for console output (on stdout) and the exit status.
# Usage: tools/qemu-run.sh IMAGE.elf
set -euo pipefail
exec qemu-system-arm -M mps2-an386 -nographic -monitor none -serial null \
  -chardev stdio,id=semihost -semihosting-config enable=on,target=native,chardev=semihost \
  -icount shift=0 -kernel "$1"

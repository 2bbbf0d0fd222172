#!/usr/bin/env bash
# The main job: builds everything (host tools, the flashable XMC4700 image,
# the QEMU images), runs the firmware's power-on self-test on the emulated
# Cortex-M4F, then the closed loop of the paper's two-pole scenario: the
# scene simulator, the firmware's application on the emulated HAL, the
# flight-controller model and the vehicle (radavoid sim), and prints the
# outcome and pictures of the flight (build/demo/trajectory.png from above,
# tracks.png: the confirmed tracks against the truth, rdmap.png: the
# range-Doppler map of frame 60, 3 s in, with its detections).
set -euo pipefail
repo="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "${repo}"
bash tools/build_all.sh host xmc4700 qemu-m4

echo "== flashable image"
for f in build/xmc4700/bin/radavoid.elf build/xmc4700/bin/radavoid.hex build/xmc4700/bin/radavoid.bin; do
  ls -l "${f}"
done
cmake -DELF=build/xmc4700/bin/radavoid.elf -DSIZE=arm-none-eabi-size -P toolchain/report_image_size.cmake

echo "== firmware self-test on the emulated Cortex-M4F (QEMU mps2-an386)"
bash tools/qemu-run.sh build/qemu-m4/bin/radavoid_selftest_qemu.elf

echo "== closed loop: the paper's two-pole scenario (tools/scenarios/two_poles.json)"
build/host/bin/radavoid sim --scenario tools/scenarios/two_poles.json --map-frame 60 --out build/demo
cat build/demo/summary.json
build/host/bin/radavoid plot build/demo

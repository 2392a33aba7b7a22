#!/usr/bin/env bash
# The viewer's frame times (issue 12's goals): a 512x512 3-D view of a 256^3 volume on this
# machine's device, along a scripted camera path with progressive rendering on. Reports the
# coarse frames' rate while the camera moves, the time from the last move to the full frame,
# and the UI's own rate without a volume. Needs a build (scripts/setup.sh) and xvfb.
# VISTF_BENCH_DEVICE picks the Vulkan driver: lavapipe (default) or the machine's own.
set -euo pipefail
cd "$(dirname "$0")/.."
. bench/need_packages.sh
need_packages xvfb xauth python3-numpy
cmake --build build --target vistf-viewer
out=build/bench/viewer
mkdir -p "$out"
if [ "${VISTF_BENCH_DEVICE:-lavapipe}" = lavapipe ]; then
  export VK_DRIVER_FILES=/usr/share/vulkan/icd.d/lvp_icd.x86_64.json
fi
echo "machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs); $(date -u +%F)"
/usr/bin/python3 bench/viewer_bench.py write "$out"   # the 256^3 volume and the scripts
run() { xvfb-run -a -s "-screen 0 1600x1000x24" build/vistf-viewer --size 892x512 --script "$out/$1.json" --frame-log "$out/$1_frames.json"; }
run path
run ui
/usr/bin/python3 bench/viewer_bench.py report "$out"

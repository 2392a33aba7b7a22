#!/usr/bin/env bash
# One visibility-driven Newton step: vistf (lavapipe or the chosen device) beside a NumPy
# implementation of the same step on the same inputs (see BENCHMARKS.md).
#   bench/run_visibility_bench.sh [VOLUME]   (default ../shared/data/ct/engine.nii.gz)
set -euo pipefail
cd "$(dirname "$0")/.."
volume=${1:-../shared/data/ct/engine.nii.gz}
[ -f "$volume" ] || { echo "skipped: $volume is not present (see ../shared/data/README.md)"; exit 0; }
. bench/need_packages.sh
need_packages python3-numpy
cmake --build build --target visibility_bench
echo "machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs); $(date -u +%F)"
out=build/bench/visibility
mkdir -p "$out"
: "${VK_DRIVER_FILES:=/usr/share/vulkan/icd.d/lvp_icd.x86_64.json}"
export VK_DRIVER_FILES
build/bench/visibility_bench "$volume" "$out"
/usr/bin/python3 bench/visibility_numpy.py "$out" 3

#!/usr/bin/env bash
# Runs the render benchmark and its VTK peers in one go (see BENCHMARKS.md).
# Needs a build (scripts/setup.sh) and, for the peers, Debian's python3-vtk9, python3-numpy
# and xvfb (installed here if missing).
set -euo pipefail
cd "$(dirname "$0")/.."
. bench/need_packages.sh
need_packages python3-vtk9 python3-numpy xvfb xauth
cmake --build build --target render_bench
echo "machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs); $(date -u +%F)"
VK_DRIVER_FILES=/usr/share/vulkan/icd.d/lvp_icd.x86_64.json build/bench/render_bench ../shared/data/ct/engine.nii.gz build/bench
xvfb-run -a -s "-screen 0 1024x768x24" /usr/bin/python3 bench/vtk_render_bench.py build/bench

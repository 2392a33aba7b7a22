#!/usr/bin/env bash
# One visibility-driven Newton step: vistf (lavapipe or the chosen device) beside a NumPy
# implementation of the same step on the same inputs (see BENCHMARKS.md), per volume, with
# a table row of the ratio at the end. vistf runs twice: with the replay in the shader, and
# with auto-tf's default (on a CPU driver, the host's replay).
#   bench/run_visibility_bench.sh [VOLUME...]   (default ../shared/data/ct/engine.nii.gz)
set -euo pipefail
cd "$(dirname "$0")/.."
[ $# -gt 0 ] || set -- ../shared/data/ct/engine.nii.gz
. bench/need_packages.sh
need_packages python3-numpy
: "${BUILD:=build}"
[ "$BUILD" != build ] || cmake --build build --target visibility_bench
echo "machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs); $(date -u +%F)"
: "${VK_DRIVER_FILES:=/usr/share/vulkan/icd.d/lvp_icd.x86_64.json}"
export VK_DRIVER_FILES
rows=""
for volume in "$@"; do
  [ -e "$volume" ] || { echo "skipped: $volume is not present (see ../shared/data/README.md)"; continue; }
  out=$BUILD/bench/visibility/$(basename "$volume" | sed 's/\..*//')
  mkdir -p "$out"
  # The replay in the shader first (its files are then overwritten by the default run).
  "$BUILD"/bench/visibility_bench "$volume" "$out" device > /dev/null
  cp "$out/vistf.json" "$out/vistf_device.json"
  "$BUILD"/bench/visibility_bench "$volume" "$out" > /dev/null
  /usr/bin/python3 bench/visibility_numpy.py "$out" 3 > "$out/numpy.json"
  rows="$rows$(/usr/bin/python3 - "$out" <<'PY'
import json, sys
d = sys.argv[1]
v, g, n = (json.load(open(d + f)) for f in ("/vistf.json", "/vistf_device.json", "/numpy.json"))
dims = "x".join(str(x) for x in v["dims"])
print(f"| {v['volume'].split('/')[-1]} | {dims} | {v['rays_per_view'][0]} | {v['runs'] / 1e6:.1f} M | {g['step_median_s']:.3f} s | "
      f"{v['step_median_s']:.3f} s | {n['step_median_s']:.2f} s | {n['step_median_s'] / v['step_median_s']:.1f}x | "
      f"{g['optimization_s']:.2f} s | {v['optimization_s']:.2f} s |")
PY
)"$'\n'
done
echo "| volume | dims | rays per side | runs | vistf step, replay in the shader | vistf step, default | NumPy step (median of 3) | ratio (default) | optimisation, shader | optimisation, default |"
echo "|---|---|---|---|---|---|---|---|---|---|"
printf "%s" "$rows"

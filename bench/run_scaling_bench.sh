#!/usr/bin/env bash
# auto-tf on 512 x 512 x Z series made from the shared DICOM part (bench/series_scaling_bench.cpp):
# the whole command's time, its stages, the runs recorded and the peak memory, against the
# voxel count (issue 16: <= 30 s at 512 x 512 x 120, cost no worse than linear up to 512^3).
#   bench/run_scaling_bench.sh [Z...]   (default 40 80 120 240 512)
set -euo pipefail
cd "$(dirname "$0")/.."
dicom=../shared/data/dicom/vs-seg-001-part
[ -d "$dicom" ] || { echo "skipped: $dicom is not present (see ../shared/data/README.md)"; exit 0; }
sizes=${*:-40 80 120 240 512}
build=${BUILD:-build}  # a Release build (scripts/setup.sh makes one); BUILD names another
cmake --build "$build" --target series_scaling_bench vistf >/dev/null
echo "machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs); $(date -u +%F)"
out="$build"/bench/scaling
mkdir -p "$out"
: "${VK_DRIVER_FILES:=/usr/share/vulkan/icd.d/lvp_icd.x86_64.json}"
export VK_DRIVER_FILES
"$build"/bench/series_scaling_bench "$dicom" "$out" $sizes >/dev/null
echo "| volume | voxels | total s | read | prepare | histogram | visibility setup | optimisation | colour | runs | D_JS first -> shown | opacity scale | replay | peak RSS |"
echo "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"
for z in $sizes; do
  f="$out/series_512x512x$z.nii"
  /usr/bin/time -f "%M" -o "$out/rss_$z.txt" "$build"/vistf --quiet auto-tf "$f" -o "$out/tf_$z.json" --report "$out/r_$z.json" >/dev/null
  /usr/bin/python3 - "$out/r_$z.json" "$out/rss_$z.txt" "$z" <<'PY'
import json, sys
j = json.load(open(sys.argv[1])); t = j["timings_s"]; rss = int(open(sys.argv[2]).read().split()[-1]) / 1024
z = int(sys.argv[3]); js = j["js_divergence"]
g = lambda k: f"{t.get(k, 0):.2f}"
print(f"| 512x512x{z} | {512*512*z/1e6:.1f} M | {t['total']:.2f} | {g('read')} | {g('prepare')} | {g('histogram')} | {g('visibility_setup')} | {g('optimization')} | {g('color')} | {j['visibility_runs']/1e6:.1f} M | {js[0]:.4f} -> {j.get('js_divergence_shown', js[-1]):.4f} | {j.get('opacity_scale', 1):.2f} | {j.get('visibility_replay', '?')} | {rss:.0f} MB |")
PY
done

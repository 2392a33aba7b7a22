#!/usr/bin/env bash
# Mean foreground luma of auto-tf's default rendering under each display rule, on the embedded
# default and every CT/MR of ../shared/data (see BENCHMARKS.md, "Legibility").
#   bench/run_legibility_bench.sh [--tile N]
set -euo pipefail
cd "$(dirname "$0")/.."
cmake --build build --target legibility_bench
D=../shared/data
echo "machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs); $(date -u +%F)"
: "${VK_DRIVER_FILES:=/usr/share/vulkan/icd.d/lvp_icd.x86_64.json}"
export VK_DRIVER_FILES
build/bench/legibility_bench "$@" build/bench/legibility /usr/share/mricron/templates/ch2.nii.gz \
  $D/ct/engine.nii.gz $D/ct/tooth.nrrd $D/ct/headsq/quarter.nhdr $D/ct/totalseg/example_ct.nii.gz \
  $D/ct/totalseg/example_ct_sm.nii.gz $D/mr/pyradiomics/brain1_image.nrrd $D/mr/pyradiomics/breast1_image.nrrd \
  $D/mr/monai/anatomical.nii $D/dicom/vs-seg-001-part

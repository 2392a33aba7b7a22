#!/usr/bin/env bash
# A longer fuzzing campaign, run by hand (RELIABILITY.md records its results): each target for
# SECONDS (default 600) from the checked-in seeds, one after the other, with its final stats.
#   tests/fuzz/campaign.sh [SECONDS] [BUILD_DIR] > campaign.log
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
seconds=${1:-600} build=${2:-$root/build}
declare -A exts=([nifti]=".nii .nii.gz .hdr" [mgh]=".mgh .mgz" [nrrd]=".nrrd .nhdr" [metaimage]=".mha .mhd" [vti]=".vti" [slc]=".slc"
                 [dicom]=".dcm .nii" [map]=".npy .csv" [gaze]=".asc .csv" [aoi]=".json" [session]=".session" [rules]=".rules"
                 [slicer_vp]=".vp" [tf_xml]=".xml" [tf_json]=".json"
                 [dicomdir]=".dcmdir DICOMDIR" [parrec]=".PAR .par" [minc1]=".mnc" [minc2]=".mnc")
bin=$(mktemp -d)
trap 'rm -rf "$bin"' EXIT
cp "$build"/fuzz/fuzz_* "$bin/"  # a rebuild during the campaign must not swap binaries under it
for format in nifti mgh nrrd metaimage vti slc dicom map gaze aoi session rules slicer_vp tf_xml tf_json dicomdir parrec minc1 minc2; do
  echo "=== fuzz_$format ($seconds s) $(date -u +%FT%TZ)"
  # shellcheck disable=SC2086
  "$root/tests/fuzz/run_fuzzer.sh" "$bin/fuzz_$format" "$seconds" "$root/tests/corpus" ${exts[$format]} 2>&1 |
    grep -E '^#[0-9]+[[:space:]]+(INITED|DONE)|^stat::|ERROR|SUMMARY|crash-|leak-|timeout-' || true
done

#!/usr/bin/env bash
# Two-level clustering benchmark (see BENCHMARKS.md), in one run:
#   quality  vistf's clusters beside k-means on the same features and on intensity alone,
#            purity and ARI over the labelled TotalSegmentator CT, seeds 0, 1, 2;
#   time     the pipeline on the Engine CT (7 features, 256 x 256 map, 10 epochs, 1% sample),
#            beside a NumPy batch SOM on the very same sample and SciPy / scikit-image local
#            statistics of the same volume.
# Needs a build and ../shared/data; installs python3-scipy and python3-skimage if missing.
set -euo pipefail
cd "$(dirname "$0")/.."
data=../shared/data
[ -d "$data" ] || { echo "skipped: $data is not present (see ../shared/data/README.md)"; exit 0; }
. bench/need_packages.sh
need_packages python3-scipy python3-skimage
cmake --build build --target cluster_bench
echo "machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs); $(date -u +%F)"
out=build/bench
for variant in "--refine 0" "" "--second-level umatrix-hits"; do
  echo "== labelled CT, two-level ${variant:-(default)}"
  build/bench/cluster_bench "$data/ct/totalseg/example_ct_sm.nii.gz" "$data/ct/totalseg/example_seg.nii.gz" $variant | tee "$out/cluster_quality.json"
done
echo "== labelled CT, 64 x 64 map"
build/bench/cluster_bench "$data/ct/totalseg/example_ct_sm.nii.gz" "$data/ct/totalseg/example_seg.nii.gz" --som 64
echo "== Engine CT timings, 7 features"
build/bench/cluster_bench "$data/ct/engine.nii.gz" - --features int,gmag,d2,mean,std,entropy,skew --seeds 3 --dump-sample "$out/engine_sample.npy" |
  tee "$out/cluster_engine.json"
/usr/bin/python3 bench/cluster_peers.py "$out/engine_sample.npy" "$data/ct/engine.nii.gz" --repeats 3

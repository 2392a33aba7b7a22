#!/usr/bin/env bash
# Attention-analysis benchmark: vistf and its peers (OpenCV saliency, NumPy metrics and
# fixation map) in one run, on OSIE image 1001 (see BENCHMARKS.md). Needs a build and
# ../shared/attention; installs python3-opencv and python3-numpy if missing.
set -euo pipefail
cd "$(dirname "$0")/.."
osie=../shared/attention/osie
[ -d "$osie" ] || { echo "skipped: $osie is not present (see ../shared/attention/README.md)"; exit 0; }
. bench/need_packages.sh
need_packages python3-opencv python3-numpy
cmake --build build --target attention_bench
echo "machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs); $(date -u +%F)"
# vistf first: NumPy's OpenBLAS threads keep spinning after its calls.
build/bench/attention_bench "$osie" 21 | tee build/bench/attention_vistf.json
/usr/bin/python3 bench/attention_peers.py "$osie" build/bench/attention_vistf.json 21

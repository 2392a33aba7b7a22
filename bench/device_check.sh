#!/usr/bin/env bash
# The GPU check for a lent NVIDIA machine (the `device` tool), prepared here and run there in
# one call: the GPU test suite on NVIDIA's Vulkan driver (validation on), `vistf devices`,
# then the render, visibility and auto-TF benchmarks. Its output goes in BENCHMARKS.md.
#
#   bench/device_check.sh pack          here: build (Release) and pack .device-kit/: the
#                                       binaries, the shared libraries they need that the
#                                       device image lacks (Vulkan loader, validation layer,
#                                       GDCM, stb), and the ../shared volumes the run reads
#   bench/device_check.sh run [DIR]     there (or here): run everything, logs into DIR
#                                       (default build/device-check); with the device tool's
#                                       $OUT set, also summary.txt and results.tar.gz there
#                                       (it returns at most 8 files)
#
# The device machine has no network and no Debian packages, so everything travels in the
# kit (one 22 MiB archive; the tool carries up to 64 MiB). With the device tool:
#   run(command="bash bench/device_check.sh run", carry=[".device-kit"], timeout_s=540)
# VISTF_CHECK_DRIVER=lavapipe runs the same steps on lavapipe (to try the script here).
set -euo pipefail
cd "$(dirname "$0")/.."
# What travels is one archive (the kit is ~70 MiB unpacked, ~22 MiB as .tar.xz).
archive=.device-kit/kit.tar.xz

pack() {
  cmake --build build --target vistf gpu_tests render_bench visibility_bench
  local kit=build/device-kit
  rm -rf "$kit"
  mkdir -p "$kit/bin" "$kit/lib" "$kit/layers" "$kit/shared/data/ct" "$kit/shared/data/dicom" "$kit/shared/data/sim" "$kit/shared/data/mr/pyradiomics"
  cp build/vistf build/tests/gpu_tests build/bench/render_bench build/bench/visibility_bench "$kit/bin/"
  # Every library the binaries load except the C runtime, which the device image has (newer).
  for b in "$kit"/bin/*; do ldd "$b"; done | awk '/=> \//{print $3}' | sort -u |
    grep -vE '/(libc|libm|libstdc\+\+|libgcc_s|ld-linux[^/]*)\.so' | xargs -I{} cp -L {} "$kit/lib/"
  cp -L /usr/lib/x86_64-linux-gnu/libVkLayer_khronos_validation.so "$kit/layers/"
  sed 's|"library_path": *"[^"]*"|"library_path": "./libVkLayer_khronos_validation.so"|' \
    /usr/share/vulkan/explicit_layer.d/VkLayer_khronos_validation.json >"$kit/layers/VkLayer_khronos_validation.json"
  if [ -d ../shared/data ]; then
    # What the GPU suite and the benchmarks read.
    cp -r ../shared/data/ct/engine.nii.gz ../shared/data/ct/tooth.nrrd ../shared/data/ct/headsq "$kit/shared/data/ct/"
    cp ../shared/data/sim/hydrogen.vti "$kit/shared/data/sim/"
    cp ../shared/data/mr/pyradiomics/brain1_image.nrrd "$kit/shared/data/mr/pyradiomics/"
    cp -r ../shared/data/dicom/vs-seg-001-part "$kit/shared/data/dicom/"
  else
    echo "device_check: ../shared/data is absent: the kit has no real volumes (tests on them skip)" >&2
  fi
  mkdir -p "$(dirname "$archive")"
  tar -C "$kit" -cf - . | xz -T0 -6 >"$archive.tmp" && mv "$archive.tmp" "$archive"
  grep -qx "/.device-kit/" .git/info/exclude 2>/dev/null || echo "/.device-kit/" >>.git/info/exclude
  du -sh "$kit" "$archive"
}

run() {
  local out=${1:-build/device-check}
  mkdir -p "$out"
  [ -f "$archive" ] || { echo "device_check: no $archive (run 'bench/device_check.sh pack' here first)" >&2; exit 2; }
  local kit; kit=$(mktemp -d /tmp/vistf-kit.XXXXXX)
  xz -dc "$archive" | tar -C "$kit" -xf -
  export LD_LIBRARY_PATH="$kit/lib${LD_LIBRARY_PATH:+:$LD_LIBRARY_PATH}"
  export VK_LAYER_PATH="$kit/layers" VISTF_SOURCE_DIR="$PWD" VISTF_SHARED="$kit/shared"
  if [ "${VISTF_CHECK_DRIVER:-nvidia}" = lavapipe ]; then
    export VK_DRIVER_FILES=/usr/share/vulkan/icd.d/lvp_icd.x86_64.json
  else
    for icd in /usr/local/nvidia/share/vulkan/icd.d/nvidia_icd.json /usr/share/vulkan/icd.d/nvidia_icd.json /etc/vulkan/icd.d/nvidia_icd.json; do
      [ -f "$icd" ] && { export VK_DRIVER_FILES=$icd; break; }
    done
    [ -n "${VK_DRIVER_FILES:-}" ] || { echo "device_check: no NVIDIA Vulkan ICD found" >&2; exit 4; }
  fi
  export VK_ICD_FILENAMES=$VK_DRIVER_FILES
  local bin=$kit/bin data=$kit/shared/data
  {
    echo "date: $(date -u +%FT%TZ)"
    echo "machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs)"
    command -v nvidia-smi >/dev/null && nvidia-smi --query-gpu=name,driver_version,memory.total --format=csv,noheader
    echo "driver manifest: $VK_DRIVER_FILES"
  } | tee "$out/machine.txt"
  "$bin/vistf" devices --report "$out/devices.json" | tee "$out/devices.txt"
  # The GPU suite twice, as CTest runs it: device memory as the driver offers it, then forced
  # through staging (on a discrete GPU both are the real paths).
  local status=0
  "$bin/gpu_tests" --gtest_brief=1 --gtest_output=json:"$out/gpu_tests.json" >"$out/gpu_tests.log" 2>&1 || status=1
  VISTF_MEMORY=discrete "$bin/gpu_tests" --gtest_brief=1 >"$out/gpu_tests_discrete.log" 2>&1 || status=1
  tail -n 3 "$out/gpu_tests.log" "$out/gpu_tests_discrete.log"
  if [ -f "$data/ct/engine.nii.gz" ]; then
    "$bin/render_bench" "$data/ct/engine.nii.gz" "$out" >"$out/render_bench.log" 2>&1 || status=1
    "$bin/visibility_bench" "$data/ct/engine.nii.gz" "$out" >"$out/visibility_bench.log" 2>&1 || status=1
    for v in "$data/ct/engine.nii.gz" "$data/ct/tooth.nrrd" "$data/dicom/vs-seg-001-part"; do
      local name; name=$(basename "$v"); name=${name%%.*}
      "$bin/vistf" --quiet auto-tf "$v" -o "$out/autotf_$name.json" --report "$out/autotf_${name}_report.json" || status=1
    done
    # The case a 128 MiB storage-buffer limit used to refuse: 130 views of a 512 x 512 series
    # (over 6 minutes on lavapipe on 2 cores, so only on a GPU).
    if [ "${VISTF_CHECK_DRIVER:-nvidia}" != lavapipe ]; then
      "$bin/vistf" --quiet auto-tf "$data/dicom/vs-seg-001-part" --views 130 --iterations 2 -o "$out/autotf_130.json" \
        --report "$out/autotf_130_report.json" || status=1
    fi
    python3 - "$out" <<'EOF' | tee "$out/summary.txt" || true
import json, sys, glob, os
for f in sorted(glob.glob(os.path.join(sys.argv[1], "autotf_*_report.json"))):
    r = json.load(open(f))
    t = r.get("timings_s", {})
    js = r.get("js_divergence") or [float("nan")]
    print(f"{os.path.basename(f)}: total {t.get('total'):.2f} s, optimisation {t.get('optimization'):.2f} s, "
          f"D_JS {js[0]:.4f} -> {js[-1]:.4f}, visibility runs {r.get('visibility_runs')}")
EOF
    tail -n 20 "$out/render_bench.log" "$out/visibility_bench.log"
  fi
  cat "$out/machine.txt" "$out/devices.txt" >>"$out/summary.txt"
  tail -n 3 "$out/gpu_tests.log" "$out/gpu_tests_discrete.log" >>"$out/summary.txt"
  if [ -n "${OUT:-}" ]; then  # the device tool's return folder: a few files only
    cp "$out/summary.txt" "$OUT/"
    tar -C "$out" -czf "$OUT/results.tar.gz" $(cd "$out" && ls *.txt *.log *.json *.png 2>/dev/null)
  fi
  echo "device_check: done (status $status); logs in $out"
  return $status
}

case "${1:-}" in
  pack) pack ;;
  run) shift; run "$@" ;;
  *) echo "usage: bench/device_check.sh pack | run [OUT]" >&2; exit 2 ;;
esac

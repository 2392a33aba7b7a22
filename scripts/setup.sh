#!/usr/bin/env bash
# Set-up in one command on Debian 12: install what vistf needs (only what is missing),
# configure and build into build/, then run the main job on the embedded default volume
# (the Colin27 T1 MRI head from Debian's mricron-data): vistf auto-tf designs its transfer
# function automatically and renders it (build/main-job/).
#
#   scripts/setup.sh            install, build (Release, clang) into build/, run the main job
#   scripts/setup.sh --no-run   install and build only
#   scripts/setup.sh --sanitize  build with AddressSanitizer + UBSan (-O1 -g1) into build-sanitize/,
#                                as CI does (combine with --no-run)
#   scripts/setup.sh --fuzz      also build the libFuzzer targets, which the tests then run
#                                for a few seconds each (CI's sanitizer build does)
# The benchmarks are configured, not built: each bench/run_*.sh builds the one it runs.
set -euo pipefail
cd "$(dirname "$0")/.."

# clang compiles this code base (Eigen, Spectra, Vulkan-Hpp, GoogleTest) 1.8x faster than
# GCC 12: 5.8 instead of 10.6 minutes on 2 cores, for the same results and run times (README,
# Set-up). The sanitizer build uses it too.
run=1 sanitize=OFF build_type=Release fuzz=OFF dir=build
compilers=(-DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++)
for arg in "$@"; do
  case "$arg" in
    --no-run) run=0 ;;
    --sanitize) sanitize=ON build_type=RelWithDebInfo dir=build-sanitize ;;
    --fuzz) fuzz=ON ;;
    --no-bench) ;;  # accepted for older scripts: the benchmarks are never built by set-up now
    *) echo "setup: unknown option $arg (known: --no-run, --sanitize, --fuzz)" >&2; exit 2 ;;
  esac
done
packages=(
  build-essential cmake ninja-build python3
  libvulkan-dev mesa-vulkan-drivers vulkan-validationlayers vulkan-tools glslc glslang-tools
  libglfw3-dev libglm-dev libeigen3-dev libimgui-dev libgtest-dev
  zlib1g-dev nlohmann-json3-dev libstb-dev libgdcm-dev libgdcm-tools libspectra-dev
  clang libclang-rt-14-dev libomp-dev
  xvfb xauth fonts-dejavu-core
  mricron-data
  # The TF-interop tests: the real VTK renders vistf's exports, and Slicer's JSON schema
  # checks the .vp.json (tests/interop, tests/cli/test_cli_tf.cpp).
  python3-vtk9 python3-numpy python3-jsonschema
  # MINC 2 volumes are HDF5 files (engine/io/minc2_reader.cpp).
  libhdf5-dev
  # nibabel, the reference reader of PAR/REC and MINC, and its test data: tests/unit/
  # test_parrec_minc.cpp reads nibabel's files (h5py: nibabel's MINC 2, make_corpus.py's seeds).
  python3-nibabel python3-h5py
  # pydicom's test files are the DICOMDIR and RT dose tests' data (tests/unit/test_dicomdir.cpp,
  # test_dicom.cpp, tests/cli/test_cli_dicomdir.cpp), and pydicom their reference reader.
  python3-pydicom
  # The Python module (ui/python, pybind11) and its tests, the cohort runner on Dask, and the
  # README's Python example (matplotlib).
  pybind11-dev python3-dev python3-pytest python3-dask python3-distributed python3-matplotlib
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing ${missing[*]}"
  sudo=""
  [ "$(id -u)" -ne 0 ] && sudo=sudo
  $sudo apt-get update -qq
  $sudo env DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi


# A build folder configured with another compiler (GCC, before set-up chose clang) or another
# generator is configured afresh: CMake cannot switch either in an existing cache.
if [ -f "$dir/CMakeCache.txt" ] && ! { grep -q '^CMAKE_CXX_COMPILER:[A-Z]*=.*clang++$' "$dir/CMakeCache.txt" &&
                                       grep -q '^CMAKE_C_COMPILER:[A-Z]*=.*clang$' "$dir/CMakeCache.txt" &&
                                       grep -q '^CMAKE_GENERATOR:INTERNAL=Ninja$' "$dir/CMakeCache.txt"; }; then
  echo "setup: $dir/ was configured with another compiler or generator; configuring it again (clang, Ninja)"
  rm -rf "$dir/CMakeCache.txt" "$dir/CMakeFiles"
fi
cmake -S . -B "$dir" -G Ninja -DCMAKE_BUILD_TYPE=$build_type -DVISTF_SANITIZE=$sanitize -DVISTF_BUILD_FUZZERS=$fuzz "${compilers[@]}"
cmake --build "$dir"

if [ $run = 1 ]; then
  # The main job: vistf's reason to exist, an importance-driven TF designed automatically
  # (Newton on D_JS over visibility from six views, colours by normalized cut), rendered.
  default=/usr/share/mricron/templates/ch2.nii.gz
  out=$dir/main-job
  mkdir -p "$out"
  echo
  echo "setup: main job: vistf auto-tf on the embedded default ($default)"
  start=$(date +%s.%N)
  "$dir"/vistf --quiet auto-tf "$default" -o "$out/ch2_tf.json" --render "$out/ch2.png" --report "$out/ch2_report.json" >/dev/null
  end=$(date +%s.%N)
  python3 - "$out" "$start" "$end" <<'EOF'
import json, sys
out, start, end = sys.argv[1], float(sys.argv[2]), float(sys.argv[3])
r = json.load(open(f"{out}/ch2_report.json"))
js = r["js_divergence"]
print(f"setup: D_JS {js[0]:.3f} -> {r['js_divergence_shown']:.3f} in {len(js) - 1} Newton iterations, opacity scale {r['opacity_scale']:.2f}; {end - start:.1f} s in all")
print(f"setup: rendering        {out}/ch2.png (exposure gain {r.get('exposure_gain', 1):.2f}; the TF is unchanged)")
print(f"setup: six views        {out}/ch2_views.png")
print("setup: diagnostics      " + "  ".join(r["images"]))
print(f"setup: TF and report    {out}/ch2_tf.json  {out}/ch2_report.json")
EOF
fi

#!/usr/bin/env bash
# Set-up in one command on Debian 12: install what vistf needs (only what is missing),
# configure and build into build/, then run the main job on the embedded default volume
# (the Colin27 T1 MRI head from Debian's mricron-data): a rendering of its six views.
#
#   scripts/setup.sh            install, build, run the main job
#   scripts/setup.sh --no-run   install and build only
#   scripts/setup.sh --sanitize  build with AddressSanitizer + UBSan (RelWithDebInfo), as CI does
#                                (combine with --no-run)
set -euo pipefail
cd "$(dirname "$0")/.."

run=1 sanitize=OFF build_type=Release
for arg in "$@"; do
  case "$arg" in
    --no-run) run=0 ;;
    --sanitize) sanitize=ON build_type=RelWithDebInfo ;;
    *) echo "setup: unknown option $arg (known: --no-run, --sanitize)" >&2; exit 2 ;;
  esac
done

packages=(
  build-essential cmake ninja-build python3
  libvulkan-dev mesa-vulkan-drivers vulkan-validationlayers vulkan-tools glslc glslang-tools
  libglfw3-dev libglm-dev libeigen3-dev libimgui-dev libgtest-dev
  zlib1g-dev nlohmann-json3-dev libstb-dev libgdcm-dev libgdcm-tools libspectra-dev
  clang libclang-rt-14-dev
  mricron-data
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


cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=$build_type -DVISTF_SANITIZE=$sanitize
cmake --build build

if [ $run = 1 ]; then
  default=/usr/share/mricron/templates/ch2.nii.gz
  echo
  echo "setup: main job: render the embedded default ($default) with the mr-brain preset"
  build/vistf info "$default"
  build/vistf render "$default" --tf mr-brain --views all6 -o build/ch2.png --report build/ch2-render.json
  echo "setup: look at build/ch2.png (contact sheet of the six views) and build/ch2-render.json"
fi

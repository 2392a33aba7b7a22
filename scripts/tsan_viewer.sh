#!/usr/bin/env bash
# The viewer under ThreadSanitizer: builds vistf and vistf-viewer with -fsanitize=thread into
# build-tsan/ (clang, -O1 -g1), then runs a script that toggles clusters (the 3-D view's label
# hook) and moves the overview's alpha while auto TF runs on its worker (issue 32). Any data race
# TSan sees in vistf's code fails the run: on the scene of before the fix it reports the race of
# the labels with the worker's upload. Needs scripts/setup.sh's packages and ../shared/data.
#   scripts/tsan_viewer.sh
set -euo pipefail
cd "$(dirname "$0")/.."
volume=../shared/data/sim/neghip.slc
[ -e "$volume" ] || { echo "tsan: $volume is missing (see ../shared/data/README.md)" >&2; exit 1; }
dir=build-tsan
cmake -S . -B "$dir" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1" -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ \
      -DCMAKE_CXX_FLAGS="-fsanitize=thread -O1 -g1" -DCMAKE_EXE_LINKER_FLAGS=-fsanitize=thread \
      -DVISTF_BUILD_TESTS=OFF -DVISTF_BUILD_FUZZERS=OFF >/dev/null
cmake --build "$dir" --target vistf vistf-viewer

out=$dir/race
mkdir -p "$out"
# Mesa's lavapipe, its LLVM, the validation layers, OpenMP's runtime and the X libraries are
# not built with TSan: what happens inside them is theirs (ignore_noninstrumented_modules, and
# races with a frame in them). Eigen runs on one OpenMP thread here.
cat > "$out/suppressions.txt" <<'EOF'
race:libvulkan_lvp.so
race:libLLVM-15.so
race:libVkLayer_khronos_validation.so
race:libomp.so.5
race:libX11.so
race:libxcb.so
race:libglfw.so
EOF
export TSAN_OPTIONS="suppressions=$out/suppressions.txt ignore_noninstrumented_modules=1 halt_on_error=1 exitcode=66 second_deadlock_stack=1"
export OMP_NUM_THREADS=1 VK_DRIVER_FILES=/usr/share/vulkan/icd.d/lvp_icd.x86_64.json
"$dir"/vistf --quiet cluster "$volume" -o "$out/s.json" --som 16 --clusters 5 --sample 0.2
actions='{"open": "'"$out"'/s.json"}, {"set": {"name": "iterations", "value": 4}}, {"run": "auto-tf"}'
for i in $(seq 0 23); do
  actions="$actions, {\"cluster-toggle\": $((1 + i % 5))}, {\"set\": {\"name\": \"overview-alpha\", \"value\": 0.$((i % 5))}}"
  actions="$actions, {\"set\": {\"name\": \"show-clusters\", \"value\": $([ $((i % 3)) = 0 ] && echo false || echo true)}}"
done
# Then a clustering run of the open volume, with the same edits racing it.
actions="$actions, {\"wait\": \"auto-tf\"}, {\"expect\": {\"status\": \"auto TF done\"}}, {\"cluster\": {\"som\": 16, \"clusters\": 5, \"sample\": 0.2}}"
for i in $(seq 0 11); do
  actions="$actions, {\"cluster-toggle\": $((1 + i % 5))}, {\"set\": {\"name\": \"overview-alpha\", \"value\": 0.$((i % 5))}}"
done
echo "[$actions, {\"wait\": \"clusters\"}]" > "$out/race.json"

if xvfb-run -a -s "-screen 0 1600x1000x24" "$dir"/vistf-viewer --size 1000x700 --script "$out/race.json"; then
  echo "tsan: no data race while clusters and the overview changed under auto TF and a clustering run"
else
  code=$?
  echo "tsan: the viewer failed (exit $code; 66 is a data race, reported above)" >&2
  exit $code
fi

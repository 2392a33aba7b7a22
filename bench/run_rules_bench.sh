#!/usr/bin/env bash
# Rule-enhanced TF benchmark (see BENCHMARKS.md), in one run:
#   quality  Dice over all slices of the ch2 brain (3 axial slices) and the brain1 tumour
#            (2 slices), thesis and learned refinement, beside the interval baseline;
#   time     `vistf rules learn` on ch2 (median of 5), and the GA for exactly 100 generations
#            beside the same GA in DEAP with a NumPy fitness on the very same samples.
# Needs a build and mricron-data; brain1 needs ../shared/data; installs python3-deap if missing.
set -euo pipefail
cd "$(dirname "$0")/.."
. bench/need_packages.sh
need_packages python3-deap python3-numpy mricron-data
cmake --build build --target vistf rules_bench
echo "machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs); $(date -u +%F)"
out=build/bench/rules
mkdir -p "$out"
t=/usr/share/mricron/templates
dice() {  # volume labels slices attributes refine
  local slices=()
  [ -n "$3" ] && slices=(--slices "$3")
  build/vistf --quiet rules learn "$1" --labels "$2" "${slices[@]}" --attributes "$4" -o "$out/r.json" --report "$out/l.json"
  build/vistf --quiet rules apply "$1" --rules "$out/r.json" --labels "$2" "${slices[@]}" --refine "$5" -o "$out/t.nii.gz" --report "$out/a.json"
  /usr/bin/python3 -c "import json; l=json.load(open('$out/l.json')); a=json.load(open('$out/a.json'));
print(f\"  {'$4':18s} {'$5':8s} Dice {a['dice']:.3f} (P {a['precision']:.3f}, R {a['recall']:.3f})  baseline {a['baseline']['dice']:.3f}  rules {len(l['selected_rules'])}/{l['candidates']}  t={a['threshold']} sel2d={a['sel2d']}  learn {l['timings_s']['total']:.2f} s\")"
}
echo "== ch2 brain, slices at 25/50/75% of the brain"
for a in int int,gmag,std int,gmag,std,size; do for m in template thesis learned; do dice $t/ch2.nii.gz $t/ch2bet.nii.gz "" $a $m; done; done
data=../shared/data/mr/pyradiomics
if [ -d "$data" ]; then
  echo "== brain1 tumour, slices 15,16 (its two largest)"
  for a in std int,gmag,std,size; do for m in template thesis learned; do dice $data/brain1_image.nrrd $data/brain1_label.nrrd 15,16 $a $m; done; done
fi
for a in int int,gmag,std,size; do
  echo "== ch2 learn timings and GA, attributes $a"
  build/bench/rules_bench $t/ch2.nii.gz $t/ch2bet.nii.gz --attributes $a --repeats 5 --dump-samples "$out/ch2_samples.npy"
  /usr/bin/python3 bench/rules_ga_deap.py "$out/ch2_samples.npy" --repeats 3
done

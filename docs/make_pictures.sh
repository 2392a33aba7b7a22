#!/usr/bin/env bash
# Makes the README's pictures (docs/*.png) with vistf itself: the main job's TF on the
# embedded default and its diagnostics, the Fig. 3.4-style comparison on the Engine CT, and
# an auto-TF in vistf beside the same TF exported to VTK, and the cluster overview's two styles.
# Run after scripts/setup.sh; the comparison and the attention overlay need ../shared. The
# overlay is shrunk to 320 pixels wide: on the full photograph it is 1 MB as PNG.
set -euo pipefail
cd "$(dirname "$0")/.."
work=build/docs
mkdir -p "$work"
ch2=/usr/share/mricron/templates/ch2.nii.gz
build/vistf --quiet auto-tf "$ch2" -o "$work/ch2_tf.json" >/dev/null
build/vistf --quiet render "$ch2" --tf "$work/ch2_tf.json" --size 320x320 -o docs/ch2_auto_tf.png >/dev/null
for d in histogram visibility convergence; do cp "$work/ch2_tf_$d.png" "docs/ch2_$d.png"; done
build/vistf --quiet auto-tf --compare ../shared/data/ct/engine.nii.gz --tile 160 -o docs/engine_compare.png >/dev/null
osie=../shared/attention/osie
build/vistf --quiet attention fixmap --fixations "$osie/osie_fixations_1001-1011.csv" --image "$osie/1001.jpg" -o "$work/osie1001_map.png" \
  --overlay docs/osie1001_attention.png --overlay-width 320 >/dev/null
# One auto-TF on the totalseg CT by vistf beside the same TF in VTK 9.1 from the exported .vti
# and .vp (tests/interop/vtk_agreement.py; Debian's python3-vtk9 under xvfb-run).
xvfb-run -a /usr/bin/python3 tests/interop/vtk_agreement.py --vistf build/vistf --workdir "$work/vtk_compare" \
  --picture docs/ct_vtk_compare.png >/dev/null
# The cluster overview's two styles on ch2 and the engine CT (bench/overview_styles.py).
/usr/bin/python3 bench/overview_styles.py --build build --picture docs/cluster_overview.png >/dev/null
ls -la docs/*.png

"""The cluster overview's two styles (issue 35) on ch2 and the engine CT: eq. 4.11's opacities
against those balanced by visibility. Prints BENCHMARKS.md's table (the share of clusters with
at least 1% of the overview's visibility, D_JS to the target, times) for eq411, the visibility style (uniform importance, the default) and
the visibility style with --importance size, and writes docs/cluster_overview.png, the six
overviews labelled.

usage: /usr/bin/python3 bench/overview_styles.py [--build build] [--picture docs/cluster_overview.png]
Run with VK_DRIVER_FILES pointing at lavapipe for this machine's numbers."""
import argparse
import json
import pathlib
import subprocess
import tempfile

import matplotlib

matplotlib.use("Agg")
import matplotlib.image as mpimg  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402

ROOT = pathlib.Path(__file__).resolve().parents[1]
VOLUMES = {"ch2 (MR head)": pathlib.Path("/usr/share/mricron/templates/ch2.nii.gz"),
           "engine CT": ROOT.parent / "shared/data/ct/engine.nii.gz"}
# Style name -> (the CLI's options, the picture's title).
STYLES = {"eq411": (["--overview", "eq411"], "eq. 4.11 (thesis)"),
          "visibility": (["--overview", "visibility"], "by visibility (default)"),
          "visibility, size": (["--overview", "visibility", "--importance", "size"], "by visibility, --importance size")}


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--build", default="build")
    p.add_argument("--picture", default="docs/cluster_overview.png")
    a = p.parse_args()
    cli = pathlib.Path(a.build) / "vistf"
    rows, pictures = [], {}
    with tempfile.TemporaryDirectory() as tmp:
        tmp = pathlib.Path(tmp)
        for name, volume in VOLUMES.items():
            for style, (options, _) in STYLES.items():
                stem = tmp / f"{volume.stem.split('.')[0]}_{style.replace(', ', '_')}"
                subprocess.run([cli, "--quiet", "cluster", volume, "-o", f"{stem}.json", "--overview", f"{stem}.png", *options,
                                "--size", "320x320", "--report", f"{stem}_report.json"], check=True)
                r = json.loads(pathlib.Path(f"{stem}_report.json").read_text())
                o, k = r["overview"], len(r["clusters"])
                rows.append(f"| {name} | {style} | {k} | {o['clusters_above_1_percent']} ({o['clusters_above_1_percent'] / k:.0%}) | "
                            f"{o['js_divergence_before']:.3f} | {o['js_divergence_after']:.3f} | {r['timings_s']['overview']:.1f} s | {r['timings_s']['total']:.1f} s |")
                pictures[(name, style)] = mpimg.imread(f"{stem}.png")
    print("| volume | style | clusters | clusters with >= 1% of the visibility | D_JS, eq. 4.11's opacities | D_JS, shown | overview step | whole run |")
    print("|---|---|---|---|---|---|---|---|")
    print("\n".join(rows))
    fig, axes = plt.subplots(2, 3, figsize=(9.6, 7.2), dpi=100)
    for i, name in enumerate(VOLUMES):
        for j, style in enumerate(STYLES):
            ax = axes[i][j]
            ax.imshow(pictures[(name, style)])
            ax.set_title(f"{name}: {STYLES[style][1]}", fontsize=8)
            ax.axis("off")
    fig.suptitle("vistf cluster --overview: every cluster in its colour", fontsize=10)
    fig.tight_layout(h_pad=2.0)  # room for the second row's titles
    fig.savefig(a.picture, facecolor="white")
    print(f"wrote {a.picture}")


if __name__ == "__main__":
    main()

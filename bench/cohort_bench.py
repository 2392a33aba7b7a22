"""Cohort throughput (issue 34): 20 studies made from the shared volumes (ten volumes, targets
int and gmag) through `python3 -m vistf.cohort`'s run_cohort on a LocalCluster of 1 and then 2
workers, each into a fresh OUTDIR; then the second run over the same manifest (nothing to do).
Prints BENCHMARKS.md's table.

usage: VK_DRIVER_FILES=... PYTHONPATH=build/python /usr/bin/python3 bench/cohort_bench.py [--workers 1,2]"""
import argparse
import csv
import pathlib
import statistics
import tempfile
import time

from vistf.cohort import run_cohort

DATA = pathlib.Path(__file__).resolve().parents[2] / "shared" / "data"
VOLUMES = ["sim/fuel.nii.gz", "sim/neghip.slc", "sim/hydrogen.vti", "mr/monai/anatomical.nii", "mr/pyradiomics/breast1_image.nrrd",
           "mr/pyradiomics/brain1_image.nrrd", "ct/headsq/quarter.nhdr", "ct/tooth.nrrd", "ct/totalseg/example_ct_sm.nii.gz", "ct/engine.nii.gz"]


def write_manifest(path: pathlib.Path) -> int:
    with path.open("w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["study", "path", "target"])
        for v in VOLUMES:
            for target in ("int", "gmag"):
                w.writerow([f"{pathlib.Path(v).name.split('.')[0]}-{target}", DATA / v, target])
    return 2 * len(VOLUMES)


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--workers", default="1,2")
    a = p.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        tmp = pathlib.Path(tmp)
        n = write_manifest(tmp / "cohort.csv")
        print(f"{n} studies; 2-core machine, lavapipe")
        print("| workers | wall time | studies per minute | speed-up | median study | second run |\n|---|---|---|---|---|---|")
        base = None
        for workers in map(int, a.workers.split(",")):
            out = tmp / f"out{workers}"
            t = time.perf_counter()
            rows = run_cohort(tmp / "cohort.csv", out, workers=workers, quiet=True, dashboard_address=":0")
            wall = time.perf_counter() - t
            assert all(r["status"] == "ok" for r in rows), [r for r in rows if r["status"] != "ok"]
            t = time.perf_counter()
            again = run_cohort(tmp / "cohort.csv", out, workers=workers, quiet=True, dashboard_address=":0")
            rerun = time.perf_counter() - t
            assert all(r["reused"] == "yes" for r in again), "the second run should reuse every study"
            base = base or wall
            median = statistics.median(float(r["seconds"]) for r in rows)
            print(f"| {workers} | {wall:.1f} s | {60 * n / wall:.1f} | {base / wall:.2f} | {median:.1f} s | {rerun:.1f} s |")


if __name__ == "__main__":
    main()

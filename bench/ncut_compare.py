#!/usr/bin/python3
"""Normalized cut beside its peers, in one run (issue 4): vistf ncut, SciPy's eigsh on the
same normalised matrix, and scikit-learn's SpectralClustering (affinity precomputed from
the same W, assign_labels="discretize"). Reports the adjusted Rand index between vistf's
and scikit-learn's labels, both Ncut values, and timings.

  bench/ncut_compare.py [MAP.npy] [--k 10 55] [--radius 1]
Without MAP, makes the 256x256 log IGM histogram of ../shared/data/ct/engine.nii.gz with
build/vistf igm-histogram. Needs Debian's python3-scipy and python3-sklearn.
"""
import argparse, json, os, subprocess, sys, tempfile, time
import numpy as np
import scipy.sparse as sp

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from ncut_graph import affinity, ncut_value  # noqa: E402
from scipy.sparse.linalg import eigsh
from sklearn.cluster import SpectralClustering
from sklearn.metrics import adjusted_rand_score

ap = argparse.ArgumentParser()
ap.add_argument("map", nargs="?")
ap.add_argument("--k", type=int, nargs="+", default=[10, 55])
ap.add_argument("--radius", type=float, default=1.0)
ap.add_argument("--vistf", default="build/vistf")
args = ap.parse_args()
tmp = tempfile.mkdtemp()
if args.map is None:
    args.map = os.path.join(tmp, "engine_igm.npy")
    subprocess.run([args.vistf, "igm-histogram", "../shared/data/ct/engine.nii.gz", "-o", args.map], check=True, stdout=subprocess.DEVNULL)
f = np.load(args.map).astype(np.float64)
h, w = f.shape


sigma_i = 0.1 * (f.max() - f.min())
W = affinity(f, args.radius, sigma_i=sigma_i)
d = np.asarray(W.sum(axis=1)).ravel()
Dm = sp.diags(1 / np.sqrt(np.maximum(d, 1e-12)))
M = Dm @ W @ Dm
print(f"map {args.map}: {w}x{h}, radius {args.radius}, sigma_i {sigma_i:.4g}, {W.nnz} edges")
results = []
# vistf first, for every k: OpenBLAS threads keep spinning for a while after SciPy and
# scikit-learn calls, which would steal the cores from a vistf run that follows them.
for k in args.k:
    subprocess.run([args.vistf, "ncut", args.map, "--k", str(k), "--radius", str(args.radius), "-o", os.path.join(tmp, f"labels{k}.png"),
                    "--report", os.path.join(tmp, f"r{k}.json")], check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
for k in args.k:
    r = json.load(open(os.path.join(tmp, f"r{k}.json")))
    ours = np.loadtxt(os.path.join(tmp, f"labels{k}.csv"), delimiter=",", dtype=int).ravel()
    ours_t = r["timings_s"]["eigen"] + r["timings_s"]["discretize"]
    t0 = time.perf_counter()
    eigsh(M, k=k, which="LA", tol=1e-3)  # the tolerance vistf uses
    eigsh_t = time.perf_counter() - t0
    t0 = time.perf_counter()
    eigsh(M, k=k, which="LA")  # SciPy's default: machine precision
    eigsh0_t = time.perf_counter() - t0
    t0 = time.perf_counter()
    theirs = SpectralClustering(n_clusters=k, affinity="precomputed", assign_labels="discretize", random_state=0,
                                eigen_solver="arpack").fit_predict(W)
    sk_t = time.perf_counter() - t0
    row = dict(k=k, vistf_s=ours_t, eigsh_s=eigsh_t, sklearn_s=sk_t, ari=adjusted_rand_score(theirs, ours),
               ncut_vistf=ncut_value(W, ours), ncut_sklearn=ncut_value(W, theirs))
    results.append(row)
    print(f"k={k:3d}: vistf {ours_t:6.2f} s (eigen+discretize) | eigsh tol 1e-3 {eigsh_t:6.2f} s ({eigsh_t / ours_t:5.1f}x), "
          f"default tol {eigsh0_t:6.2f} s ({eigsh0_t / ours_t:5.1f}x) | "
          f"sklearn {sk_t:6.2f} s ({sk_t / ours_t:5.1f}x) | ARI {row['ari']:.3f} | "
          f"Ncut vistf {row['ncut_vistf']:.4f}, sklearn {row['ncut_sklearn']:.4f}", flush=True)

#!/usr/bin/python3
"""Normalized cut beside its peers, in one run (issue 4): vistf ncut, SciPy's eigsh on the
same normalised matrix, and scikit-learn's SpectralClustering (affinity precomputed from
the same W, assign_labels="discretize"). Reports the adjusted Rand index between vistf's
and scikit-learn's labels, both Ncut values, and timings.

  bench/ncut_compare.py [MAP.npy] [--k 10 55] [--radius 1]
Without MAP, makes the 256x256 log IGM histogram of ../shared/data/ct/engine.nii.gz with
build/vistf igm-histogram. Needs Debian's python3-scipy and python3-sklearn.
"""
import argparse, json, os, subprocess, tempfile, time
import numpy as np
import scipy.sparse as sp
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


def affinity(f, r, sigma_i, sigma_x):
    """The same graph as vistf: pixels at 0 < distance <= r, Gaussian in value and distance."""
    idx = np.arange(h * w).reshape(h, w)
    rows, cols, vals = [], [], []
    ri = int(np.floor(r))
    for dy in range(-ri, ri + 1):
        for dx in range(-ri, ri + 1):
            d2 = dx * dx + dy * dy
            if d2 == 0 or d2 > r * r:
                continue
            y0, y1 = max(0, -dy), min(h, h - dy)
            x0, x1 = max(0, -dx), min(w, w - dx)
            a = idx[y0:y1, x0:x1].ravel()
            b = idx[y0 + dy:y1 + dy, x0 + dx:x1 + dx].ravel()
            df = f[y0:y1, x0:x1].ravel() - f[y0 + dy:y1 + dy, x0 + dx:x1 + dx].ravel()
            rows.append(a); cols.append(b)
            vals.append(np.exp(-df * df / sigma_i ** 2) * np.exp(-d2 / sigma_x ** 2))
    return sp.csr_matrix((np.concatenate(vals), (np.concatenate(rows), np.concatenate(cols))), shape=(h * w, h * w))


def ncut_value(W, labels):
    labels = np.asarray(labels).ravel()
    total = 0.0
    deg = np.asarray(W.sum(axis=1)).ravel()
    for s in np.unique(labels):
        m = labels == s
        assoc = deg[m].sum()
        within = W[m][:, m].sum()
        total += (assoc - within) / assoc if assoc > 0 else 0
    return total


sigma_i = 0.1 * (f.max() - f.min())
W = affinity(f, args.radius, sigma_i, args.radius)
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

#!/usr/bin/python3
"""Normalized cut at scale (issue 17): vistf ncut on wide affinity radii and many segments,
beside SciPy's eigsh and scikit-learn's discretisation on the identical graph, in one run.

  bench/ncut_scale.py [--maps engine engine-masked tooth tooth-masked ridges]
                      [--radii 1 5 10] [--k 10 35 55] [--json OUT.json] [--sklearn-check]

Maps: the 256x256 log IGM histograms of ../shared/data/ct/engine.nii.gz and ct/tooth.nrrd
(made with build/vistf igm-histogram), each also with its empty bins masked out, and a smooth
synthetic 256x256 map with ridges (a stand-in for a SOM U-matrix until the clustering issue
lands). Per map and radius R, W is built here with vistf's definition (pixels at
0 < distance <= R, no self-loops, w = exp(-df^2 / sigma_i^2) exp(-d^2 / sigma_x^2), sigma_i =
0.1 x value range, sigma_x = R).

Per case:
  vistf      eigen + discretisation (+ its refinement) from the report, eigen_method, peak memory
  eigsh      eigsh(D^-1/2 W D^-1/2, k, which="LA", tol=1e-3): vistf's tolerance
  sklearn    scikit-learn's discretize() (what SpectralClustering(affinity="precomputed",
             assign_labels="discretize", random_state=0) runs after its embedding) on the
             eigsh vectors scaled as sklearn's spectral_embedding scales them. Its own
             embedding (arpack shift-invert at machine precision) takes minutes per case;
             --sklearn-check runs the full SpectralClustering once (engine, R = 5, k = 10)
             and prints the agreement with the proxy.
  Ncut       of vistf's and of sklearn's labels, both on the W built here, and how many of
             the k segments hold any volume (empty segments, or ones of isolated nodes only,
             add nothing to Ncut: such a labeling solved an easier, smaller cut).
vistf runs first for every k of a (map, R): OpenBLAS threads keep spinning after SciPy calls.
Needs Debian's python3-scipy and python3-sklearn (bench/need_packages.sh).
"""
import argparse, json, os, subprocess, sys, tempfile, time
import numpy as np
import scipy.sparse as sp
from scipy.sparse.linalg import eigsh
from sklearn.cluster._spectral import discretize
from sklearn.metrics import adjusted_rand_score

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from ncut_graph import affinity, ncut_value  # noqa: E402

ap = argparse.ArgumentParser()
ap.add_argument("--maps", nargs="+", default=["engine", "engine-masked", "tooth", "tooth-masked", "ridges"])
ap.add_argument("--radii", type=float, nargs="+", default=[1, 5, 10])
ap.add_argument("--k", type=int, nargs="+", default=[10, 35, 55])
ap.add_argument("--vistf", default="build/vistf")
ap.add_argument("--shared", default="../shared/data")
ap.add_argument("--json")
ap.add_argument("--sklearn-check", action="store_true")
args = ap.parse_args()
tmp = tempfile.mkdtemp()


def ridge_map(seed=0, n=256):
    """Smooth bumps plus ridges along the Voronoi edges of 40 random sites, with noise: the
    look of a SOM U-matrix (low inside clusters, high between them)."""
    rng = np.random.default_rng(seed)
    y, x = np.mgrid[0:n, 0:n].astype(float)
    sites = rng.uniform(0, n, size=(40, 2))
    d = np.sort(np.hypot(x[..., None] - sites[:, 0], y[..., None] - sites[:, 1]), axis=-1)
    ridges = np.exp(-((d[..., 1] - d[..., 0]) / 3.0) ** 2)
    bumps = 0.3 * np.sin(x / 23.0) * np.cos(y / 31.0)
    return (ridges + bumps + 0.05 * rng.standard_normal((n, n))).astype(np.float32)


def make_map(name):
    """(map.npy path, mask.npy path or None)"""
    base = name.replace("-masked", "")
    path = os.path.join(tmp, base + ".npy")
    if not os.path.exists(path):
        if base == "ridges":
            np.save(path, ridge_map())
        else:
            src = {"engine": "ct/engine.nii.gz", "tooth": "ct/tooth.nrrd"}[base]
            subprocess.run([args.vistf, "--quiet", "igm-histogram", os.path.join(args.shared, src), "-o", path], check=True)
    if not name.endswith("-masked"):
        return path, None
    mask = os.path.join(tmp, base + "_mask.npy")
    np.save(mask, (np.load(path) > 0).astype(np.float32))  # log(1 + count) > 0: populated bins
    return path, mask


def segments_with_volume(W, labels):
    """Segments that hold graph volume: an empty one, or one of only isolated (degree-0)
    nodes, adds nothing to Ncut, so a labeling with fewer of them than k is an easier cut."""
    deg = np.asarray(W.sum(axis=1)).ravel()
    return int(np.count_nonzero(np.bincount(labels, weights=deg) > 0))


def sklearn_labels(vecs, d):
    """scikit-learn's SpectralClustering after its embedding: spectral_embedding scales the
    eigenvectors of the normalised Laplacian by D^-1/2 and fixes their signs, then discretize."""
    emb = vecs / np.sqrt(np.maximum(d, 1e-12))[:, None]
    signs = np.sign(emb[np.abs(emb).argmax(axis=0), range(emb.shape[1])])
    return discretize(emb * signs, random_state=0)


rows_out = []
for name in args.maps:
    map_path, mask_path = make_map(name)
    f = np.load(map_path).astype(np.float64)
    valid = np.isfinite(f) & ((np.load(mask_path) > 0) if mask_path else True)
    for r in args.radii:
        W = affinity(f, r, valid)
        d = np.asarray(W.sum(axis=1)).ravel()
        Dm = sp.diags(1 / np.sqrt(np.maximum(d, 1e-12)))
        M = (Dm @ W @ Dm).tocsr()
        print(f"{name}, R = {r:g}: {W.shape[0]} nodes, {W.nnz} edges", flush=True)
        reports = {}
        for k in args.k:
            out = os.path.join(tmp, f"l_{name}_{r:g}_{k}.png")
            cmd = [args.vistf, "--quiet", "ncut", map_path, "--k", str(k), "--radius", str(r), "-o", out, "--report", out + ".json"]
            if mask_path:
                cmd += ["--mask", mask_path]
            subprocess.run(cmd, check=True)
            labels = np.loadtxt(out.replace(".png", ".csv"), delimiter=",", dtype=int).ravel()
            reports[k] = (json.load(open(out + ".json")), labels[valid.ravel()])
        for k in args.k:
            rep, ours = reports[k]
            t = rep["timings_s"]
            ours_t = t["eigen"] + t["discretize"] + t.get("refine", 0)
            t0 = time.perf_counter()
            _, vecs = eigsh(M, k=k, which="LA", tol=1e-3, v0=np.ones(M.shape[0]))
            eigsh_t = time.perf_counter() - t0
            theirs = sklearn_labels(vecs, d)
            row = dict(map=name, radius=r, k=k, nodes=W.shape[0], edges=int(W.nnz), eigen_method=rep["eigen_method"],
                       vistf_eigen_s=t["eigen"], vistf_discretize_s=t["discretize"], vistf_refine_s=t.get("refine", 0),
                       vistf_s=ours_t, vistf_peak_mb=rep["peak_memory_bytes"] / 2**20,
                       vistf_rss_mb=rep.get("process_peak_rss_bytes", 0) / 2**20, eigen_residual=rep["eigen_residual"],
                       eigsh_s=eigsh_t, speedup=eigsh_t / ours_t, ncut_vistf=ncut_value(W, ours), ncut_sklearn=ncut_value(W, theirs),
                       ari=adjusted_rand_score(theirs, ours), segments_vistf=segments_with_volume(W, ours),
                       segments_sklearn=segments_with_volume(W, theirs))
            row["ncut_ratio"] = row["ncut_vistf"] / row["ncut_sklearn"] if row["ncut_sklearn"] > 0 else float("nan")
            rows_out.append(row)
            print(f"  k={k:3d} {row['eigen_method']:>12}: vistf {ours_t:6.2f} s (eigen {t['eigen']:.2f}, discretize "
                  f"{t['discretize']:.2f}, refine {t.get('refine', 0):.2f}; {row['vistf_peak_mb']:.0f} MB, RSS {row['vistf_rss_mb']:.0f} MB) | eigsh {eigsh_t:6.2f} s "
                  f"({row['speedup']:5.1f}x) | Ncut vistf {row['ncut_vistf']:.4f} sklearn {row['ncut_sklearn']:.4f} "
                  f"({100 * (row['ncut_ratio'] - 1):+.1f}%) ARI {row['ari']:.2f} | segments with volume {row['segments_vistf']}, "
                  f"{row['segments_sklearn']}", flush=True)
        del W, M

if args.sklearn_check:
    from sklearn.cluster import SpectralClustering
    map_path, _ = make_map("engine")
    f = np.load(map_path).astype(np.float64)
    W = affinity(f, 5)
    d = np.asarray(W.sum(axis=1)).ravel()
    Dm = sp.diags(1 / np.sqrt(d))
    t0 = time.perf_counter()
    full = SpectralClustering(n_clusters=10, affinity="precomputed", assign_labels="discretize", random_state=0,
                              eigen_solver="arpack", eigen_tol=1e-3).fit_predict(W)
    full_t = time.perf_counter() - t0
    _, vecs = eigsh((Dm @ W @ Dm).tocsr(), k=10, which="LA", tol=1e-3, v0=np.ones(W.shape[0]))
    proxy = sklearn_labels(vecs, d)
    print(f"sklearn check (engine, R = 5, k = 10): SpectralClustering {full_t:.1f} s, Ncut {ncut_value(W, full):.4f}; "
          f"proxy Ncut {ncut_value(W, proxy):.4f}; ARI(full, proxy) {adjusted_rand_score(full, proxy):.3f}")

if args.json:
    json.dump(rows_out, open(args.json, "w"), indent=1)

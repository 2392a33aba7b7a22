#!/usr/bin/python3
"""NumPy peer of bench/visibility_bench.cpp: the same visibility step on the same inputs
(levels, gradient magnitudes, corrected opacity table, target q written by vistf), vectorised
over all rays of a view: 6 orthographic axis views with one ray through each voxel column,
samples every 0.5 voxel, linear interpolation between the two slices a sample lies between
(trilinear on these rays), the 256 x 16 bins, front-to-back compositing, vis(b) and e(b) by
np.bincount, then the diagonal Newton update. Prints JSON with the median step time and the
JS divergence between its first distribution and the GPU's (other ray positions, so close,
not equal).  Usage: visibility_numpy.py DIR [REPEATS]"""
import json
import sys
import time

import numpy as np


def load(d):
    meta = json.load(open(d + "/vistf.json"))
    nx, ny, nz = meta["dims"]
    levels = np.fromfile(d + "/levels.u16", dtype=np.uint16).reshape(nz, ny, nx).astype(np.float32)
    gmag = np.fromfile(d + "/gmag.u8", dtype=np.uint8).reshape(nz, ny, nx).astype(np.float32) / 255.0
    alpha = np.fromfile(d + "/opacity_corrected.f32", dtype=np.float32)
    q = np.fromfile(d + "/q.f64")
    p_gpu = np.fromfile(d + "/p_gpu.f64")
    return meta, levels, gmag, alpha, q, p_gpu


def views(volume):
    """The six axis views as arrays with the ray axis first, front to back."""
    out = []
    for axis in range(3):
        v = np.moveaxis(volume, 2 - axis, 0)  # (z, y, x) storage: x is array axis 2
        out += [v, v[::-1]]
    return out


def visibility(levels_views, gmag_views, alpha, scale, offset):
    vis = np.zeros(alpha.size)
    e = np.zeros(alpha.size)
    for lv, gv in zip(levels_views, gmag_views):
        n = lv.shape[0]
        T = np.ones(lv.shape[1:], dtype=np.float32)
        for k in range(2 * n - 1):
            z = 0.5 * k
            z0 = int(z)
            z1 = min(z0 + 1, n - 1)
            f = z - z0
            level = (1 - f) * lv[z0] + f * lv[z1]
            g = (1 - f) * gv[z0] + f * gv[z1]
            bi = np.minimum((np.clip(level * scale + offset, 0, 1) * 256).astype(np.int32), 255)
            bg = np.minimum((g * 16).astype(np.int32), 15)
            b = (bi + 256 * bg).ravel()
            a = alpha[b]
            t = T.ravel()
            c = t * a
            vis += np.bincount(b, weights=c, minlength=alpha.size)
            e += np.bincount(b, weights=t, minlength=alpha.size)
            T = (t - c).reshape(T.shape)
    return vis, e


def newton(alpha, vis, e, q, step=0.05, alpha_min=1e-4):
    total = vis.sum()
    p = vis / total
    dp = e / total * (1 - p)
    pi = np.maximum(p, 1e-300)
    with np.errstate(divide="ignore", invalid="ignore"):
        g = 0.5 * np.log2(2 * pi / (pi + q)) * dp
        h = q / (2 * np.log(2) * pi * (pi + q)) * dp * dp
        move = np.where(h > 0, np.clip(g / h, -step, step), 0)
    out = np.clip(alpha - move, alpha_min, 1)
    return np.where(q > 0, out, 0).astype(np.float32)


def js(p, q):
    m = 0.5 * (p + q)
    with np.errstate(divide="ignore", invalid="ignore"):
        a = np.where(p > 0, p * np.log2(p / m), 0).sum()
        b = np.where(q > 0, q * np.log2(q / m), 0).sum()
    return 0.5 * (a + b)


def main():
    d = sys.argv[1]
    repeats = int(sys.argv[2]) if len(sys.argv) > 2 else 3
    meta, levels, gmag, alpha, q, p_gpu = load(d)
    scale, offset = meta["intensity_map"]
    lv, gv = views(levels), views(gmag)
    times = []
    first = None
    for _ in range(repeats):
        t0 = time.perf_counter()
        vis, e = visibility(lv, gv, alpha, scale, offset)
        newton(alpha, vis, e, q)
        times.append(time.perf_counter() - t0)
        if first is None:
            first = vis / vis.sum()
    times.sort()
    print(json.dumps({"numpy": np.__version__, "step_median_s": times[len(times) // 2], "step_min_s": times[0], "runs": repeats,
                      "js_divergence_numpy_vs_gpu_first_distribution": float(js(first, p_gpu))}, indent=2))


if __name__ == "__main__":
    main()

#!/usr/bin/python3
"""Peers of vistf's two-level clustering, timed on the same inputs:
  som       a NumPy batch SOM with vistf's map size, PCA start and sigma schedule
            (sigma(e) = sigma0 exp(-e log(sigma0) / T), sigma0 = sqrt(2) m, e = 1..T) on the
            very sample vistf trained on (cluster_bench --dump-sample);
  features  SciPy / scikit-image local statistics of a volume: gradient magnitude, second
            derivative along the gradient, and the 5x5x5 neighbourhood's mean, standard
            deviation, skewness, kurtosis (uniform filters of x, x^2, x^3, x^4) and entropy
            (skimage.filters.rank.entropy over the same cube, 32 grey levels).
Prints one JSON object of medians. Usage: cluster_peers.py SAMPLE.npy VOLUME [--repeats N]
"""
import json, sys, time
import numpy as np


def batch_som(x, m=256, epochs=10):
    n, d = x.shape
    mean = x.mean(0)
    lam, vec = np.linalg.eigh(np.cov((x - mean).T, bias=True))
    a1 = vec[:, -1] * np.sqrt(max(lam[-1], 0))
    a2 = vec[:, -2] * np.sqrt(max(lam[-2], 0)) if d > 1 else np.zeros(d)
    u = 2 * (2 * np.arange(m) / (m - 1) - 1)
    w = (mean + u[None, :, None] * a1 + u[:, None, None] * a2).reshape(m * m, d)
    s0 = np.sqrt(2) * m
    grid = np.arange(m)
    x32 = x.astype(np.float32)
    for e in range(1, epochs + 1):
        sigma = s0 * np.exp(-e * np.log(s0) / epochs)
        w32 = w.astype(np.float32)
        ww = (w32 * w32).sum(1)
        bmu = np.empty(n, dtype=np.int64)
        for b in range(0, n, 32):  # float32 chunks of 32 x m^2: the fastest of 32..4096 measured here
            bmu[b:b + 32] = np.argmin(ww[None, :] - 2 * (x32[b:b + 32] @ w32.T), axis=1)
        acc = np.zeros((m * m, d + 1))
        np.add.at(acc, bmu, np.hstack([x, np.ones((n, 1))]))
        g = np.exp(-0.5 * (grid[:, None] - grid[None, :]) ** 2 / sigma ** 2)
        acc = (g @ acc.reshape(m, m * (d + 1))).reshape(m, m, d + 1)          # along rows
        acc = np.matmul(g, acc.transpose(1, 0, 2).reshape(m, m * (d + 1)))   # along columns
        acc = acc.reshape(m, m, d + 1).transpose(1, 0, 2).reshape(m * m, d + 1)
        ok = acc[:, d] > 1e-12
        w[ok] = acc[ok, :d] / acc[ok, d:]
    return w


def local_features(v, spacing=(1, 1, 1)):
    from scipy import ndimage
    from skimage.filters import rank
    v = v.astype(np.float32)
    g = np.gradient(v, *spacing)
    gm = np.sqrt(sum(c * c for c in g))
    h = [np.gradient(c, *spacing) for c in g]
    q = sum(g[i] * h[i][j] * g[j] for i in range(3) for j in range(3))
    d2 = np.where(gm > 0, q / np.maximum(gm * gm, 1e-30), 0)
    m1 = ndimage.uniform_filter(v, 5, mode='nearest')
    m2 = ndimage.uniform_filter(v * v, 5, mode='nearest')
    m3 = ndimage.uniform_filter(v ** 3, 5, mode='nearest')
    m4 = ndimage.uniform_filter(v ** 4, 5, mode='nearest')
    var = np.maximum(m2 - m1 * m1, 0)
    sd = np.sqrt(var)
    skew = np.where(sd > 0, (m3 - 3 * m1 * m2 + 2 * m1 ** 3) / np.maximum(sd ** 3, 1e-30), 0)
    kurt = np.where(var > 0, (m4 - 4 * m1 * m3 + 6 * m1 * m1 * m2 - 3 * m1 ** 4) / np.maximum(var * var, 1e-30), 0)
    levels = np.clip(((v - v.min()) / max(v.max() - v.min(), 1e-30) * 32).astype(np.uint8), 0, 31)
    ent = rank.entropy(levels, np.ones((5, 5, 5), dtype=bool))
    return [gm, d2, m1, sd, skew, kurt, ent]


def read_nifti(path):
    """A NIfTI-1 volume (.nii or .nii.gz) as a NumPy array indexed [x, y, z]."""
    import gzip, struct
    raw = open(path, 'rb').read()
    if raw[:2] == b'\x1f\x8b':
        raw = gzip.decompress(raw)
    dims = struct.unpack_from('<8h', raw, 40)
    code = struct.unpack_from('<h', raw, 70)[0]
    offset = int(struct.unpack_from('<f', raw, 108)[0])
    dtype = {2: np.uint8, 4: np.int16, 8: np.int32, 16: np.float32, 64: np.float64, 256: np.int8, 512: np.uint16}[code]
    n = dims[1] * dims[2] * dims[3]
    return np.frombuffer(raw, dtype=dtype, count=n, offset=offset).reshape(dims[3], dims[2], dims[1]).transpose(2, 1, 0)


def median_time(f, repeats):
    t = []
    for _ in range(repeats):
        a = time.perf_counter()
        f()
        t.append(time.perf_counter() - a)
    return float(np.median(t)), t


def main():
    sample, volume = sys.argv[1], sys.argv[2]
    repeats = int(sys.argv[sys.argv.index('--repeats') + 1]) if '--repeats' in sys.argv else 3
    x = np.load(sample).astype(np.float64)
    v = read_nifti(volume)
    som_med, som_all = median_time(lambda: batch_som(x), repeats)
    feat_med, feat_all = median_time(lambda: local_features(v), repeats)
    print(json.dumps({'sample': list(x.shape), 'volume': list(v.shape), 'numpy_batch_som_s': som_med, 'numpy_batch_som_runs': som_all,
                      'scipy_local_features_s': feat_med, 'scipy_local_features_runs': feat_all}, indent=1))


if __name__ == '__main__':
    main()

#!/usr/bin/python3
"""Peers of bench/attention_bench.cpp, timed the same way on the same inputs (OSIE 1001):
OpenCV's saliency module (spectral residual and fine-grained, Debian's python3-opencv), a
NumPy implementation of the deterministic MIT metrics, and a NumPy FFT fixation map
(antonioGaussian as in the benchmark code). Prints JSON; checks the metric values against
vistf's when its JSON is given.  Usage: attention_peers.py OSIE_DIR [VISTF_JSON] [REPEATS]"""
import json
import sys
import time

import cv2
import numpy as np

EPS = np.finfo(float).eps


def timed(f, repeats):
    f()
    t = []
    for _ in range(repeats):
        a = time.perf_counter()
        f()
        t.append(time.perf_counter() - a)
    t.sort()
    return {"median_s": t[len(t) // 2], "min_s": t[0], "max_s": t[-1], "runs": len(t)}


def grey16(path):
    return cv2.imread(path, cv2.IMREAD_UNCHANGED).astype(float) / 65535.0


def minmax(s):
    r = s.max() - s.min()
    return (s - s.min()) / r if r > 0 else np.zeros_like(s)


def auc_judd(s, fix):
    s = minmax(s)
    th = np.sort(s[fix > 0])[::-1]
    n, N = th.size, s.size
    flat = np.sort(s.ravel())
    above = N - np.searchsorted(flat, th, side="left")
    tp = np.concatenate([[0], np.arange(1, n + 1) / n, [1]])
    fp = np.concatenate([[0], (above - np.arange(1, n + 1)) / (N - n), [1]])
    return float(np.trapz(tp, fp))


def nss(s, fix):
    z = (s - s.mean()) / s.std(ddof=1)
    return float(z[fix > 0].mean())


def cc(s, fc):
    a = (s - s.mean()) / s.std(ddof=1)
    b = (fc - fc.mean()) / fc.std(ddof=1)
    return float((a * b).sum() / np.sqrt((a * a).sum() * (b * b).sum()))


def sim(s, fc):
    a = minmax(s); a = a / a.sum()
    b = minmax(fc); b = b / b.sum()
    return float(np.minimum(a, b).sum())


def kl(s, fc):
    p = s / s.sum()
    q = fc / fc.sum()
    return float((q * np.log(EPS + q / (p + EPS))).sum())


def ig(s, fix, base):
    a = minmax(s); a = a / a.sum()
    b = minmax(base); b = b / b.sum()
    m = fix > 0
    return float((np.log2(EPS + a[m]) - np.log2(EPS + b[m])).mean())


def antonio_gaussian(img, fc=8.0):
    h, w = img.shape
    n = max(h, w)
    n += n % 2
    n = int(2 ** np.ceil(np.log2(n)))
    f = np.arange(n) - n / 2
    fx, fy = np.meshgrid(f, f)
    s = fc / np.sqrt(np.log(2))
    g = np.fft.fftshift(np.exp(-(fx ** 2 + fy ** 2) / s ** 2))
    out = np.real(np.fft.ifft2(np.fft.fft2(img, (n, n)) * g))
    return out[:h, :w]


def main():
    d = sys.argv[1]
    ref = json.load(open(sys.argv[2])) if len(sys.argv) > 2 else None
    repeats = int(sys.argv[3]) if len(sys.argv) > 3 else 15
    img = cv2.imread(d + "/1001.jpg")
    rows = np.loadtxt(d + "/osie_fixations_1001-1011.csv", delimiter=",", skiprows=1, dtype=str)
    rows = rows[rows[:, 0] == "1001.jpg"]
    h, w = img.shape[:2]
    fix = np.zeros((h, w))
    # MATLAB rounds halves away from zero; np.round would round them to even.
    xs = np.clip(np.floor(rows[:, 3].astype(float) + 0.5).astype(int), 1, w) - 1
    ys = np.clip(np.floor(rows[:, 4].astype(float) + 0.5).astype(int), 1, h) - 1
    fix[ys, xs] = 1
    fc = grey16(d + "/osie1001_fixmap_fc8.png")
    sal = grey16(d + "/osie1001_gbvs_ittikochmap_resized16.png")
    base = grey16(d + "/osie1001_cv_spectralresidual16.png")
    out = {"opencv": cv2.__version__, "numpy": np.__version__}
    sr = cv2.saliency.StaticSaliencySpectralResidual_create()
    fg = cv2.saliency.StaticSaliencyFineGrained_create()
    out["opencv_spectral_residual"] = timed(lambda: sr.computeSaliency(img), repeats)
    out["opencv_fine_grained"] = timed(lambda: fg.computeSaliency(img), repeats)
    values = {}

    def metrics():
        values.update(auc_judd=auc_judd(sal, fix), nss=nss(sal, fix), cc=cc(sal, fc), sim=sim(sal, fc), kl=kl(sal, fc), ig=ig(sal, fix, base))

    out["numpy_metrics"] = timed(metrics, repeats)
    out["metric_values"] = values
    subjects = rows[:, 1]

    def fixmap():
        count = np.zeros((h, w))
        for s in np.unique(subjects):
            b = np.zeros((h, w))
            m = subjects == s
            b[ys[m], xs[m]] = 1
            count += b
        return minmax(antonio_gaussian(count))

    out["numpy_fixation_map"] = timed(fixmap, repeats)
    out["numpy_fixation_map_max_abs_vs_reference"] = float(np.abs(fixmap() - fc).max())
    if ref:
        out["max_abs_metric_difference_vs_vistf"] = max(abs(values[k] - ref["metric_values"][k]) for k in values)
    print(json.dumps(out, indent=2))


if __name__ == "__main__":
    main()

"""vistf's normalized-cut graph and Ncut in NumPy/SciPy, for the benches that put vistf ncut
beside SciPy and scikit-learn on the identical W (bench/ncut_compare.py, bench/ncut_scale.py)."""
import numpy as np
import scipy.sparse as sp


def affinity(f, r, valid=None, sigma_i=None, sigma_x=None):
    """W over the valid pixels of the 2-D map f, as vistf builds it: pixels at
    0 < distance <= r (no self-loops), w = exp(-df^2 / sigma_i^2) exp(-d^2 / sigma_x^2);
    sigma_i defaults to 0.1 x the valid values' range, sigma_x to r. Nodes are the valid
    pixels in row-major order."""
    h, w = f.shape
    valid = np.isfinite(f) if valid is None else (valid & np.isfinite(f))
    node = -np.ones(h * w, dtype=np.int64)
    node[valid.ravel()] = np.arange(valid.sum())
    node = node.reshape(h, w)
    values = f[valid]
    sigma_i = sigma_i or 0.1 * (values.max() - values.min())
    sigma_x = sigma_x or r
    rows, cols, vals = [], [], []
    ri = int(np.floor(r))
    for dy in range(-ri, ri + 1):
        for dx in range(-ri, ri + 1):
            d2 = dx * dx + dy * dy
            if d2 == 0 or d2 > r * r:
                continue
            y0, y1 = max(0, -dy), min(h, h - dy)
            x0, x1 = max(0, -dx), min(w, w - dx)
            a = node[y0:y1, x0:x1].ravel()
            b = node[y0 + dy:y1 + dy, x0 + dx:x1 + dx].ravel()
            keep = (a >= 0) & (b >= 0)
            df = (f[y0:y1, x0:x1].ravel() - f[y0 + dy:y1 + dy, x0 + dx:x1 + dx].ravel())[keep]
            rows.append(a[keep].astype(np.int32))
            cols.append(b[keep].astype(np.int32))
            vals.append(np.exp(-df * df / sigma_i ** 2) * np.exp(-d2 / sigma_x ** 2))
    n = int(valid.sum())
    W = sp.csr_matrix((np.concatenate(vals), (np.concatenate(rows), np.concatenate(cols))), shape=(n, n))
    W.eliminate_zeros()
    return W


def ncut_value(W, labels):
    """Sum over segments A of cut(A, V - A) / assoc(A, V); segments without volume add 0."""
    labels = np.asarray(labels).ravel()
    coo = W.tocoo()
    k = labels.max() + 1
    assoc = np.bincount(labels[coo.row], weights=coo.data, minlength=k)
    same = labels[coo.row] == labels[coo.col]
    within = np.bincount(labels[coo.row][same], weights=coo.data[same], minlength=k)
    ok = assoc > 0
    return float(np.sum((assoc[ok] - within[ok]) / assoc[ok]))

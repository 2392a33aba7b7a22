"""Inputs and summary of bench/run_viewer_bench.sh.

write DIR:  DIR/engine256.nii (the Engine CT, 256x256x128, stretched to 256^3 by linear
            interpolation in z, so that the volume has the issue's size with real structure),
            DIR/path.json (open it; 120 drags of 6 px, one per frame, then 60 idle frames) and
            DIR/ui.json (no volume; 300 frames).
report DIR: reads the frame logs and prints medians and percentiles.
"""
import json, os, struct, sys, gzip

import numpy as np

SHARED = os.path.join(os.path.dirname(__file__), "..", "..", "shared", "data", "ct", "engine.nii.gz")


def read_engine():
    raw = gzip.open(SHARED, "rb").read()
    dims = struct.unpack_from("<8h", raw, 40)
    offset = int(struct.unpack_from("<f", raw, 108)[0])
    nx, ny, nz = dims[1], dims[2], dims[3]
    return np.frombuffer(raw, np.uint8, nx * ny * nz, offset).reshape(nz, ny, nx)


def write_nifti(path, vol):
    nz, ny, nx = vol.shape
    h = bytearray(348)
    struct.pack_into("<i", h, 0, 348)
    struct.pack_into("<8h", h, 40, 3, nx, ny, nz, 1, 1, 1, 1)
    struct.pack_into("<h", h, 70, 2)   # uint8
    struct.pack_into("<h", h, 72, 8)
    struct.pack_into("<8f", h, 76, 1, 1, 1, 1, 1, 1, 1, 1)
    struct.pack_into("<f", h, 108, 352)
    struct.pack_into("<f", h, 112, 1)  # scl_slope
    h[344:348] = b"n+1\0"
    with open(path, "wb") as f:
        f.write(bytes(h) + b"\0" * 4 + vol.astype(np.uint8).tobytes())


def write(out):
    v = read_engine().astype(np.float32)
    z = np.linspace(0, v.shape[0] - 1, 256)
    lo = np.floor(z).astype(int)
    hi = np.minimum(lo + 1, v.shape[0] - 1)
    w = (z - lo)[:, None, None]
    write_nifti(os.path.join(out, "engine256.nii"), np.rint(v[lo] * (1 - w) + v[hi] * w))
    vol = os.path.abspath(os.path.join(out, "engine256.nii"))
    path = [{"open": vol}, {"tf": "ct-bone"}, {"set": {"name": "show-slices", "value": False}}, {"frames": 5},
            {"set": {"name": "progressive", "value": True}}]
    path += [{"drag": {"dx": 6, "dy": 1 if i % 4 == 0 else 0}} for i in range(120)]
    path += [{"frames": 60}]
    json.dump(path, open(os.path.join(out, "path.json"), "w"))
    json.dump([{"panel": "view"}, {"frames": 300}], open(os.path.join(out, "ui.json"), "w"))


def report(out):
    path = json.load(open(os.path.join(out, "path_frames.json")))
    frames = path["frames"]
    coarse = [f for f in frames if f["kind"] == "coarse"]
    # The full frame after the camera's last move, and the time since the last coarse frame ended.
    last_coarse = max(i for i, f in enumerate(frames) if f["kind"] == "coarse")
    full = next(f for f in frames[last_coarse + 1:] if f["kind"] == "full")
    end_coarse = frames[last_coarse]["t_s"] + frames[last_coarse]["ms"] / 1000
    settle = full["t_s"] + full["ms"] / 1000 - end_coarse
    ms = np.array([f["ms"] for f in coarse])
    print(f"device: {path['device']}")
    print(f"coarse frames while moving: {len(coarse)}, median {np.median(ms):.1f} ms ({1000 / np.median(ms):.1f} frames/s), "
          f"p90 {np.percentile(ms, 90):.1f} ms, divisors {sorted(set(f['divisor'] for f in coarse))}")
    print(f"full frame {settle:.3f} s after the last move (its render {full['render_ms']:.0f} ms; the settle delay is 0.2 s)")
    ui = json.load(open(os.path.join(out, "ui_frames.json")))["frames"][20:]
    u = np.array([f["ms"] for f in ui])
    print(f"UI alone: median {np.median(u):.2f} ms ({1000 / np.median(u):.0f} frames/s), p90 {np.percentile(u, 90):.2f} ms")


if __name__ == "__main__":
    {"write": write, "report": report}[sys.argv[1]](sys.argv[2])

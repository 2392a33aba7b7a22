"""The files a study's input consists of, and one sha256 over their bytes.

A cohort reruns a study only when this hash (or a parameter) changes, so it covers every
file the reader takes: all files of a DICOM folder, the data files a detached NRRD or
MetaImage header names, the .img of an Analyze/NIfTI pair and the REC of a PAR.
"""

import hashlib
import os
from pathlib import Path

_CHUNK = 1 << 20


def _expand_pattern(parts: list) -> list:
    # "name%03d.raw min max step", as the NRRD and MetaIO specifications give it; inclusive.
    fmt, lo, hi, step = parts[0], int(parts[1]), int(parts[2]), int(parts[3])
    if step == 0:
        return []
    return [fmt % i for i in range(lo, hi + (1 if step > 0 else -1), step)]


def _header_lines(path: Path, limit: int = 1 << 16) -> list:
    with open(path, "rb") as f:
        head = f.read(limit)
    return head.decode("latin-1").splitlines()


def _nrrd_data_files(path: Path) -> list:
    lines = _header_lines(path)
    for i, line in enumerate(lines):
        if not line.strip():
            break  # the header ends at a blank line: attached data
        field, sep, value = line.partition(": ")
        if sep and field.strip().lower() in ("data file", "datafile"):
            parts = value.split()
            if parts and parts[0] == "LIST":
                return [l.strip() for l in lines[i + 1:] if l.strip()]
            return _expand_pattern(parts) if len(parts) >= 4 else [value.strip()]
    return []


def _metaimage_data_files(path: Path) -> list:
    lines = _header_lines(path)
    for i, line in enumerate(lines):
        key, sep, value = line.partition("=")
        if sep and key.strip().lower() == "elementdatafile":
            value = value.strip()
            parts = value.split()
            if value.lower() == "local":
                return []
            if parts and parts[0].lower() == "list":
                return [l.strip() for l in lines[i + 1:] if l.strip()]
            return _expand_pattern(parts) if len(parts) >= 4 and "%" in value else [value]
    return []


def _beside(path: Path, suffixes: tuple) -> list:
    stem = str(path)[: -len(path.suffix)]
    return [Path(stem + s) for s in suffixes if Path(stem + s).is_file()][:1]


def input_files(path) -> list:
    """The files of the input at `path`, main file first; OSError when `path` does not exist.

    Files a header names but that are missing are left out: the reader reports them."""
    path = Path(path)
    if path.is_dir():
        files = []
        for root, dirs, names in os.walk(path):
            dirs[:] = sorted(d for d in dirs if not d.startswith("."))
            files += [Path(root) / n for n in sorted(names) if not n.startswith(".")]
        return files
    if not path.is_file():
        raise FileNotFoundError(f"{path}: no such file or folder")
    name = path.name.lower()
    try:
        if name.endswith((".nhdr", ".nrrd")):
            named = _nrrd_data_files(path)
        elif name.endswith((".mhd", ".mha")):
            named = _metaimage_data_files(path)
        elif name.endswith(".hdr"):
            return [path] + _beside(path, (".img", ".IMG", ".img.gz"))
        elif name.endswith(".par"):
            return [path] + _beside(path, (".rec", ".REC"))
        else:
            named = []
    except (ValueError, TypeError, IndexError):
        named = []  # a malformed header: the reader says what is wrong with it
    data = [p if p.is_absolute() else path.parent / p for p in map(Path, named)]
    return [path] + [p for p in data if p.is_file() and p != path]


def input_sha256(path) -> str:
    """sha256 over the input's files: each file's name relative to the input's folder, its
    size and its bytes, so that renaming or reordering slices changes it too."""
    path = Path(path)
    base = path if path.is_dir() else path.parent
    h = hashlib.sha256()
    for f in input_files(path):
        rel = os.path.relpath(f, base).encode("utf-8", "surrogateescape")
        h.update(rel + b"\0" + str(f.stat().st_size).encode() + b"\0")
        with open(f, "rb") as src:
            while chunk := src.read(_CHUNK):
                h.update(chunk)
    return h.hexdigest()


def file_sha256(path) -> str:
    """sha256 of one file's bytes (a pipeline's RULES.json or TF.json)."""
    h = hashlib.sha256()
    with open(path, "rb") as src:
        while chunk := src.read(_CHUNK):
            h.update(chunk)
    return h.hexdigest()

"""The studies of a cohort: a CSV manifest (one row a study) or a folder of volumes.

A study is a name (its output folder), an input path (a volume file, or a folder of DICOM)
and the options its row sets. Unreadable inputs are not a manifest error: they become the
study's failure, so that one bad file does not stop a cohort.
"""

import csv
import os
from dataclasses import dataclass, field
from pathlib import Path

from .options import convert, option_name, unusable


class ManifestError(ValueError):
    """The manifest itself is unusable (a missing `path` column, an unknown column, a bad value, no rows)."""


@dataclass(frozen=True)
class Study:
    name: str
    path: Path                       # absolute
    options: dict = field(default_factory=dict)  # keyword form, converted


# Volume files by name; data files that headers name (.img, .raw, .REC, slices) are not studies.
VOLUME_SUFFIXES = (".nii", ".nii.gz", ".hdr", ".nrrd", ".nhdr", ".mha", ".mhd", ".mgh", ".mgz",
                   ".vti", ".slc", ".mnc", ".par")


def volume_suffix(name: str) -> str:
    """The volume suffix `name` ends with (case-insensitive), or ''."""
    lower = name.lower()
    return next((s for s in VOLUME_SUFFIXES if lower.endswith(s)), "")


def default_name(path: Path) -> str:
    """A study's name from its input: the file name less its volume suffix, or the folder name."""
    suffix = volume_suffix(path.name)
    return path.name[: len(path.name) - len(suffix)] if suffix and not path.is_dir() else path.name


def is_dicom_file(path: Path) -> bool:
    if path.name.lower().endswith(".dcm") or path.name.upper() == "DICOMDIR":
        return True
    try:
        with open(path, "rb") as f:
            head = f.read(132)
    except OSError:
        return False
    return len(head) == 132 and head[128:] == b"DICM"


def holds_dicom(folder: Path) -> bool:
    return any(p.is_file() and is_dicom_file(p) for p in sorted(folder.iterdir()))


def check_name(name: str, where: str) -> str:
    # A name is a folder under OUTDIR: no separators, and no leading dot (temp folders use one).
    if not name or name.startswith(".") or "/" in name or os.sep in name or "\0" in name or name == "summary.csv":
        raise ManifestError(f"{where}: study name '{name}' cannot be a folder name under OUTDIR")
    return name


def unique_names(paths_and_names, where_of) -> list:
    """Names for (path, explicit name or None) pairs: explicit ones kept (and checked for
    clashes), the others the input's stem, with -2, -3, ... where taken."""
    taken = {}
    for i, (_, name) in enumerate(paths_and_names):
        if name:
            check_name(name, where_of(i))
            if name in taken:
                raise ManifestError(f"{where_of(i)}: study name '{name}' is used twice")
            taken[name] = i
    names = []
    for i, (path, name) in enumerate(paths_and_names):
        if not name:
            stem = default_name(path)
            name, k = stem, 1
            while name in taken:
                k += 1
                name = f"{stem}-{k}"
            taken[name] = i
            check_name(name, where_of(i))
        names.append(name)
    return names


def read_csv(manifest: Path, pipeline: str, defaults: dict) -> list:
    """Studies of a CSV manifest; `defaults` (keyword form) apply where a row leaves a cell empty."""
    with open(manifest, newline="", encoding="utf-8-sig") as f:  # -sig: spreadsheets write a BOM
        rows = list(csv.reader(f))
    header_at = next((i for i, r in enumerate(rows) if any(c.strip() for c in r)), None)
    if header_at is None:
        raise ManifestError(f"{manifest}: empty manifest (it needs a header row with a 'path' column)")
    columns = [option_name(c) for c in rows[header_at]]
    if "path" not in columns:
        raise ManifestError(f"{manifest}: no 'path' column (columns: {', '.join(columns)})")
    for i, c in enumerate(columns):
        problem = None if c in ("path", "study", "") else unusable(c, pipeline, "column")
        if problem:
            raise ManifestError(f"{manifest}: {problem}; the columns are path, study and options")
        if c and c in columns[:i]:
            raise ManifestError(f"{manifest}: column '{c}' appears twice")
    entries = []  # (line, path, name, options)
    for line, row in enumerate(rows[header_at + 1:], start=header_at + 2):
        if not any(c.strip() for c in row):
            continue
        if len(row) > len(columns):
            raise ManifestError(f"{manifest} line {line}: {len(row)} cells for {len(columns)} columns")
        cells = dict(zip(columns, (c.strip() for c in row)))
        if not cells.get("path"):
            raise ManifestError(f"{manifest} line {line}: empty path")
        options = dict(defaults)
        for c, text in cells.items():
            if c == "" and text:  # a spreadsheet's trailing empty columns are harmless; values are not
                raise ManifestError(f"{manifest} line {line}: a value ('{text}') in a column without a name")
            if c not in ("path", "study", "") and text:
                try:
                    options[c] = convert(c, text, pipeline, f"{manifest} line {line}")
                except ValueError as e:
                    raise ManifestError(str(e)) from None
        path = Path(os.path.expanduser(cells["path"]))
        path = path if path.is_absolute() else manifest.parent / path
        entries.append((line, Path(os.path.abspath(path)), cells.get("study") or None, options))
    if not entries:
        raise ManifestError(f"{manifest}: no studies: the manifest has a header but no rows")
    names = unique_names([(p, n) for _, p, n, _ in entries], lambda i: f"{manifest} line {entries[i][0]}")
    return [Study(name, path, options) for name, (_, path, _, options) in zip(names, entries)]


def scan_folder(folder: Path, defaults: dict) -> list:
    """Studies of a folder, in name order: each volume file, and each folder holding DICOM
    (one series a folder, the given folder too). Other subfolders are looked into in turn."""
    found = []

    def walk(d: Path):
        if holds_dicom(d):
            found.append(d)
            return
        for p in sorted(d.iterdir(), key=lambda q: q.name):
            if p.name.startswith("."):
                continue
            if p.is_dir():
                walk(p)
            elif volume_suffix(p.name):
                found.append(p)

    walk(folder)
    if not found:
        raise ManifestError(f"{folder}: no volume files or DICOM folders in it")
    names = unique_names([(p, None) for p in found], lambda i: str(found[i]))
    return [Study(n, Path(os.path.abspath(p)), dict(defaults)) for n, p in zip(names, found)]


def read_manifest(manifest, pipeline: str = "auto-tf", defaults: dict | None = None) -> list:
    """The studies of `manifest` (a CSV file or a folder), in its order."""
    manifest = Path(manifest)
    if manifest.is_dir():
        return scan_folder(manifest, defaults or {})
    try:
        return read_csv(manifest, pipeline, defaults or {})
    except (OSError, UnicodeDecodeError, csv.Error) as e:
        raise ManifestError(f"{manifest}: cannot read the manifest: {e}") from None

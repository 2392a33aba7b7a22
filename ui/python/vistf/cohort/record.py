"""study.json: what ran on a study, and the key that decides whether a later run may reuse it.

The key is a sha256 over the input's bytes, the pipeline (with its RULES/TF file's bytes),
the study's parameters and the vistf build (version and the compiled module's hash): equal keys give the same outputs, so a study
whose stored key equals the one a run computes is complete and is not run again.
"""

import functools
import hashlib
import json
from pathlib import Path

RECORD_NAME = "study.json"
RECORD_FORMAT = 1


def jsonable(options: dict) -> dict:
    """Options as JSON holds them (a size tuple becomes a list), sorted by name."""
    return {k: list(v) if isinstance(v, tuple) else v for k, v in sorted(options.items())}


@functools.lru_cache(maxsize=None)
def _build_id(path: str) -> str:
    with open(path, "rb") as f:
        return hashlib.file_digest(f, "sha256").hexdigest()[:16]


def vistf_version(vistf) -> str:
    """The version and the compiled module's own hash: a rebuild that changes the code gives
    another key (0.1.0 stays 0.1.0 while the methods change), so its studies run again."""
    v = getattr(vistf, "__version__", None) or getattr(vistf, "version", None)
    version = str(v() if callable(v) else v) if v is not None else "unknown"
    compiled = getattr(getattr(vistf, "_vistf", None), "__file__", None)
    return f"{version}+{_build_id(compiled)}" if compiled else version


def study_key(input_sha256: str, pipeline_kind: str, pipeline_file_sha256, options: dict, version: str) -> str:
    what = {"format": RECORD_FORMAT, "input_sha256": input_sha256, "pipeline": pipeline_kind,
            "pipeline_file_sha256": pipeline_file_sha256, "parameters": jsonable(options), "vistf_version": version}
    return hashlib.sha256(json.dumps(what, sort_keys=True, separators=(",", ":")).encode()).hexdigest()


def load_record(folder: Path):
    """The study.json in `folder` as a dict, or None when there is none or it is unreadable."""
    try:
        with open(Path(folder) / RECORD_NAME, encoding="utf-8") as f:
            record = json.load(f)
    except (OSError, ValueError):
        return None
    return record if isinstance(record, dict) else None


def is_complete(record, key: str, folder: Path) -> bool:
    """Whether `record` was made under `key` and every output it lists is still there."""
    return (record is not None and record.get("key") == key and record.get("status") == "ok"
            and all((Path(folder) / name).is_file() for name in record.get("outputs", [])))

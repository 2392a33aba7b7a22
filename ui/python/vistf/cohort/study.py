"""One study on a worker: read, run the pipeline, write its folder atomically.

Everything is written into OUTDIR/.tmp-STUDY-* and renamed to OUTDIR/STUDY only once
study.json is in it, so a failed or killed study leaves no half folder (a stale temp folder
of a killed worker is removed by the runner). The task never raises for a bad study: it
returns a failed record, so one bad file cannot stop the cohort.
"""

import json
import os
import shutil
import socket
import time
import traceback
import uuid
from datetime import datetime, timezone
from pathlib import Path

from .inputs import file_sha256, input_sha256
from .options import split_by_stage
from .pipelines import RUNNERS, Pipeline
from .record import RECORD_NAME, jsonable, study_key, vistf_version

TEMP_PREFIX = ".tmp-"
OLD_PREFIX = ".old-"


def fresh_folder(parent: Path, prefix: str) -> Path:
    """A new empty folder under `parent` with a unique name (mode from the umask, unlike mkdtemp's 0700)."""
    path = parent / f"{prefix}{os.getpid()}-{uuid.uuid4().hex[:8]}"
    os.mkdir(path)
    return path


def commit(tmp: Path, final: Path) -> None:
    """Renames `tmp` to `final`, replacing a previous `final` (kept aside until then)."""
    if not final.exists():
        os.rename(tmp, final)
        return
    old = fresh_folder(final.parent, f"{OLD_PREFIX}{final.name}-")
    os.rename(final, old)  # onto an empty folder: allowed
    try:
        os.rename(tmp, final)
    except OSError:
        os.rename(old, final)
        raise
    shutil.rmtree(old, ignore_errors=True)


def _validation_messages(vistf) -> list:
    return list(vistf.validation_messages()) if hasattr(vistf, "validation_messages") else []


def one_line(error: BaseException) -> str:
    text = " ".join(str(error).split())
    return f"{type(error).__name__}: {text}" if text else type(error).__name__


def run_study(task: dict) -> dict:
    """Runs `task` (study, path, options, pipeline kind and file, outdir); returns its record."""
    started, clock = datetime.now(timezone.utc).isoformat(timespec="seconds"), time.perf_counter()
    name, outdir = task["study"], Path(task["outdir"])
    pipeline = Pipeline(task["pipeline"], task.get("pipeline_file"))
    options = task.get("options", {})
    record = {"study": name, "path": task["path"], "pipeline": pipeline.kind, "pipeline_file": pipeline.file,
              "parameters": jsonable(options), "worker": f"{socket.gethostname()}:{os.getpid()}"}
    tmp = None
    try:
        tmp = fresh_folder(outdir, f"{TEMP_PREFIX}{name}-")
        import vistf  # here, so that only workers create a device context

        said = _validation_messages(vistf)  # the layers' messages (VISTF_VALIDATION=1) go in the record
        timings = {}
        t = time.perf_counter()
        record["input_sha256"] = input_sha256(task["path"])
        record["pipeline_file_sha256"] = file_sha256(pipeline.file) if pipeline.file else None
        record["vistf_version"] = vistf_version(vistf)
        record["key"] = study_key(record["input_sha256"], pipeline.kind, record["pipeline_file_sha256"],
                                  options, record["vistf_version"])
        timings["hash"] = time.perf_counter() - t
        stages = split_by_stage(options)
        t = time.perf_counter()
        volume = vistf.read_volume(task["path"], **stages.get("read", {}))
        timings["read"] = time.perf_counter() - t
        record["volume"] = {"dims": list(volume.dims), "spacing": list(volume.spacing),
                            "source": str(volume.source), "warnings": list(volume.warnings)}
        t = time.perf_counter()
        results = RUNNERS[pipeline.kind](vistf, volume, stages, tmp, pipeline)
        timings.update(results.pop("timings_s", {}))
        timings["pipeline"] = time.perf_counter() - t
        record.update(results)
        record["device"] = vistf.device_name() if hasattr(vistf, "device_name") else None
        record["validation_messages"] = _validation_messages(vistf)[len(said):]
        record.update(status="ok", error="", started_utc=started, seconds=time.perf_counter() - clock)
        record["timings_s"] = timings | {"total": record["seconds"]}
        with open(tmp / RECORD_NAME, "w", encoding="utf-8") as f:
            json.dump(record, f, indent=1)
        commit(tmp, outdir / name)
        tmp = None
        return record
    except Exception as e:  # noqa: BLE001 -- any failure is this study's, not the cohort's
        # The runner prints the traceback of an unexpected error (not a reader's or a parameter's).
        record.update(status="failed", error=one_line(e), started_utc=started, seconds=time.perf_counter() - clock,
                      traceback=None if isinstance(e, (OSError, ValueError)) else traceback.format_exc())
        return record
    finally:
        if tmp is not None:
            shutil.rmtree(tmp, ignore_errors=True)

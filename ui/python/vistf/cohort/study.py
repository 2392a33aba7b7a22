"""One study on a worker: read, run the pipeline, write its folder atomically.

Everything is written into OUTDIR/.tmp-STUDY-PID-* and renamed to OUTDIR/STUDY only once
study.json is in it, so a failed or killed study leaves no half folder (a stale temp folder
of a killed worker is removed by the runner). The task never raises for a bad study: it
returns a failed record, so one bad file cannot stop the cohort.

Each task carries its run's id, and the run holding OUTDIR writes its id into
OUTDIR/.cohort.lock (and clears it when it ends): a task of an earlier, interrupted run that
is still running on some worker (Dask cannot stop a running task) does not commit over a
later run's folders, and discards what it wrote.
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
LOCK_NAME = ".cohort.lock"  # held (flock) by the run writing OUTDIR; holds that run's id


class StaleRun(RuntimeError):
    """A task of a run that no longer holds OUTDIR: its result is discarded."""


def current_run(outdir: Path) -> str:
    """The id of the run that holds `outdir` now ('' when none does)."""
    try:
        with open(Path(outdir) / LOCK_NAME, encoding="utf-8") as f:
            return f.readline().strip()
    except OSError:
        return ""


def check_run(outdir: Path, run_id) -> None:
    """StaleRun when `run_id` (None: not checked) is not the run holding `outdir`."""
    if run_id is None:
        return
    holder = current_run(outdir)
    if holder != run_id:
        now = f"run {holder} holds it now" if holder else "no run holds it now"
        raise StaleRun(f"{outdir}: this task's run {run_id} ended ({now}); its result is discarded")


def writer_pid(name: str, prefix: str):
    """The pid in a temp folder's name PREFIX-STUDY-PID-HEX (as fresh_folder names it), or None."""
    parts = name[len(prefix):].rsplit("-", 2)
    return int(parts[1]) if len(parts) == 3 and parts[1].isdigit() else None


def study_of(name: str, prefix: str) -> str:
    """STUDY of a temp folder's name PREFIX-STUDY-PID-HEX."""
    return name[len(prefix):].rsplit("-", 2)[0]


def fresh_folder(parent: Path, prefix: str) -> Path:
    """A new empty folder under `parent` with a unique name (mode from the umask, unlike mkdtemp's 0700)."""
    path = parent / f"{prefix}{os.getpid()}-{uuid.uuid4().hex[:8]}"
    os.mkdir(path)
    return path


def commit(tmp: Path, final: Path, run_id=None) -> None:
    """Renames `tmp` to `final`, replacing a previous `final` (kept aside until then).

    With `run_id`, only while that run holds final's folder: otherwise `tmp` is removed and
    StaleRun raised, `final` left as it is. A crash between the two renames leaves the
    previous `final` in .old-STUDY-*, which the next run puts back (runner._remove_stale_temps)."""
    try:
        check_run(final.parent, run_id)
    except StaleRun:
        shutil.rmtree(tmp, ignore_errors=True)
        raise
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
    """Runs `task` (study, path, options, pipeline kind and file, outdir, run_id); returns its record."""
    started, clock = datetime.now(timezone.utc).isoformat(timespec="seconds"), time.perf_counter()
    name, outdir, run_id = task["study"], Path(task["outdir"]), task.get("run_id")
    pipeline = Pipeline(task["pipeline"], task.get("pipeline_file"))
    options = task.get("options", {})
    record = {"study": name, "path": task["path"], "pipeline": pipeline.kind, "pipeline_file": pipeline.file,
              "parameters": jsonable(options), "worker": f"{socket.gethostname()}:{os.getpid()}"}
    tmp = None
    try:
        check_run(outdir, run_id)  # a task of an interrupted run that Dask starts late does nothing
        tmp = fresh_folder(outdir, f"{TEMP_PREFIX}{name}-")
        import vistf  # here, so that only workers create a device context

        said = _validation_messages(vistf)  # the layers' messages (VISTF_VALIDATION=1) go in the record
        timings = {}
        stages = split_by_stage(options)
        # Read first: a missing or unreadable input fails with the reader's InputError ("PATH: ...").
        t = time.perf_counter()
        volume = vistf.read_volume(task["path"], **stages.get("read", {}))
        timings["read"] = time.perf_counter() - t
        t = time.perf_counter()
        try:
            record["input_sha256"] = input_sha256(task["path"])
        except OSError as e:  # gone since it was read: the same kind of message
            text = str(e) if task["path"] in str(e) else f"{task['path']}: {e.strerror or e}"
            raise vistf.InputError(text) from None
        record["pipeline_file_sha256"] = file_sha256(pipeline.file) if pipeline.file else None
        record["vistf_version"] = vistf_version(vistf)
        record["key"] = study_key(record["input_sha256"], pipeline.kind, record["pipeline_file_sha256"],
                                  options, record["vistf_version"])
        timings["hash"] = time.perf_counter() - t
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
        commit(tmp, outdir / name, run_id)
        tmp = None
        return record
    except Exception as e:  # noqa: BLE001 -- any failure is this study's, not the cohort's
        # The runner prints the traceback of an unexpected error (not a reader's or a parameter's).
        record.update(status="failed", error=one_line(e), started_utc=started, seconds=time.perf_counter() - clock,
                      traceback=None if isinstance(e, (OSError, ValueError, StaleRun)) else traceback.format_exc())
        return record
    finally:
        if tmp is not None:
            shutil.rmtree(tmp, ignore_errors=True)

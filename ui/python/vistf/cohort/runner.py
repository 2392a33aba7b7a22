"""run_cohort: every study of a manifest through one pipeline on Dask, reusing complete ones."""

import fcntl
import os
import shutil
import sys
import uuid
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

from .cluster import cohort_client
from .inputs import file_sha256, input_sha256
from .manifest import read_manifest
from .options import check
from .pipelines import Pipeline, check_available
from .record import is_complete, load_record, study_key, vistf_version
from .study import LOCK_NAME, OLD_PREFIX, TEMP_PREFIX, run_study, study_of, writer_pid
from .summary import TEMP_GLOB, Summary, failed_row, row_of


class CohortBusy(RuntimeError):
    """Another run holds OUTDIR."""


def _stderr(line: str) -> None:
    print(line, file=sys.stderr, flush=True)


def _pid_alive(pid) -> bool:
    """Whether process `pid` exists on this host."""
    if pid is None or pid <= 0:
        return False
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True  # someone else's
    return True


def _is_stale(folder: Path, prefix: str, since: float) -> bool:
    """A temp folder no writer uses: its writer (the pid in its name) is dead on this host, or
    it was last changed before this run took OUTDIR (`since`, the lock's mtime)."""
    try:
        older = folder.stat().st_mtime < since
    except OSError:
        return False  # gone meanwhile
    return older or not _pid_alive(writer_pid(folder.name, prefix))


def _remove_stale_temps(outdir: Path, since: float) -> None:
    """Removes what killed workers and runs left: their .tmp-* folders and summary.csv's
    temporary files; a .old-STUDY-* whose STUDY is missing (a crash between commit's two
    renames) is put back as STUDY instead. Called while holding OUTDIR's lock: no other run
    writes the summary, and this run's studies are not running."""
    for p in sorted(outdir.iterdir(), key=lambda q: q.name):
        if p.is_dir() and p.name.startswith(TEMP_PREFIX) and _is_stale(p, TEMP_PREFIX, since):
            shutil.rmtree(p, ignore_errors=True)
        elif p.is_dir() and p.name.startswith(OLD_PREFIX) and _is_stale(p, OLD_PREFIX, since):
            study = outdir / study_of(p.name, OLD_PREFIX)
            if not study.exists() and not study.name.startswith("."):
                try:
                    os.rename(p, study)  # the only copy of the previous result
                    continue
                except OSError:
                    pass
            shutil.rmtree(p, ignore_errors=True)
    for p in outdir.glob(TEMP_GLOB):
        p.unlink(missing_ok=True)


def _write_run_id(lock, run_id: str) -> float:
    """Writes `run_id` ('' when the run ends) into the held lock file; returns its mtime."""
    lock.seek(0)
    lock.truncate()
    lock.write(f"{run_id}\n" if run_id else "")
    lock.flush()
    os.fsync(lock.fileno())
    return os.fstat(lock.fileno()).st_mtime


def _lock(outdir: Path, run_id: str):
    # "a+": not truncated before the lock is ours, so a busy OUTDIR keeps its run's id.
    f = open(outdir / LOCK_NAME, "a+", encoding="utf-8")
    try:
        fcntl.flock(f, fcntl.LOCK_EX | fcntl.LOCK_NB)
    except BlockingIOError:
        f.close()
        raise CohortBusy(f"{outdir}: another cohort run is writing here") from None
    try:
        since = _write_run_id(f, run_id)
    except BaseException:
        f.close()
        raise
    return f, since


def stored_record(study, pipeline: Pipeline, pipeline_sha, version: str, outdir: Path):
    """The study's stored record when it is complete for this input and these parameters."""
    folder = outdir / study.name
    record = load_record(folder)
    if record is None:
        return None
    try:
        key = study_key(input_sha256(study.path), pipeline.kind, pipeline_sha, study.options, version)
    except OSError:
        return None  # unreadable now: the study runs and fails with the reader's message
    return record if is_complete(record, key, folder) else None


def _progress(summary: Summary, reused: int, log) -> None:
    done = summary.count("ok") + summary.count("failed")
    extra = f" ({reused} reused)" if reused else ""
    log(f"cohort: {done}/{len(summary.rows)} done{extra}, {summary.count('failed')} failed")


def run_cohort(manifest, outdir, pipeline="auto-tf", options=None, *, scheduler=None, workers=None,
               retries=3, client=None, dashboard_address=":8787", quiet=False) -> list:
    """Runs `pipeline` on every study of `manifest` (a CSV or a folder) into OUTDIR/STUDY/.

    `options` ({name: value}, keyword form) apply to every study; a manifest's cells override
    them. The studies run on `client`, else on a scheduler at `scheduler`, else on a
    LocalCluster of `workers` processes (one started only when some study needs running).
    Returns the summary rows (dicts, manifest order), as OUTDIR/summary.csv has them; a
    study that failed has status 'failed' and its error. ManifestError, PipelineError and
    CohortBusy are raised before any work, and ValueError for an option `options` gives
    that does not apply or is out of the module's range.

    Row values: study, path, status, error str; reused bool; js_before, js_after,
    opacity_scale, seconds float or None."""
    pipeline = pipeline if isinstance(pipeline, Pipeline) else Pipeline.parse(pipeline)
    for name, value in (options or {}).items():
        check(name, value, pipeline.kind, "run_cohort options")
    import vistf

    check_available(pipeline, vistf)
    studies = read_manifest(manifest, pipeline.kind, options or {})
    log = (lambda line: None) if quiet else _stderr
    outdir = Path(outdir).absolute()
    outdir.mkdir(parents=True, exist_ok=True)
    run_id = uuid.uuid4().hex[:12]
    lock, since = _lock(outdir, run_id)
    try:
        _remove_stale_temps(outdir, since)
        summary = Summary(outdir, studies)
        pipeline_sha = file_sha256(pipeline.file) if pipeline.file else None
        version = vistf_version(vistf)
        todo = []
        with ThreadPoolExecutor(max_workers=4) as hashing:  # reading is the cost; hashlib frees the GIL
            records = hashing.map(lambda s: stored_record(s, pipeline, pipeline_sha, version, outdir), studies)
        for study, record in zip(studies, records):
            if record is not None:
                summary.set(row_of(study, record, reused=True))
            else:
                todo.append(study)
        reused = len(studies) - len(todo)
        summary.write()
        if reused:
            log(f"cohort: {reused} of {len(studies)} studies complete from an earlier run")
        try:
            if todo and client is not None:
                _run_on(client, todo, pipeline, outdir, summary, reused, log, run_id)
            elif todo:
                with cohort_client(scheduler, workers, retries, dashboard_address, log) as c:
                    _run_on(c, todo, pipeline, outdir, summary, reused, log, run_id)
        except KeyboardInterrupt:
            for row in summary.rows.values():
                if row["status"] == "pending":
                    row["status"] = "cancelled"
            summary.write()
            raise
        _remove_stale_temps(outdir, since)
        log(f"cohort: {len(studies)} studies: {summary.count('ok')} ok ({reused} reused), "
            f"{summary.count('failed')} failed; {summary.path}")
        return list(summary.rows.values())
    finally:
        try:
            _write_run_id(lock, "")  # this run's tasks still running somewhere commit nothing now
        finally:
            lock.close()


def _run_on(client, studies, pipeline: Pipeline, outdir: Path, summary: Summary, reused: int, log, run_id: str) -> None:
    from dask.distributed import KilledWorker, as_completed

    # The run id is in each key (a reused client may still hold old results) and task (see commit).
    waiting = list(studies)  # manifest order
    by_key = {}
    done = as_completed()

    def submit_while_threads_free():
        # No more studies out than worker threads: a worker holds only the study it runs, so
        # one that dies charges its retries to that study alone (the scheduler counts every
        # task a dead worker held), and studies start in manifest order.
        threads = max(1, sum(client.nthreads().values()))
        while waiting and len(by_key) < threads:
            study = waiting.pop(0)
            task = {"study": study.name, "path": str(study.path), "options": study.options,
                    "pipeline": pipeline.kind, "pipeline_file": pipeline.file, "outdir": str(outdir),
                    "run_id": run_id}
            future = client.submit(run_study, task, key=f"cohort-{study.name}-{run_id}", pure=False)
            by_key[future.key] = study
            done.add(future)

    try:
        submit_while_threads_free()
        for future in done:
            study = by_key.pop(future.key)
            try:
                record = future.result()
                row = row_of(study, record, reused=False)
                if record.get("traceback"):
                    log(f"cohort: {study.name}: {record['traceback'].rstrip()}")
            except KilledWorker as e:
                allowed = getattr(e, "allowed_failures", None)
                times = f"{allowed + 1} times (--retries {allowed})" if allowed is not None else "(--retries)"
                row = failed_row(study, f"KilledWorker: the worker running it died {times}")
            except Exception as e:  # noqa: BLE001 -- the scheduler or connection failed for it
                row = failed_row(study, f"{type(e).__name__}: {' '.join(str(e).split())}")
            future.release()
            submit_while_threads_free()
            summary.set(row)
            summary.write()
            if row["status"] == "failed":
                log(f"cohort: {study.name} failed: {row['error']}")
            _progress(summary, reused, log)
    except BaseException:
        client.cancel(list(done.futures))
        raise

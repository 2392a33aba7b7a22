"""run_cohort: every study of a manifest through one pipeline on Dask, reusing complete ones."""

import fcntl
import shutil
import sys
import uuid
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

from .cluster import cohort_client
from .inputs import file_sha256, input_sha256
from .manifest import read_manifest
from .options import unusable
from .pipelines import Pipeline, check_available
from .record import is_complete, load_record, study_key, vistf_version
from .study import OLD_PREFIX, TEMP_PREFIX, run_study
from .summary import Summary, failed_row, row_of


class CohortBusy(RuntimeError):
    """Another run holds OUTDIR."""


def _stderr(line: str) -> None:
    print(line, file=sys.stderr, flush=True)


def _remove_stale_temps(outdir: Path) -> None:
    # Left by a killed worker or run; no study of this run is writing while this runs.
    for p in outdir.iterdir():
        if p.is_dir() and p.name.startswith((TEMP_PREFIX, OLD_PREFIX)):
            shutil.rmtree(p, ignore_errors=True)


def _lock(outdir: Path):
    f = open(outdir / ".cohort.lock", "w")
    try:
        fcntl.flock(f, fcntl.LOCK_EX | fcntl.LOCK_NB)
    except BlockingIOError:
        f.close()
        raise CohortBusy(f"{outdir}: another cohort run is writing here") from None
    return f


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
    CohortBusy are raised before any work."""
    pipeline = pipeline if isinstance(pipeline, Pipeline) else Pipeline.parse(pipeline)
    for name in options or {}:
        if problem := unusable(name, pipeline.kind):
            raise ValueError(f"run_cohort options: {problem}")
    import vistf

    check_available(pipeline, vistf)
    studies = read_manifest(manifest, pipeline.kind, options or {})
    log = (lambda line: None) if quiet else _stderr
    outdir = Path(outdir).absolute()
    outdir.mkdir(parents=True, exist_ok=True)
    lock = _lock(outdir)
    try:
        _remove_stale_temps(outdir)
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
                _run_on(client, todo, pipeline, outdir, summary, reused, log)
            elif todo:
                with cohort_client(scheduler, workers, retries, dashboard_address, log) as c:
                    _run_on(c, todo, pipeline, outdir, summary, reused, log)
        except KeyboardInterrupt:
            for row in summary.rows.values():
                if row["status"] == "pending":
                    row["status"] = "cancelled"
            summary.write()
            raise
        _remove_stale_temps(outdir)
        log(f"cohort: {len(studies)} studies: {summary.count('ok')} ok ({reused} reused), "
            f"{summary.count('failed')} failed; {summary.path}")
        return list(summary.rows.values())
    finally:
        lock.close()


def _run_on(client, studies, pipeline: Pipeline, outdir: Path, summary: Summary, reused: int, log) -> None:
    from dask.distributed import KilledWorker, as_completed

    run_id = uuid.uuid4().hex[:8]  # keys unique per run: a reused client may still hold old results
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
                    "pipeline": pipeline.kind, "pipeline_file": pipeline.file, "outdir": str(outdir)}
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

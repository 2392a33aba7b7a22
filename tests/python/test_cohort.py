"""The cohort runner (python3 -m vistf.cohort): manifests, input hashes, the summary, and
runs on a 2-worker LocalCluster with a corrupt study, a missing file, a killed worker, a rerun
that reuses everything and a changed parameter that reruns one study; the rules and render
pipelines; the lock, Ctrl-C, and what interrupted runs and workers leave behind."""

import csv
import fcntl
import json
import os
import signal
import struct
import subprocess
import threading
import time
from contextlib import contextmanager
from pathlib import Path

import pytest

from conftest_cohort import (FAST_OPTIONS, copy_outdir, corrupt_copy, dask_client, require,  # noqa: F401
                             rules_file, shared_data, tf_file, write_manifest)

try:
    import vistf.cohort as cohort
    from vistf.cohort.__main__ import main as cohort_main
    from vistf.cohort.inputs import input_files, input_sha256
    from vistf.cohort.manifest import ManifestError, Study, read_manifest
    from vistf.cohort.pipelines import Pipeline
    from vistf.cohort.record import study_key
    from vistf.cohort.runner import _remove_stale_temps, stored_record
    from vistf.cohort.study import StaleRun, commit, run_study
    from vistf.cohort.summary import COLUMNS, Summary, csv_row, row_of
except ImportError as e:  # the module is built into BUILD/python
    require(False, f"vistf.cohort is not importable ({e}); run with PYTHONPATH=BUILD/python")


# distributed 2022.12 on tornado 6.2 warns of this on every LocalCluster; nothing of ours.
pytestmark = pytest.mark.filterwarnings("ignore:make_current is deprecated:DeprecationWarning")


def read_summary(outdir: Path) -> list:
    with open(outdir / "summary.csv", newline="") as f:
        return list(csv.DictReader(f))


def leftovers(outdir: Path) -> list:
    return [p.name for p in outdir.iterdir() if p.name.startswith((".tmp-", ".old-", ".summary"))]


def dead_pid() -> int:
    """The pid of a process that has exited (and been reaped)."""
    done = subprocess.Popen(["true"])
    done.wait()
    return done.pid


def png_size(path: Path) -> tuple:
    data = path.read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n", path
    return struct.unpack(">II", data[16:24])


class InterruptingClient:
    """A Dask client stand-in whose first submit is interrupted (Ctrl-C). (as_completed takes
    its event loop from the default client: a test using this one asks for dask_client.)"""

    def nthreads(self):
        return {"worker": 1}

    def submit(self, *args, **kwargs):
        raise KeyboardInterrupt

    def cancel(self, futures):
        pass


# --- manifests, hashes, summary: no device needed ---------------------------------------

def test_manifest_resolves_paths_names_and_options(tmp_path):
    (tmp_path / "sub").mkdir()
    m = tmp_path / "m.csv"
    m.write_text("path,study,iterations,newton-step,views\n"
                 "sub/a.nii.gz,,3,,\n"
                 "/data/a.nii.gz,,,0.1,all6\n"
                 "b.nhdr,mine,,,2\n"
                 "\n"
                 "a.mgz,,,,\n")
    studies = read_manifest(m, "auto-tf", {"iterations": 5})
    assert [s.name for s in studies] == ["a", "a-2", "mine", "a-3"]
    assert studies[0].path == tmp_path / "sub" / "a.nii.gz"
    assert studies[1].path == Path("/data/a.nii.gz")
    assert studies[0].options == {"iterations": 3}
    assert studies[1].options == {"iterations": 5, "newton_step": 0.1, "views": "all6"}
    assert studies[2].options == {"iterations": 5, "views": 2}


@pytest.mark.parametrize("text, pipeline, message", [
    ("path,colour\nx.nii,red\n", "auto-tf", "unknown column 'colour'"),
    ("study\nx\n", "auto-tf", "no 'path' column"),
    ("path,iterations\nx.nii,many\n", "auto-tf", "line 2: iterations must be an integer in 0..1000, got 'many'"),
    ("path,iterations\nx.nii,2\n", "render", "column 'iterations' does not apply to --pipeline render"),
    ("path,study\nx.nii,a\ny.nii,a\n", "auto-tf", "line 3: study name 'a' is used twice"),
    ("path,study\nx.nii,../up\n", "auto-tf", "cannot be a folder name"),
    ("path,iterations,iterations\nx.nii,2,3\n", "auto-tf", "column 'iterations' appears twice"),
    # values out of the module's ranges are manifest errors too, naming the line and the column
    ("path,iterations\nx.nii,2\ny.nii,5000\n", "auto-tf", "line 3: iterations must be an integer in 0..1000, got '5000'"),
    ("path,views\nx.nii,0\n", "auto-tf", "line 2: views must be all6 or a number of viewpoints in 1..1000, got '0'"),
    ("path,opacity-scale\nx.nii,0.5\n", "auto-tf", "line 2: opacity_scale must be auto or a number in [1, 64], got '0.5'"),
    ("path,up\nx.nii,z\n", "render", "line 2: up must be one of +x, -x, +y, -y, +z, -z, got 'z'"),
    ("path,size\nx.nii,8x8\n", "rules", "line 2: size must be WxH with 16..8192 pixels a side, got '8x8'"),
    ("path,tile\nx.nii,64\n", "rules", "column 'tile' does not apply to --pipeline rules"),
    ("path,study\n\n", "auto-tf", "m.csv: no studies"),
])
def test_manifest_errors_name_the_problem(tmp_path, text, pipeline, message):
    m = tmp_path / "m.csv"
    m.write_text(text)
    with pytest.raises(ManifestError, match=message.replace("(", r"\(").replace(".", r"\.").replace("[", r"\[").replace("+", r"\+")):
        read_manifest(m, pipeline)


def test_folder_manifest_takes_volumes_and_dicom_folders(tmp_path):
    for name in ["b.nii.gz", "a.nhdr", "a.raw", "c.hdr", "c.img", "notes.txt", ".hidden.nii"]:
        (tmp_path / name).write_bytes(b"x")
    series = tmp_path / "series1"
    series.mkdir()
    (series / "IM0001").write_bytes(b"\0" * 128 + b"DICM" + b"\0" * 16)  # DICOM by its magic
    (tmp_path / "deeper" / "more").mkdir(parents=True)
    (tmp_path / "deeper" / "more" / "b.mha").write_bytes(b"x")
    studies = read_manifest(tmp_path)
    assert [(s.name, s.path.relative_to(tmp_path).as_posix()) for s in studies] == [
        ("a", "a.nhdr"), ("b", "b.nii.gz"), ("c", "c.hdr"), ("b-2", "deeper/more/b.mha"), ("series1", "series1")]
    assert [(s.name, s.path) for s in read_manifest(series)] == [("series1", series)]  # a series folder itself


def test_input_hash_covers_every_file_the_reader_takes(tmp_path):
    nhdr = tmp_path / "v.nhdr"
    nhdr.write_text("NRRD0004\ndimension: 3\nsizes: 2 2 2\ntype: uchar\nencoding: raw\ndata file: s.%02d 1 2 1\n")
    (tmp_path / "s.01").write_bytes(b"1234")
    (tmp_path / "s.02").write_bytes(b"5678")
    assert [p.name for p in input_files(nhdr)] == ["v.nhdr", "s.01", "s.02"]
    before = input_sha256(nhdr)
    (tmp_path / "s.02").write_bytes(b"5679")
    assert input_sha256(nhdr) != before
    mhd = tmp_path / "w.mhd"
    mhd.write_text("ObjectType = Image\nNDims = 3\nElementDataFile = w.raw\n")
    (tmp_path / "w.raw").write_bytes(b"x")
    assert [p.name for p in input_files(mhd)] == ["w.mhd", "w.raw"]
    series = tmp_path / "dicom"
    series.mkdir()
    for i in range(3):
        (series / f"{i}.dcm").write_bytes(bytes([i]) * 10)
    before = input_sha256(series)
    os.rename(series / "2.dcm", series / "3.dcm")  # same bytes, another name
    assert input_sha256(series) != before
    with pytest.raises(OSError, match="missing.nii"):
        input_sha256(tmp_path / "missing.nii")


def test_a_stored_study_is_reused_only_for_the_same_input_parameters_and_version(tmp_path):
    volume = tmp_path / "a.nii"
    volume.write_bytes(b"voxels")
    study, auto_tf = Study("a", volume, {"iterations": 2}), Pipeline("auto-tf")
    folder = tmp_path / "out" / "a"
    folder.mkdir(parents=True)
    (folder / "tf.json").write_text("{}")
    key = study_key(input_sha256(volume), "auto-tf", None, study.options, "v1")
    (folder / "study.json").write_text(json.dumps({"status": "ok", "key": key, "outputs": ["tf.json"]}))
    assert stored_record(study, auto_tf, None, "v1", tmp_path / "out") is not None
    assert stored_record(study, auto_tf, None, "v2", tmp_path / "out") is None
    assert stored_record(Study("a", volume, {"iterations": 3}), auto_tf, None, "v1", tmp_path / "out") is None
    (folder / "tf.json").unlink()
    assert stored_record(study, auto_tf, None, "v1", tmp_path / "out") is None  # an output went missing
    (folder / "tf.json").write_text("{}")
    volume.write_bytes(b"voxelz")
    assert stored_record(study, auto_tf, None, "v1", tmp_path / "out") is None


def test_input_files_of_the_shared_detached_nrrd(shared_data):
    files = input_files(shared_data / "ct/headsq/quarter.nhdr")
    assert len(files) == 94 and files[1].name == "quarter.1" and files[-1].name == "quarter.93"


def test_summary_is_rewritten_whole_in_manifest_order(tmp_path):
    m = write_manifest(tmp_path / "m.csv", [{"path": "a.nii"}, {"path": "b.nii"}, {"path": "c.nii"}])
    studies = read_manifest(m)
    summary = Summary(tmp_path, studies)
    summary.set(row_of(studies[2], {"status": "ok", "js_before": 0.4, "js_after": 0.1, "seconds": 1.234}, False))
    summary.write()
    rows = read_summary(tmp_path)
    assert list(rows[0]) == COLUMNS
    assert [(r["study"], r["status"]) for r in rows] == [("a", "pending"), ("b", "pending"), ("c", "ok")]
    assert rows[2]["js_after"] == "0.1" and rows[2]["seconds"] == "1.23" and rows[2]["reused"] == "no"
    assert rows[2]["opacity_scale"] == "" and rows[0]["reused"] == "no"
    assert leftovers(tmp_path) == []


def test_summary_rows_hold_typed_values_and_the_csv_text(tmp_path):
    study = Study("c", tmp_path / "c.nii")
    row = row_of(study, {"status": "ok", "js_before": 0.4213521, "js_after": 0.1, "opacity_scale": 4, "seconds": 1.234}, True)
    assert row == {"study": "c", "path": str(tmp_path / "c.nii"), "status": "ok", "reused": True, "js_before": 0.4213521,
                   "js_after": 0.1, "opacity_scale": 4.0, "seconds": 1.234, "error": ""}
    assert type(row["opacity_scale"]) is float
    failed = row_of(study, {"status": "failed", "error": "InputError: c.nii: truncated", "seconds": 0.01}, False)
    assert failed["reused"] is False and failed["js_before"] is None and failed["js_after"] is None
    assert failed["opacity_scale"] is None and failed["seconds"] == 0.01
    assert csv_row(row) == {"study": "c", "path": str(tmp_path / "c.nii"), "status": "ok", "reused": "yes", "js_before": "0.421352",
                            "js_after": "0.1", "opacity_scale": "4", "seconds": "1.23", "error": ""}
    assert csv_row(failed)["js_before"] == "" and csv_row(failed)["reused"] == "no"


def test_commit_replaces_a_previous_folder_whole(tmp_path):
    (tmp_path / "s").mkdir()
    (tmp_path / "s" / "old.txt").write_text("old")
    (tmp_path / ".tmp-s-1").mkdir()
    (tmp_path / ".tmp-s-1" / "new.txt").write_text("new")
    commit(tmp_path / ".tmp-s-1", tmp_path / "s")
    assert [p.name for p in (tmp_path / "s").iterdir()] == ["new.txt"]
    assert sorted(p.name for p in tmp_path.iterdir()) == ["s"]


def test_commit_without_a_previous_folder(tmp_path):
    (tmp_path / ".cohort.lock").write_text("run-a\n")
    tmp = tmp_path / ".tmp-s-1-abc"
    tmp.mkdir()
    (tmp / "new.txt").write_text("new")
    commit(tmp, tmp_path / "s", "run-a")
    assert [p.name for p in (tmp_path / "s").iterdir()] == ["new.txt"]
    assert sorted(p.name for p in tmp_path.iterdir()) == [".cohort.lock", "s"]


def test_commit_of_a_stale_run_is_refused_and_discarded(tmp_path):
    # Run b holds OUTDIR now; a task of the interrupted run a, still running on a worker, finishes.
    (tmp_path / ".cohort.lock").write_text("run-b\n")
    (tmp_path / "s").mkdir()
    (tmp_path / "s" / "old.txt").write_text("b's")
    for final in ["s", "t"]:  # over a folder, and where there is none
        tmp = tmp_path / f".tmp-{final}-1-abc"
        tmp.mkdir()
        (tmp / "new.txt").write_text("a's")
        with pytest.raises(StaleRun, match="run-a ended .run run-b holds it now."):
            commit(tmp, tmp_path / final, "run-a")
        assert not tmp.exists()
    assert [p.name for p in (tmp_path / "s").iterdir()] == ["old.txt"] and not (tmp_path / "t").exists()
    (tmp_path / ".cohort.lock").write_text("")  # no run holds it: a's task after Ctrl-C
    tmp = tmp_path / ".tmp-t-1-abc"
    tmp.mkdir()
    with pytest.raises(StaleRun, match="no run holds it now"):
        commit(tmp, tmp_path / "t", "run-a")
    # A task of a stale run that starts late writes nothing.
    record = run_study({"study": "u", "path": str(tmp_path / "u.nii"), "pipeline": "auto-tf", "outdir": str(tmp_path),
                        "run_id": "run-a"})
    assert record["status"] == "failed" and record["error"].startswith("StaleRun:") and not record.get("traceback")
    assert sorted(p.name for p in tmp_path.iterdir()) == [".cohort.lock", "s"]


def test_only_stale_temp_folders_are_removed_and_a_lost_study_is_put_back(tmp_path):
    dead, alive, since = dead_pid(), os.getpid(), time.time() - 60

    def folder(name, mtime=None):
        (tmp_path / name).mkdir()
        (tmp_path / name / "study.json").write_text(name)
        if mtime is not None:
            os.utime(tmp_path / name, (mtime, mtime))

    folder(f".tmp-a-{dead}-1")                      # its worker died
    folder(f".tmp-b-x-{alive}-2")                   # its writer is alive and wrote since the run began
    folder(f".tmp-c-{alive}-3", mtime=since - 100)  # older than the run holding OUTDIR
    folder(f".old-d-{dead}-4")                      # a crash between commit's renames: d is missing
    folder(f".old-e-{dead}-5")                      # e was committed: this copy is an old one
    folder("e")
    (tmp_path / f".summary.csv.{dead}.tmp").write_text("study\n")
    _remove_stale_temps(tmp_path, since)
    assert sorted(p.name for p in tmp_path.iterdir()) == [f".tmp-b-x-{alive}-2", "d", "e"]
    assert (tmp_path / "d" / "study.json").read_text() == f".old-d-{dead}-4" and (tmp_path / "e" / "study.json").read_text() == "e"


def test_cli_usage_and_manifest_errors(tmp_path, capsys):
    with pytest.raises(SystemExit) as e:
        cohort_main(["m.csv", "-o", str(tmp_path), "--pipeline", "cluster"])
    assert e.value.code == 2 and "--pipeline takes auto-tf" in capsys.readouterr().err
    with pytest.raises(SystemExit) as e:
        cohort_main(["--help"])
    assert e.value.code == 0 and "1 some studies failed" in capsys.readouterr().out
    m = tmp_path / "m.csv"
    m.write_text("path,colour\nx.nii,red\n")
    assert cohort_main([str(m), "-o", str(tmp_path / "out")]) == 3
    assert "unknown column 'colour'" in capsys.readouterr().err


def test_bad_option_values_stop_the_run_before_any_study(tmp_path, capsys):
    m = write_manifest(tmp_path / "m.csv", [{"path": "x.nii"}])
    out = tmp_path / "out"
    for argv, message in [
        (["--iterations", "-3"], "--iterations: iterations must be an integer in 0..1000, got '-3'"),
        (["--rays", "8"], "--rays: rays must be an integer in 16..2048, got '8'"),
        (["--newton-step", "0"], "--newton-step: newton_step must be a number in (0, 10], got '0'"),
        (["--target", "colour"], "--target: target must be one of int, gmag"),
        (["--tile", "64", "--pipeline", f"rules:{m}"], "--tile: option 'tile' does not apply to --pipeline rules"),
    ]:
        with pytest.raises(SystemExit) as e:
            cohort_main([str(m), "-o", str(out), *argv])
        assert e.value.code == 2 and message in capsys.readouterr().err, argv
    m.write_text("path,iterations\nx.nii,5000\n")
    assert cohort_main([str(m), "-o", str(out)]) == 3
    assert f"{m} line 2: iterations must be an integer in 0..1000, got '5000'" in capsys.readouterr().err
    m.write_text("path,study\n")
    assert cohort_main([str(m), "-o", str(out)]) == 3
    assert f"{m}: no studies" in capsys.readouterr().err
    with pytest.raises(ValueError, match="run_cohort options: iterations must be an integer in 0..1000, got -3"):
        cohort.run_cohort(m, out, options={"iterations": -3})
    with pytest.raises(ValueError, match=r"size must be WxH with 1\.\.16384 pixels a side"):
        cohort.run_cohort(m, out, options={"size": 64})
    bad = tmp_path / "bad.json"
    bad.write_text('{"format": "vistf-rules"}')
    m.write_text("path\nx.nii\n")
    assert cohort_main([str(m), "-o", str(out), "--pipeline", f"rules:{bad}"]) == 2
    assert "bad.json" in capsys.readouterr().err
    assert not out.exists()


def test_a_second_run_in_the_same_outdir_is_busy(tmp_path, capsys):
    m = write_manifest(tmp_path / "m.csv", [{"path": "x.nii"}])
    out = tmp_path / "out"
    out.mkdir()
    lock = out / ".cohort.lock"
    lock.write_text("run-a\n")
    with open(lock, "a") as held:  # run a holds OUTDIR
        fcntl.flock(held, fcntl.LOCK_EX | fcntl.LOCK_NB)
        with pytest.raises(cohort.CohortBusy, match="another cohort run is writing here"):
            cohort.run_cohort(m, out, client=InterruptingClient(), quiet=True)
        assert cohort_main([str(m), "-o", str(out), "--quiet"]) == 2
        assert "another cohort run is writing here" in capsys.readouterr().err
        assert lock.read_text() == "run-a\n"  # run a's id is kept: its tasks may still commit
    assert sorted(p.name for p in out.iterdir()) == [".cohort.lock"]


def test_ctrl_c_leaves_the_unfinished_rows_cancelled(tmp_path, monkeypatch, capsys, dask_client):
    m = write_manifest(tmp_path / "m.csv", [{"path": "x.nii"}, {"path": "y.nii"}])
    out = tmp_path / "out"
    with pytest.raises(KeyboardInterrupt):
        cohort.run_cohort(m, out, client=InterruptingClient(), quiet=True)
    assert [(r["study"], r["status"]) for r in read_summary(out)] == [("x", "cancelled"), ("y", "cancelled")]
    assert (out / ".cohort.lock").read_text() == ""  # no run holds OUTDIR: late tasks of that run commit nothing
    with open(out / ".cohort.lock") as f:
        fcntl.flock(f, fcntl.LOCK_EX | fcntl.LOCK_NB)  # released
        fcntl.flock(f, fcntl.LOCK_UN)

    @contextmanager
    def interrupting_cluster(*args, **kwargs):
        yield InterruptingClient()

    monkeypatch.setattr(cohort.runner, "cohort_client", interrupting_cluster)
    assert cohort_main([str(m), "-o", str(out), "--quiet"]) == 130
    assert "interrupted" in capsys.readouterr().err
    assert [r["status"] for r in read_summary(out)] == ["cancelled", "cancelled"] and leftovers(out) == []


def test_a_missing_file_fails_as_the_readers_input_error(tmp_path):
    (tmp_path / ".cohort.lock").write_text("run-a\n")
    missing = tmp_path / "missing.nii"
    record = run_study({"study": "missing", "path": str(missing), "pipeline": "auto-tf", "outdir": str(tmp_path),
                        "run_id": "run-a"})
    assert record["status"] == "failed" and record["error"] == f"InputError: {missing}: no such file or folder", record
    assert not record.get("traceback") and sorted(p.name for p in tmp_path.iterdir()) == [".cohort.lock"]


# --- runs on the module and a 2-worker LocalCluster -------------------------------------

@pytest.fixture(scope="module")
def first_run(tmp_path_factory, shared_data, dask_client):
    """A cohort of the four small shared volumes and a corrupt .nii.gz, run once."""
    folder = tmp_path_factory.mktemp("cohort")
    corrupt = corrupt_copy(shared_data / "sim/fuel.nii.gz", folder / "corrupt.nii.gz")
    rows = [{"path": shared_data / "sim/fuel.nii.gz"}, {"path": shared_data / "mr/monai/anatomical.nii"},
            {"path": shared_data / "sim/neghip.slc", "iterations": 3}, {"path": shared_data / "ct/headsq/quarter.nhdr"},
            {"path": corrupt.name}, {"path": "missing.nii"}]
    manifest = write_manifest(folder / "manifest.csv", rows)
    outdir = folder / "out"
    t = time.perf_counter()
    result = cohort.run_cohort(manifest, outdir, options=FAST_OPTIONS, client=dask_client, quiet=True)
    return {"manifest": manifest, "outdir": outdir, "rows": result, "rows_in": rows, "seconds": time.perf_counter() - t}


def test_good_studies_complete_and_the_corrupt_one_fails(first_run):
    import vistf

    outdir, rows = first_run["outdir"], first_run["rows"]
    assert [r["study"] for r in rows] == ["fuel", "anatomical", "neghip", "quarter", "corrupt", "missing"]
    assert read_summary(outdir) == [csv_row(r) for r in rows]
    for row in rows[:4]:
        assert row["status"] == "ok", row
        folder = outdir / row["study"]
        for name in ["tf.json", "tf_histogram.png", "render.png", "render_views.png", "study.json"]:
            assert (folder / name).is_file(), folder / name
        vistf.TransferFunction.load(str(folder / "tf.json"))
        record = json.loads((folder / "study.json").read_text())
        assert record["parameters"]["iterations"] == (3 if row["study"] == "neghip" else 2)
        assert len(record["input_sha256"]) == 64 and record["vistf_version"]
        assert record["validation_messages"] == []  # said on the worker, so conftest's check cannot see them
        assert row["reused"] is False and isinstance(row["seconds"], float) and isinstance(row["opacity_scale"], float)
        assert row["js_before"] == record["js_divergence"][0] and row["js_after"] == record["js_after"] > 0
    failed = rows[4]
    assert failed["status"] == "failed" and "corrupt.nii.gz" in failed["error"], failed
    assert failed["js_before"] is None and failed["js_after"] is None and failed["opacity_scale"] is None
    assert not (outdir / "corrupt").exists() and leftovers(outdir) == []
    assert first_run["seconds"] < 60


def test_a_missing_file_is_a_failed_row_naming_it(first_run):
    missing = first_run["rows"][5]
    path = first_run["manifest"].parent / "missing.nii"
    assert (missing["status"], missing["error"]) == ("failed", f"InputError: {path}: no such file or folder"), missing
    assert not (first_run["outdir"] / "missing").exists()


def test_second_run_recomputes_nothing_complete(first_run, dask_client, capsys):
    outdir, manifest = first_run["outdir"], first_run["manifest"]
    mtimes = {p: p.stat().st_mtime_ns for p in outdir.glob("*/study.json")}
    # Through the CLI, on the same cluster: the corrupt study fails again, so the exit status is 1.
    argv = [str(manifest), "-o", str(outdir), "--scheduler", dask_client.cluster.scheduler_address, "--quiet"]
    for name, value in FAST_OPTIONS.items():
        argv += ["--" + name, "x".join(map(str, value)) if isinstance(value, tuple) else str(value)]
    assert cohort_main(argv) == 1
    rows = read_summary(outdir)
    assert [(r["study"], r["status"], r["reused"]) for r in rows] == [
        ("fuel", "ok", "yes"), ("anatomical", "ok", "yes"), ("neghip", "ok", "yes"), ("quarter", "ok", "yes"),
        ("corrupt", "failed", "no"), ("missing", "failed", "no")]
    assert {p: p.stat().st_mtime_ns for p in outdir.glob("*/study.json")} == mtimes


def test_complete_cohort_starts_no_cluster(first_run, tmp_path, monkeypatch):
    outdir = copy_outdir(first_run["outdir"], tmp_path / "out")
    manifest = write_manifest(first_run["manifest"].parent / "good.csv", first_run["rows_in"][:4])

    def no_cluster(*args, **kwargs):
        raise AssertionError("a cluster was started for a complete cohort")

    monkeypatch.setattr(cohort.runner, "cohort_client", no_cluster)
    rows = cohort.run_cohort(manifest, outdir, options=FAST_OPTIONS, quiet=True)
    assert [r["reused"] for r in rows] == [True] * 4


def test_a_study_lost_between_commits_renames_is_put_back(first_run, tmp_path, monkeypatch):
    # A worker killed between commit's two renames leaves the only copy of fuel in .old-fuel-*.
    outdir = copy_outdir(first_run["outdir"], tmp_path / "out")
    os.rename(outdir / "fuel", outdir / f".old-fuel-{dead_pid()}-0123abcd")
    manifest = write_manifest(first_run["manifest"].parent / "good.csv", first_run["rows_in"][:4])

    def no_cluster(*args, **kwargs):
        raise AssertionError("a cluster was started: fuel's folder was not put back")

    monkeypatch.setattr(cohort.runner, "cohort_client", no_cluster)
    rows = cohort.run_cohort(manifest, outdir, options=FAST_OPTIONS, quiet=True)
    assert [r["reused"] for r in rows] == [True] * 4 and (outdir / "fuel" / "tf.json").is_file() and leftovers(outdir) == []


def test_changed_parameter_reruns_exactly_that_study(first_run, dask_client, tmp_path):
    outdir = copy_outdir(first_run["outdir"], tmp_path / "out")
    rows_in = [dict(r) for r in first_run["rows_in"][:4]]
    rows_in[0]["iterations"] = 3  # fuel only
    manifest = write_manifest(first_run["manifest"].parent / "changed.csv", rows_in)
    mtimes = {p.parent.name: p.stat().st_mtime_ns for p in outdir.glob("*/study.json")}
    rows = cohort.run_cohort(manifest, outdir, options=FAST_OPTIONS, client=dask_client, quiet=True)
    assert [(r["study"], r["status"], r["reused"]) for r in rows] == [
        ("fuel", "ok", False), ("anatomical", "ok", True), ("neghip", "ok", True), ("quarter", "ok", True)]
    after = {p.parent.name: p.stat().st_mtime_ns for p in outdir.glob("*/study.json")}
    assert [name for name in mtimes if after[name] != mtimes[name]] == ["fuel"]
    assert json.loads((outdir / "fuel" / "study.json").read_text())["parameters"]["iterations"] == 3


def test_a_killed_worker_loses_no_study(shared_data, dask_client, tmp_path):
    volumes = ["sim/fuel.nii.gz", "sim/neghip.slc", "mr/monai/anatomical.nii", "sim/fuel.nii.gz", "sim/neghip.slc"]
    manifest = write_manifest(tmp_path / "m.csv", [{"path": shared_data / v, "study": f"s{i}"} for i, v in enumerate(volumes)])
    outdir = tmp_path / "out"
    worker_pids = set(dask_client.run(os.getpid).values())
    killed = []  # (pid, temp folder, whether the study was still unfinished) of each kill

    def kill_a_worker_mid_study():
        # A study's temp folder is named .tmp-STUDY-PID-*: that worker is running it now.
        while not run_over.is_set() and not any(mid for _, _, mid in killed):
            for tmp in sorted(outdir.glob(".tmp-*")) if outdir.is_dir() else []:
                pid = int(tmp.name.rsplit("-", 2)[1])
                if pid in worker_pids:
                    worker_pids.discard(pid)
                    os.kill(pid, signal.SIGKILL)
                    time.sleep(0.2)  # dead by now; had it finished first, its folder is renamed
                    killed.append((pid, tmp, tmp.exists()))
                    break
            time.sleep(0.02)

    run_over = threading.Event()
    killer = threading.Thread(target=kill_a_worker_mid_study)
    killer.start()
    try:
        rows = cohort.run_cohort(manifest, outdir, options=FAST_OPTIONS, client=dask_client, quiet=True)
    finally:
        run_over.set()
        killer.join()
        dask_client.wait_for_workers(2, timeout=60)  # the nanny restarts the killed one for later tests
    mid_study = [(pid, tmp) for pid, tmp, mid in killed if mid]
    assert mid_study, f"no worker was killed while a study ran (kills: {killed})"
    assert [(r["study"], r["status"]) for r in rows] == [(f"s{i}", "ok") for i in range(len(volumes))], rows
    pid, tmp = mid_study[0]
    study = tmp.name[len(".tmp-"):].rsplit("-", 2)[0]
    worker = json.loads((outdir / study / "study.json").read_text())["worker"]
    assert not worker.endswith(f":{pid}"), f"{study} was recorded by the killed worker {pid}"
    assert leftovers(outdir) == []


# --- the rules and render pipelines ------------------------------------------------------

def test_rules_pipeline_writes_the_target_and_its_renderings(shared_data, rules_file, dask_client, tmp_path):
    import vistf

    manifest = write_manifest(tmp_path / "m.csv", [{"path": shared_data / "mr/monai/anatomical.nii"}], ("path", "study"))
    outdir = tmp_path / "out"
    pipeline = f"rules:{rules_file}"
    rows = cohort.run_cohort(manifest, outdir, pipeline, {"size": (64, 48)}, client=dask_client, quiet=True)
    assert [(r["study"], r["status"], r["reused"]) for r in rows] == [("anatomical", "ok", False)], rows
    folder = outdir / "anatomical"
    names = ["target.nii.gz", "target_refinement.png", "render.png", "render_views.png", "study.json"]
    assert sorted(p.name for p in folder.iterdir()) == sorted(names)
    assert all((folder / n).stat().st_size > 0 for n in names)
    assert png_size(folder / "render.png") == (64, 48)  # the enhanced view
    sheet = png_size(folder / "render_views.png")  # the default and the enhanced view side by side
    assert sheet[0] > 2 * 64 and sheet[1] >= 48
    record = json.loads((folder / "study.json").read_text())
    assert record["outputs"] == ["target.nii.gz", "target_refinement.png", "render.png", "render_views.png"]
    assert record["target_voxels"] > 0 and record["template_fit"]["poor"] is False
    assert set(record["template_fit"]["js_divergence"]) == {"int", "gmag", "std", "size"}
    assert record["warnings"] == [] and record["timings_s"]["rules_apply"] > 0
    target = vistf.read_volume(folder / "target.nii.gz")
    assert list(target.dims) == [33, 41, 25] and 0 < int((target.array > 0).sum()) <= record["target_voxels"]
    mtime = (folder / "study.json").stat().st_mtime_ns
    again = cohort.run_cohort(manifest, outdir, pipeline, {"size": (64, 48)}, client=dask_client, quiet=True)
    assert [(r["status"], r["reused"]) for r in again] == [("ok", True)]
    assert (folder / "study.json").stat().st_mtime_ns == mtime and leftovers(outdir) == []


def test_render_pipeline_writes_the_renderings_of_a_given_tf(shared_data, tf_file, dask_client, tmp_path):
    import vistf

    manifest = write_manifest(tmp_path / "m.csv", [{"path": shared_data / "mr/monai/anatomical.nii"},
                                                   {"path": shared_data / "sim/neghip.slc"}], ("path", "study"))
    outdir = tmp_path / "out"
    pipeline, options = f"render:{tf_file}", {"size": (64, 64), "tile": 32}
    rows = cohort.run_cohort(manifest, outdir, pipeline, options, client=dask_client, quiet=True)
    assert [(r["study"], r["status"], r["reused"]) for r in rows] == [("anatomical", "ok", False), ("neghip", "ok", False)], rows
    for row in rows:
        folder = outdir / row["study"]
        names = ["tf.json", "render.png", "render_views.png", "study.json"]
        assert sorted(p.name for p in folder.iterdir()) == sorted(names)
        assert all((folder / n).stat().st_size > 0 for n in names)
        assert png_size(folder / "render.png") == (64, 64) and png_size(folder / "render_views.png")[0] >= 3 * 32
        vistf.TransferFunction.load(str(folder / "tf.json"))
        assert json.loads((folder / "study.json").read_text())["pipeline_file"] == str(tf_file)
    mtimes = {p: p.stat().st_mtime_ns for p in outdir.glob("*/study.json")}
    again = cohort.run_cohort(manifest, outdir, pipeline, options, client=dask_client, quiet=True)
    assert [(r["status"], r["reused"]) for r in again] == [("ok", True), ("ok", True)]
    assert {p: p.stat().st_mtime_ns for p in outdir.glob("*/study.json")} == mtimes and leftovers(outdir) == []

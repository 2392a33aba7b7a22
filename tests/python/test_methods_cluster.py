"""vistf.cluster and vistf.structures as the CLI's (issue 34), their errors, progress and cancel,
and a ClusterSession shared between threads and calls that fail."""
import json
import os
import threading

import numpy as np
import pytest
import vistf

from conftest import close, option_args, same_bytes


# --- cluster and structures ------------------------------------------------------------------

CLUSTER_OPTIONS = {"som": 12, "epochs": 3, "clusters": 6, "seed": 2}


def test_cluster_writes_the_clis_session_pictures_and_overview(cli, tmp_path, mr):
    volume, labels = mr
    (tmp_path / "cli").mkdir()
    (tmp_path / "py").mkdir()
    cli("cluster", volume, "-o", tmp_path / "cli/s.json", "--labels", labels, "--overview", tmp_path / "cli/overview.png", "--size", "64x48",
            "--report", tmp_path / "report.json", *option_args(CLUSTER_OPTIONS))
    result = vistf.cluster(volume, labels=labels, overview=True, size=(64, 48), **CLUSTER_OPTIONS)
    written = result.save(tmp_path / "py/s.json")
    vistf.write_png(tmp_path / "py/overview.png", result.overview)
    names = ["s.json", "s.som.bin", "s.ids.bin", "s_umatrix.png", "s_som.png", "s_legend.png", "s_som_convergence.png"]
    assert written == [str(tmp_path / "py" / n) for n in names]
    for name in names + ["overview.png"]:
        assert same_bytes(tmp_path / "cli" / name, tmp_path / "py" / name), name
    report = json.loads((tmp_path / "report.json").read_text())
    assert result.k == len(report["clusters"]) and [c["size"] for c in result.clusters] == [c["size"] for c in report["clusters"]]
    assert close(report["quantization_error"], result.quantization_error) and close(report["topographic_error"], result.topographic_error)
    assert close(report["purity"], result.purity) and close(report["adjusted_rand"], result.adjusted_rand)
    assert result.scored_voxels == report["scored_voxels"] and result.nonbackground_voxels == report["nonbackground_voxels"]
    assert result.background_rule == report["background_rule"] and result.samples == report["samples"]
    assert result.ids.shape == (25, 41, 33) and result.ids.max() == result.k
    assert result.u_matrix.shape == (12, 12) and set(result.pictures()) == {"umatrix", "som", "legend", "som_convergence"}
    assert result.session.k == result.k and result.session.input == os.path.abspath(volume)  # absolute, symlinks kept, as the CLI writes it


@pytest.fixture
def session(tmp_path, mr):
    """A session vistf.cluster made, saved twice (for the CLI and for Python)."""
    result = vistf.cluster(mr[0], **CLUSTER_OPTIONS)
    for d in ("cli", "py"):
        (tmp_path / d).mkdir()
        result.save(tmp_path / d / "s.json")
    return tmp_path


def test_structures_render_and_edit_as_the_cli(cli, session):
    theirs, py = session / "cli", session / "py"
    cli("structures", theirs / "s.json", "-o", theirs / "shown.png", "--show", "1,2", "--color", "1,0.5,0", "--size", "64x48")
    result = vistf.structures(py / "s.json", show=[1, 2], color=(1, 0.5, 0), size=(64, 48))
    vistf.write_png(py / "shown.png", result.image)
    assert same_bytes(theirs / "shown.png", py / "shown.png")
    assert result.shown_clusters == [1, 2] and result.written is None and not result.session_changed
    # A weight edit and a saved structure: the session is written back as the CLI writes it.
    cli("structures", theirs / "s.json", "-o", theirs / "edit.png", "--weight", "1=3", "--with", "2,3", "--show", "1,2", "--save-structure", "bone",
        "--size", "64x48", "--report", theirs / "report.json")
    result = vistf.structures(py / "s.json", weight=(1, 3.0), with_=[2, 3], show=[1, 2], save_structure="bone", size=(64, 48))
    vistf.write_png(py / "edit.png", result.image)
    for name in ["s.json", "s.som.bin", "s.ids.bin", "edit.png"]:
        assert same_bytes(theirs / name, py / name), name
    report = json.loads((theirs / "report.json").read_text())
    assert result.moved_voxels == report["moved_voxels"] > 0 and result.moved_by_cluster == report["moved_by_cluster"]
    assert result.written == str(py / "s.json") and [s["name"] for s in result.session.structures] == report["structures"] == ["bone"]
    # Fusing the saved structure, on a session object (edited in place, not written).
    loaded = vistf.ClusterSession.load(py / "s.json")
    cli("structures", theirs / "s.json", "-o", theirs / "fused.png", "--fuse", "bone", "--size", "64x48")
    fused = vistf.structures(loaded, fuse=["bone"], volume=vistf.read_volume(loaded.input), size=(64, 48))
    vistf.write_png(py / "fused.png", fused.image)
    assert same_bytes(theirs / "fused.png", py / "fused.png") and fused.written is None


@pytest.mark.parametrize("keywords, message", [
    ({"som": 1}, "som must be in 2..1024, got 1"),
    ({"epochs": 0}, "epochs must be in"),
    ({"clusters": 0}, "clusters must be in"),
    ({"neighbourhood": 4}, "neighbourhood must be in"),
    ({"entropy_bins": 100}, "entropy_bins must be in"),
    ({"sample": 2}, "sample must be in"),
    ({"refine_centres": -1}, "refine_centres must be in"),
    ({"alpha": 0.9}, "alpha must be in"),
    ({"features": "int,colour"}, "features must be in"),
    ({"normalization": "l2"}, "normalization must be in"),
    ({"mode": "stochastic"}, "mode must be batch or online, got \"stochastic\""),
    ({"init": "grid"}, "init must be pca or random, got \"grid\""),
    ({"second_level": "hits"}, "second_level must be umatrix or umatrix-hits, got \"hits\""),
    ({"size": (8, 8)}, "size must be in"),
    ({"elevation": 100}, "elevation must be in"),
    ({"background_threshold": 5, "background_removal": False}, "give background_threshold or background_removal=False, not both"),
])
def test_cluster_parameter_out_of_range_raises_value_error_naming_it(keywords, message):
    volume = vistf.Volume(np.arange(512, dtype=np.uint8).reshape(8, 8, 8), spacing=(1, 1, 1))
    with pytest.raises(ValueError, match=message):
        vistf.cluster(volume, **keywords)


@pytest.mark.parametrize("keywords, message", [
    ({"show": [0]}, "show must be in cluster ids 1..256, got 0"),
    ({"show": [99]}, "show must be in cluster ids 1..6, got 99"),
    ({"fuse": ["nothing"]}, "fuse must be in"),
    ({"weight": (1, 2.0)}, "with_ must be in one or more cluster ids, got nothing"),
    ({"weight": (1, 2.0), "with_": [1]}, r"with_ must be in clusters other than the weighted one \(1\), got 1"),
    ({"weight": (1, 2e7), "with_": [2]}, r"weight must be in \(0, 1e6\], got 2e\+07"),
    ({"weight": (1, 0.0), "with_": [2]}, "weight must be in"),
    ({"weight": (1, 2.0), "with_": [50]}, "with_ must be in cluster ids 1..6, got 50"),
    ({"with_": [2]}, "with_ was given without weight: it applies to a weight edit only"),
    ({"opacity": 2}, "opacity must be in"),
    ({"color": (1, 2, 0)}, r"color must be R,G,B in \[0, 1\], got \"1,2,0\""),
    ({"save_structure": "bone"}, "save_structure must be in"),
])
def test_structures_bad_parameter_raises_value_error_naming_it(session, keywords, message):
    loaded = vistf.ClusterSession.load(session / "py" / "s.json")
    with pytest.raises(ValueError, match=message):
        vistf.structures(loaded, size=(16, 16), **keywords)


def test_labels_on_another_grid_are_refused_before_the_clustering(mr):
    volume = vistf.read_volume(mr[0])
    labels = vistf.Volume(np.zeros((4, 4, 4), dtype=np.uint8), spacing=(1, 1, 1))
    with pytest.raises(vistf.InputError, match="labels: its grid 4x4x4 differs from "):
        vistf.cluster(volume, labels=labels, **CLUSTER_OPTIONS)


def test_structures_of_a_session_from_an_array_need_its_volume(mr):
    """A session made in memory names no volume file: the CLI's InputError, unless volume= is given."""
    on_disk = vistf.read_volume(mr[0])
    volume = vistf.Volume(on_disk.array, spacing=on_disk.spacing)
    session = vistf.cluster(volume, **CLUSTER_OPTIONS).session
    assert session.input == ""
    with pytest.raises(vistf.InputError, match=r"the session was made from a volume in memory \(vistf.cluster on an array\) and names no volume file to render"):
        vistf.structures(session, size=(16, 16))
    assert vistf.structures(session, volume=volume, size=(16, 16)).image.shape == (16, 16, 4)
    other = vistf.Volume(np.zeros((4, 4, 4), dtype=np.float32), spacing=(1, 1, 1))
    with pytest.raises(vistf.InputError, match="the volume: its grid differs from the one the session was made on"):
        vistf.structures(session, volume=other, size=(16, 16))


def test_cluster_and_session_bad_files_raise_os_error(tmp_path, session):
    with pytest.raises(OSError, match="nothing.nii"):
        vistf.cluster(tmp_path / "nothing.nii")
    with pytest.raises(OSError, match="nothing.json"):
        vistf.ClusterSession.load(tmp_path / "nothing.json")
    (session / "py" / "s.ids.bin").write_bytes(b"short")
    with pytest.raises(OSError, match="s.ids.bin"):
        vistf.structures(session / "py" / "s.json")



def test_progress_and_cancel_reach_the_clustering(mr):
    seen = []
    vistf.cluster(mr[0], progress=lambda stage, fraction: seen.append(stage), **CLUSTER_OPTIONS)
    assert "som" in seen and "assignment" in seen, seen

    class Stop(Exception):
        pass

    def stop(stage, fraction):
        if stage == "som":
            raise Stop("enough")

    with pytest.raises(Stop, match="enough"):
        vistf.cluster(mr[0], progress=stop, **CLUSTER_OPTIONS)


# --- a session shared between threads, and calls that fail -------------------------------------

EDIT = {"weight": (1, 3.0), "with_": [2, 3], "size": (16, 16)}


def sizes_agree(ids, clusters):
    """The session's cluster sizes are its id volume's counts (one state, not half of two)."""
    return np.bincount(ids.ravel(), minlength=len(clusters) + 1)[1:].tolist() == [c["size"] for c in clusters]


def test_a_structures_call_that_fails_leaves_the_session_as_it_was(session):
    loaded = vistf.ClusterSession.load(session / "py" / "s.json")
    ids, clusters = loaded.ids, loaded.clusters

    class Stop(Exception):
        pass

    def stop_after_the_features(stage, fraction):
        if stage == "features" and fraction == 1:  # the edit's last report: it writes the ids after it
            raise Stop("enough")

    with pytest.raises(Stop, match="enough"):
        vistf.structures(loaded, show=[1, 2], save_structure="bone", progress=stop_after_the_features, **EDIT)
    with pytest.raises(ValueError, match="show must be in cluster ids 1..6, got 7"):  # found by the work (k = 6)
        vistf.structures(loaded, show=[7], **EDIT)
    assert (loaded.ids == ids).all() and loaded.clusters == clusters and loaded.structures == []
    # The same edit, not stopped, changes the session object it was given (and only then).
    result = vistf.structures(loaded, show=[1, 2], save_structure="bone", **EDIT)
    assert result.session is loaded and result.moved_voxels > 0 and (loaded.ids != ids).any()
    assert [s["name"] for s in loaded.structures] == ["bone"] and sizes_agree(loaded.ids, loaded.clusters)


def test_threads_that_share_a_session_see_it_whole(session):
    """One thread edits a session while others render it, read it and edit a copy of it: each
    sees the session before the edit or after it, never in between, and gets what one thread
    alone gets."""
    path = session / "py" / "s.json"
    shown = {"show": [1, 2, 3], "size": (16, 16)}
    alone = vistf.ClusterSession.load(path)
    image_before = vistf.structures(alone, **shown).image
    edited_alone = vistf.structures(alone, **EDIT)
    image_after = vistf.structures(alone, **shown).image
    assert edited_alone.moved_voxels > 0 and not (image_before == image_after).all()

    shared_session, copy = vistf.ClusterSession.load(path), vistf.ClusterSession.load(path)
    states = {"before": shared_session.ids, "after": alone.ids}
    got, errors, checks = {}, [], []
    editing = threading.Event()

    def guarded(work):
        def run():
            try:
                work()
            except BaseException as e:  # raised again in the main thread
                errors.append(e)
        return threading.Thread(target=run)

    def edit(name, s):
        editing.set()
        got[name] = vistf.structures(s, **EDIT)

    def render():
        editing.wait()
        got["renders"] = [vistf.structures(shared_session, **shown).image for _ in range(6)]

    def read():
        editing.wait()
        while "shared" not in got and not errors:
            ids, clusters, again = shared_session.ids, shared_session.clusters, shared_session.ids
            if (ids == again).all():  # no edit landed between the reads
                checks.append(any((ids == s).all() for s in states.values()) and sizes_agree(ids, clusters))

    threads = [guarded(lambda: edit("shared", shared_session)), guarded(lambda: edit("copy", copy)), guarded(render), guarded(read)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    if errors:
        raise errors[0]
    for name in ("shared", "copy"):
        assert got[name].moved_voxels == edited_alone.moved_voxels and got[name].moved_by_cluster == edited_alone.moved_by_cluster, name
        assert (got[name].image == edited_alone.image).all(), name
    assert (shared_session.ids == alone.ids).all() and (copy.ids == alone.ids).all() and shared_session.clusters == alone.clusters
    assert all((image == image_before).all() or (image == image_after).all() for image in got["renders"])
    assert checks and all(checks), f"{checks.count(False)} of {len(checks)} reads saw a half-edited session"

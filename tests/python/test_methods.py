"""The methods' bindings (issue 34): vistf.cluster, structures, rules.learn/apply, ncut,
attention.*, tf_export/tf_import/tf_list. Each gives what the CLI gives for the same input (the
files it writes, bit for bit, and its report's fields), a parameter out of range raises
ValueError naming the keyword, a bad file OSError, and help() lists every keyword."""
import json
import os
import pathlib
import shutil
import subprocess

import numpy as np
import pytest
import vistf

ROOT = pathlib.Path(__file__).resolve().parents[2]
SHARED = ROOT.parent / "shared"


def need(path):
    """`path`, or a skip naming it (a failure under CI=true, where ../shared exists)."""
    path = pathlib.Path(path)
    if not path.exists():
        if os.environ.get("CI") == "true":
            pytest.fail(f"{path} is missing, and CI provides it")
        pytest.skip(f"skipped: {path} is not present (../shared is provided in CI; see its README)")
    return path


def data(relative):
    return need(SHARED / "data" / relative)


def osie(name):
    return need(SHARED / "attention" / "osie" / name)


@pytest.fixture
def run_cli():
    """Runs the CLI (env VISTF_CLI, which ctest sets) with --quiet; returns the completed process."""
    binary = os.environ.get("VISTF_CLI")
    if not binary:
        pytest.fail("VISTF_CLI is not set: run these tests through ctest, or set it to build/vistf")

    def run(*args, quiet=True):
        done = subprocess.run([binary, *(["--quiet"] if quiet else []), *map(str, args)], capture_output=True, text=True)
        if done.returncode != 0:
            raise AssertionError(f"vistf {' '.join(map(str, args))} exited {done.returncode}: {done.stderr}")
        return done

    return run


def same_bytes(a, b):
    return pathlib.Path(a).read_bytes() == pathlib.Path(b).read_bytes()


def close(report_value, value):
    """The CLI's report prints 13 significant digits."""
    return value == pytest.approx(report_value, rel=1e-11, abs=1e-13)


def documents(function, keywords):
    doc = function.__doc__
    missing = [k for k in keywords if f"\n  {k} " not in doc]
    assert not missing, f"{function.__name__}'s help lacks {missing}"


# --- ncut ----------------------------------------------------------------------------------

@pytest.fixture
def two_blobs(tmp_path):
    y, x = np.mgrid[0:32, 0:48]
    m = np.exp(-((x - 12) ** 2 + (y - 10) ** 2) / 40.0) + 0.8 * np.exp(-((x - 34) ** 2 + (y - 20) ** 2) / 60.0) + 0.02 * x / 48
    np.save(tmp_path / "map.npy", m.astype(np.float32))
    return tmp_path / "map.npy"


def test_ncut_writes_the_clis_labels_and_pictures(run_cli, tmp_path, two_blobs):
    run_cli("ncut", two_blobs, "--k", 3, "--radius", 2, "--seed", 1, "--no-refine", "-o", tmp_path / "cli.png", "--overlay", tmp_path / "cli_o.png",
            "--report", tmp_path / "report.json")
    result = vistf.ncut(two_blobs, 3, radius=2, seed=1, refine=False)
    assert result.save(tmp_path / "py.png", overlay=tmp_path / "py_o.png") == [str(tmp_path / n) for n in ("py.png", "py.csv", "py_o.png")]
    for cli, py in [("cli.png", "py.png"), ("cli.csv", "py.csv"), ("cli_o.png", "py_o.png")]:
        assert same_bytes(tmp_path / cli, tmp_path / py), cli
    report = json.loads((tmp_path / "report.json").read_text())
    assert result.segment_sizes == report["segment_sizes"]
    assert close(report["ncut_value"], result.ncut_value) and close(report["sigma_i"], result.sigma_i)
    assert result.eigen_method == report["eigen_method"] and result.edges == report["edges"]
    assert result.refine_moves == report["refine_moves"] == 0
    labels = np.loadtxt(tmp_path / "cli.csv", delimiter=",", dtype=np.int32)
    assert result.labels.dtype == np.int32 and (result.labels == labels).all()
    assert result.image.shape == (32, 48, 4) and result.image.dtype == np.uint8
    # An array gives what its file gives; a mask leaves pixels out.
    assert (vistf.ncut(np.load(two_blobs), 3, radius=2, seed=1, refine=False).labels == labels).all()
    mask = np.ones((32, 48), np.float32)
    mask[:, :4] = 0
    masked = vistf.ncut(np.load(two_blobs), 3, mask=mask)
    assert (masked.labels[:, :4] == -1).all() and masked.invalid_pixels == 32 * 4
    assert set(result.timings) == {"affinity", "eigen", "discretize", "refine", "total"}


@pytest.mark.parametrize("keywords, message", [
    ({"k": 0}, "k must be in 1..100000, got 0"),
    ({"radius": 30}, "radius must be in"),
    ({"sigma_i": -1}, "sigma_i must be in"),
    ({"tolerance": 0.5}, "tolerance must be in"),
    ({"restarts": 0}, "restarts must be in"),
    ({"seed": -1}, "seed must be in"),
    ({"method": "spectral"}, "method must be"),
    ({"eigen_method": "arpack"}, "eigen_method must be"),
    ({"mask": np.ones((3, 3))}, "mask is 3 x 3"),
])
def test_ncut_parameter_out_of_range_raises_value_error_naming_it(keywords, message):
    with pytest.raises(ValueError, match=message):
        vistf.ncut(np.random.default_rng(0).random((20, 30)), **{"k": 2, **keywords})


def test_ncut_bad_map_raises(tmp_path):
    with pytest.raises(OSError, match="nowhere.npy"):
        vistf.ncut(tmp_path / "nowhere.npy", 2)
    (tmp_path / "bad.npy").write_bytes(b"\x93NUMPY garbage")
    with pytest.raises(OSError, match="bad.npy"):
        vistf.ncut(tmp_path / "bad.npy", 2)
    with pytest.raises(ValueError, match="map must be"):
        vistf.ncut(np.zeros((2, 2, 2)), 2)


# --- cluster and structures ------------------------------------------------------------------

CLUSTER_OPTIONS = {"som": 12, "epochs": 3, "clusters": 6, "seed": 2}


def cluster_args(options):
    return [a for k, v in options.items() for a in (f"--{k.replace('_', '-')}", v)]


@pytest.fixture
def mr():
    return data("mr/monai/anatomical.nii"), data("mr/monai/anatomical_label.nii.gz")


def test_cluster_writes_the_clis_session_pictures_and_overview(run_cli, tmp_path, mr):
    volume, labels = mr
    (tmp_path / "cli").mkdir()
    (tmp_path / "py").mkdir()
    run_cli("cluster", volume, "-o", tmp_path / "cli/s.json", "--labels", labels, "--overview", tmp_path / "cli/overview.png", "--size", "64x48",
            "--report", tmp_path / "report.json", *cluster_args(CLUSTER_OPTIONS))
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
    assert result.session.k == result.k and result.session.input == str(volume.resolve())


@pytest.fixture
def session(tmp_path, mr):
    """A session vistf.cluster made, saved twice (for the CLI and for Python)."""
    result = vistf.cluster(mr[0], **CLUSTER_OPTIONS)
    for d in ("cli", "py"):
        (tmp_path / d).mkdir()
        result.save(tmp_path / d / "s.json")
    return tmp_path


def test_structures_render_and_edit_as_the_cli(run_cli, session):
    cli, py = session / "cli", session / "py"
    run_cli("structures", cli / "s.json", "-o", cli / "shown.png", "--show", "1,2", "--color", "1,0.5,0", "--size", "64x48")
    result = vistf.structures(py / "s.json", show=[1, 2], color=(1, 0.5, 0), size=(64, 48))
    vistf.write_png(py / "shown.png", result.image)
    assert same_bytes(cli / "shown.png", py / "shown.png")
    assert result.shown_clusters == [1, 2] and result.written is None and not result.session_changed
    # A weight edit and a saved structure: the session is written back as the CLI writes it.
    run_cli("structures", cli / "s.json", "-o", cli / "edit.png", "--weight", "1=3", "--with", "2,3", "--show", "1,2", "--save-structure", "bone",
            "--size", "64x48", "--report", cli / "report.json")
    result = vistf.structures(py / "s.json", weight=(1, 3.0), with_=[2, 3], show=[1, 2], save_structure="bone", size=(64, 48))
    vistf.write_png(py / "edit.png", result.image)
    for name in ["s.json", "s.som.bin", "s.ids.bin", "edit.png"]:
        assert same_bytes(cli / name, py / name), name
    report = json.loads((cli / "report.json").read_text())
    assert result.moved_voxels == report["moved_voxels"] > 0 and result.moved_by_cluster == report["moved_by_cluster"]
    assert result.written == str(py / "s.json") and [s["name"] for s in result.session.structures] == report["structures"] == ["bone"]
    # Fusing the saved structure, on a session object (edited in place, not written).
    loaded = vistf.ClusterSession.load(py / "s.json")
    run_cli("structures", cli / "s.json", "-o", cli / "fused.png", "--fuse", "bone", "--size", "64x48")
    fused = vistf.structures(loaded, fuse=["bone"], volume=vistf.read_volume(loaded.input), size=(64, 48))
    vistf.write_png(py / "fused.png", fused.image)
    assert same_bytes(cli / "fused.png", py / "fused.png") and fused.written is None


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
    ({"mode": "stochastic"}, "mode must be"),
    ({"second_level": "hits"}, "second_level must be"),
    ({"size": (8, 8)}, "size must be in"),
    ({"elevation": 100}, "elevation must be in"),
    ({"background_threshold": 5, "background_removal": False}, "not both"),
])
def test_cluster_parameter_out_of_range_raises_value_error_naming_it(keywords, message):
    volume = vistf.Volume(np.arange(512, dtype=np.uint8).reshape(8, 8, 8), spacing=(1, 1, 1))
    with pytest.raises(ValueError, match=message):
        vistf.cluster(volume, **keywords)


@pytest.mark.parametrize("keywords, message", [
    ({"show": [0]}, "show must be in cluster ids 1..256, got 0"),
    ({"show": [99]}, "show must be in cluster ids 1..6, got 99"),
    ({"fuse": ["nothing"]}, "fuse must be in"),
    ({"weight": (1, 2.0)}, "weight needs with_"),
    ({"weight": (1, 0.0), "with_": [2]}, "weight must be in"),
    ({"weight": (1, 2.0), "with_": [50]}, "with_ must be in cluster ids 1..6, got 50"),
    ({"with_": [2]}, "with_ applies to weight only"),
    ({"opacity": 2}, "opacity must be in"),
    ({"color": (1, 2, 0)}, "color must be in"),
    ({"save_structure": "bone"}, "save_structure must be in"),
])
def test_structures_bad_parameter_raises_value_error_naming_it(session, keywords, message):
    loaded = vistf.ClusterSession.load(session / "py" / "s.json")
    with pytest.raises(ValueError, match=message):
        vistf.structures(loaded, size=(16, 16), **keywords)


def test_cluster_and_session_bad_files_raise_os_error(tmp_path, session):
    with pytest.raises(OSError, match="nothing.nii"):
        vistf.cluster(tmp_path / "nothing.nii")
    with pytest.raises(OSError, match="nothing.json"):
        vistf.ClusterSession.load(tmp_path / "nothing.json")
    (session / "py" / "s.ids.bin").write_bytes(b"short")
    with pytest.raises(OSError, match="s.ids.bin"):
        vistf.structures(session / "py" / "s.json")


# --- rules -----------------------------------------------------------------------------------

GA_OPTIONS = {"population": 20, "generations": 20, "stall": 5, "seed": 3}


def test_rules_learn_and_apply_write_the_clis_files(run_cli, tmp_path, mr):
    volume, labels = mr
    run_cli("rules", "learn", volume, "--labels", labels, "-o", tmp_path / "cli.json", "--report", tmp_path / "learn.json", *cluster_args(GA_OPTIONS))
    learned = vistf.rules.learn(volume, labels, **GA_OPTIONS)
    learned.save(tmp_path / "py.json")
    assert same_bytes(tmp_path / "cli.json", tmp_path / "py.json")
    report = json.loads((tmp_path / "learn.json").read_text())
    assert learned.selected_rules == report["selected_rules"] == learned.template.rules and learned.slices == report["slices"]
    assert learned.generations == report["generations"] and close(report["best_fitness"], learned.best_fitness)
    assert learned.refinement["threshold"] == report["refinement"]["threshold"] and learned.candidates == report["candidates"]
    assert len(learned.fitness_curve) == len(report["fitness_curve"])

    run_cli("rules", "apply", volume, "--rules", tmp_path / "cli.json", "--labels", labels, "-o", tmp_path / "cli.nii.gz", "--render", tmp_path / "cli.png",
            "--size", "64x48", "--k", 2, "--report", tmp_path / "apply.json")
    applied = vistf.rules.apply(volume, vistf.rules.RuleTemplate.load(tmp_path / "py.json"), labels=labels, render=True, size=(64, 48), k=2)
    applied.save(tmp_path / "py.nii.gz")
    assert same_bytes(tmp_path / "cli.nii.gz", tmp_path / "py.nii.gz")
    vistf.write_png(tmp_path / "py.png", applied.images["sheet"])
    assert same_bytes(tmp_path / "cli.png", tmp_path / "py.png")
    report = json.loads((tmp_path / "apply.json").read_text())
    assert applied.refine == report["refine"] and applied.threshold == report["threshold"] and applied.sel2d == report["sel2d"]
    assert applied.target_voxels == report["target_voxels"] and close(report["dice"], applied.agreement["dice"])
    assert close(report["baseline"]["dice"], applied.baseline["dice"]) and applied.template_fit["poor"] == report["template_fit"]["poor"]
    target = vistf.read_volume(tmp_path / "py.nii.gz")
    assert (target.array == applied.target.array).all() and list(applied.target.dims) == [33, 41, 25]


@pytest.mark.parametrize("keywords, message", [
    ({"population": 1}, "population must be in 2..10000, got 1"),
    ({"crossover": 2}, "crossover must be in"),
    ({"value_bins": 1}, "value_bins must be in"),
    ({"frequency_bins": 64}, "frequency_bins must be in"),
    ({"window": 4}, "window must be in"),
    ({"std_window": (5, 5, 2)}, "std_window must be in"),
    ({"size_steps": 0}, "size_steps must be in"),
    ({"attributes": "int,hue"}, "attributes must be in"),
    ({"axis": "w"}, "axis must be"),
    ({"seed": -2}, "seed must be in"),
])
def test_rules_learn_parameter_out_of_range_raises_value_error_naming_it(mr, keywords, message):
    with pytest.raises(ValueError, match=message):
        vistf.rules.learn(mr[0], mr[1], **keywords)


@pytest.mark.parametrize("keywords, message", [
    ({"k": 200}, "k must be in"),
    ({"context": 2}, "context must be in"),
    ({"max_sel2d": 0}, "max_sel2d must be in"),
    ({"refine": "greedy"}, "refine must be"),
    ({"refine": "learned"}, "needs labels"),
    ({"tf": "no-such-preset"}, "no-such-preset"),
])
def test_rules_apply_bad_parameter_raises_value_error_naming_it(tmp_path, mr, keywords, message):
    vistf.rules.learn(mr[0], mr[1], **GA_OPTIONS).save(tmp_path / "rules.json")
    with pytest.raises(ValueError, match=message):
        vistf.rules.apply(mr[0], tmp_path / "rules.json", **keywords)


def test_rules_bad_files_raise_os_error(tmp_path, mr):
    with pytest.raises(OSError, match="nothing.json"):
        vistf.rules.apply(mr[0], tmp_path / "nothing.json")
    (tmp_path / "bad.json").write_text('{"format": "vistf-rules"}')
    with pytest.raises(OSError, match="bad.json"):
        vistf.rules.RuleTemplate.load(tmp_path / "bad.json")
    with pytest.raises(OSError, match="nothing.nii"):
        vistf.rules.learn(mr[0], tmp_path / "nothing.nii")


# --- attention -------------------------------------------------------------------------------

@pytest.fixture
def aoi_file(tmp_path):
    path = tmp_path / "aoi.json"
    path.write_text(json.dumps({"aois": [{"name": "centre", "importance": 2, "circle": [400, 300, 120]},
                                         {"name": "left", "polygon": [[0, 0], [200, 0], [200, 600], [0, 600]]}]}))
    return path


def test_attention_fixmap_and_aoi_as_the_cli(run_cli, tmp_path, aoi_file):
    fixations, image = osie("osie_fixations_1001-1011.csv"), osie("1001.jpg")
    run_cli("attention", "fixmap", "--fixations", fixations, "--image", image, "-o", tmp_path / "cli.png", "--overlay", tmp_path / "cli_o.png",
            "--overlay-width", 200, "--binary", tmp_path / "cli_b.png", "--report", tmp_path / "fixmap.json")
    result = vistf.attention.fixmap(fixations, image)
    result.save(tmp_path / "py.png", overlay=tmp_path / "py_o.png", overlay_width=200, binary=tmp_path / "py_b.png")
    for cli, py in [("cli.png", "py.png"), ("cli_o.png", "py_o.png"), ("cli_b.png", "py_b.png")]:
        assert same_bytes(tmp_path / cli, tmp_path / py), cli
    report = json.loads((tmp_path / "fixmap.json").read_text())
    assert result.fixations.used == report["fixations_used"] and result.fixations.read == report["fixations_read"]
    assert result.fixations.dropped_by_reason == report["dropped_by_reason"] and result.fixated_pixels == report["fixated_pixels"]
    assert result.stimulus == "1001.jpg" and result.map.shape == (600, 800) and result.map.max() == 1
    vistf.attention.write_map(tmp_path / "again.png", result.map)
    assert same_bytes(tmp_path / "cli.png", tmp_path / "again.png")

    run_cli("attention", "aoi", "--map", tmp_path / "cli.png", "--aoi", aoi_file, "--report", tmp_path / "aoi_report.json")
    quality = vistf.attention.aoi(aoi_file, map=tmp_path / "cli.png")
    report = json.loads((tmp_path / "aoi_report.json").read_text())
    assert close(report["q"], quality["q"]) and [a["pixels"] for a in quality["aois"]] == [a["pixels"] for a in report["aois"]]
    run_cli("attention", "aoi", "--fixations", fixations, "--image", image, "--aoi", aoi_file, "--report", tmp_path / "aoi_report2.json")
    quality = vistf.attention.aoi(aoi_file, fixations=fixations, image=image)
    assert close(json.loads((tmp_path / "aoi_report2.json").read_text())["q"], quality["q"]) and quality["fixations"].used == result.fixations.used


def test_attention_rank_saliency_and_score_as_the_cli(run_cli, tmp_path, aoi_file):
    fixations, images = osie("osie_fixations_1001-1011.csv"), [osie("1001.jpg"), osie("1002.jpg")]
    (tmp_path / "cli").mkdir()
    (tmp_path / "py").mkdir()
    run_cli("attention", "rank", "--fixations", fixations, "--images", *images, "--aoi", aoi_file, "--csv", tmp_path / "cli.csv",
            "--markdown", tmp_path / "cli.md", "--overlays", tmp_path / "cli", "--report", tmp_path / "rank.json")
    ranked = vistf.attention.rank(fixations, images, aoi_file)
    ranked.save(csv=tmp_path / "py.csv", markdown=tmp_path / "py.md", overlays=tmp_path / "py")
    for cli, py in [("cli.csv", "py.csv"), ("cli.md", "py.md"), ("cli/1001_attention.png", "py/1001_attention.png"),
                    ("cli/1002_attention.png", "py/1002_attention.png")]:
        assert same_bytes(tmp_path / cli, tmp_path / py), cli
    report = json.loads((tmp_path / "rank.json").read_text())
    assert [(r["image"], r["rank"]) for r in ranked.rows] == [(r["image"], r["rank"]) for r in report["ranking"]]
    assert all(close(a["q"], b["q"]) for a, b in zip(report["ranking"], ranked.rows))

    run_cli("attention", "saliency", "--image", images[0], "-o", tmp_path / "cli_s.png", "--overlay", tmp_path / "cli_so.png", "--conspicuity",
            "--border", 0.2)
    saliency = vistf.attention.saliency(images[0], border=0.2)
    saliency.save(tmp_path / "py_s.png", overlay=tmp_path / "py_so.png", conspicuity=True)
    for suffix in ["s.png", "so.png", "s_intensity.png", "s_color.png", "s_orientation.png"]:
        assert same_bytes(tmp_path / f"cli_{suffix}", tmp_path / f"py_{suffix}"), suffix
    assert saliency.saliency.shape == (600, 800)

    run_cli("attention", "score", "--saliency", tmp_path / "cli_s.png", "--fixations", fixations, "--image", images[0], "--splits", 10,
            "--report", tmp_path / "score.json")
    scores = vistf.attention.score(tmp_path / "cli_s.png", fixations, image=images[0], splits=10)
    report = json.loads((tmp_path / "score.json").read_text())
    assert set(scores["metrics"]) == set(report["metrics"]) and not scores["skipped"]
    assert all(close(report["metrics"][k], v) for k, v in scores["metrics"].items())
    assert scores["ig_baseline"] == report["ig_baseline"] and scores["other_stimuli"] == report["other_stimuli"] == 10
    # Only some metrics, the saliency map as an array.
    some = vistf.attention.score(vistf.attention.read_map(tmp_path / "cli_s.png"), fixations, stimulus="1001.jpg", metrics="nss,cc")
    assert set(some["metrics"]) == {"nss", "cc"} and some["grid"] == [800, 600]


@pytest.mark.parametrize("keywords, message", [
    ({"eye": "middle"}, "eye must be in"),
    ({"cutoff": 0}, "cutoff must be in"),
    ({"stimulus_scale": 0}, "stimulus_scale must be in"),
    ({"weighting": "time"}, "weighting must be"),
])
def test_attention_bad_parameter_raises_value_error_naming_it(keywords, message):
    with pytest.raises(ValueError, match=message):
        vistf.attention.fixmap(osie("osie_fixations_1001-1011.csv"), osie("1001.jpg"), **keywords)


@pytest.mark.parametrize("call, message", [
    (lambda: vistf.attention.saliency(np.zeros((20, 20, 3), np.uint8), map_level=9), "map_level must be in"),
    (lambda: vistf.attention.saliency(np.zeros((20, 20, 3), np.uint8), weights=(0, 0, 0)), "weights must be"),
    (lambda: vistf.attention.saliency(np.zeros((20, 20), np.uint8)), "image must be"),
    (lambda: vistf.attention.score(np.zeros((20, 20)), osie("osie_fixations_1001-1011.csv"), metrics="nss,auc"), "unknown metric \"auc\""),
    (lambda: vistf.attention.score(np.zeros((20, 20)), osie("osie_fixations_1001-1011.csv")), "11 stimuli"),
    (lambda: vistf.attention.aoi("aoi.json"), "either map or fixations"),
])
def test_attention_bad_arguments_raise_value_error(call, message):
    with pytest.raises(ValueError, match=message):
        call()


def test_attention_bad_files_raise_os_error(tmp_path):
    with pytest.raises(OSError, match="nothing.csv"):
        vistf.attention.fixmap(tmp_path / "nothing.csv", osie("1001.jpg"))
    with pytest.raises(OSError, match="nothing.jpg"):
        vistf.attention.saliency(tmp_path / "nothing.jpg")
    with pytest.raises(OSError, match="nothing.json"):
        vistf.attention.aoi(tmp_path / "nothing.json", map=np.ones((10, 10)))


# --- TF export and import ----------------------------------------------------------------------

@pytest.mark.parametrize("to, out, files", [
    ("slicer-vp", "x.vp", ["x.vp"]),
    ("slicer-json", "x.vp.json", ["x.vp.json"]),
    ("paraview", "x.json", ["x.json"]),
    ("vtk", "x.vti", ["x.vti", "x_apply.py"]),
    ("niivue", "x.json", ["x.json", "x_apply.js"]),
])
def test_tf_export_writes_the_clis_files_and_loss(run_cli, tmp_path, to, out, files):
    volume = data("sim/neghip.slc")
    (tmp_path / "cli").mkdir()
    (tmp_path / "py").mkdir()
    run_cli("tf", "export", "ct-bone", "--to", to, "-o", tmp_path / "cli" / out, "--volume", volume, "--tf-units", "range", "--views", 2,
            "--report", tmp_path / "report.json")
    result = vistf.tf_export("ct-bone", to=to, out=tmp_path / "py" / out, volume=volume, tf_units="range", views=2)
    assert result.written == [str(tmp_path / "py" / f) for f in files]
    for f in files:
        assert same_bytes(tmp_path / "cli" / f, tmp_path / "py" / f), f
    report = json.loads((tmp_path / "report.json").read_text())
    assert result.format == report["format"] == to and result.keeps_most == report["keeps_most"] and result.target == report["target"]
    assert close(report["opacity_l2"], result.loss["opacity_l2"]) and close(report["js_to_original"], result.loss["js_to_original"])
    assert [f["format"] for f in result.formats] == [f["format"] for f in report["formats"]]
    assert all(close(a["js_divergence"], b["js_divergence"]) for a, b in zip(report["formats"], result.formats))


def test_tf_import_and_list_as_the_cli(run_cli, tmp_path):
    volume = data("sim/neghip.slc")
    exported = vistf.tf_export("ct-bone", to="slicer-vp", out=tmp_path / "x.vp", volume=volume, tf_units="range", views=2)
    assert set(exported.files) == {""}
    run_cli("tf", "import", tmp_path / "x.vp", "-o", tmp_path / "cli.json")
    tf = vistf.tf_import(tmp_path / "x.vp")
    tf.save(tmp_path / "py.json")
    assert same_bytes(tmp_path / "cli.json", tmp_path / "py.json") and tf == vistf.TransferFunction.load(tmp_path / "cli.json")
    # An imported TF exports its own functions again.
    again = vistf.tf_export(tf, to="slicer-vp", volume=volume, views=2)
    assert again.exact_functions and again.written == []
    vistf.tf_export("ct-bone", to="paraview", out=tmp_path / "pv.json", volume=volume, tf_units="range", views=2)
    listed = run_cli("tf", "list", tmp_path / "pv.json", quiet=False).stdout.split("\n")
    assert [p["name"] for p in vistf.tf_list(tmp_path / "pv.json")] == [line for line in listed if line] == ["pv"]


@pytest.mark.parametrize("keywords, message", [
    ({"to": "blender"}, "to must be one of slicer-vp"),
    ({"to": "vtk", "views": 0}, "views must be in"),
    ({"to": "vtk", "vtk_size": (1, 8)}, "vtk_size must be in"),
    ({"to": "slicer-vp", "vtk_size": (8, 8)}, "vtk_size applies"),
    ({"to": "vtk", "tf_units": "kelvin"}, "kelvin"),
])
def test_tf_export_bad_parameter_raises_value_error_naming_it(keywords, message):
    with pytest.raises(ValueError, match=message):
        vistf.tf_export("ct-bone", volume=data("sim/neghip.slc"), **keywords)


def test_tf_export_and_import_bad_files_raise(tmp_path):
    with pytest.raises(OSError, match="nothing.vp"):
        vistf.tf_import(tmp_path / "nothing.vp")
    (tmp_path / "bad.vp").write_text("not a volume property\n")
    with pytest.raises(OSError, match="bad.vp"):
        vistf.tf_import(tmp_path / "bad.vp")
    with pytest.raises(OSError, match="nothing.nii"):
        vistf.tf_export("ct-bone", to="vtk", volume=tmp_path / "nothing.nii")
    with pytest.raises(ValueError, match="needs volume="):
        vistf.tf_export(vistf.TransferFunction.preset("ct-bone", vistf.read_volume(data("sim/neghip.slc")), units="range"), to="vtk")


# --- help ------------------------------------------------------------------------------------

@pytest.mark.parametrize("function, keywords", [
    (vistf.ncut, ["k", "radius", "sigma_i", "sigma_x", "method", "eigen_method", "tolerance", "restarts", "refine", "mask", "seed", "progress"]),
    (vistf.cluster, ["features", "neighbourhood", "entropy_bins", "normalization", "background_threshold", "background_removal", "som", "epochs",
                     "sample", "mode", "init", "clusters", "second_level", "refine_centres", "alpha", "beta", "labels", "overview", "size", "view",
                     "azimuth", "elevation", "up", "flip", "seed", "progress"]),
    (vistf.structures, ["volume", "show", "color", "opacity", "weight", "save_structure", "fuse", "highlight", "size", "view", "progress"]),
    (vistf.rules.learn, ["labels", "slices", "axis", "target_label", "attributes", "window", "value_bins", "std_window", "size_steps",
                         "size_tolerance", "population", "crossover", "mutation", "stall", "generations", "initial_density",
                         "background_threshold", "background_removal", "seed", "progress"]),
    (vistf.rules.apply, ["labels", "refine", "max_sel2d", "k", "context", "tf", "tf_units", "render", "size", "progress"]),
    (vistf.attention.fixmap, ["fixations", "stimulus_msg", "stimulus", "eye", "stimulus_offset", "stimulus_scale", "zero_based", "weighting", "cutoff"]),
    (vistf.attention.saliency, ["model", "map_level", "border", "blur", "weights"]),
    (vistf.attention.score, ["image", "all_images", "metrics", "fixation_map", "baseline", "splits", "eye", "cutoff"]),
    (vistf.tf_export, ["to", "out", "volume", "name", "tf_units", "views", "vtk_size", "progress"]),
])
def test_help_documents_every_keyword(function, keywords):
    documents(function, keywords)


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

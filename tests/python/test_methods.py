"""The methods' bindings (issue 34): vistf.ncut, rules.learn/apply, tf_export/tf_import/tf_list,
and what the calls share (their keywords' errors, help). Each gives what the CLI gives for the
same input (the files it writes, bit for bit, and its report's fields), a parameter out of range
raises ValueError naming the keyword, a bad file OSError, and help() lists every keyword.
test_methods_cluster.py and test_methods_attention.py hold cluster/structures and attention."""
import json
import re

import numpy as np
import pytest
import vistf

from conftest import close, option_args, same_bytes, shared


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


def test_ncut_writes_the_clis_labels_and_pictures(cli, tmp_path, two_blobs):
    cli("ncut", two_blobs, "--k", 3, "--radius", 2, "--seed", 1, "--no-refine", "-o", tmp_path / "cli.png", "--overlay", tmp_path / "cli_o.png",
            "--report", tmp_path / "report.json")
    result = vistf.ncut(two_blobs, 3, radius=2, seed=1, refine=False)
    assert result.save(tmp_path / "py.png", overlay=tmp_path / "py_o.png") == [str(tmp_path / n) for n in ("py.png", "py.csv", "py_o.png")]
    for theirs, ours in [("cli.png", "py.png"), ("cli.csv", "py.csv"), ("cli_o.png", "py_o.png")]:
        assert same_bytes(tmp_path / theirs, tmp_path / ours), theirs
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


# --- rules -----------------------------------------------------------------------------------

GA_OPTIONS = {"population": 20, "generations": 20, "stall": 5, "seed": 3}


def test_rules_learn_and_apply_write_the_clis_files(cli, tmp_path, mr):
    volume, labels = mr
    cli("rules", "learn", volume, "--labels", labels, "-o", tmp_path / "cli.json", "--report", tmp_path / "learn.json", *option_args(GA_OPTIONS))
    learned = vistf.rules.learn(volume, labels, **GA_OPTIONS)
    assert learned.save(tmp_path / "py.json") == [str(tmp_path / f"py{s}") for s in (".json", "_slices.png", "_fitness.png")]
    for suffix in (".json", "_slices.png", "_fitness.png"):
        assert same_bytes(tmp_path / f"cli{suffix}", tmp_path / f"py{suffix}"), suffix
    vistf.write_png(tmp_path / "slices.png", learned.images["slices"])
    assert same_bytes(tmp_path / "cli_slices.png", tmp_path / "slices.png")
    assert learned.save(tmp_path / "bare.json", pictures=False) == [str(tmp_path / "bare.json")] and not (tmp_path / "bare_slices.png").exists()
    report = json.loads((tmp_path / "learn.json").read_text())
    assert learned.selected_rules == report["selected_rules"] == learned.template.rules and learned.slices == report["slices"]
    assert learned.generations == report["generations"] and close(report["best_fitness"], learned.best_fitness)
    assert learned.refinement["threshold"] == report["refinement"]["threshold"] and learned.candidates == report["candidates"]
    assert len(learned.fitness_curve) == len(report["fitness_curve"])

    cli("rules", "apply", volume, "--rules", tmp_path / "cli.json", "--labels", labels, "-o", tmp_path / "cli.nii.gz", "--render", tmp_path / "cli.png",
            "--size", "64x48", "--k", 2, "--report", tmp_path / "apply.json")
    applied = vistf.rules.apply(volume, vistf.rules.RuleTemplate.load(tmp_path / "py.json"), labels=labels, render=True, size=(64, 48), k=2)
    assert applied.save(tmp_path / "py.nii.gz", render=tmp_path / "py.png") == [str(tmp_path / f) for f in ("py.nii.gz", "py_refinement.png", "py.png")]
    for name in ("cli.nii.gz", "cli_refinement.png", "cli.png"):
        assert same_bytes(tmp_path / name, tmp_path / name.replace("cli", "py")), name
    vistf.write_png(tmp_path / "sheet.png", applied.images["sheet"])
    assert same_bytes(tmp_path / "cli.png", tmp_path / "sheet.png")
    vistf.write_png(tmp_path / "steps.png", applied.images["refinement"])
    assert same_bytes(tmp_path / "cli_refinement.png", tmp_path / "steps.png")
    assert set(applied.images) == {"refinement", "default", "enhanced", "sheet"}
    unrendered = vistf.rules.apply(volume, tmp_path / "py.json")
    assert set(unrendered.images) == {"refinement"}
    with pytest.raises(ValueError, match="render=True"):
        unrendered.save(tmp_path / "u.nii.gz", render=tmp_path / "u.png")
    assert not (tmp_path / "u.nii.gz").exists()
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
    ({"slices": "3,x"}, "slices takes slice indices"),
    ({"background_threshold": 5, "background_removal": False}, "give background_threshold or background_removal=False, not both"),
    ({"seed": -2}, "seed must be in"),
])
def test_rules_learn_parameter_out_of_range_raises_value_error_naming_it(mr, keywords, message):
    with pytest.raises(ValueError, match=message):
        vistf.rules.learn(mr[0], mr[1], **keywords)


@pytest.mark.parametrize("labels, keywords, message", [
    (["a.png", "b.png"], {}, "PNG masks need slices"),
    (["a.png"], {"slices": [3], "target_label": 2}, "target_label applies to a label volume"),
])
def test_rules_learn_png_masks_need_their_slices_and_no_target_label(mr, labels, keywords, message):
    with pytest.raises(ValueError, match=message):
        vistf.rules.learn(mr[0], labels, **keywords)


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


# --- TF export and import ----------------------------------------------------------------------

@pytest.mark.parametrize("to, out, files", [
    ("slicer-vp", "x.vp", ["x.vp"]),
    ("slicer-json", "x.vp.json", ["x.vp.json"]),
    ("paraview", "x.json", ["x.json"]),
    ("vtk", "x.vti", ["x.vti", "x_apply.py"]),
    ("niivue", "x.json", ["x.json", "x_apply.js"]),
])
def test_tf_export_writes_the_clis_files_and_loss(cli, tmp_path, to, out, files):
    volume = shared("sim/neghip.slc")
    (tmp_path / "cli").mkdir()
    (tmp_path / "py").mkdir()
    cli("tf", "export", "ct-bone", "--to", to, "-o", tmp_path / "cli" / out, "--volume", volume, "--tf-units", "range", "--views", 2,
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


def test_tf_import_and_list_as_the_cli(cli, tmp_path):
    volume = shared("sim/neghip.slc")
    exported = vistf.tf_export("ct-bone", to="slicer-vp", out=tmp_path / "x.vp", volume=volume, tf_units="range", views=2)
    assert set(exported.files) == {""}
    cli("tf", "import", tmp_path / "x.vp", "-o", tmp_path / "cli.json")
    tf = vistf.tf_import(tmp_path / "x.vp")
    tf.save(tmp_path / "py.json")
    assert same_bytes(tmp_path / "cli.json", tmp_path / "py.json") and tf == vistf.TransferFunction.load(tmp_path / "cli.json")
    # An imported TF exports its own functions again.
    again = vistf.tf_export(tf, to="slicer-vp", volume=volume, views=2)
    assert again.exact_functions and again.written == []
    vistf.tf_export("ct-bone", to="paraview", out=tmp_path / "pv.json", volume=volume, tf_units="range", views=2)
    listed = cli("tf", "list", tmp_path / "pv.json", quiet=False).stdout.split("\n")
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
        vistf.tf_export("ct-bone", volume=shared("sim/neghip.slc"), **keywords)


def test_tf_export_and_import_bad_files_raise(tmp_path):
    with pytest.raises(OSError, match="nothing.vp"):
        vistf.tf_import(tmp_path / "nothing.vp")
    (tmp_path / "bad.vp").write_text("not a volume property\n")
    with pytest.raises(OSError, match="bad.vp"):
        vistf.tf_import(tmp_path / "bad.vp")
    with pytest.raises(OSError, match="nothing.nii"):
        vistf.tf_export("ct-bone", to="vtk", volume=tmp_path / "nothing.nii")
    with pytest.raises(ValueError, match="needs volume="):
        vistf.tf_export(vistf.TransferFunction.preset("ct-bone", vistf.read_volume(shared("sim/neghip.slc")), units="range"), to="vtk")


# --- what the calls share: keywords in their own words, TF paths, pairs ------------------------

@pytest.fixture
def tiny():
    return vistf.Volume(np.zeros((4, 4, 4), np.uint8), spacing=(1, 1, 1))


@pytest.mark.parametrize("call, message", [
    (lambda v: vistf.render(v, "no-such-preset"), r'^tf "no-such-preset" is neither a file nor a preset \(presets: ct-bone'),
    (lambda v: vistf.render(v, "ct-bone", up="sideways"), r'^up must be one of \+x -x \+y -y \+z -z .*got "sideways"'),
    (lambda v: vistf.render(v, "ct-bone", flip=["w"]), r'^flip takes x, y or z .*got "w"'),
    (lambda v: vistf.render(v, "ct-bone", tf_units="kelvin"), r'^tf_units must be auto, hu or range, got "kelvin"'),
    (lambda v: vistf.render_views(v, "ct-bone", tf_units="kelvin"), r'^tf_units must be'),
    (lambda v: vistf.render_views(v, "ct-bone", up="+w"), r'^up must be one of'),
    (lambda v: vistf.cluster(v, flip=["q"]), r'^flip takes x, y or z'),
    (lambda v: vistf.tf_export("no-such-preset", to="vtk", volume=v), r'^tf "no-such-preset" is neither'),
])
def test_the_clis_option_names_are_the_keywords_names(tiny, call, message):
    with pytest.raises(ValueError, match=message) as e:
        call(tiny)
    assert "--" not in str(e.value), e.value


def test_a_tf_file_that_is_not_there_is_an_os_error_naming_it(tmp_path, tiny):
    for missing in [str(tmp_path / "missing_tf.json"), "missing_tf.json", "no/such/ct-bone", tmp_path / "missing"]:
        with pytest.raises(vistf.InputError, match=re.escape(str(missing))):
            vistf.render(tiny, missing)
    with pytest.raises(OSError, match="missing_tf.json"):
        vistf.render_views(tiny, tmp_path / "missing_tf.json", tf_units="range")
    with pytest.raises(OSError, match="missing_tf.json"):
        vistf.tf_export(str(tmp_path / "missing_tf.json"), to="vtk", volume=tiny)


def test_tf_export_into_a_folder_that_is_not_there_is_an_os_error(tmp_path, tiny):
    with pytest.raises(OSError, match="no_folder"):
        vistf.tf_export("ct-bone", to="slicer-vp", out=tmp_path / "no_folder" / "x.vp", volume=tiny, views=1)


@pytest.mark.parametrize("call, message", [
    (lambda v: vistf.render(v, "ct-bone", size=(10,)), r"^size must be \(width, height\), got \(10,\)$"),
    (lambda v: vistf.render(v, "ct-bone", size="64x48"), r"^size must be \(width, height\), got '64x48'$"),
    (lambda v: vistf.render(v, "ct-bone", size=(16.5, 16)), r"^size must be \(width, height\)"),
    (lambda v: vistf.render_views(v, "ct-bone", size=(1, 2, 3)), r"^size must be \(width, height\)"),
    (lambda v: vistf.structures("nothing.json", size=(16,)), r"^size must be \(width, height\)"),
    (lambda v: vistf.tf_export("ct-bone", to="vtk", volume=v, vtk_size=[8]), r"^vtk_size must be \(width, height\), got \[8\]$"),
])
def test_a_pair_of_the_wrong_shape_is_a_value_error_naming_it(tiny, call, message):
    with pytest.raises(ValueError, match=message):  # not pybind11's TypeError listing every argument
        call(tiny)


def test_render_views_fits_a_preset_by_tf_units_and_takes_size_as_an_array():
    volume = vistf.Volume(np.arange(16 ** 3, dtype=np.int16).reshape(16, 16, 16) - 1000, spacing=(1, 1, 1))
    as_hu = vistf.render_views(volume, "ct-bone", size=np.array([32, 16]), tile=16, tf_units="hu")
    as_range = vistf.render_views(volume, "ct-bone", size=(32, 16), tile=16, tf_units="range")
    assert as_hu["view"].shape == as_range["view"].shape == (16, 32, 4)
    assert not (as_hu["sheet"] == as_range["sheet"]).all()  # the preset fitted two ways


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

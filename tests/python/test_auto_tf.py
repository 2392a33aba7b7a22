"""auto_tf: the CLI's TF bit for bit, its keywords, errors, progress and cancel."""
import _thread
import json
import os
import threading
import time

import numpy as np
import pytest
import vistf

from conftest import CH2, require, shared


def test_the_tf_is_the_clis_bit_for_bit(cli, tmp_path):
    path = require(CH2)
    cli("auto-tf", path, "-o", tmp_path / "cli.json", "--report", tmp_path / "report.json")
    result = vistf.auto_tf(vistf.read_volume(path))
    result.tf.save(tmp_path / "python.json")
    assert (tmp_path / "python.json").read_bytes() == (tmp_path / "cli.json").read_bytes()
    assert result.tf == vistf.TransferFunction.load(tmp_path / "cli.json")
    assert result.js_divergence_shown < result.js_divergence[0]
    assert set(result.timings) == {"histogram", "visibility_setup", "optimization", "ncut", "color"}


def test_keywords_are_the_clis_options(cli, tmp_path):
    path = shared("sim/fuel.nii.gz")
    cli("auto-tf", path, "-o", tmp_path / "cli.json", "--target", "gmag", "--iterations", 3, "--newton-step", 0.1, "--views", 4,
        "--rays", 32, "--segments", 5, "--opacity-scale", 2, "--step-rule", "scale", "--report", tmp_path / "report.json")
    result = vistf.auto_tf(vistf.read_volume(path), target="gmag", iterations=3, newton_step=0.1, views=4, rays=32, segments=5,
                           opacity_scale=2, step_rule="scale")
    result.tf.save(tmp_path / "python.json")
    assert (tmp_path / "python.json").read_bytes() == (tmp_path / "cli.json").read_bytes()
    assert result.opacity_scale == 2
    assert len(result.js_divergence) == 4


def test_help_documents_every_keyword():
    doc = vistf.auto_tf.__doc__
    for keyword in ["target", "threshold", "prior_int", "prior_sigma", "views", "rays", "iterations", "tolerance", "newton_step",
                    "step_rule", "opacity_scale", "segments", "progress"]:
        assert f"\n  {keyword} " in doc, keyword


@pytest.mark.parametrize(
    "keywords, message",
    [
        ({"iterations": -1}, "iterations must be in 0..1000, got -1"),
        ({"newton_step": 0}, "newton_step must be in"),
        ({"target": "brightest"}, "target must be in"),
        ({"views": 0}, "views must be in"),
        ({"views": "all7"}, "views must be"),
        ({"rays": 8}, "rays must be in"),
        ({"opacity_scale": 100}, "opacity_scale must be"),
        ({"prior_int": 300}, "prior_int must be in"),
        ({"step_rule": "halve"}, "step_rule must be"),
    ],
)
def test_a_parameter_out_of_range_raises_value_error_naming_it(keywords, message):
    volume = vistf.Volume(np.zeros((4, 4, 4), np.uint8), spacing=(1, 1, 1))
    with pytest.raises(ValueError, match=message):
        vistf.auto_tf(volume, **keywords)


def test_progress_reports_each_stage_in_order():
    seen = []
    vistf.auto_tf(vistf.read_volume(shared("sim/fuel.nii.gz")), iterations=2, progress=lambda stage, fraction: seen.append((stage, fraction)))
    stages = list(dict.fromkeys(stage for stage, _ in seen))
    assert stages[0] == "histogram" and "newton" in stages and stages[-1] == "colour", stages
    assert all(0 <= f <= 1 for _, f in seen)


def test_an_exception_in_the_callback_stops_the_work_and_is_raised():
    class Stop(Exception):
        pass

    def stop_at_newton(stage, fraction):
        if stage == "newton":
            raise Stop("enough")

    with pytest.raises(Stop, match="enough"):
        vistf.auto_tf(vistf.read_volume(shared("sim/fuel.nii.gz")), progress=stop_at_newton)


def test_ctrl_c_cancels_between_steps():
    volume = vistf.read_volume(require(CH2))
    started = time.monotonic()
    full = None
    timer = threading.Timer(0.5, _thread.interrupt_main)  # what Ctrl-C does: SIGINT's handler on the main thread
    timer.start()
    try:
        with pytest.raises(KeyboardInterrupt):
            full = vistf.auto_tf(volume, iterations=1000, tolerance=0)
    finally:
        timer.cancel()
    assert full is None
    assert time.monotonic() - started < 30  # 1000 iterations take minutes; the cancel comes within one step
    assert vistf.auto_tf(vistf.read_volume(shared("sim/fuel.nii.gz")), iterations=1).tf.is_2d  # the context still works


def test_the_provenance_names_the_volumes_file():
    path = shared("sim/fuel.nii.gz")
    assert vistf.auto_tf(vistf.read_volume(path), iterations=1).tf.provenance["input"] == os.path.abspath(path)  # absolute, symlinks kept, as the CLI writes it
    from_array = vistf.Volume(np.asarray(vistf.read_volume(path).array), spacing=(1, 1, 1))
    assert "input" not in vistf.auto_tf(from_array, iterations=1).tf.provenance


def test_diagnostics_are_the_clis_pictures(cli, tmp_path):
    path = shared("sim/fuel.nii.gz")
    cli("auto-tf", path, "-o", tmp_path / "cli.json", "--iterations", 2)
    result = vistf.auto_tf(vistf.read_volume(path), iterations=2)
    pictures = result.diagnostics()
    assert set(pictures) == {"histogram", "visibility", "convergence"}
    for name, image in pictures.items():
        vistf.write_png(tmp_path / f"python_{name}.png", image)
        assert (tmp_path / f"python_{name}.png").read_bytes() == (tmp_path / f"cli_{name}.png").read_bytes(), name
    # save() writes what -o writes: the TF and the three pictures beside it.
    written = result.save(tmp_path / "saved.json")
    assert written == [str(tmp_path / f"saved{s}") for s in (".json", "_histogram.png", "_visibility.png", "_convergence.png")]
    for suffix in (".json", "_histogram.png", "_visibility.png", "_convergence.png"):
        assert (tmp_path / f"saved{suffix}").read_bytes() == (tmp_path / f"cli{suffix}").read_bytes(), suffix
    with pytest.raises(ValueError, match="must end in .json"):
        result.save(tmp_path / "saved.txt")


def test_d_js_per_evaluation_is_the_clis_report(cli, tmp_path):
    path = shared("sim/fuel.nii.gz")
    cli("auto-tf", path, "-o", tmp_path / "cli.json", "--iterations", 2, "--report", tmp_path / "report.json")
    report = json.loads((tmp_path / "report.json").read_text())
    result = vistf.auto_tf(vistf.read_volume(path), iterations=2)
    assert result.js_divergence == pytest.approx(report["js_divergence"], rel=1e-12)  # the report keeps 13 digits

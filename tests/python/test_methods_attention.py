"""vistf.attention (issue 34): fixmap, aoi, rank, saliency and score as the CLI's, and their
errors."""
import json

import numpy as np
import pytest
import vistf

from conftest import ROOT, SHARED_DATA, close, require, same_bytes


def osie(name):
    return require(SHARED_DATA.parent / "attention" / "osie" / name)


# --- attention -------------------------------------------------------------------------------

@pytest.fixture
def aoi_file(tmp_path):
    path = tmp_path / "aoi.json"
    path.write_text(json.dumps({"aois": [{"name": "centre", "importance": 2, "circle": [400, 300, 120]},
                                         {"name": "left", "polygon": [[0, 0], [200, 0], [200, 600], [0, 600]]}]}))
    return path


def test_attention_fixmap_and_aoi_as_the_cli(cli, tmp_path, aoi_file):
    fixations, image = osie("osie_fixations_1001-1011.csv"), osie("1001.jpg")
    cli("attention", "fixmap", "--fixations", fixations, "--image", image, "-o", tmp_path / "cli.png", "--overlay", tmp_path / "cli_o.png",
            "--overlay-width", 200, "--binary", tmp_path / "cli_b.png", "--report", tmp_path / "fixmap.json")
    result = vistf.attention.fixmap(fixations, image)
    result.save(tmp_path / "py.png", overlay=tmp_path / "py_o.png", overlay_width=200, binary=tmp_path / "py_b.png")
    for theirs, ours in [("cli.png", "py.png"), ("cli_o.png", "py_o.png"), ("cli_b.png", "py_b.png")]:
        assert same_bytes(tmp_path / theirs, tmp_path / ours), theirs
    report = json.loads((tmp_path / "fixmap.json").read_text())
    assert result.fixations.used == report["fixations_used"] and result.fixations.read == report["fixations_read"]
    assert result.fixations.dropped_by_reason == report["dropped_by_reason"] and result.fixated_pixels == report["fixated_pixels"]
    assert result.stimulus == "1001.jpg" and result.map.shape == (600, 800) and result.map.max() == 1
    vistf.attention.write_map(tmp_path / "again.png", result.map)
    assert same_bytes(tmp_path / "cli.png", tmp_path / "again.png")

    cli("attention", "aoi", "--map", tmp_path / "cli.png", "--aoi", aoi_file, "--report", tmp_path / "aoi_report.json")
    quality = vistf.attention.aoi(aoi_file, map=tmp_path / "cli.png")
    report = json.loads((tmp_path / "aoi_report.json").read_text())
    assert close(report["q"], quality["q"]) and [a["pixels"] for a in quality["aois"]] == [a["pixels"] for a in report["aois"]]
    cli("attention", "aoi", "--fixations", fixations, "--image", image, "--aoi", aoi_file, "--report", tmp_path / "aoi_report2.json")
    quality = vistf.attention.aoi(aoi_file, fixations=fixations, image=image)
    assert close(json.loads((tmp_path / "aoi_report2.json").read_text())["q"], quality["q"]) and quality["fixations"].used == result.fixations.used


def test_attention_rank_saliency_and_score_as_the_cli(cli, tmp_path, aoi_file):
    fixations, images = osie("osie_fixations_1001-1011.csv"), [osie("1001.jpg"), osie("1002.jpg")]
    (tmp_path / "cli").mkdir()
    (tmp_path / "py").mkdir()
    cli("attention", "rank", "--fixations", fixations, "--images", *images, "--aoi", aoi_file, "--csv", tmp_path / "cli.csv",
            "--markdown", tmp_path / "cli.md", "--overlays", tmp_path / "cli", "--report", tmp_path / "rank.json")
    ranked = vistf.attention.rank(fixations, images, aoi_file)
    ranked.save(csv=tmp_path / "py.csv", markdown=tmp_path / "py.md", overlays=tmp_path / "py")
    for theirs, ours in [("cli.csv", "py.csv"), ("cli.md", "py.md"), ("cli/1001_attention.png", "py/1001_attention.png"),
                    ("cli/1002_attention.png", "py/1002_attention.png")]:
        assert same_bytes(tmp_path / theirs, tmp_path / ours), theirs
    report = json.loads((tmp_path / "rank.json").read_text())
    assert [(r["image"], r["rank"]) for r in ranked.rows] == [(r["image"], r["rank"]) for r in report["ranking"]]
    assert all(close(a["q"], b["q"]) for a, b in zip(report["ranking"], ranked.rows))

    cli("attention", "saliency", "--image", images[0], "-o", tmp_path / "cli_s.png", "--overlay", tmp_path / "cli_so.png", "--conspicuity",
            "--border", 0.2)
    saliency = vistf.attention.saliency(images[0], border=0.2)
    saliency.save(tmp_path / "py_s.png", overlay=tmp_path / "py_so.png", conspicuity=True)
    for suffix in ["s.png", "so.png", "s_intensity.png", "s_color.png", "s_orientation.png"]:
        assert same_bytes(tmp_path / f"cli_{suffix}", tmp_path / f"py_{suffix}"), suffix
    assert saliency.saliency.shape == (600, 800)

    cli("attention", "score", "--saliency", tmp_path / "cli_s.png", "--fixations", fixations, "--image", images[0], "--splits", 10,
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
    # The library's message names the options as Python spells them.
    (lambda: vistf.attention.score(np.zeros((20, 20)), osie("osie_fixations_1001-1011.csv")), "image or stimulus, or pool them all with all_images=True"),
    (lambda: vistf.attention.aoi("aoi.json"), "either map or fixations"),
    (lambda: vistf.attention.score(np.zeros((600, 800)), osie("osie_fixations_1001-1011.csv"), stimulus="1001.jpg", fixation_map=np.ones((5, 5))),
     "fixation_map is 5 x 5, the grid 800 x 600"),
    (lambda: vistf.attention.score(np.zeros((600, 800)), osie("osie_fixations_1001-1011.csv"), stimulus="1001.jpg", all_images=True),
     "give stimulus or all_images=True, not both"),
])
def test_attention_bad_arguments_raise_value_error(call, message):
    with pytest.raises(ValueError, match=message):
        call()


def test_attention_rank_with_a_stimulus_message_that_names_no_trial_raises_os_error(tmp_path):
    # Every image would get every fixation: identical rows. Refused as the CLI refuses it.
    tiny = ROOT / "tests" / "corpus" / "gaze" / "good" / "tiny.asc"
    aoi_file = tmp_path / "aoi.json"
    aoi_file.write_text(json.dumps({"aois": [{"name": "centre", "circle": [200, 150, 20]}]}))
    images = [tmp_path / "a.png", tmp_path / "b.png"]
    for image in images:
        vistf.write_png(image, np.full((300, 400, 4), 100, np.uint8))
    with pytest.raises(OSError, match="stimulus_msg \"NO_SUCH %s\" matches no MSG line"):
        vistf.attention.rank(tiny, images, aoi_file, stimulus_msg="NO_SUCH %s")


def test_attention_bad_files_raise_os_error(tmp_path):
    with pytest.raises(OSError, match="nothing.csv"):
        vistf.attention.fixmap(tmp_path / "nothing.csv", osie("1001.jpg"))
    with pytest.raises(OSError, match="nothing.jpg"):
        vistf.attention.saliency(tmp_path / "nothing.jpg")
    with pytest.raises(OSError, match="nothing.json"):
        vistf.attention.aoi(tmp_path / "nothing.json", map=np.ones((10, 10)))

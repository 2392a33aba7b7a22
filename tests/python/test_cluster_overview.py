"""vistf.cluster's overview keywords (issue 35) against `vistf cluster --overview STYLE`."""
import json

import pytest
import vistf

from conftest import shared

SMALL = {"som": 8, "clusters": 4, "sample": 1.0, "features": "int,mean"}


@pytest.mark.parametrize("style", ["visibility", "eq411"])
def test_the_overview_visibility_is_the_clis(cli, tmp_path, style):
    path = shared("sim/fuel.nii.gz")
    cli("cluster", path, "-o", tmp_path / "s.json", "--som", 8, "--clusters", 4, "--sample", 1, "--features", "int,mean",
        "--overview", style, "--report", tmp_path / "r.json")
    report = json.loads((tmp_path / "r.json").read_text())
    ours = vistf.cluster(vistf.read_volume(path), overview_style=style, **SMALL).overview_visibility
    assert ours["style"] == report["overview"]["style"] == style
    assert ours["visibility_share"] == pytest.approx([c["visibility_share"] for c in report["clusters"]], rel=1e-11)
    assert ours["opacity"] == pytest.approx([c["opacity"] for c in report["clusters"]], rel=1e-6)  # the report has floats
    assert ours["js_divergence_after"] == pytest.approx(report["overview"]["js_divergence_after"], rel=1e-11, abs=1e-15)
    assert ours["clusters_above_1_percent"] == report["overview"]["clusters_above_1_percent"]


def test_importance_takes_a_list_of_weights_and_checks_it():
    volume = vistf.read_volume(shared("sim/fuel.nii.gz"))
    shares = vistf.cluster(volume, importance=[0, 0, 1, 1], size_floor=0, **SMALL).overview_visibility["visibility_share"]
    assert shares[0] == 0 and shares[1] == 0 and shares[2] > 0 and shares[3] > 0
    with pytest.raises(ValueError, match="one weight per cluster"):
        vistf.cluster(volume, importance=[1, 2], **SMALL)
    with pytest.raises(ValueError, match="overview_style"):
        vistf.cluster(volume, overview_style="brightest", **SMALL)
    with pytest.raises(ValueError, match="size_floor"):
        vistf.cluster(volume, size_floor=1.5, **SMALL)

"""render and render_views: the CLI's pictures bit for bit, as (height, width, 4) uint8."""
import numpy as np
import pytest
import vistf

from conftest import shared


@pytest.fixture(scope="module")
def engine_tf(tmp_path_factory):
    folder = tmp_path_factory.mktemp("tf")
    volume = vistf.read_volume(shared("ct/engine.nii.gz"))
    tf = vistf.auto_tf(volume, iterations=2, rays=64)
    tf.tf.save(folder / "tf.json")
    return volume, folder / "tf.json"


def test_render_is_the_clis_png_bit_for_bit(cli, tmp_path, engine_tf):
    volume, tf_path = engine_tf
    cli("render", volume.source, "--tf", tf_path, "--size", "160x120", "--view", "+y", "-o", tmp_path / "cli.png")
    image = vistf.render(volume, vistf.TransferFunction.load(tf_path), view="+y", size=(160, 120))
    assert image.shape == (120, 160, 4) and image.dtype == np.uint8
    vistf.write_png(tmp_path / "python.png", image)
    assert (tmp_path / "python.png").read_bytes() == (tmp_path / "cli.png").read_bytes()


def test_render_takes_a_preset_and_the_clis_camera_options(cli, tmp_path):
    path = shared("ct/totalseg/example_ct_sm.nii.gz")
    cli("render", path, "--tf", "ct-bone", "--size", "96x96", "--azimuth", 60, "--elevation", -10, "--ortho", "--shading", "off",
        "--exposure", 1, "--background", "1,1,1", "-o", tmp_path / "cli.png")
    image = vistf.render(vistf.read_volume(path), "ct-bone", size=(96, 96), azimuth=60, elevation=-10, ortho=True, shading=False,
                         exposure=1, background=(1, 1, 1))
    vistf.write_png(tmp_path / "python.png", image)
    assert (tmp_path / "python.png").read_bytes() == (tmp_path / "cli.png").read_bytes()


def test_render_views_are_auto_tf_renders(cli, tmp_path):
    path = shared("sim/fuel.nii.gz")
    cli("auto-tf", path, "-o", tmp_path / "tf.json", "--iterations", 2, "--render", tmp_path / "cli.png")
    pictures = vistf.render_views(vistf.read_volume(path), vistf.TransferFunction.load(tmp_path / "tf.json"))
    vistf.write_png(tmp_path / "python.png", pictures["view"])
    vistf.write_png(tmp_path / "python_views.png", pictures["sheet"])
    assert (tmp_path / "python.png").read_bytes() == (tmp_path / "cli.png").read_bytes()
    assert (tmp_path / "python_views.png").read_bytes() == (tmp_path / "cli_views.png").read_bytes()
    assert pictures["exposure_gain"] >= 1


def test_the_image_owns_its_pixels_once():
    volume = vistf.Volume(np.full((8, 8, 8), 200, np.uint8), spacing=(1, 1, 1))
    image = vistf.render(volume, "ct-bone", size=(32, 16))
    assert image.shape == (16, 32, 4)
    assert not image.flags.owndata and image.base is not None  # the readback's own buffer, not a copy of it


@pytest.mark.parametrize(
    "keywords, message",
    [
        ({"size": (0, 10)}, "size must be in"),
        ({"step": 0}, "step must be in"),
        ({"view": "+w"}, "view must be"),
        ({"exposure": -1}, "exposure must be"),
        ({"elevation": 100}, "elevation must be in"),
        ({"background": (2, 0, 0)}, "background"),
        ({"up": "sideways"}, "up must be one of"),
        ({"fov": 200}, "fov must be in"),
        ({"distance": 0.5}, "distance must be in"),
        # 4 GiB, past what any device binds as one image buffer (a 32-bit range): said, naming size.
        ({"size": (16384, 16384)}, "size 16384x16384 needs a .* image buffer, more than"),
    ],
)
def test_bad_render_parameters_raise_value_error(keywords, message):
    volume = vistf.Volume(np.zeros((4, 4, 4), np.uint8), spacing=(1, 1, 1))
    with pytest.raises(ValueError, match=message):
        vistf.render(volume, "ct-bone", **keywords)


def test_a_tf_that_is_neither_file_nor_preset_is_a_value_error():
    volume = vistf.Volume(np.zeros((4, 4, 4), np.uint8), spacing=(1, 1, 1))
    with pytest.raises(ValueError, match="no-such-preset"):
        vistf.render(volume, "no-such-preset")

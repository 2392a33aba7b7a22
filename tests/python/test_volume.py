"""Volume: the axis order (z, y, x) against nibabel's, numpy views, and bad input."""
import gzip

import nibabel as nib
import numpy as np
import pytest
import vistf

from conftest import CH2, require, shared


def test_read_volume_is_z_y_x_of_nibabels_x_y_z():
    img = nib.load(require(CH2))
    v = vistf.read_volume(CH2)
    assert v.array.shape == img.shape[::-1] == (181, 217, 181)
    assert v.dims == [181, 217, 181]
    np.testing.assert_array_equal(v.array, np.asarray(img.dataobj).transpose(2, 1, 0))
    np.testing.assert_allclose(v.affine, img.affine)


@pytest.mark.parametrize("relative", ["mr/monai/anatomical.nii", "ct/totalseg/example_ct_sm.nii.gz"])
def test_from_nibabel_equals_vistfs_own_reader(relative):
    # anatomical.nii is big-endian with a mirrored x axis; example_ct_sm has 3 mm voxels.
    path = shared(relative)
    ours, theirs = vistf.read_volume(path), vistf.Volume.from_nibabel(nib.load(path))
    np.testing.assert_array_equal(ours.array, theirs.array)
    assert ours.array.dtype == theirs.array.dtype.newbyteorder("=")
    np.testing.assert_allclose(ours.spacing, theirs.spacing)
    np.testing.assert_allclose(ours.direction, theirs.direction, atol=1e-12)
    np.testing.assert_allclose(ours.origin, theirs.origin, atol=1e-9)


def test_a_numpy_volume_means_what_the_same_array_written_by_nibabel_means(tmp_path):
    # Distinct sizes and values per axis, so that any transposition shows.
    x, y, z = 5, 4, 3
    xyz = (np.arange(x)[:, None, None] + 10 * np.arange(y)[None, :, None] + 100 * np.arange(z)[None, None, :]).astype(np.int16)
    affine = np.diag([0.5, 2.0, 3.0, 1.0])
    nib.Nifti1Image(xyz, affine).to_filename(tmp_path / "axes.nii")
    from_file = vistf.read_volume(tmp_path / "axes.nii")
    from_array = vistf.Volume(xyz.transpose(2, 1, 0), spacing=(0.5, 2.0, 3.0))
    assert from_array.dims == [x, y, z]
    np.testing.assert_array_equal(from_file.array, from_array.array)
    assert from_array.array[2, 1, 4] == 4 + 10 + 200  # array[z, y, x]
    assert from_file.spacing == from_array.spacing == [0.5, 2.0, 3.0]


def test_array_is_a_read_only_view_not_a_copy():
    v = vistf.Volume(np.zeros((3, 4, 5), np.float32), spacing=(1, 1, 1))
    a, b = v.array, v.array
    assert np.shares_memory(a, b)
    assert not a.flags.writeable
    with pytest.raises(ValueError):
        a[0, 0, 0] = 1
    del v
    assert a.sum() == 0  # the view keeps its volume alive


def test_a_volume_copies_the_array_it_is_made_from():
    source = np.ones((2, 3, 4), np.uint8)
    v = vistf.Volume(source, spacing=(1, 1, 1))
    source[:] = 7
    assert v.array.max() == 1


def test_strided_and_fortran_arrays_are_taken_in_their_logical_order():
    c = np.arange(60, dtype=np.float64).reshape(3, 4, 5)
    for a in (np.asfortranarray(c), c[:, :, ::-1], c.transpose(0, 1, 2).copy(order="F")):
        np.testing.assert_array_equal(vistf.Volume(a, spacing=(1, 1, 1)).array, a)


@pytest.mark.parametrize(
    "array, spacing, words",
    [
        (np.zeros((4, 4)), (1, 1, 1), "array must be 3-D"),
        (np.zeros((2, 2, 2), np.int64), (1, 1, 1), "dtype int64"),
        (np.zeros((2, 2, 2), np.complex64), (1, 1, 1), "dtype complex64"),
        (np.zeros((0, 2, 2), np.uint8), (1, 1, 1), "must not be empty"),
        (np.zeros((2, 2, 2), np.uint8), (1, -1, 1), "spacing"),
        (np.zeros((2, 2, 2), np.uint8), (1, float("nan"), 1), "spacing"),
    ],
)
def test_bad_arrays_raise_value_error_naming_the_argument(array, spacing, words):
    with pytest.raises(ValueError, match=words):
        vistf.Volume(array, spacing=spacing)


def test_direction_and_origin_are_checked():
    a = np.zeros((2, 2, 2), np.uint8)
    with pytest.raises(ValueError, match="direction"):
        vistf.Volume(a, spacing=(1, 1, 1), direction=np.zeros((3, 3)))
    with pytest.raises(ValueError, match="origin needs direction"):
        vistf.Volume(a, spacing=(1, 1, 1), origin=(0, 0, 0))


def test_a_missing_or_truncated_file_raises_oserror_naming_it(tmp_path):
    with pytest.raises(OSError, match="no_such.nii"):
        vistf.read_volume(tmp_path / "no_such.nii")
    truncated = tmp_path / "truncated.nii.gz"
    data = gzip.compress(gzip.decompress(shared("sim/fuel.nii.gz").read_bytes())[:2000])
    truncated.write_bytes(data)
    with pytest.raises(vistf.InputError, match="truncated.nii.gz"):
        vistf.read_volume(truncated)
    assert issubclass(vistf.InputError, OSError)


def test_a_frame_out_of_range_raises_value_error_naming_frame(tmp_path):
    with pytest.raises(ValueError, match="frame"):
        vistf.read_volume(shared("sim/fuel.nii.gz"), frame=3)


def test_reader_warnings_are_python_warnings(tmp_path):
    four_d = np.zeros((4, 3, 2, 2), np.uint8)
    nib.Nifti1Image(four_d, np.eye(4)).to_filename(tmp_path / "4d.nii")
    with pytest.warns(UserWarning, match="volume"):
        v = vistf.read_volume(tmp_path / "4d.nii")
    assert v.frames == 2 and v.frame == 0 and v.warnings
    assert vistf.read_volume(tmp_path / "4d.nii", frame=1).frame == 1


def test_a_path_object_and_a_string_both_work():
    path = shared("sim/fuel.nii.gz")
    assert vistf.read_volume(path).dims == vistf.read_volume(str(path)).dims

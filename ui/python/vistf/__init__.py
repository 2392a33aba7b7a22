"""vistf: importance-driven transfer-function design for medical volume rendering.

The same pipeline calls as the ``vistf`` command line, on numpy arrays:

    import nibabel as nib, vistf
    volume = vistf.Volume.from_nibabel(nib.load("ch2.nii.gz"))
    result = vistf.auto_tf(volume)             # keywords as the CLI's options
    image = vistf.render(volume, result.tf)    # (height, width, 4) uint8

Axis order: ``Volume.array`` is (z, y, x), as SimpleITK's GetArrayFromImage; nibabel's
arrays are (x, y, z), which ``Volume.from_nibabel`` transposes (a view, with the affine kept).
"""
import warnings as _warnings

import numpy as _np

from ._vistf import *  # noqa: F401,F403  (the compiled calls and classes)
from ._vistf import Volume, __version__  # noqa: F401


def _from_nibabel(img, frame=None):
    """A Volume from a nibabel image: its data (x, y, z) as (z, y, x), its affine as spacing,
    direction (RAS+) and origin. ``frame`` picks the volume of a 4-D image (None: the first,
    with a warning, as read_volume does)."""
    if not (hasattr(img, "dataobj") and hasattr(img, "affine")):
        raise ValueError(f"img must be a nibabel image (with dataobj and affine), got {type(img).__name__}")
    shape = tuple(img.shape)
    frames = shape[3] if len(shape) == 4 else 1
    if len(shape) not in (3, 4) or (len(shape) == 4 and frames < 1):
        raise ValueError(f"img must be a 3-D or 4-D image, got shape {shape}")
    chosen = 0 if frame is None else frame
    if not 0 <= chosen < frames:
        raise ValueError(f"frame must be in 0..{frames - 1}, got {frame}")
    if frames > 1 and frame is None:
        _warnings.warn(f"img has {frames} volumes (4-D); using the first (frame=0)", UserWarning, stacklevel=3)
    data = _np.asanyarray(img.dataobj[..., chosen] if len(shape) == 4 else img.dataobj)
    affine = _np.asarray(img.affine, dtype=float)
    spacing = _np.linalg.norm(affine[:3, :3], axis=0)
    if not _np.all(spacing > 0):
        raise ValueError(f"img's affine has a zero axis: {affine[:3, :3].tolist()}")
    return Volume(data.transpose(2, 1, 0), spacing=tuple(spacing), origin=tuple(affine[:3, 3]), direction=affine[:3, :3] / spacing,
                  frame=chosen, frames=frames)


def _affine(self):
    """The 4 x 4 voxel-to-RAS+ matrix of (x, y, z) indices, as nibabel's; None without a direction."""
    if self.direction is None:
        return None
    a = _np.eye(4)
    a[:3, :3] = self.direction * _np.asarray(self.spacing)
    a[:3, 3] = self.origin if self.origin is not None else 0.0
    return a


Volume.from_nibabel = staticmethod(_from_nibabel)
Volume.affine = property(_affine)

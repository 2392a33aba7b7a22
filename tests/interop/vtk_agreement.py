#!/usr/bin/env python3
"""Do vistf's exported TFs render in VTK as they do in vistf?

Designs an auto-TF on a CT with vistf, exports it as the 2-D table (`--to vtk`, .vti) and as
Slicer's separable form (`--to slicer-vp`), renders both in VTK's GPU ray caster and in vistf
under the same orthographic camera, and compares the opacity images (Pearson r) and the
colour (mean absolute luminance difference). Perturbed exports (gradient axis doubled,
intensity domain shifted by 10% of the data range) must fall below the floors, so the test
is shown to fail when an axis is wrong. The two VTK conventions the exporter writes for are
measured on synthetic volumes (probe_vtk) and checked: VTK's |grad| is per mean voxel
spacing, and a 2-D table's alpha is per sample (the unit distance is ignored).

Run under a display: xvfb-run -a /usr/bin/python3 tests/interop/vtk_agreement.py --vistf build/vistf
Exit: 0 pass, 1 fail, 77 skipped (no vtk, or no volume outside CI).
"""
import argparse
import importlib.util
import json
import math
import os
import subprocess
import sys

SKIP = 77
SIZE = 256          # pixels per side of every render
STEP_VOXELS = 0.5   # vistf's --step, in voxels of the smallest spacing
VIEW = "+z"         # the axial view: the CT's widest footprint (122 x 101 voxels)
FOOTPRINT = 0.02    # opacity above which a pixel counts for the luminance difference

# Floors: Pearson r of the opacity images at least min_r, mean |luma difference| (of 255) at
# most max_dy. Measured on example_ct_sm, view +z, 256^2 (2-core EPYC, Mesa llvmpipe for VTK
# 9.1, lavapipe for vistf; BENCHMARKS.md, "TF export: agreement with VTK"):
#   an export with |grad| per mm and the .vti's alpha per unit distance (the first exporter,
#   wrong for VTK 9.1)                          2-D r 0.735, luma 52.1; .vp r 0.868, luma 23.1
#   export in VTK's units (the exporter now)    2-D r 0.935, luma 9.0;  .vp r 0.977, luma 4.2
#   the same with the gradient axis doubled     2-D r 0.833, luma 26.0; .vp r 0.865, luma 21.1
#   the same with intensity shifted by 10%      2-D r 0.436, luma 88.9; .vp r 0.537, luma 90.0
# What remains of the difference is the renderers' gradients: vistf
# interpolates per-voxel central-difference magnitudes (8-bit), VTK takes central
# differences of the interpolated field at each sample, and the 2-D table, with 16 gradient
# bins, depends on the gradient more than the separable fit. Each floor sits about midway
# between a right export and the nearest wrong one (gradient x2), so either way the margin
# is about 0.03 to 0.05 in r and 4 to 8 luma levels; renders are deterministic (no jitter,
# llvmpipe and lavapipe), so the margin is for other drivers and VTK versions.
FLOORS = {
    "2d": {"min_r": 0.90, "max_dy": 13.0},
    "vp": {"min_r": 0.93, "max_dy": 10.0},
}


def parse_args():
    here = os.path.dirname(os.path.abspath(__file__))
    shared = os.environ.get("VISTF_SHARED") or os.path.join(here, "..", "..", "..", "shared")
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--vistf", required=True, help="the vistf binary")
    p.add_argument("--volume", default=os.path.join(shared, "data", "ct", "totalseg", "example_ct_sm.nii.gz"),
                   help="a CT in HU (default: ../shared's totalseg example_ct_sm, or $VISTF_SHARED's)")
    p.add_argument("--workdir", default="vtk_agreement_out", help="where the TF, exports and renders go")
    p.add_argument("--json", help="write the figures here")
    p.add_argument("--png", action="store_true", help="write side-by-side PNGs (vistf | VTK) to the workdir")
    p.add_argument("--picture", help="write the labelled vistf-vs-VTK picture (docs) here")
    return p.parse_args()


def skip(why):
    print("skipped: " + why)
    sys.exit(SKIP)


def import_vtk():
    try:
        import numpy  # noqa: F401
        import vtkmodules.all as vtk
        from vtkmodules.util import numpy_support
    except ImportError as e:
        skip("vtk or numpy is not importable (%s); use Debian's /usr/bin/python3 with python3-vtk9" % e)
    return vtk, numpy_support


# --- vistf --------------------------------------------------------------------------------

def vistf(args, *cmd):
    r = subprocess.run([args.vistf, *cmd], capture_output=True, text=True)
    if r.returncode != 0:
        sys.exit("vistf %s failed (%d):\n%s%s" % (" ".join(cmd), r.returncode, r.stdout, r.stderr))
    return r.stdout


def design_and_export(args):
    """The auto-TF and its two exports; returns their paths."""
    w = args.workdir
    tf, vti, vp = (os.path.join(w, n) for n in ("tf.json", "t.vti", "t.vp"))
    vistf(args, "auto-tf", args.volume, "-o", tf)
    vistf(args, "tf", "export", tf, "--to", "vtk", "-o", vti, "--volume", args.volume)
    vistf(args, "tf", "export", tf, "--to", "slicer-vp", "-o", vp, "--volume", args.volume)
    return tf, vti, vp


def vistf_render(args, tf, background, out):
    # The camera VTK is given in vtk_camera(): vistf's +x orthographic view.
    vistf(args, "render", args.volume, "--tf", tf, "-o", out, "--ortho", "--view", VIEW, "--shading", "off",
          "--step", str(STEP_VOXELS), "--no-jitter", "--exposure", "1", "--size", "%dx%d" % (SIZE, SIZE),
          "--background", ",".join(str(c) for c in background))
    return out


# --- VTK ----------------------------------------------------------------------------------

class Vtk:
    """One offscreen window, reused for every render (a new GL context per render is slow)."""

    def __init__(self, vtk, ns, volume_path=None, image=None, size=SIZE):
        self.vtk, self.ns, self.size = vtk, ns, size
        if image is None:
            reader = vtk.vtkNIFTIImageReader()
            reader.SetFileName(volume_path)
            reader.Update()
            image = reader.GetOutput()
        self.image = image
        # vtkNIFTIImageReader keeps the grid (it ignores qform/sform); vistf's view frame for
        # this file is the identity (sform diag(1,1,1): grid x,y,z = right, anterior,
        # superior), so grid axes match; a file with another orientation would need its axes
        # permuted and flipped here (engine/render/view_frame.cpp).
        self.spacing = self.image.GetSpacing()
        self.window = vtk.vtkRenderWindow()
        self.window.SetOffScreenRendering(1)
        self.window.SetSize(size, size)
        self.renderer = vtk.vtkRenderer()
        self.window.AddRenderer(self.renderer)
        self.mapper = vtk.vtkGPUVolumeRayCastMapper()
        self.mapper.SetInputData(self.image)
        # The same sampling as vistf's --step 0.5 --no-jitter.
        self.mapper.AutoAdjustSampleDistancesOff()
        self.mapper.LockSampleDistanceToInputSpacingOff()
        self.mapper.SetSampleDistance(STEP_VOXELS * min(self.spacing))
        self.mapper.UseJitteringOff()
        self.volume = vtk.vtkVolume()
        self.volume.SetMapper(self.mapper)
        self.renderer.AddVolume(self.volume)
        self.vtk_camera()

    def vtk_camera(self):
        """vistf's `--ortho --view VIEW` (engine/render/camera.cpp): the eye on that side, +z up
        (+y for views along z), half height 1.02 x the bounding sphere's radius of the box
        dims x spacing. VTK's box is (dims - 1) x spacing (points at voxel centres): the same
        centre, half a voxel less on each side."""
        dims = self.image.GetDimensions()
        radius = 0.5 * math.sqrt(sum((d * s) ** 2 for d, s in zip(dims, self.spacing)))
        b = self.image.GetBounds()
        centre = [(b[0] + b[1]) / 2, (b[2] + b[3]) / 2, (b[4] + b[5]) / 2]
        cam = self.renderer.GetActiveCamera()
        cam.ParallelProjectionOn()
        cam.SetFocalPoint(*centre)
        axis, sign = "xyz".index(VIEW[1]), 1 if VIEW[0] == "+" else -1
        eye = list(centre)
        eye[axis] += sign * 4 * radius
        cam.SetPosition(*eye)
        cam.SetViewUp(*((0, 1, 0) if axis == 2 else (0, 0, 1)))
        cam.SetParallelScale(1.02 * radius)
        self.renderer.ResetCameraClippingRange()

    def render(self, prop, background):
        """RGB in [0, 1], top row first."""
        import numpy as np
        self.volume.SetProperty(prop)
        self.renderer.SetBackground(*background)
        self.window.Render()
        grab = self.vtk.vtkWindowToImageFilter()
        grab.SetInput(self.window)
        grab.ReadFrontBufferOff()
        grab.Update()
        out = grab.GetOutput()
        rgb = self.ns.vtk_to_numpy(out.GetPointData().GetScalars()).reshape(self.size, self.size, -1)[..., :3]
        return np.flipud(rgb).astype(np.float64) / 255.0


def read_png(vtk, ns, path):
    import numpy as np
    r = vtk.vtkPNGReader()
    r.SetFileName(path)
    r.Update()
    im = r.GetOutput()
    w, h, _ = im.GetDimensions()
    a = ns.vtk_to_numpy(im.GetPointData().GetScalars()).reshape(h, w, -1)[..., :3]
    return np.flipud(a).astype(np.float64) / 255.0


def load_apply_module(vti):
    """The exporter's own t_apply.py, so the test checks what users run."""
    path = os.path.splitext(vti)[0] + "_apply.py"
    spec = importlib.util.spec_from_file_location("vistf_apply", path)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def table_array(vtk, ns, table):
    import numpy as np
    w, h, _ = table.GetDimensions()
    return np.array(ns.vtk_to_numpy(table.GetPointData().GetScalars()).reshape(h, w, 4))


def table_image(vtk, ns, arr):
    h, w, _ = arr.shape
    im = vtk.vtkImageData()
    im.SetDimensions(w, h, 1)
    a = ns.numpy_to_vtk(arr.reshape(-1, 4).astype("float32"), deep=1)
    a.SetNumberOfComponents(4)
    im.GetPointData().SetScalars(a)
    return im


def property_2d(vtk, apply_mod, mapper, table=None):
    prop = apply_mod.apply(vtk.vtkVolumeProperty(), mapper)
    if table is not None:
        prop.SetTransferFunction2D(table)
    return prop


def read_vp(path):
    """Slicer's .vp: 9 lines; functions are counts of values, then the values."""
    lines = open(path).read().split("\n")
    def fn(line, k):
        v = [float(t) for t in line.split()]
        assert int(v[0]) == len(v) - 1, "%s: count %d for %d values" % (path, v[0], len(v) - 1)
        return [tuple(v[1 + i:1 + i + k]) for i in range(0, len(v) - 1, k)]
    return {"interpolation": int(lines[0]), "shade": int(lines[1]),
            "scalar": fn(lines[6], 2), "gradient": fn(lines[7], 2), "colour": fn(lines[8], 4)}


def property_vp(vtk, vp, shift=0.0, gradient_scale=1.0):
    """The .vp as Slicer loads it (opacity per 1 mm, VTK's default unit distance).
    shift moves the intensity axis; gradient_scale multiplies the gradient axis."""
    so, go, ctf = vtk.vtkPiecewiseFunction(), vtk.vtkPiecewiseFunction(), vtk.vtkColorTransferFunction()
    for x, y in vp["scalar"]:
        so.AddPoint(x + shift, y)
    for x, y in vp["gradient"]:
        go.AddPoint(x * gradient_scale, y)
    for x, r, g, b in vp["colour"]:
        ctf.AddRGBPoint(x + shift, r, g, b)
    prop = vtk.vtkVolumeProperty()
    prop.SetScalarOpacity(so)
    prop.SetGradientOpacity(go)
    prop.SetColor(ctf)
    prop.SetScalarOpacityUnitDistance(1.0)
    prop.SetInterpolationType(vp["interpolation"])
    prop.SetShade(0)  # vistf renders with --shading off
    return prop


# --- comparison ---------------------------------------------------------------------------

def opacity_and_colour(black, white):
    """Opacity from the two backgrounds (white - black = 1 - alpha); colour premultiplied."""
    import numpy as np
    alpha = np.clip(1.0 - (white - black).mean(axis=2), 0.0, 1.0)
    return alpha, black


def luma(rgb):
    return 0.2126 * rgb[..., 0] + 0.7152 * rgb[..., 1] + 0.0722 * rgb[..., 2]


def compare(a, b):
    """Pearson r of the opacity images; mean |luma difference| (0..255) over the pixels
    either shows, so an empty background does not dilute it."""
    import numpy as np
    (aa, ca), (ab, cb) = a, b
    r = float(np.corrcoef(aa.ravel(), ab.ravel())[0, 1])
    shown = (aa > FOOTPRINT) | (ab > FOOTPRINT)
    dy = float(np.abs(luma(ca) - luma(cb))[shown].mean() * 255.0) if shown.any() else 0.0
    return {"r": round(r, 4), "dy": round(dy, 2), "alpha_vistf": round(float(aa.mean()), 4),
            "alpha_vtk": round(float(ab.mean()), 4)}


def passes(fig, floor):
    return fig["r"] >= floor["min_r"] and fig["dy"] <= floor["max_dy"]


# --- VTK's conventions, measured -----------------------------------------------------------

def probe_image(vtk, ns, values, spacing):
    im = vtk.vtkImageData()
    im.SetDimensions(values.shape[2], values.shape[1], values.shape[0])
    im.SetSpacing(*spacing)
    a = ns.numpy_to_vtk(values.ravel().astype("float32"), deep=1)
    im.GetPointData().SetScalars(a)
    return im


def probe_centre(vtk, ns, image, prop, sample_distance):
    """RGBA (0..255) of the centre pixel, looking along -z at a 48^3 probe volume."""
    v = Vtk(vtk, ns, image=image, size=32)
    v.mapper.SetSampleDistance(sample_distance)
    v.volume.SetProperty(prop)
    v.window.SetAlphaBitPlanes(1)
    v.window.Render()
    grab = vtk.vtkWindowToImageFilter()
    grab.SetInput(v.window)
    grab.SetInputBufferTypeToRGBA()
    grab.ReadFrontBufferOff()
    grab.Update()
    return ns.vtk_to_numpy(grab.GetOutput().GetPointData().GetScalars()).reshape(32, 32, 4)[16, 16].astype(float)


def probe_vtk(vtk, ns, spacing):
    """What VTK's GPU ray caster does with a 2-D table, on synthetic volumes with the CT's
    spacing (the exporter's assumptions, checked rather than trusted):
    - gradient_mm: the length, in mm, of VTK's gradient unit. A ramp of 200 per voxel
      along x (200 / spacing per mm) under a table whose red channel is its row shows which
      row VTK reads: 1 means |grad| per mm (as the exporter writes the .vti and .vp), the
      average spacing means per voxel.
    - unit_distance_2d: whether SetScalarOpacityUnitDistance changes a 2-D table's opacity.
      VTK corrects 1-D opacity for the sample distance; if it ignores the unit distance with
      a 2-D table, the table's alpha is taken per sample."""
    import numpy as np
    n = 48
    # Linear over x in 19..29 (the centre ray and its gradient stencil), clipped to
    # -1000..1000 beyond: the range is 2000, so VTK's top row is |grad| 500 and the ramp reads
    # near row 100, where one 8-bit level is 1%.
    ramp = np.broadcast_to(np.clip(200.0 * (np.arange(n) - 23.5), -1000, 1000), (n, n, n)).copy()
    rows = np.zeros((256, 256, 4))
    rows[..., 0] = np.arange(256)[:, None] / 255.0
    rows[..., 3] = 1.0
    prop = vtk.vtkVolumeProperty()
    prop.SetTransferFunctionMode(vtk.vtkVolumeProperty.TF_2D)
    prop.SetTransferFunction2D(table_image(vtk, ns, rows))
    prop.SetInterpolationTypeToLinear()
    red = probe_centre(vtk, ns, probe_image(vtk, ns, ramp, spacing), prop, 0.5 * min(spacing))[0]
    vtk_gradient = (red + 0.5) / 256.0 * 0.25 * 2000.0  # the row's texel centre
    gradient_mm = vtk_gradient / (200.0 / spacing[0])

    flat = np.full((n, n, n), 100.0)
    flat[0, 0, 0] = 0.0
    faint = np.ones((256, 256, 4))
    faint[..., 3] = 0.05
    alphas = []
    for unit in (1.0, 4.0):
        prop = vtk.vtkVolumeProperty()
        prop.SetTransferFunctionMode(vtk.vtkVolumeProperty.TF_2D)
        prop.SetTransferFunction2D(table_image(vtk, ns, faint))
        prop.SetScalarOpacityUnitDistance(unit)
        alphas.append(probe_centre(vtk, ns, probe_image(vtk, ns, flat, spacing), prop, 0.5 * min(spacing))[3])
    return {"gradient_mm": round(float(gradient_mm), 2), "unit_distance_2d": bool(abs(alphas[0] - alphas[1]) > 3),
            "probe_alpha_unit_1_4": alphas}


# --- the cases ----------------------------------------------------------------------------

def vtk_pair(v, prop):
    return opacity_and_colour(v.render(prop, (0, 0, 0)), v.render(prop, (1, 1, 1)))


def vistf_pair(args, vtk, ns, tf, name):
    black = vistf_render(args, tf, (0, 0, 0), os.path.join(args.workdir, name + "_black.png"))
    white = vistf_render(args, tf, (1, 1, 1), os.path.join(args.workdir, name + "_white.png"))
    return opacity_and_colour(read_png(vtk, ns, black), read_png(vtk, ns, white))


def perturbed_tables(table):
    """The 2-D table as a wrong exporter would write it: a gradient axis twice as long as it
    should be (row y holds what belongs at 2y), and the intensity domain shifted by +10% of
    the data range (column i holds what belongs at i - 0.1 W)."""
    import numpy as np
    h, w, _ = table.shape
    rows = np.minimum(2 * np.arange(h), h - 1)
    cols = np.clip(np.arange(w) - int(round(0.1 * w)), 0, w - 1)
    return {"gradient x2": table[rows], "intensity +10%": table[:, cols]}


def run_cases(args, vtk, ns, v, tf, vti, vp_path):
    """Figures for the exports as written ("2d", "vp"), and for perturbations of them, which
    must fail."""
    apply_mod = load_apply_module(vti)
    lo, hi = apply_mod.DATA_RANGE
    probe = probe_vtk(vtk, ns, v.spacing)
    probe["mean_spacing"] = sum(v.spacing) / 3.0
    ref_2d = vistf_pair(args, vtk, ns, tf, "vistf_2d")
    ref_vp = vistf_pair(args, vtk, ns, vp_path, "vistf_vp")
    vp = read_vp(vp_path)
    table = table_array(vtk, ns, apply_mod.load_table())
    vtk_img = {"2d": vtk_pair(v, property_2d(vtk, apply_mod, v.mapper)), "vp": vtk_pair(v, property_vp(vtk, vp))}
    # apply() set the mapper's sample distance to the table's; the test's is the same (vistf's step).
    assert abs(v.mapper.GetSampleDistance() - STEP_VOXELS * min(v.spacing)) < 1e-6, v.mapper.GetSampleDistance()
    ref = {"2d": ref_2d, "vp": ref_vp}
    figures = {name: compare(ref[name], img) for name, img in vtk_img.items()}
    figures["probe"] = probe
    perturbed = {}
    for name, t in perturbed_tables(table).items():
        perturbed["2d, " + name] = compare(ref_2d, vtk_pair(v, property_2d(vtk, apply_mod, v.mapper, table_image(vtk, ns, t))))
    perturbed["vp, gradient x2"] = compare(ref_vp, vtk_pair(v, property_vp(vtk, vp, gradient_scale=0.5)))
    perturbed["vp, intensity +10%"] = compare(ref_vp, vtk_pair(v, property_vp(vtk, vp, shift=0.1 * (hi - lo))))
    figures["perturbed"] = perturbed
    images = {name: (ref[name], img) for name, img in vtk_img.items()}
    return figures, images


def check(figures):
    """Fails when an export disagrees with vistf, when VTK's conventions are not those the
    exporter writes for, or when a perturbed export passes (the floor would then not see a
    wrong axis)."""
    failures = []
    for form in ("2d", "vp"):
        floor, f = FLOORS[form], figures[form]
        if not passes(f, floor):
            failures.append("%s: r %.4f (floor %.2f), luma difference %.2f (at most %.1f)" % (
                form, f["r"], floor["min_r"], f["dy"], floor["max_dy"]))
    probe = figures["probe"]
    if abs(probe["gradient_mm"] - probe["mean_spacing"]) > 0.1 * probe["mean_spacing"]:
        failures.append("VTK reads |grad| in units of %.2f mm; the exports assume the mean spacing, %.2f mm" % (
            probe["gradient_mm"], probe["mean_spacing"]))
    if probe["unit_distance_2d"]:
        failures.append("VTK applies SetScalarOpacityUnitDistance to a 2-D table; the exported table is per sample")
    for name, f in figures["perturbed"].items():
        if passes(f, FLOORS[name.split(",")[0]]):
            failures.append("perturbed %s passes the floor (r %.4f, luma %.2f): the test cannot see that axis" % (name, f["r"], f["dy"]))
    return failures


# --- pictures -----------------------------------------------------------------------------

def write_png(vtk, ns, rgb, path):
    import numpy as np
    a = (np.clip(np.flipud(rgb), 0, 1) * 255 + 0.5).astype(np.uint8)
    im = vtk.vtkImageData()
    im.SetDimensions(a.shape[1], a.shape[0], 1)
    arr = ns.numpy_to_vtk(a.reshape(-1, 3), deep=1)
    arr.SetNumberOfComponents(3)
    im.GetPointData().SetScalars(arr)
    w = vtk.vtkPNGWriter()
    w.SetFileName(path)
    w.SetInputData(im)
    w.Write()


def side_by_side(images):
    import numpy as np
    return np.vstack([np.hstack([a[1], b[1]]) for a, b in images])


def labelled_picture(vtk, ns, tiles, labels, title, path):
    """Colour tiles in a row under a title, each with its label, drawn by VTK's text actors
    over a 2-D image actor (no other imaging library is needed)."""
    import numpy as np
    band = 40
    rgb = np.hstack(tiles)
    h, w, _ = rgb.shape
    canvas = np.zeros((h + band, w, 3))
    canvas[band:] = rgb
    a = (np.flipud(canvas) * 255 + 0.5).astype(np.uint8)
    im = vtk.vtkImageData()
    im.SetDimensions(w, h + band, 1)
    arr = ns.numpy_to_vtk(a.reshape(-1, 3), deep=1)
    arr.SetNumberOfComponents(3)
    im.GetPointData().SetScalars(arr)
    mapper = vtk.vtkImageMapper()
    mapper.SetInputData(im)
    mapper.SetColorWindow(255)
    mapper.SetColorLevel(127.5)
    actor = vtk.vtkActor2D()
    actor.SetMapper(mapper)
    ren = vtk.vtkRenderer()
    ren.AddActor2D(actor)

    def text(s, x, y, size):
        t = vtk.vtkTextActor()
        t.SetInput(s)
        t.GetTextProperty().SetFontSize(size)
        t.GetTextProperty().SetColor(1, 1, 1)
        t.SetDisplayPosition(x, y)
        ren.AddActor2D(t)
    text(title, 6, h + band - 17, 13)
    tile_w = w // len(tiles)
    for k, label in enumerate(labels):
        text(label, k * tile_w + 6, h + 4, 11)
    win = vtk.vtkRenderWindow()
    win.SetOffScreenRendering(1)
    win.SetSize(w, h + band)
    win.AddRenderer(ren)
    win.Render()
    grab = vtk.vtkWindowToImageFilter()
    grab.SetInput(win)
    grab.ReadFrontBufferOff()
    grab.Update()
    writer = vtk.vtkPNGWriter()
    writer.SetFileName(path)
    writer.SetInputConnection(grab.GetOutputPort())
    writer.SetCompressionLevel(9)
    writer.Write()


def write_picture(vtk, ns, figures, images, path):
    """Each form in vistf beside the exported file in VTK."""
    f2, fv = figures["2d"], figures["vp"]
    labelled_picture(vtk, ns, [images["2d"][0][1], images["2d"][1][1], images["vp"][0][1], images["vp"][1][1]],
                     ["vistf: the 2-D TF", "VTK 9.1: exported .vti, r %.2f" % f2["r"],
                      "vistf: its Slicer form", "VTK 9.1: exported .vp, r %.2f" % fv["r"]],
                     "One auto-TF on the totalseg CT, from above (+z), shading off; "
                     "r: correlation of VTK's opacity with vistf's", path)


_held_display = None  # kept open: an X server resets when its last client leaves


def wait_for_display(seconds=20.0):
    """Waits until $DISPLAY accepts a connection, and holds that connection open. On a loaded
    machine xvfb-run's server has refused VTK's first connection (VTK then aborts): a late
    server is waited for, and a missing one is a clear failure rather than VTK's abort. The
    connection is not closed, because Xvfb resets when its last client disconnects and
    refuses connections while it does; VTK connected in that moment once (CI, 2026-12-22)."""
    global _held_display
    import ctypes
    import ctypes.util
    import time
    name = ctypes.util.find_library("X11")
    if not name or not os.environ.get("DISPLAY"):
        return
    x11 = ctypes.CDLL(name)
    x11.XOpenDisplay.restype = ctypes.c_void_p
    x11.XOpenDisplay.argtypes = [ctypes.c_char_p]
    deadline = time.monotonic() + seconds
    while True:
        display = x11.XOpenDisplay(None)
        if display:
            _held_display = (x11, display)  # closed at exit, after VTK's windows
            return
        if time.monotonic() > deadline:
            sys.exit("the X display %s accepted no connection in %.0f s" % (os.environ["DISPLAY"], seconds))
        time.sleep(0.2)


def main():
    args = parse_args()
    vtk, ns = import_vtk()
    wait_for_display()
    if not os.path.exists(args.volume):
        if os.environ.get("CI") == "true":
            sys.exit("missing in CI: " + args.volume)
        skip("the volume is absent: " + args.volume)
    if not os.access(args.vistf, os.X_OK):
        sys.exit("not an executable: " + args.vistf)
    os.makedirs(args.workdir, exist_ok=True)
    tf, vti, vp = design_and_export(args)
    v = Vtk(vtk, ns, args.volume)
    figures, images = run_cases(args, vtk, ns, v, tf, vti, vp)
    p = figures["probe"]
    print("VTK probe: |grad| unit %.2f mm (spacing %s); unit distance applied to 2-D tables: %s" % (
        p["gradient_mm"], v.spacing, p["unit_distance_2d"]))
    labels = {"2d": "2-D table (.vti)", "vp": "Slicer separable (.vp)"}
    for form, label in labels.items():
        f = figures[form]
        print("%-26s r %.4f  mean |luma difference| %5.2f/255  mean opacity vistf %.4f VTK %.4f" % (
            label, f["r"], f["dy"], f["alpha_vistf"], f["alpha_vtk"]))
    for name, f in figures["perturbed"].items():
        print("perturbed %-26s r %.4f  mean |luma difference| %5.2f/255" % (name, f["r"], f["dy"]))
    failures = check(figures)
    figures["floors"], figures["failures"] = FLOORS, failures
    if args.json:
        with open(args.json, "w") as f:
            json.dump(figures, f, indent=1)
    if args.png:
        for form in images:
            write_png(vtk, ns, side_by_side([images[form]]), os.path.join(args.workdir, "compare_%s.png" % form.replace(" ", "_")))
    if args.picture:
        write_picture(vtk, ns, figures, images, args.picture)
    for msg in failures:
        print("FAIL: " + msg)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())

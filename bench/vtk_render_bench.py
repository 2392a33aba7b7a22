#!/usr/bin/python3
"""VTK peers for bench/render_bench: the same 256^3 u8 volume, 512x512 image, sample
distance 0.5 mm, TF table and rotating camera, with
  - vtkFixedPointVolumeRayCastMapper (CPU, 2 threads), and
  - vtkGPUVolumeRayCastMapper on Mesa llvmpipe (run under xvfb-run).
Uses Debian's python3-vtk9 and python3-numpy:  xvfb-run -a /usr/bin/python3 bench/vtk_render_bench.py build/bench
"""
import os, sys, time
import numpy as np
import vtk
from vtk.util import numpy_support

d = sys.argv[1] if len(sys.argv) > 1 else "build/bench"
vol = np.fromfile(os.path.join(d, "volume256.raw"), dtype=np.uint8).reshape(256, 256, 256)
tf = np.loadtxt(os.path.join(d, "tf256.txt"))
gmax = float(open(os.path.join(d, "gradient_max.txt")).read())

img = vtk.vtkImageData()
img.SetDimensions(256, 256, 256)
img.SetSpacing(1, 1, 1)
arr = numpy_support.numpy_to_vtk(vol.ravel(), deep=True, array_type=vtk.VTK_UNSIGNED_CHAR)
img.GetPointData().SetScalars(arr)


def make_property(shading):
    color, opacity = vtk.vtkColorTransferFunction(), vtk.vtkPiecewiseFunction()
    for i, (r, g, b, a) in enumerate(tf):
        x = (i + 0.5) * 255.0 / 256.0
        color.AddRGBPoint(x, r, g, b)
        opacity.AddPoint(x, a)
    p = vtk.vtkVolumeProperty()
    p.SetColor(color)
    p.SetScalarOpacity(opacity)
    p.SetScalarOpacityUnitDistance(1.0)  # opacity per 1 mm, as vistf's reference length
    p.SetInterpolationTypeToLinear()
    if shading:
        # 2-D TF equivalent: opacity times a ramp in gradient magnitude up to half the robust max.
        go = vtk.vtkPiecewiseFunction()
        go.AddPoint(0, 0.0625)
        go.AddPoint(gmax / 2, 1.0)
        go.AddPoint(gmax * 10, 1.0)
        p.SetGradientOpacity(go)
        p.ShadeOn()
        p.SetAmbient(0.35)
        p.SetDiffuse(0.65)
        p.SetSpecular(0.25)
        p.SetSpecularPower(24)
    return p


def bench(name, mapper, shading):
    mapper.SetInputData(img)
    mapper.SetAutoAdjustSampleDistances(0)
    mapper.SetSampleDistance(0.5)
    volume = vtk.vtkVolume()
    volume.SetMapper(mapper)
    volume.SetProperty(make_property(shading))
    ren = vtk.vtkRenderer()
    ren.AddVolume(volume)
    ren.SetBackground(0, 0, 0)
    win = vtk.vtkRenderWindow()
    win.SetOffScreenRendering(1)
    win.SetSize(512, 512)
    win.AddRenderer(ren)
    cam = ren.GetActiveCamera()
    cam.SetViewAngle(30)
    ren.ResetCamera()
    cam.Elevation(20)
    times = []
    for f in range(11):
        cam.Azimuth(36)
        t0 = time.perf_counter()
        win.Render()
        t1 = time.perf_counter()
        if f:
            times.append((t1 - t0) * 1000)
    times.sort()
    med = (times[4] + times[5]) / 2
    print(f"{name:<44} median {med:7.1f} ms/frame  (min {times[0]:7.1f}, max {times[-1]:7.1f})", flush=True)
    return med


vtk.vtkMultiThreader.SetGlobalMaximumNumberOfThreads(2)
for shading in (False, True):
    label = "2-D-like TF (gradient opacity), shading" if shading else "1-D TF, no shading"
    cpu = vtk.vtkFixedPointVolumeRayCastMapper()
    cpu.SetNumberOfThreads(2)
    cpu.SetImageSampleDistance(1.0)
    cpu.SetMinimumImageSampleDistance(1.0)
    cpu.SetMaximumImageSampleDistance(1.0)
    bench("VTK FixedPoint CPU (2 threads), " + label, cpu, shading)
    bench("VTK GPU mapper on llvmpipe, " + label, vtk.vtkGPUVolumeRayCastMapper(), shading)

"""vtkBVHVolumeMapper.WholeVolumeExtent: pieces composited = the whole volume.

What a distributed renderer (ParaView + IceT) does, without MPI: the volume is
split in two along one axis (the pieces share one point layer, as ParaView's
pieces do), each piece is rendered alone by a mapper that knows the whole
extent, and the two RGBA images are composited front to back ("over") on the
CPU. The result must equal one mapper rendering the whole volume within 2/255
(8-bit images composited), for skipping on and off, jittering on and off, and
a split along each axis. A mapper whose WholeVolumeExtent is its own extent
renders the stock image bit for bit.
Run with PYTHONPATH holding bvhvolume and VTK, under X (or offscreen GL).
"""
import os
import sys

import numpy as np
import vtkmodules.vtkRenderingOpenGL2  # noqa: F401
import vtkmodules.vtkRenderingVolumeOpenGL2  # noqa: F401
from vtkmodules.util.numpy_support import vtk_to_numpy
from vtkmodules.vtkCommonDataModel import vtkPiecewiseFunction
from vtkmodules.vtkImagingCore import vtkExtractVOI
from vtkmodules.vtkIOImage import vtkMetaImageReader
from vtkmodules.vtkRenderingCore import (vtkColorTransferFunction, vtkRenderWindow, vtkRenderer,
                                         vtkVolume, vtkVolumeProperty, vtkWindowToImageFilter)

import bvhvolume

data_dir = os.environ.get("BVHV_DATA_DIR", "data")
reader = vtkMetaImageReader()
reader.SetFileName(os.path.join(data_dir, "cthead.mha"))
reader.Update()
image = reader.GetOutput()
whole = image.GetExtent()
lo, hi = image.GetScalarRange()
ctf = vtkColorTransferFunction()
ctf.AddRGBPoint(lo, 0.23, 0.3, 0.75)
ctf.AddRGBPoint(0.5 * (lo + hi), 0.87, 0.87, 0.87)
ctf.AddRGBPoint(hi, 0.7, 0.02, 0.15)
otf = vtkPiecewiseFunction()
otf.AddPoint(lo, 0.0)
otf.AddPoint(lo + 0.15 * (hi - lo), 0.0)
otf.AddPoint(lo + 0.25 * (hi - lo), 0.8)
otf.AddPoint(hi, 0.8)
prop = vtkVolumeProperty()
prop.SetColor(ctf)
prop.SetScalarOpacity(otf)
prop.SetInterpolationTypeToLinear()
CAMERA = (-1.0, -2.0, 1.0)
failures = []
# One window for every render: an X server started by xvfb-run resets when its
# last client disconnects, and a window opened during the reset fails.
ren = vtkRenderer()
ren.SetBackground(0.0, 0.0, 0.0)
ren.SetBackgroundAlpha(0.0)
window = vtkRenderWindow()
window.SetSize(300, 300)
window.SetAlphaBitPlanes(1)
window.SetMultiSamples(0)
window.OffScreenRenderingOn()
window.AddRenderer(ren)


def piece(extent):
    voi = vtkExtractVOI()
    voi.SetInputData(image)
    voi.SetVOI(*extent)
    voi.Update()
    return voi.GetOutput()


def render(data, ess, jitter, whole_extent=None):
    """RGBA in [0, 1] (premultiplied, over a transparent background) and the mapper."""
    mapper = bvhvolume.vtkBVHVolumeMapper()
    mapper.SetInputData(data)
    mapper.SetUseJittering(jitter)
    mapper.LockSampleDistanceToInputSpacingOn()
    mapper.AutoAdjustSampleDistancesOff()
    mapper.SetEmptySpaceSkipping(ess)
    if whole_extent is not None:
        mapper.SetWholeVolumeExtent(*whole_extent)
    volume = vtkVolume()
    volume.SetMapper(mapper)
    volume.SetProperty(prop)
    ren.RemoveAllViewProps()
    ren.AddVolume(volume)
    b = image.GetBounds()
    c = [0.5 * (b[0] + b[1]), 0.5 * (b[2] + b[3]), 0.5 * (b[4] + b[5])]
    cam = ren.GetActiveCamera()
    cam.SetFocalPoint(*c)
    cam.SetPosition(*[c[i] + 300.0 * CAMERA[i] for i in range(3)])
    cam.SetViewUp(0.0, 0.0, 1.0)
    ren.ResetCamera(b)  # the whole volume's bounds: the same camera for every piece
    window.Render()
    grab = vtkWindowToImageFilter()
    grab.SetInput(window)
    grab.SetInputBufferTypeToRGBA()
    grab.ReadFrontBufferOff()
    grab.Update()
    out = grab.GetOutput()
    dims = out.GetDimensions()
    rgba = vtk_to_numpy(out.GetPointData().GetScalars()).reshape(dims[1], dims[0], 4)
    ren.RemoveAllViewProps()
    return rgba.astype(np.float64) / 255.0, mapper


def check(ok, message):
    print(("ok   " if ok else "FAIL ") + message, flush=True)
    if not ok:
        failures.append(message)


for ess in (1, 0):
    for jitter in (1, 0):
        reference, ref_mapper = render(image, ess, jitter)
        same, same_mapper = render(image, ess, jitter, whole)
        check(np.array_equal(same, reference) and not same_mapper.GetWholeVolumeLatticeActive(),
              "ess %d jitter %d: WholeVolumeExtent = own extent renders the stock image "
              "bit for bit (lattice off)" % (ess, jitter))
        for axis in range(3):
            split = (whole[2 * axis] + whole[2 * axis + 1]) // 2
            e0, e1 = list(whole), list(whole)
            e0[2 * axis + 1] = split
            e1[2 * axis] = split
            for lattice in (1, 0):
                p0, m0 = render(piece(e0), ess, jitter, whole if lattice else None)
                p1, m1 = render(piece(e1), ess, jitter, whole if lattice else None)
                front, back = (p0, p1) if CAMERA[axis] < 0 else (p1, p0)
                composite = front + (1.0 - front[..., 3:4]) * back
                d = np.abs(np.round(composite * 255.0) - np.round(reference * 255.0))
                line = ("ess %d jitter %d split axis %d at %d, lattice %d: composite vs whole "
                        "max |diff| %d/255, mean %.4f/255, %d px > 2/255"
                        % (ess, jitter, axis, split, lattice, d.max(), d.mean(),
                           int((d.max(axis=2) > 2).sum())))
                if lattice:
                    check(m0.GetWholeVolumeLatticeActive() and m1.GetWholeVolumeLatticeActive()
                          and d.max() <= 2, line)
                else:
                    print("info " + line, flush=True)

if failures:
    print("%d check(s) failed" % len(failures))
    sys.exit(1)
print("all checks passed")

# SPDX-License-Identifier: BSD-3-Clause
"""Mapper benchmark: vtkBVHVolumeMapper against the stock GPU ray caster and
VTK's CPU fixed-point ray caster on the real volumes, side by side in one run.

For each volume (with a transfer function that hides the background, as a
scientist would set it) and each renderer it prints the first-frame time, the
median frame time over a small orbit, the speedup over the stock mapper, the
max |pixel difference| from the stock image, and for the BVH mapper the
samples taken, the stock ray caster's samples and the samples that read a
positive opacity (counted exactly by the mapper's diagnostic modes), and the
memory skipping holds. A last row per run renders one volume with an
all-opaque transfer function (skipping turns itself off).

  PYTHONPATH=build/vtk92/python xvfb-run -a /usr/bin/python3 \
      Testing/Benchmarks/bench_mapper.py [--size 512] [--views 6] [--volumes a,b] [--quick]
"""
import argparse
import math
import os
import statistics
import sys
import time

from vtkmodules.vtkCommonDataModel import vtkPiecewiseFunction
from vtkmodules.vtkIOImage import vtkMetaImageReader, vtkNIFTIImageReader, vtkNrrdReader
from vtkmodules.vtkRenderingCore import (vtkCamera, vtkColorTransferFunction, vtkRenderer,
                                         vtkRenderWindow, vtkVolume, vtkVolumeProperty)
from vtkmodules.vtkRenderingVolume import vtkFixedPointVolumeRayCastMapper
from vtkmodules.vtkRenderingVolumeOpenGL2 import vtkOpenGLGPUVolumeRayCastMapper
from vtkmodules.vtkCommonCore import vtkUnsignedCharArray
import vtkmodules.vtkRenderingOpenGL2  # noqa: F401

import bvhvolume

# The data path and the volumes with their "hide the background" TFs are
# bvhv_bench's (one table for both benchmarks).
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from bvhv_bench_lib.common import DATA, VOLUMES  # noqa: E402


def read(path):
    if path.endswith(".mha"):
        r = vtkMetaImageReader()
    elif path.endswith(".nrrd"):
        r = vtkNrrdReader()
    else:
        r = vtkNIFTIImageReader()
    r.SetFileName(path)
    r.Update()
    return r.GetOutput()


def transfer(lo, hi, start, full, alpha):
    p = vtkVolumeProperty()
    o = vtkPiecewiseFunction()
    o.AddPoint(lo, 0.0)
    if start > 0:
        o.AddPoint(lo + start * (hi - lo), 0.0)
    o.AddPoint(lo + full * (hi - lo), alpha)
    o.AddPoint(hi, alpha)
    c = vtkColorTransferFunction()
    c.AddRGBPoint(lo, 0.2, 0.1, 0.1)
    c.AddRGBPoint(lo + 0.5 * (hi - lo), 0.9, 0.6, 0.4)
    c.AddRGBPoint(hi, 1.0, 1.0, 0.9)
    p.SetScalarOpacity(o)
    p.SetColor(c)
    p.SetInterpolationTypeToLinear()
    return p


def offscreen(size):
    """An offscreen `size`² window without multisampling and its renderer."""
    window = vtkRenderWindow()
    window.SetOffScreenRendering(1)
    window.SetMultiSamples(0)
    window.SetSize(size, size)
    ren = vtkRenderer()
    window.AddRenderer(ren)
    return window, ren


def pixels(window, size):
    """The `size`² window's RGBA bytes."""
    a = vtkUnsignedCharArray()
    window.GetRGBACharPixelData(0, 0, size - 1, size - 1, 0, a)
    return memoryview(a).tobytes()


class Bench:
    def __init__(self, size):
        self.size = size
        self.window, self.renderer = offscreen(size)

    def pixels(self):
        return pixels(self.window, self.size)

    def run(self, mapper, image, prop, views):
        """First-frame time, median frame time over the orbit, first view's pixels."""
        ren = self.renderer
        ren.RemoveAllViewProps()
        mapper.SetInputData(image)
        if hasattr(mapper, "SetAutoAdjustSampleDistances"):
            mapper.SetAutoAdjustSampleDistances(0)
        spacing = min(image.GetSpacing())
        mapper.SetSampleDistance(0.5 * spacing)
        vol = vtkVolume()
        vol.SetMapper(mapper)
        vol.SetProperty(prop)
        ren.AddVolume(vol)
        cam = vtkCamera()
        ren.SetActiveCamera(cam)
        ren.ResetCamera()
        cam.Elevation(20)
        cam.OrthogonalizeViewUp()
        ren.ResetCameraClippingRange()
        t = time.perf_counter()
        self.window.Render()
        first = time.perf_counter() - t
        pixels = self.pixels()
        times = []
        for _ in range(views):
            cam.Azimuth(360.0 / views)
            ren.ResetCameraClippingRange()
            t = time.perf_counter()
            self.window.Render()
            times.append(time.perf_counter() - t)
        cam.Azimuth(0.0)
        ren.RemoveAllViewProps()
        return first, statistics.median(times) if times else first, pixels

    def count(self, mapper, image, prop, mode):
        """Sum over pixels of a diagnostic count (exact, 24-bit in RGB), first view."""
        mapper.SetDiagnosticMode(mode)
        mapper.SetDiagnosticCounts(True)
        _, _, px = self.run(mapper, image, prop, 0)
        mapper.SetDiagnosticMode(0)
        total = 0
        for i in range(0, len(px), 4):
            if px[i + 3]:
                total += px[i] + 256 * px[i + 1] + 65536 * px[i + 2]
        return total


def edit_scene(image, size, prop):
    """The edit benchmarks' scene: an offscreen `size`² window whose renderer
    holds two hidden vtkVolumes of `image` with property `prop`, rendered by
    a vtkBVHVolumeMapper with the automatic region size (False) and one with
    the cost model on (True); the camera on the image's bounds at azimuth
    30, elevation 20. Returns the window and {cost: (mapper, volume)}; show
    one volume at a time to render it."""
    window, ren = offscreen(size)
    pair = {}
    for cost in (False, True):
        m = bvhvolume.vtkBVHVolumeMapper()
        m.SetInputData(image)
        m.SetRegionSize(0)
        m.SetRegionSizeByCost(cost)
        v = vtkVolume()
        v.SetMapper(m)
        v.SetProperty(prop)
        v.VisibilityOff()
        ren.AddVolume(v)
        pair[cost] = (m, v)
    ren.ResetCamera(image.GetBounds())  # the volumes are hidden: bounds of none
    ren.GetActiveCamera().Azimuth(30)
    ren.GetActiveCamera().Elevation(20)
    return window, pair


def max_diff(a, b):
    return max((abs(x - y) for x, y in zip(a, b)), default=0)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--size", type=int, default=512)
    ap.add_argument("--views", type=int, default=6)
    ap.add_argument("--volumes", default=",".join(VOLUMES))
    ap.add_argument("--quick", action="store_true", help="256^2, 3 views, three volumes")
    ap.add_argument("--no-fixed", action="store_true", help="skip vtkFixedPointVolumeRayCastMapper")
    args = ap.parse_args()
    if args.quick:
        args.size, args.views = 256, 3
        if args.volumes == ",".join(VOLUMES):
            args.volumes = "cthead,stent,ch2better"
    bench = Bench(args.size)
    print("window %d^2, %d views, sample distance 0.5 voxel, times in ms (median over the orbit)"
          % (args.size, args.views))
    header = ("volume", "renderer", "first", "median", "speedup", "maxdiff", "samples",
              "stock samples", "useful", "active", "clusters", "ESS host+GPU KiB")
    print("| " + " | ".join(header) + " |")
    print("|" + "---|" * len(header))
    speedups, vs_fixed = [], []
    names = [n for n in args.volumes.split(",") if n]
    rows = [(n, False) for n in names] + [(names[0], True)]
    for name, dense in rows:
        fname, start, full, alpha = VOLUMES[name]
        image = read(os.path.join(DATA, fname))
        lo, hi = image.GetScalarRange()
        def make_prop():
            # A fresh property per renderer: vtkFixedPointVolumeRayCastMapper
            # creates a default gradient-opacity function on the property it
            # renders, which would turn gradient opacity on for the others.
            return transfer(lo, hi, 0.0, 0.0, 0.5) if dense else transfer(lo, hi, start, full, alpha)
        prop = make_prop()
        label = name + (" (all opaque)" if dense else "")
        first, median, ref = bench.run(vtkOpenGLGPUVolumeRayCastMapper(), image, prop, args.views)
        print("| %s | stock GPU | %.0f | %.1f | 1.00 | 0 | | | | | | |" % (label, first * 1e3, median * 1e3), flush=True)
        fixed_median = None
        if not args.no_fixed and not dense:
            f_first, fixed_median, f_px = bench.run(vtkFixedPointVolumeRayCastMapper(), image, make_prop(), args.views)
            print("| %s | fixed point (CPU) | %.0f | %.1f | %.2f | %d | | | | | | |"
                  % (label, f_first * 1e3, fixed_median * 1e3, median / fixed_median, max_diff(f_px, ref)), flush=True)
        m = bvhvolume.vtkBVHVolumeMapper()
        prop = make_prop()
        b_first, b_median, b_px = bench.run(m, image, prop, args.views)
        speed = median / b_median
        state = ("on, size %d" % m.GetEffectiveRegionSize()[0]) if m.GetSkippingActive() else m.GetSkippingStatus()
        taken = stock_samples = useful = ""
        if m.GetSkippingActive():
            taken = bench.count(m, image, prop, 2)
            useful = bench.count(m, image, prop, 3)
            m.SetEmptySpaceSkipping(False)
            stock_samples = bench.count(m, image, prop, 2)
            m.SetEmptySpaceSkipping(True)
        memory = (m.GetHostMemoryBytes() + m.GetGPUMemoryBytes()) / 1024.0
        print("| %s | BVH (%s) | %.0f | %.1f | %.2f | %d | %s | %s | %s | %.1f%% | %d | %.0f |"
              % (label, state,
                 b_first * 1e3, b_median * 1e3, speed, max_diff(b_px, ref), taken, stock_samples, useful,
                 100.0 * m.GetNumberOfActiveRegions() / max(1, m.GetNumberOfRegions()),
                 m.GetNumberOfClusters(), memory), flush=True)
        if not dense:
            speedups.append(speed)
            if fixed_median:
                vs_fixed.append(fixed_median / b_median)
        else:
            print("all-opaque %s: BVH / stock frame time = %.3f" % (name, b_median / median))
    geo = math.exp(sum(math.log(s) for s in speedups) / len(speedups))
    print("geometric mean speedup over the stock GPU mapper: %.2fx on %d volumes" % (geo, len(speedups)))
    if vs_fixed:
        geo_f = math.exp(sum(math.log(s) for s in vs_fixed) / len(vs_fixed))
        print("geometric mean speedup over the fixed-point CPU mapper: %.2fx" % geo_f)


if __name__ == "__main__":
    sys.exit(main())

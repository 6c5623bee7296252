"""Helpers shared by the ParaView plugin tests (pvpython / pvbatch scripts).

Every script takes --plugin PATH (the BVHVolumePlugin.so; or leave it out
when PV_PLUGIN_PATH has already loaded it), --data DIR and --out DIR.
"""
import argparse
import os
import sys

import numpy as np

# 2/255: the largest |difference| per 8-bit channel the issue accepts.
MAX_ABS_DIFF = 2

STAT_NAMES = [
    "SkippingActive", "SkippingStatus", "EffectiveRegionSize", "NumberOfRegions",
    "NumberOfActiveRegions", "NumberOfClusters", "NumberOfBVHNodes",
    "LastActivityTime", "LastClusteringTime", "LastBVHBuildTime", "LastRebuildTime",
    "RegionGridBuilds", "ActivityPasses", "ClusteringPasses", "BVHBuilds", "ClustersFromCostModel",
    "NumberOfRenders",
]


def parse_args(extra=None):
    p = argparse.ArgumentParser()
    p.add_argument("--plugin", default=os.environ.get("BVHV_PLUGIN", ""))
    p.add_argument("--data", default=os.environ.get("BVHV_DATA_DIR", ""))
    p.add_argument("--out", default=os.environ.get("BVHV_TEST_OUT", "."))
    p.add_argument("--size", type=int, nargs=2, default=[400, 400])
    if extra:
        extra(p)
    args = p.parse_args()
    os.makedirs(args.out, exist_ok=True)
    os.environ["BVHV_TEST_OUT"] = args.out
    return args


def load_plugin(path, remote=False):
    """LoadPlugin on the client (and on the server when remote)."""
    from paraview import simple
    simple.LoadPlugin(path, remote=False, ns=None)
    if remote:
        simple.LoadPlugin(path, remote=True, ns=None)


def has_bvh_volume(display):
    return "BVH Volume" in display.GetProperty("Representation").Available


def make_view(size):
    from paraview import simple
    view = simple.CreateView("RenderView")
    view.ViewSize = list(size)
    view.OrientationAxesVisibility = 0
    if view.GetProperty("UseColorPaletteForBackground") is not None:
        view.UseColorPaletteForBackground = 0
    view.Background = [0.0, 0.0, 0.0]
    return view


def open_volume(path):
    from paraview import simple
    reader = simple.OpenDataFile(path)
    if reader is None:
        raise RuntimeError("ParaView cannot read " + path)
    reader.UpdatePipeline()
    return reader


def scalar_name(reader):
    return reader.PointData.keys()[0]


def set_tf(display, name, lo_frac, hi_frac, peak=0.8, scalar_range=None):
    """Opacity 0 below lo_frac of the range, a ramp to `peak` at hi_frac, flat above."""
    from paraview import simple
    lut = simple.GetColorTransferFunction(name)
    pwf = simple.GetOpacityTransferFunction(name)
    lo, hi = scalar_range
    a = lo + lo_frac * (hi - lo)
    b = lo + hi_frac * (hi - lo)
    pwf.Points = [lo, 0.0, 0.5, 0.0, a, 0.0, 0.5, 0.0, b, peak, 0.5, 0.0, hi, peak, 0.5, 0.0]
    lut.RescaleTransferFunction(lo, hi)
    pwf.RescaleTransferFunction(lo, hi)
    return lut, pwf


class Scene:
    """The tests' common start: cthead.mha (or `source`) shown in a new view
    with the given representation, coloured by its scalars, with
    set_tf(0.15, 0.25)."""

    def __init__(self, args, representation, source=None):
        from paraview import simple
        self.reader = source or open_volume(os.path.join(args.data, "cthead.mha"))
        self.name = scalar_name(self.reader)
        self.range = self.reader.PointData[self.name].GetRange()
        self.view = make_view(args.size)
        self.display = simple.Show(self.reader, self.view)
        self.display.Representation = representation
        simple.ColorBy(self.display, ("POINTS", self.name))
        self.lut, self.pwf = set_tf(self.display, self.name, 0.15, 0.25, scalar_range=self.range)
        self.view.ResetCamera()


def partitioned_halves(path, multiblock=False):
    """A Programmable Source whose output is a vtkPartitionedDataSet (or, with
    `multiblock`, a vtkMultiBlockDataSet) of two images: the .mha volume's
    lower and upper halves in z (sharing a slice)."""
    from paraview import simple
    kind = "vtkMultiblockDataSet" if multiblock else "vtkPartitionedDataSet"  # ParaView's spelling
    halves = simple.ProgrammableSource(OutputDataSetType=kind)
    halves.Script = """
from vtkmodules.vtkIOImage import vtkMetaImageReader
from vtkmodules.vtkImagingCore import vtkExtractVOI
from vtkmodules.vtkCommonDataModel import vtkImageData
r = vtkMetaImageReader()
r.SetFileName(%r)
r.Update()
nx, ny, nz = r.GetOutput().GetDimensions()
out = self.GetOutput()
for i, (z0, z1) in enumerate(((0, nz // 2), (nz // 2, nz - 1))):
    voi = vtkExtractVOI()
    voi.SetInputData(r.GetOutput())
    voi.SetVOI(0, nx - 1, 0, ny - 1, z0, z1)
    voi.Update()
    piece = vtkImageData()
    piece.ShallowCopy(voi.GetOutput())
    out.%s(i, piece)
""" % (path, "SetBlock" if multiblock else "SetPartition")
    halves.UpdatePipeline()
    return halves


_capture_count = [0]


def capture(view, out_dir=None):
    """The view's image as an (h, w, 3) uint8 array, through SaveScreenshot
    (5.11 has no in-memory capture on the proxy)."""
    from paraview import simple
    _capture_count[0] += 1
    out_dir = out_dir or os.environ.get("BVHV_TEST_OUT", ".")
    path = os.path.join(out_dir, "_capture_%d_%d.png" % (os.getpid(), _capture_count[0]))
    size = list(view.ViewSize)
    simple.SaveScreenshot(path, view, ImageResolution=size, TransparentBackground=0)
    array = read_png(path)
    os.remove(path)
    return array


def save_png(array, path):
    from vtkmodules.vtkIOImage import vtkPNGWriter
    from vtkmodules.vtkCommonDataModel import vtkImageData
    from vtkmodules.util.numpy_support import numpy_to_vtk
    h, w, c = array.shape
    image = vtkImageData()
    image.SetDimensions(w, h, 1)
    flat = np.ascontiguousarray(array[::-1]).reshape(-1, c)
    image.GetPointData().SetScalars(numpy_to_vtk(flat, deep=True))
    writer = vtkPNGWriter()
    writer.SetFileName(path)
    writer.SetInputData(image)
    writer.Write()


def read_png(path):
    from vtkmodules.vtkIOImage import vtkPNGReader
    from vtkmodules.util.numpy_support import vtk_to_numpy
    reader = vtkPNGReader()
    reader.SetFileName(path)
    reader.Update()
    image = reader.GetOutput()
    dims = image.GetDimensions()
    array = vtk_to_numpy(image.GetPointData().GetScalars()).reshape(dims[1], dims[0], -1)
    return np.ascontiguousarray(array[::-1, :, :3])


def diff(a, b):
    """(max |a-b|, mean |a-b|, fraction of pixels that differ) over 8-bit channels."""
    d = np.abs(a.astype(np.int32) - b.astype(np.int32))
    return int(d.max()), float(d.mean()), float((d.max(axis=2) > 0).mean())


def nonblack(a):
    return float((a.max(axis=2) > 0).mean())


def stats(display):
    """The statistics properties of a "BVH Volume" display, freshly pulled."""
    display.UpdatePropertyInformation()
    out = {}
    for name in STAT_NAMES:
        value = display.GetPropertyValue(name)
        if isinstance(value, list) and len(value) == 1:
            value = value[0]
        out[name] = value
    return out


def format_stats(s):
    return ("skipping=%s (%s) region=%s regions=%s active=%s clusters=%s nodes=%s "
            "rebuild_ms=%.3f (activity %.3f + clustering %.3f + bvh %.3f) "
            "passes grid/activity/clustering/bvh=%s/%s/%s/%s" % (
                s["SkippingActive"], s["SkippingStatus"], s["EffectiveRegionSize"],
                s["NumberOfRegions"], s["NumberOfActiveRegions"], s["NumberOfClusters"],
                s["NumberOfBVHNodes"], s["LastRebuildTime"], s["LastActivityTime"],
                s["LastClusteringTime"], s["LastBVHBuildTime"], s["RegionGridBuilds"], s["ActivityPasses"],
                s["ClusteringPasses"], s["BVHBuilds"]))


class Checker:
    """Collects failures; exit(1) at the end if any."""

    def __init__(self):
        self.failures = []

    def check(self, ok, message):
        print(("ok   " if ok else "FAIL ") + message, flush=True)
        if not ok:
            self.failures.append(message)
        return ok

    def image_equal(self, label, a, b, bound=MAX_ABS_DIFF):
        mx, mean, frac = diff(a, b)
        return self.check(mx <= bound, "%s: max |diff| %d/255 (bound %d), mean %.5f/255, "
                          "%.3f%% of pixels differ" % (label, mx, bound, mean, 100 * frac))

    def finish(self):
        if self.failures:
            print("%d check(s) failed" % len(self.failures), flush=True)
            sys.exit(1)
        print("all checks passed", flush=True)

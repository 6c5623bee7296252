# SPDX-License-Identifier: BSD-3-Clause
"""bvhv_bench's scene: volumes, transfer functions, mappers, the render window.

opacity_points() / make_property(): a volume's TF ("hide" the background, a
narrow "band", all "opaque"; shift= moves the points for the TF edit).
make_mapper(): a configuration's mapper (stock, fixed or vtkBVHVolumeMapper),
automatic sample distances off. Scene: the one off-screen render window of
the whole run (64^2 until a group sets its size), the camera on the orbit
(20 degrees elevation, reset to the volume), the timed render (Render() +
WaitForCompletion()), pixels read back, the mapper's exact diagnostic count
images, the volumes as read (NAMEx2: upsampled 2x per axis, linear; one
cached) and the reference images: sample distance finest / --ref-factor,
no jitter, image sample distance 1, rendered by vtkBVHVolumeMapper with
skipping on (bit-identical to the stock mapper, checked on the first view
of each volume's first reference unless --no-ref-check). errors(): RMSE,
PSNR, max abs and SSIM (scikit-image) of images against the reference.

Imports VTK and bvhvolume: --report does not load this module.
"""
import math
import os
import statistics
import time

import numpy as np
import vtkmodules.vtkRenderingOpenGL2  # noqa: F401
import vtkmodules.vtkRenderingVolumeOpenGL2  # noqa: F401
from vtkmodules.vtkCommonCore import vtkUnsignedCharArray
from vtkmodules.vtkCommonDataModel import vtkPiecewiseFunction
from vtkmodules.vtkIOImage import vtkMetaImageReader, vtkNIFTIImageReader, vtkNrrdReader
from vtkmodules.vtkImagingCore import vtkImageResample
from vtkmodules.vtkRenderingCore import (vtkCamera, vtkColorTransferFunction, vtkRenderer,
                                         vtkRenderWindow, vtkVolume, vtkVolumeProperty)
from vtkmodules.vtkRenderingVolume import vtkFixedPointVolumeRayCastMapper
from vtkmodules.vtkRenderingVolumeOpenGL2 import vtkOpenGLGPUVolumeRayCastMapper
from vtkmodules.util.numpy_support import vtk_to_numpy
import bvhvolume

from .common import BAND_ALPHA, BAND_HALF, DATA, ORBIT, VOLUMES, log
from .matrix import config


def opacity_points(tf, lo, hi, spec, shift=0.0):
    _, start, full, alpha = spec
    span = hi - lo
    if tf == "hide":
        pts = [(lo, 0.0), (lo + (start + shift) * span, 0.0), (lo + (full + shift) * span, alpha), (hi, alpha)]
    elif tf == "band":
        c = full + shift
        pts = [(lo, 0.0), (lo + (c - BAND_HALF) * span, 0.0), (lo + c * span, BAND_ALPHA),
               (lo + (c + BAND_HALF) * span, 0.0), (hi, 0.0)]
    else:  # opaque
        pts = [(lo, 0.0), (lo + (0.01 + shift) * span, 0.5), (hi, 0.5)]
    return pts


def make_property(tf, lo, hi, spec):
    p = vtkVolumeProperty()
    o = vtkPiecewiseFunction()
    for x, y in opacity_points(tf, lo, hi, spec):
        o.AddPoint(x, y)
    c = vtkColorTransferFunction()
    c.AddRGBPoint(lo, 0.2, 0.1, 0.1)
    c.AddRGBPoint(lo + 0.5 * (hi - lo), 0.9, 0.6, 0.4)
    c.AddRGBPoint(hi, 1.0, 1.0, 0.9)
    p.SetScalarOpacity(o)
    p.SetColor(c)
    p.SetInterpolationTypeToLinear()
    return p


def make_mapper(cf, image):
    if cf["renderer"] == "stock":
        m = vtkOpenGLGPUVolumeRayCastMapper()
    elif cf["renderer"] == "fixed":
        m = vtkFixedPointVolumeRayCastMapper()
    else:
        m = bvhvolume.vtkBVHVolumeMapper()
        m.SetEmptySpaceSkipping(bool(cf["ess"]))
        if cf["ess"]:
            m.SetRegionSize(int(cf["region_req"]))
            if cf["clustering"] == "sat":
                m.SetClusteringMethodToSatCubes()
            else:
                m.SetClusteringMethodToGreedyBoxes()
    m.SetInputData(image)
    m.SetAutoAdjustSampleDistances(0)
    m.SetSampleDistance(cf["sd"] * min(image.GetSpacing()))
    m.SetImageSampleDistance(cf["isd"])
    return m


def solo(vols, keep):
    for v in vols:
        v.SetVisibility(1 if v is keep else 0)


def errors(imgs, ref_imgs):
    from skimage.metrics import structural_similarity
    se, n, mx, ss = 0.0, 0, 0, []
    for v, im in imgs.items():
        r = ref_imgs[v]
        d = im.astype(np.float64) - r.astype(np.float64)
        se += float((d * d).sum())
        n += d.size
        mx = max(mx, int(np.abs(d).max()))
        ss.append(structural_similarity(im, r, channel_axis=2, data_range=255))
    rmse = math.sqrt(se / n)
    psnr = 20 * math.log10(255.0 / rmse) if rmse > 0 else float("inf")
    return rmse, psnr, mx, statistics.mean(ss)


class Scene:
    """The run's render window and renderer, its camera, and the references."""

    def __init__(self, args):
        self.args = args
        window = vtkRenderWindow()
        window.SetOffScreenRendering(1)
        window.SetMultiSamples(0)
        window.SetSize(64, 64)
        renderer = vtkRenderer()
        renderer.SetBackground(0, 0, 0)
        window.AddRenderer(renderer)
        window.Render()
        self.window = window
        self.renderer = renderer
        self.images_cache = {}
        self.base_cam = vtkCamera()
        self.refs = {}
        self.checked = set()  # volumes whose reference was checked against the stock mapper

    def load(self, name):
        images_cache = self.images_cache
        if name in images_cache:
            return images_cache[name]
        base = name[:-2] if name.endswith("x2") else name
        path = os.path.join(DATA, VOLUMES[base][0])
        if not os.path.isfile(path):
            # A reader given a missing file yields an empty image: stop instead
            # of benchmarking a 1x1x1 volume.
            raise SystemExit("bvhv_bench: volume %s not found at %s (BVHV_DATA_DIR=%s; "
                             "bash scripts/setup.sh installs the volumes)" % (name, path, DATA))
        r = vtkMetaImageReader() if path.endswith(".mha") else (
            vtkNrrdReader() if path.endswith(".nrrd") else vtkNIFTIImageReader())
        r.SetFileName(path)
        r.Update()
        img = r.GetOutput()
        if name.endswith("x2"):
            rs = vtkImageResample()
            rs.SetInputData(img)
            rs.SetMagnificationFactors(2, 2, 2)
            rs.SetInterpolationModeToLinear()
            rs.Update()
            img = rs.GetOutput()
        images_cache.clear()
        images_cache[name] = img
        return img

    def set_view(self, bounds, view):
        cam = self.renderer.GetActiveCamera()
        cam.DeepCopy(self.base_cam)
        cam.Azimuth(view * 360.0 / ORBIT)
        self.renderer.ResetCameraClippingRange(bounds)

    def setup_camera(self, image, size):
        self.window.SetSize(size, size)
        bounds = image.GetBounds()
        cam = vtkCamera()
        self.renderer.SetActiveCamera(cam)
        self.renderer.ResetCamera(bounds)
        cam.Elevation(20)
        cam.OrthogonalizeViewUp()
        self.base_cam.DeepCopy(cam)
        return bounds

    def render(self):
        t = time.perf_counter()
        self.window.Render()
        self.window.WaitForCompletion()
        return (time.perf_counter() - t) * 1e3

    def pixels(self, size):
        a = vtkUnsignedCharArray()
        self.window.GetRGBACharPixelData(0, 0, size - 1, size - 1, 0, a)
        px = vtk_to_numpy(a).reshape(size, size, 4)[::-1]
        return px

    def count_image(self, vol, m, mode, size):
        """Exact per-pixel count of a diagnostic mode (24-bit in RGB)."""
        m.SetDiagnosticMode(mode)
        m.SetDiagnosticCounts(True)
        self.render()
        px = self.pixels(size).astype(np.int64)
        m.SetDiagnosticMode(0)
        m.SetDiagnosticCounts(False)
        c = px[..., 0] + 256 * px[..., 1] + 65536 * px[..., 2]
        c[px[..., 3] == 0] = 0
        return c

    def reference(self, vname, tf, size, views, image, lo, hi, spec, finest):
        """Reference images: sample distance finest/ref_factor, no jitter, ISD 1.
        Rendered with vtkBVHVolumeMapper with skipping on (bit-identical to the
        stock mapper, checked here on the first view), since it is faster."""
        window, renderer = self.window, self.renderer
        key = (vname, tf, size)
        have = self.refs.setdefault(key, {"img": {}, "check": None, "ms": []})
        need = [v for v in views if v not in have["img"]]
        if not need:
            return have
        ref_sd = finest / self.args.ref_factor
        bounds = self.setup_camera(image, size)
        cf = config("bvh", sd=ref_sd)
        m = make_mapper(cf, image)
        vol = vtkVolume()
        vol.SetMapper(m)
        vol.SetProperty(make_property(tf, lo, hi, spec))
        renderer.AddVolume(vol)
        for v in need:
            self.set_view(bounds, v)
            have["ms"].append(self.render())
            have["img"][v] = self.pixels(size)[..., :3].copy()
        if have["check"] is None and self.args.ref_check and vname not in self.checked:
            self.checked.add(vname)
            s = vtkOpenGLGPUVolumeRayCastMapper()
            s.SetInputData(image)
            s.SetAutoAdjustSampleDistances(0)
            s.SetSampleDistance(ref_sd * min(image.GetSpacing()))
            vol.SetMapper(s)
            self.set_view(bounds, need[0])
            t = self.render()
            stock_px = self.pixels(size)[..., :3]
            have["check"] = int(np.abs(stock_px.astype(int) - have["img"][need[0]].astype(int)).max())
            log("    reference %s %s %d^2 sd %.4g: ours %.0f ms/view, stock %.0f ms; max |ours - stock| = %d"
                % (vname, tf, size, ref_sd, statistics.median(have["ms"]), t, have["check"]))
            s.ReleaseGraphicsResources(window)
        m.ReleaseGraphicsResources(window)
        renderer.RemoveAllViewProps()
        have["sd"] = ref_sd
        return have

#!/usr/bin/env python3
"""Render a real volume with VTK's stock GPU ray caster and with
bvhvolume.vtkBVHVolumeMapper (empty-space skipping on), write both PNGs and
the BVH mapper's diagnostic images, print frame times, the speedup, the pixel
difference and the mapper's statistics.

    xvfb-run -a env PYTHONPATH=build/vtk92/python /usr/bin/python3 \\
        Examples/render_png.py [--volume data/ch2better.nii.gz] [--size 512] \\
        [--out out/] [--blend composite] [--tf auto]

Exit status: 0 when the two images agree within --max-diff (default 2 of 255)
on every pixel and channel, 1 when they do not, 2 on a usage or input error.

Works with VTK 9.1 and 9.2 Python (import vtkmodules.*, never `import vtk`).
"""
import argparse
import os
import statistics
import sys
import time

import numpy as np

# Rendering back-ends (object factories) before any rendering class is used.
import vtkmodules.vtkRenderingOpenGL2  # noqa: F401
import vtkmodules.vtkRenderingVolumeOpenGL2  # noqa: F401
import vtkmodules.vtkInteractionStyle  # noqa: F401
from vtkmodules.util.numpy_support import vtk_to_numpy
from vtkmodules.vtkCommonCore import vtkVersion
from vtkmodules.vtkIOImage import (vtkMetaImageReader, vtkNIFTIImageReader,
                                   vtkNrrdReader, vtkPNGWriter)
from vtkmodules.vtkIOXML import vtkXMLImageDataReader
from vtkmodules.vtkRenderingCore import (vtkCamera, vtkColorTransferFunction,
                                         vtkRenderer, vtkRenderWindow,
                                         vtkVolume, vtkVolumeProperty,
                                         vtkWindowToImageFilter)
from vtkmodules.vtkCommonDataModel import vtkPiecewiseFunction
from vtkmodules.vtkRenderingVolumeOpenGL2 import vtkOpenGLGPUVolumeRayCastMapper

try:
    import bvhvolume
except ImportError as exc:  # pragma: no cover - a setup problem
    sys.exit("cannot import bvhvolume (%s): put build/<flavour>/python on "
             "PYTHONPATH and use /usr/bin/python3" % exc)

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
DEFAULT_VOLUME = os.path.join(REPO, "data", "ch2better.nii.gz")
BLENDS = ("composite", "mip", "minip", "average", "additive", "iso")


# --------------------------------------------------------------------------
# Reading
def read_volume(path):
    """vtkImageData with point scalars from .nii[.gz], .nrrd, .mha/.mhd, .vti."""
    lower = path.lower()
    if lower.endswith((".nii", ".nii.gz")):
        reader = vtkNIFTIImageReader()
    elif lower.endswith((".nrrd", ".nhdr")):
        reader = vtkNrrdReader()
    elif lower.endswith((".mha", ".mhd")):
        reader = vtkMetaImageReader()
    elif lower.endswith(".vti"):
        reader = vtkXMLImageDataReader()
    else:
        raise ValueError("no reader for %s (.nii[.gz], .nrrd, .mha/.mhd, .vti)" % path)
    if not os.path.isfile(path):
        raise ValueError("missing %s (install the volumes with scripts/setup.sh)" % path)
    reader.SetFileName(path)
    reader.Update()
    image = reader.GetOutput()
    if image is None or image.GetPointData().GetScalars() is None:
        raise ValueError("no point scalars in %s" % path)
    return image


# --------------------------------------------------------------------------
# Transfer-function presets. Each returns (opacity points, colour points,
# iso value, average range) for a scalar range; every preset maps the
# background (air, label 0) to opacity 0 so empty space can be skipped.
def _ramp(lo_frac, hi_frac, top=0.8):
    def preset(r0, r1):
        span = r1 - r0
        lo, hi = r0 + lo_frac * span, r0 + hi_frac * span
        opacity = [(r0, 0.0), (lo, 0.0), (hi, top), (r1, top)]
        colour = [(lo, (0.55, 0.25, 0.15)), (hi, (0.95, 0.75, 0.55)),
                  (r1, (1.0, 1.0, 0.95))]
        return opacity, colour, 0.5 * (lo + hi), (lo, r1)
    return preset


def _ct(lo_hu, hi_hu, top, colours):
    def preset(r0, r1):
        lo, hi = max(r0, lo_hu), min(r1, hi_hu)
        if hi <= lo:  # not HU after all: fall back to a relative ramp
            return _ramp(0.15, 0.25)(r0, r1)
        opacity = [(r0, 0.0), (lo, 0.0), (hi, top), (r1, top)]
        colour = [(lo, colours[0]), (hi, colours[1]), (r1, colours[2])]
        return opacity, colour, 0.5 * (lo + hi), (lo, r1)
    return preset


def _labels(r0, r1):
    """Label volumes: 0 is background, every label >= 1 semi-opaque."""
    opacity = [(r0, 0.0), (0.5, 0.0), (0.51, 0.35), (r1, 0.35)]
    palette = [(0.9, 0.3, 0.3), (0.3, 0.9, 0.3), (0.3, 0.4, 0.95),
               (0.95, 0.85, 0.3), (0.85, 0.35, 0.85), (0.3, 0.85, 0.85)]
    colour = [(float(v), palette[i % len(palette)])
              for i, v in enumerate(range(1, int(r1) + 1))] or [(r1, (1, 1, 1))]
    return opacity, colour, 0.75, (0.5, r1)


PRESETS = {
    # MRI (ch2, ch2better, mni152, inia19): the project's benchmark TF.
    "mri": _ramp(0.15, 0.25),
    # A sparser MRI view: only the brightest tissue.
    "mri-bright": _ramp(0.45, 0.60, 0.9),
    # CT in HU: skin/soft tissue, and bone only.
    "ct-skin": _ct(-400.0, -100.0, 0.3, [(0.8, 0.5, 0.4), (0.95, 0.8, 0.7), (1, 1, 1)]),
    "ct-bone": _ct(200.0, 900.0, 0.9, [(0.8, 0.6, 0.4), (1.0, 0.95, 0.85), (1, 1, 1)]),
    # Noisy-air CT without HU (stent): a higher relative threshold.
    "stent": _ramp(0.30, 0.45, 0.9),
    "labels": _labels,
}

AUTO = [  # (substring of the file name, preset)
    ("aal", "labels"), ("frog", "labels"), ("cthead", "ct-skin"),
    ("lung", "ct-bone"), ("stent", "stent"),
]


def auto_preset(path):
    name = os.path.basename(path).lower()
    for key, preset in AUTO:
        if key in name:
            return preset
    return "mri"


def make_property(image, preset_name, blend, shade):
    r0, r1 = image.GetPointData().GetScalars().GetRange()
    opacity_points, colour_points, iso, avg_range = PRESETS[preset_name](r0, r1)
    opacity = vtkPiecewiseFunction()
    for x, y in opacity_points:
        opacity.AddPoint(x, y)
    colour = vtkColorTransferFunction()
    for x, rgb in colour_points:
        colour.AddRGBPoint(x, *rgb)
    prop = vtkVolumeProperty()
    prop.SetScalarOpacity(opacity)
    prop.SetColor(colour)
    if preset_name == "labels":
        prop.SetInterpolationTypeToNearest()  # no blends of unrelated labels
    else:
        prop.SetInterpolationTypeToLinear()
    if shade or blend == "iso":
        prop.ShadeOn()
        prop.SetAmbient(0.3)
        prop.SetDiffuse(0.7)
        prop.SetSpecular(0.2)
    if blend == "iso":
        prop.GetIsoSurfaceValues().SetValue(0, iso)
    return prop, avg_range, iso


def configure_mapper(mapper, image, blend, avg_range, sample_distance):
    mapper.SetInputData(image)
    {"composite": mapper.SetBlendModeToComposite,
     "mip": mapper.SetBlendModeToMaximumIntensity,
     "minip": mapper.SetBlendModeToMinimumIntensity,
     "average": mapper.SetBlendModeToAverageIntensity,
     "additive": mapper.SetBlendModeToAdditive,
     "iso": mapper.SetBlendModeToIsoSurface}[blend]()
    if blend == "average":
        # Average only over the tissue (the background is out of range).
        mapper.SetAverageIPScalarRange(avg_range[0], avg_range[1])
    # Fixed sampling: the same samples in every frame and in both mappers.
    mapper.AutoAdjustSampleDistancesOff()
    mapper.SetSampleDistance(sample_distance)


# --------------------------------------------------------------------------
# Rendering
def make_camera(renderer, azimuth=30.0, elevation=15.0, zoom=1.3):
    """A fresh camera for the renderer's visible props: looking along -y at
    the volume (the front of an RAS head), +z up, then turned by azimuth and
    elevation; deterministic for equal bounds."""
    camera = vtkCamera()
    camera.SetFocalPoint(0.0, 0.0, 0.0)
    camera.SetPosition(0.0, 1.0, 0.0)
    camera.SetViewUp(0.0, 0.0, 1.0)
    renderer.SetActiveCamera(camera)
    renderer.ResetCamera()
    camera.Azimuth(azimuth)
    camera.Elevation(elevation)
    camera.OrthogonalizeViewUp()
    camera.Zoom(zoom)
    renderer.ResetCameraClippingRange()
    return camera


class Scene:
    """One render window and renderer for the whole process; each
    configuration gets its own vtkVolume and a fresh vtkCamera."""

    def __init__(self, size):
        self.window = vtkRenderWindow()
        self.window.SetOffScreenRendering(1)
        self.window.SetSize(size, size)
        self.window.SetMultiSamples(0)
        self.renderer = vtkRenderer()
        self.renderer.SetBackground(0.0, 0.0, 0.0)
        self.window.AddRenderer(self.renderer)
        self.volume = None

    def show(self, mapper, prop, azimuth=30.0, elevation=15.0, zoom=1.3):
        if self.volume is not None:
            self.renderer.RemoveVolume(self.volume)
        self.volume = vtkVolume()
        self.volume.SetMapper(mapper)
        self.volume.SetProperty(prop)
        self.renderer.AddVolume(self.volume)
        self.renderer.SetActiveCamera(make_camera(self.renderer, azimuth, elevation, zoom))

    def frame(self):
        """One frame; milliseconds until the GPU is done."""
        t0 = time.perf_counter()
        self.window.Render()
        self.window.WaitForCompletion()
        return 1000.0 * (time.perf_counter() - t0)

    def grab(self):
        return grab_window(self.window)

    def release(self):
        if self.volume is not None:
            self.volume.GetMapper().ReleaseGraphicsResources(self.window)
            self.renderer.RemoveVolume(self.volume)
            self.volume = None


def grab_window(window):
    """The back buffer as an (h, w, 3) uint8 array (top row first) and as
    vtkImageData."""
    grab = vtkWindowToImageFilter()
    grab.SetInput(window)
    grab.SetInputBufferTypeToRGB()
    grab.ReadFrontBufferOff()
    grab.Update()
    image = grab.GetOutput()
    w, h, _ = image.GetDimensions()
    pixels = vtk_to_numpy(image.GetPointData().GetScalars()).reshape(h, w, -1)
    return pixels[::-1].copy(), image


def write_png(image, path):
    writer = vtkPNGWriter()
    writer.SetFileName(path)
    writer.SetInputData(image)
    writer.Write()


def time_frames(scene, frames):
    first = scene.frame()
    rest = [scene.frame() for _ in range(frames)]
    return first, statistics.median(rest), rest


def mapper_stats(m):
    rs = m.GetEffectiveRegionSize()
    regions = m.GetNumberOfRegions()
    active = m.GetNumberOfActiveRegions()
    lines = [
        "skipping status : %s (SkippingActive=%d)" % (m.GetSkippingStatus(), m.GetSkippingActive()),
        "region size     : %d x %d x %d (RegionSize=%d%s)" % (
            rs[0], rs[1], rs[2], m.GetRegionSize(), ", automatic" if m.GetRegionSize() == 0 else ""),
        "regions         : %d, active %d (%.1f%%)" % (
            regions, active, 100.0 * active / max(1, regions)),
        "clusters        : %d (%s, MaxEmptyFraction %.2f)" % (
            m.GetNumberOfClusters(),
            "SAT cubes" if m.GetClusteringMethod() == 0 else "greedy boxes",
            m.GetMaxEmptyFraction()),
        "BVH nodes       : %d" % m.GetNumberOfBVHNodes(),
        "times (ms)      : region grid %.3f, activity %.3f, clustering %.3f, BVH %.3f, upload %.3f" % (
            m.GetLastRegionGridTime(), m.GetLastActivityTime(), m.GetLastClusteringTime(),
            m.GetLastBVHBuildTime(), m.GetLastUploadTime()),
        "CPU passes on   : %s" % m.GetThreadingDescription(),
        "passes          : region grid %d, activity %d, clustering %d, BVH %d, uploads %d" % (
            m.GetRegionGridBuilds(), m.GetActivityPasses(), m.GetClusteringPasses(),
            m.GetBVHBuilds(), m.GetBVHUploads()),
        "memory          : host %.1f KiB, GPU %.1f KiB" % (
            m.GetHostMemoryBytes() / 1024.0, m.GetGPUMemoryBytes() / 1024.0),
    ]
    return lines


def gl_renderer(window):
    for line in (window.ReportCapabilities() or "").splitlines():
        if "renderer string" in line:
            return line.split(":", 1)[1].strip()
    return "?"


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--volume", default=DEFAULT_VOLUME, help="volume file (default %(default)s)")
    ap.add_argument("--size", type=int, default=512, help="image edge in pixels (default 512)")
    ap.add_argument("--out", default="bvhv_out", help="output folder for the PNGs (default ./bvhv_out)")
    ap.add_argument("--blend", choices=BLENDS, default="composite")
    ap.add_argument("--tf", choices=["auto"] + sorted(PRESETS), default="auto",
                    help="transfer-function preset (default: by volume name)")
    ap.add_argument("--frames", type=int, default=5, help="timed frames after the first (default 5)")
    ap.add_argument("--region-size", type=int, default=0, help="BVH mapper RegionSize (0 = automatic)")
    ap.add_argument("--clustering", choices=["greedy", "sat"], default="greedy")
    ap.add_argument("--max-empty-fraction", type=float, default=0.0)
    ap.add_argument("--sample-distance", type=float, default=0.0,
                    help="world units per step (default: the smallest voxel spacing)")
    ap.add_argument("--shade", action="store_true", help="shading on (always on for iso)")
    ap.add_argument("--diagnostic-scale", type=float, default=0.0,
                    help="DiagnosticScale of the diagnostic PNGs (default: the largest count measured)")
    ap.add_argument("--azimuth", type=float, default=30.0)
    ap.add_argument("--elevation", type=float, default=15.0)
    ap.add_argument("--max-diff", type=float, default=2.0,
                    help="largest |difference| per channel allowed (default 2 of 255)")
    args = ap.parse_args(argv)

    try:
        image = read_volume(args.volume)
    except ValueError as exc:
        print("error: %s" % exc, file=sys.stderr)
        return 2
    preset = auto_preset(args.volume) if args.tf == "auto" else args.tf
    scalars = image.GetPointData().GetScalars()
    dims = image.GetDimensions()
    spacing = image.GetSpacing()
    sample_distance = args.sample_distance or min(spacing)
    os.makedirs(args.out, exist_ok=True)
    stem = os.path.basename(args.volume).split(".")[0]

    print("VTK %s, bvhvolume from %s" % (vtkVersion.GetVTKVersion(), os.path.dirname(bvhvolume.__file__)))
    print("volume: %s  %dx%dx%d %s range %g..%g spacing %s" % (
        args.volume, dims[0], dims[1], dims[2], scalars.GetDataTypeAsString(),
        scalars.GetRange()[0], scalars.GetRange()[1], " ".join("%g" % s for s in spacing)))
    print("blend %s, tf %s, %dx%d, sample distance %g, %d timed frames" % (
        args.blend, preset, args.size, args.size, sample_distance, args.frames))

    scene = Scene(args.size)
    results = {}

    # 1. Stock mapper.
    stock = vtkOpenGLGPUVolumeRayCastMapper()
    prop, avg_range, iso = make_property(image, preset, args.blend, args.shade)
    configure_mapper(stock, image, args.blend, avg_range, sample_distance)
    scene.show(stock, prop, args.azimuth, args.elevation)
    results["stock"] = time_frames(scene, args.frames)
    print("OpenGL renderer: %s" % gl_renderer(scene.window))
    stock_px, stock_img = scene.grab()
    write_png(stock_img, os.path.join(args.out, "%s_%s_stock.png" % (stem, args.blend)))
    scene.release()

    # 2. BVH mapper, skipping on.
    bvh = bvhvolume.vtkBVHVolumeMapper()
    bvh.SetEmptySpaceSkipping(True)
    bvh.SetRegionSize(args.region_size)
    bvh.SetClusteringMethod(0 if args.clustering == "sat" else 1)
    bvh.SetMaxEmptyFraction(args.max_empty_fraction)
    prop2, _, _ = make_property(image, preset, args.blend, args.shade)
    configure_mapper(bvh, image, args.blend, avg_range, sample_distance)
    scene.show(bvh, prop2, args.azimuth, args.elevation)
    results["bvh"] = time_frames(scene, args.frames)
    bvh_px, bvh_img = scene.grab()
    write_png(bvh_img, os.path.join(args.out, "%s_%s_bvh.png" % (stem, args.blend)))
    stats = mapper_stats(bvh)
    bvh_skipped = bvh.GetSkippingActive()

    # 3. Diagnostics (same mapper, same camera): per-pixel BVH nodes visited
    # (DiagnosticMode 1) and samples taken (2), plus, where the mapper has
    # them, samples that read a positive opacity (3) and the stock ray's
    # samples (mode 2 with skipping off). Counts are read exactly
    # (DiagnosticCounts: a 24-bit integer in RGB) or, on a mapper without
    # that switch, back from the heat ramp (linear in R+G+B) rendered at a
    # generous scale. Each PNG is a heat ramp up to the largest count.
    diag_files, diag_counts = [], {}
    exact = hasattr(bvh, "SetDiagnosticCounts")
    diagonal_steps = sum(((d - 1) * s) ** 2 for d, s in zip(dims, spacing)) ** 0.5 / sample_distance
    probes = [(1, True, "nodes", max(64.0, 4.0 * bvh.GetNumberOfBVHNodes())),
              (2, True, "samples", 1.25 * diagonal_steps + 16.0)]
    if exact and hasattr(bvh, "DIAGNOSTIC_USEFUL_SAMPLES") and args.blend == "composite":
        probes.append((3, True, "useful_samples", 1.25 * diagonal_steps + 16.0))
    if exact:  # mode 2 with skipping off: every sample the stock ray caster takes
        probes.append((2, False, "stock_samples", 1.25 * diagonal_steps + 16.0))
    for mode, ess, name, probe_scale in probes:
        bvh.SetEmptySpaceSkipping(ess)
        bvh.SetDiagnosticMode(mode)
        if exact:
            bvh.SetDiagnosticCounts(True)
            scene.frame()
            px, _ = scene.grab()
            counts = (px[..., 0].astype(np.int64) + 256 * px[..., 1].astype(np.int64)
                      + 65536 * px[..., 2].astype(np.int64)).astype(np.float64)
            bvh.SetDiagnosticCounts(False)
            approx = ""
        else:
            bvh.SetDiagnosticScale(probe_scale)
            scene.frame()
            px, _ = scene.grab()
            counts = px.astype(np.float64).sum(axis=2) / 765.0 * probe_scale
            approx = "~"
        diag_counts[name] = counts
        hit = counts[counts > 0]
        summary = ("max %s%.0f, mean %.1f over the %d pixels with any, total %.4g" % (
            approx, hit.max(), hit.mean(), hit.size, hit.sum())) if hit.size else "all zero"
        scale = args.diagnostic_scale or (max(1.0, float(np.ceil(hit.max()))) if hit.size else 1.0)
        bvh.SetDiagnosticScale(scale)
        scene.frame()
        _, diag_img = scene.grab()
        path = os.path.join(args.out, "%s_%s_bvh_diag_%s.png" % (stem, args.blend, name))
        write_png(diag_img, path)
        diag_files.append((path, scale, "%s per pixel: %s" % (name.replace("_", " "), summary)))
    bvh.SetEmptySpaceSkipping(True)
    bvh.SetDiagnosticMode(0)
    scene.release()

    # Report.
    diff = np.abs(stock_px.astype(np.int16) - bvh_px.astype(np.int16))
    max_diff = int(diff.max())
    mean_diff = float(diff.mean())
    differing = int(np.count_nonzero(diff.max(axis=2)))
    lit = int(np.count_nonzero(stock_px.max(axis=2)))
    s_first, s_med, s_all = results["stock"]
    b_first, b_med, b_all = results["bvh"]
    print("")
    print("stock vtkOpenGLGPUVolumeRayCastMapper: first frame %8.1f ms, median %8.1f ms  (%s)" % (
        s_first, s_med, ", ".join("%.1f" % t for t in s_all)))
    print("bvhvolume.vtkBVHVolumeMapper (ESS)   : first frame %8.1f ms, median %8.1f ms  (%s)" % (
        b_first, b_med, ", ".join("%.1f" % t for t in b_all)))
    print("speedup (median stock / median BVH)  : %.2fx" % (s_med / b_med if b_med > 0 else float("nan")))
    print("pixel |difference| (of 255)          : max %d, mean %.4f, %d of %d pixels differ "
          "(%d pixels non-black in stock)" % (max_diff, mean_diff, differing, diff.shape[0] * diff.shape[1], lit))
    if "stock_samples" in diag_counts and diag_counts["stock_samples"].sum() > 0:
        stock_total = diag_counts["stock_samples"].sum()
        if bvh_skipped:
            line = "samples taken, all pixels          : stock %.4g, BVH %.4g (%.1f%% of stock)" % (
                stock_total, diag_counts["samples"].sum(),
                100.0 * diag_counts["samples"].sum() / stock_total)
        else:
            line = ("samples taken, all pixels          : stock %.4g, BVH the same "
                    "(it did not skip)" % stock_total)
        if "useful_samples" in diag_counts:
            line += ", useful (positive opacity) %.4g" % diag_counts["useful_samples"].sum()
        print(line)
    print("BVH mapper statistics:")
    for line in stats:
        print("  " + line)
    print("wrote:")
    for name in ("stock", "bvh"):
        print("  " + os.path.join(args.out, "%s_%s_%s.png" % (stem, args.blend, name)))
    for path, scale, summary in diag_files:
        print("  %s (DiagnosticScale %g; %s)" % (path, scale, summary))
    if lit == 0:
        print("note: the stock image is entirely black (the TF hides everything for this blend mode)")
    if max_diff > args.max_diff:
        print("FAIL: max difference %d > %g" % (max_diff, args.max_diff))
        return 1
    print("OK: max difference %d <= %g" % (max_diff, args.max_diff))
    return 0


if __name__ == "__main__":
    sys.exit(main())

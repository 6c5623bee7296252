# SPDX-License-Identifier: BSD-3-Clause
"""Python tests of the wrapped vtkBVHVolumeMapper: settings, statistics and
what each kind of edit rebuilds (the rebuild counters), fallbacks, and that
the images equal the stock mapper's.

Run with the VTK the module was built against, e.g.
  PYTHONPATH=build/vtk92/python xvfb-run -a /usr/bin/python3 Testing/Python/TestBVHVolumeAPI.py
BVHV_DATA_DIR points at the real volumes (default: <repo>/data).
"""
import contextlib
import os
import sys
import unittest

from vtkmodules.vtkCommonCore import vtkFloatArray, vtkLongLongArray, vtkObject, vtkOutputWindow
from vtkmodules.vtkCommonDataModel import vtkImageData, vtkPiecewiseFunction
from vtkmodules.vtkIOImage import vtkMetaImageReader
from vtkmodules.vtkRenderingCore import (vtkCamera, vtkColorTransferFunction,
                                         vtkRenderer, vtkRenderWindow, vtkVolume,
                                         vtkVolumeProperty)
from vtkmodules.vtkRenderingVolumeOpenGL2 import vtkOpenGLGPUVolumeRayCastMapper
import vtkmodules.vtkRenderingOpenGL2  # noqa: F401 (OpenGL factory overrides)
from vtkmodules.vtkCommonCore import vtkUnsignedCharArray

import bvhvolume

DATA = os.environ.get("BVHV_DATA_DIR", os.path.join(os.path.dirname(__file__), "..", "..", "data"))

_window = None


def window():
    global _window
    if _window is None:
        _window = vtkRenderWindow()
        _window.SetOffScreenRendering(1)
        _window.SetMultiSamples(0)
        _window.SetSize(128, 128)
        _window.AddRenderer(vtkRenderer())
    return _window


@contextlib.contextmanager
def probe_env(name, value):
    """Sets (or, for None, unsets) a benchmark probe's environment variable
    for the block, and unsets it after."""
    if value is None:
        os.environ.pop(name, None)
    else:
        os.environ[name] = value
    try:
        yield
    finally:
        os.environ.pop(name, None)


def read_stent():
    r = vtkMetaImageReader()
    r.SetFileName(os.path.join(DATA, "stent.mha"))
    r.Update()
    img = vtkImageData()
    img.DeepCopy(r.GetOutput())
    return img


def make_property(lo, hi, ramp_start=0.3, ramp_end=0.5, peak=0.3):
    p = vtkVolumeProperty()
    o = vtkPiecewiseFunction()
    o.AddPoint(lo, 0.0)
    o.AddPoint(lo + ramp_start * (hi - lo), 0.0)
    o.AddPoint(lo + ramp_end * (hi - lo), peak)
    o.AddPoint(hi, peak)
    c = vtkColorTransferFunction()
    c.AddRGBPoint(lo, 0.0, 0.0, 0.0)
    c.AddRGBPoint(hi, 1.0, 0.9, 0.8)
    p.SetScalarOpacity(o)
    p.SetColor(c)
    p.SetInterpolationTypeToLinear()
    return p


class Scene:
    """One volume in the shared window; render() draws it again as it is."""

    def __init__(self, mapper, image, prop):
        self.mapper = mapper
        mapper.SetInputData(image)
        mapper.SetAutoAdjustSampleDistances(0)
        mapper.SetSampleDistance(0.8)
        self.volume = vtkVolume()
        self.volume.SetMapper(mapper)
        self.volume.SetProperty(prop)
        self.camera = vtkCamera()
        self.posed = False

    def render(self):
        w = window()
        ren = w.GetRenderers().GetFirstRenderer()
        if not ren.HasViewProp(self.volume):
            ren.RemoveAllViewProps()
            ren.AddVolume(self.volume)
            ren.SetActiveCamera(self.camera)
            if not getattr(self, "posed", False):  # the first time only: scenes that take turns keep their views
                ren.ResetCamera()
                self.camera.Azimuth(30)
                self.camera.Elevation(20)
                self.posed = True
            ren.ResetCameraClippingRange()
        w.Render()
        pixels = vtkUnsignedCharArray()
        w.GetRGBACharPixelData(0, 0, 127, 127, 0, pixels)
        return bytes(memoryview(pixels))


def render(mapper, image, prop):
    return Scene(mapper, image, prop).render()


def drawn_counts(m, mode, draw):
    """The exact per-pixel counts of diagnostic `mode` (DiagnosticCounts: a
    24-bit integer in RGB) in the frame draw() returns, for the pixels a ray
    ran in; the mode is off after."""
    m.SetDiagnosticMode(mode)
    m.DiagnosticCountsOn()
    counts = draw()
    m.SetDiagnosticMode(m.DIAGNOSTIC_OFF)
    m.DiagnosticCountsOff()
    return [counts[i] + 256 * counts[i + 1] + 65536 * counts[i + 2]
            for i in range(0, len(counts), 4) if counts[i + 3]]


def pixel_counts(m, image, prop, mode):
    """drawn_counts of `m` in its own single-view scene of `image`."""
    return drawn_counts(m, mode, lambda: render(m, image, prop))


def max_diff(a, b):
    return max(abs(x - y) for x, y in zip(a, b))


def counters(m):
    return dict(grid=m.GetRegionGridBuilds(), activity=m.GetActivityPasses(),
                clustering=m.GetClusteringPasses(), bvh=m.GetBVHBuilds(),
                upload=m.GetBVHUploads())


class StentCase(unittest.TestCase):
    """Tests on the stent volume: `image`, its scalar range `lo`, `hi`."""

    @classmethod
    def setUpClass(cls):
        cls.image = read_stent()
        cls.lo, cls.hi = cls.image.GetScalarRange()


class Api(StentCase):

    def test_defaults_and_printself(self):
        m = bvhvolume.vtkBVHVolumeMapper()
        self.assertTrue(m.IsA("vtkOpenGLGPUVolumeRayCastMapper"))
        self.assertTrue(m.GetEmptySpaceSkipping())
        self.assertEqual(m.GetRegionSize(), 0)
        self.assertEqual(m.GetClusteringMethod(), bvhvolume.vtkBVHVolumeMapper.GREEDY_BOXES)
        m.SetRegionSize(5000)  # clamped
        self.assertEqual(m.GetRegionSize(), 1024)
        text = str(m)
        for key in ("EmptySpaceSkipping", "RegionSize", "ClusteringMethod", "MaxEmptyFraction",
                    "MaxActiveFraction", "DiagnosticMode", "NumberOfActiveRegions",
                    "LastActivityTime", "BVHUploads", "ClustersFromCostModel", "GPUMemoryBytes"):
            self.assertIn(key, text)

    def test_image_equals_stock_and_stats(self):
        prop = make_property(self.lo, self.hi)
        stock = render(vtkOpenGLGPUVolumeRayCastMapper(), self.image, prop)
        m = bvhvolume.vtkBVHVolumeMapper()
        scene = Scene(m, self.image, prop)
        on = scene.render()
        print("stent: %d regions (size %d), %d active, %d clusters, %d nodes, activity %.3f ms, "
              "clustering %.3f ms, BVH %.3f ms, upload %.3f ms, host %d B, GPU %d B; max diff %d"
              % (m.GetNumberOfRegions(), m.GetEffectiveRegionSize()[0], m.GetNumberOfActiveRegions(),
                 m.GetNumberOfClusters(), m.GetNumberOfBVHNodes(), m.GetLastActivityTime(),
                 m.GetLastClusteringTime(), m.GetLastBVHBuildTime(), m.GetLastUploadTime(),
                 m.GetHostMemoryBytes(), m.GetGPUMemoryBytes(), max_diff(on, stock)))
        self.assertTrue(m.GetSkippingActive(), m.GetSkippingStatus())
        self.assertLessEqual(max_diff(on, stock), 2)
        self.assertGreater(sum(on[3::4]), 0)
        dims = self.image.GetDimensions()
        s = m.GetEffectiveRegionSize()[0]
        # Tight boxes (the default) test activity at half the edge.
        self.assertTrue(m.GetTightBoxesActive())
        expect = 1
        for d in dims:
            expect *= max(1, -(-(d - 1) // (s // 2)))
        self.assertEqual(m.GetNumberOfRegions(), expect)
        self.assertLess(m.GetNumberOfActiveRegions(), m.GetNumberOfRegions())
        self.assertGreater(m.GetNumberOfClusters(), 0)
        # The binary tree has 2 * clusters - 1 nodes; the renderer's is
        # collapsed for its array-order walk (fewer interior nodes, at least
        # a root over the leaves).
        clusters = m.GetNumberOfClusters()
        self.assertLessEqual(m.GetNumberOfBVHNodes(), 2 * clusters - 1)
        self.assertGreaterEqual(m.GetNumberOfBVHNodes(), clusters + (1 if clusters > 1 else 0))
        self.assertGreater(m.GetGPUMemoryBytes(), 0)

    def test_edit_counters(self):
        prop = make_property(self.lo, self.hi)
        m = bvhvolume.vtkBVHVolumeMapper()
        # The automatic region size: the cost model (the default on hardware
        # GL) builds its own grids and rebuilds its candidates per edit
        # (test_region_size_by_cost counts those).
        m.RegionSizeByCostOff()
        scene = Scene(m, self.image, prop)
        scene.render()
        c0 = counters(m)
        self.assertEqual(c0, dict(grid=1, activity=1, clustering=1, bvh=1, upload=1))
        # Same frame again: nothing.
        scene.render()
        self.assertEqual(counters(m), c0)
        # Colour-only edit: nothing rebuilt.
        prop.GetRGBTransferFunction().AddRGBPoint(0.5 * (self.lo + self.hi), 1.0, 0.0, 0.0)
        scene.render()
        self.assertEqual(counters(m), c0, "a colour edit must rebuild nothing")
        # Opacity edit that keeps every zero where it was: activity only.
        o = prop.GetScalarOpacity()
        o.AddPoint(self.hi, 0.6)
        scene.render()
        c1 = counters(m)
        self.assertEqual(c1["activity"], c0["activity"] + 1)
        self.assertEqual((c1["clustering"], c1["bvh"], c1["upload"]),
                         (c0["clustering"], c0["bvh"], c0["upload"]),
                         "unchanged bits must not re-cluster")
        # Opacity edit that moves the ramp: new bits, clusters, BVH, upload.
        active_before = m.GetNumberOfActiveRegions()
        o.RemoveAllPoints()
        o.AddPoint(self.lo, 0.0)
        o.AddPoint(self.lo + 0.6 * (self.hi - self.lo), 0.0)
        o.AddPoint(self.hi, 0.6)
        scene.render()
        c2 = counters(m)
        self.assertEqual(c2["activity"], c1["activity"] + 1)
        self.assertEqual(c2["clustering"], c1["clustering"] + 1)
        self.assertEqual(c2["bvh"], c1["bvh"] + 1)
        self.assertEqual(c2["upload"], c1["upload"] + 1)
        self.assertEqual(c2["grid"], 1)
        self.assertLess(m.GetNumberOfActiveRegions(), active_before)
        # A setting that changes clusters but not bits: clustering, no activity change needed.
        m.SetClusteringMethod(bvhvolume.vtkBVHVolumeMapper.SAT_CUBES)
        scene.render()
        c3 = counters(m)
        self.assertEqual(c3["clustering"], c2["clustering"] + 1)
        # Data edit (time-varying input): region min/max again.
        scalars = self.image.GetPointData().GetScalars()
        scalars.SetComponent(0, 0, scalars.GetComponent(0, 0) + 1)
        scalars.Modified()
        scene.render()
        self.assertEqual(counters(m)["grid"], 2)
        print("counters after each edit:", c0, c1, c2, c3, counters(m))

    def test_sat_and_greedy_same_image(self):
        prop = make_property(self.lo, self.hi, 0.35, 0.6, 0.4)
        images, clusters = [], []
        for method in (bvhvolume.vtkBVHVolumeMapper.SAT_CUBES,
                       bvhvolume.vtkBVHVolumeMapper.GREEDY_BOXES):
            m = bvhvolume.vtkBVHVolumeMapper()
            m.SetClusteringMethod(method)
            images.append(render(m, self.image, prop))
            clusters.append(m.GetNumberOfClusters())
        print("SAT cubes %d clusters, greedy boxes %d" % tuple(clusters))
        self.assertLessEqual(clusters[1], clusters[0])
        self.assertLessEqual(max_diff(images[0], images[1]), 2)

    def test_region_sizes(self):
        prop = make_property(self.lo, self.hi)
        ref = render(vtkOpenGLGPUVolumeRayCastMapper(), self.image, prop)
        for size in (8, 16, 32, 64, 128):
            m = bvhvolume.vtkBVHVolumeMapper()
            m.SetRegionSize(size)
            im = render(m, self.image, prop)
            self.assertEqual(m.GetEffectiveRegionSize()[0], size)
            self.assertTrue(m.GetSkippingActive() or "%" in m.GetSkippingStatus())
            self.assertLessEqual(max_diff(im, ref), 2, "region size %d" % size)

    def test_merge_gap_and_walk_probe_keep_the_image(self):
        prop = make_property(self.lo, self.hi)
        ref = render(vtkOpenGLGPUVolumeRayCastMapper(), self.image, prop)
        m = bvhvolume.vtkBVHVolumeMapper()
        self.assertEqual(m.GetIntervalMergeGap(), -1.0)
        m.SetIntervalMergeGap(-5)  # clamped
        self.assertEqual(m.GetIntervalMergeGap(), -1.0)
        samples = {}
        for gap in (-1, 0, 40):
            m = bvhvolume.vtkBVHVolumeMapper()
            m.RegionSizeByCostOff()  # one region size for every gap (the cost model's choice moves with it)
            m.SetIntervalMergeGap(gap)
            im = render(m, self.image, prop)
            self.assertTrue(m.GetSkippingActive(), m.GetSkippingStatus())
            self.assertEqual(max_diff(im, ref), 0, "merge gap %g" % gap)
            samples[gap] = sum(pixel_counts(m, self.image, prop, m.DIAGNOSTIC_SAMPLES))
        print("samples by merge gap: %s" % samples)
        # A wider gap takes the samples in the gaps too.
        self.assertLessEqual(samples[0], samples[-1])
        self.assertLess(samples[-1], samples[40])
        # The walk-only probe renders the normal image with every sample taken.
        m = bvhvolume.vtkBVHVolumeMapper()
        m.SetDiagnosticMode(m.DIAGNOSTIC_WALK_ONLY)
        im = render(m, self.image, prop)
        self.assertTrue(m.GetSkippingActive(), m.GetSkippingStatus())
        self.assertEqual(max_diff(im, ref), 0)

    def test_tight_boxes(self):
        prop = make_property(self.lo, self.hi)
        ref = render(vtkOpenGLGPUVolumeRayCastMapper(), self.image, prop)
        dims = self.image.GetDimensions()

        def regions(edge):
            n = 1
            for d in dims:
                n *= max(1, -(-(d - 1) // edge))
            return n

        def samples(m):
            return sum(pixel_counts(m, self.image, prop, m.DIAGNOSTIC_SAMPLES))

        m = bvhvolume.vtkBVHVolumeMapper()
        self.assertTrue(m.GetTightBoxes())  # the default
        for size, applies in ((8, True), (16, True), (3, False)):
            plain = bvhvolume.vtkBVHVolumeMapper()
            plain.SetRegionSize(size)
            plain.TightBoxesOff()
            self.assertEqual(max_diff(render(plain, self.image, prop), ref), 0,
                             "plain boxes, region size %d" % size)
            self.assertFalse(plain.GetTightBoxesActive())
            self.assertEqual(plain.GetNumberOfRegions(), regions(size))
            m = bvhvolume.vtkBVHVolumeMapper()
            m.SetRegionSize(size)
            im = render(m, self.image, prop)
            self.assertTrue(m.GetSkippingActive(), m.GetSkippingStatus())
            self.assertEqual(m.GetTightBoxesActive(), applies, "region size %d" % size)
            self.assertEqual(max_diff(im, ref), 0, "tight boxes, region size %d" % size)
            self.assertEqual(m.GetEffectiveRegionSize()[0], size)
            self.assertEqual(m.GetNumberOfRegions(), regions(size // 2 if applies else size))
            s_plain, s_tight = samples(plain), samples(m)
            print("region %d: samples %d plain, %d tight; clusters %d / %d"
                  % (size, s_plain, s_tight, plain.GetNumberOfClusters(), m.GetNumberOfClusters()))
            if applies:
                self.assertLess(s_tight, s_plain, "region size %d" % size)
            else:
                self.assertEqual(s_tight, s_plain)
        # Off again: the whole-edge grid and the plain boxes come back.
        m.SetRegionSize(8)
        render(m, self.image, prop)
        self.assertTrue(m.GetTightBoxesActive())
        m.TightBoxesOff()
        self.assertEqual(max_diff(render(m, self.image, prop), ref), 0)
        self.assertFalse(m.GetTightBoxesActive())
        self.assertEqual(m.GetNumberOfRegions(), regions(8))

    def test_jump_coding(self):
        # Exact jumps in whole-binade runs are the default on software GL
        # where the context has GL_ARB_shader_bit_encoding (Mesa's llvmpipe
        # has it), one run per jump on hardware GL (BVHV_GL_CLASS=hardware
        # here); BVHV_JUMP_MODE=0 makes every addition; both give the stock
        # image and the same samples. Fast positions report 0 (no exact jump).
        default = 4 if os.environ.get("BVHV_GL_CLASS") == "hardware" else 3
        prop = make_property(self.lo, self.hi)
        ref = render(vtkOpenGLGPUVolumeRayCastMapper(), self.image, prop)
        samples = {}
        for mode in (None, "0"):
            with probe_env("BVHV_JUMP_MODE", mode):
                m = bvhvolume.vtkBVHVolumeMapper()
                im = render(m, self.image, prop)
                self.assertTrue(m.GetSkippingActive(), m.GetSkippingStatus())
                self.assertEqual(m.GetJumpCodingActive(), default if mode is None else 0)
                self.assertEqual(max_diff(im, ref), 0, "jump mode %s" % mode)
                samples[mode] = sum(pixel_counts(m, self.image, prop, m.DIAGNOSTIC_SAMPLES))
        self.assertEqual(samples[None], samples["0"])
        self.assertGreater(samples[None], 0)
        m = bvhvolume.vtkBVHVolumeMapper()
        m.SetExactSamplePositions(False)
        render(m, self.image, prop)
        self.assertEqual(m.GetJumpCodingActive(), 0)

    def test_query_end_probe(self):
        # A BVH query ends one step past the ray's exit from the texture box
        # (the default); BVHV_QUERY_END=0 runs it to g_terminatePointMax (the
        # far plane here), through the widened nodes on the volume's faces:
        # the same image and samples, more nodes and intervals (stent: its
        # boxes touch the faces the rays leave through).
        prop = make_property(self.lo, self.hi)
        ref = render(vtkOpenGLGPUVolumeRayCastMapper(), self.image, prop)
        figures = {}
        for end in (None, "0"):
            with probe_env("BVHV_QUERY_END", end):
                m = bvhvolume.vtkBVHVolumeMapper()
                self.assertEqual(max_diff(render(m, self.image, prop), ref), 0, "end %s" % end)
                figures[end] = [sum(pixel_counts(m, self.image, prop, mode)) for mode in
                                (m.DIAGNOSTIC_SAMPLES, m.DIAGNOSTIC_BVH_NODES,
                                 m.DIAGNOSTIC_INTERVALS)]
        print("query end: samples, nodes, intervals at the exit %s, at the far plane %s"
              % (figures[None], figures["0"]))
        self.assertEqual(figures[None][0], figures["0"][0])
        self.assertLess(figures[None][1], figures["0"][1])
        self.assertLess(figures[None][2], figures["0"][2])

    def test_node_layout_probe(self):
        # BVHV_NODE_LAYOUT (a benchmark probe, read per render): the one-texel
        # layouts take effect, give the stock image and the same samples and
        # node visits; an unset variable restores the default, one texel.
        prop = make_property(self.lo, self.hi)
        ref = render(vtkOpenGLGPUVolumeRayCastMapper(), self.image, prop)

        def counted(m, mode):
            return sum(pixel_counts(m, self.image, prop, mode))

        figures = {}
        for layout in ("0", "1", "2", None):
            with probe_env("BVHV_NODE_LAYOUT", layout):
                m = bvhvolume.vtkBVHVolumeMapper()
                im = render(m, self.image, prop)
                self.assertTrue(m.GetSkippingActive(), m.GetSkippingStatus())
                self.assertEqual(m.GetNodeLayoutActive(), int(layout or 1))
                self.assertEqual(max_diff(im, ref), 0, "node layout %s" % layout)
                figures[layout] = (counted(m, m.DIAGNOSTIC_SAMPLES),
                                   counted(m, m.DIAGNOSTIC_BVH_NODES),
                                   m.GetGPUMemoryBytes())
        print("node layouts (samples, nodes visited, GPU bytes):", figures)
        for layout in ("1", "2", None):
            self.assertEqual(figures[layout][:2], figures["0"][:2], "node layout %s" % layout)
        self.assertGreater(figures["0"][1], 0)

    def test_count_diagnostics(self):
        # The exact per-pixel counts the benchmarks read: samples, nodes
        # visited, the nodes one walk over only the marched part of each ray
        # visits (fewer in total than the real walks, which cover the whole
        # ray) and intervals entered (far fewer than samples).
        prop = make_property(self.lo, self.hi)
        m = bvhvolume.vtkBVHVolumeMapper()
        m.SetInLoopRequery(1)  # the GPU path: re-queries count as visits
        render(m, self.image, prop)

        def counted(mode):
            px = pixel_counts(m, self.image, prop, mode)
            return sum(px), px

        samples, ps = counted(m.DIAGNOSTIC_SAMPLES)
        visited, _ = counted(m.DIAGNOSTIC_BVH_NODES)
        needed, _ = counted(m.DIAGNOSTIC_NEEDED_NODES)
        intervals, pi = counted(m.DIAGNOSTIC_INTERVALS)
        print("samples %d, nodes visited %d, needed %d, intervals %d"
              % (samples, visited, needed, intervals))
        self.assertTrue(m.GetSkippingActive(), m.GetSkippingStatus())
        self.assertGreater(needed, 0)
        self.assertLess(needed, visited)
        self.assertGreater(intervals, 0)
        self.assertLessEqual(intervals, samples)
        # Rays that enter no box take no interval and no sample.
        self.assertTrue(all(s == 0 for i, s in zip(pi, ps) if i == 0))
        self.assertEqual(m.DIAGNOSTIC_INTERVALS, 7)
        self.assertEqual(m.DIAGNOSTIC_JUMP_RUNS, 9)
        m.SetDiagnosticMode(99)  # clamped to the last mode
        self.assertEqual(m.GetDiagnosticMode(), m.DIAGNOSTIC_JUMP_RUNS)

    def test_jump_counts(self):
        # DIAGNOSTIC_JUMP_ADDITIONS and _RUNS: what the jumps cost in each
        # coding, for the same samples and image. Every addition
        # (BVHV_JUMP_MODE=0) adds all the steps jumped and takes no run; the
        # binade runs (3) make few additions and runs; the one-run coding (4)
        # takes at most one run per jump (so at most the intervals entered
        # on every pixel) and the rest as additions; a multiply-add
        # (ExactSamplePositions off) neither.
        prop = make_property(self.lo, self.hi)
        ref = render(vtkOpenGLGPUVolumeRayCastMapper(), self.image, prop)

        def counted(m, mode):
            return pixel_counts(m, self.image, prop, mode)

        adds, runs, samples = {}, {}, {}
        # j5 (the probe) needs the next interval inside VTK's loop; without
        # BVHV_NEXT_IN_LOOP it is j4 (the last pass).
        for mode, in_loop, active in (("0", None, 0), ("3", None, 3), ("4", None, 4),
                                      ("5", "1", 5), ("5", None, 4)):
            with probe_env("BVHV_JUMP_MODE", mode), probe_env("BVHV_NEXT_IN_LOOP", in_loop):
                m = bvhvolume.vtkBVHVolumeMapper()
                m.SetInLoopRequery(1)
                image = render(m, self.image, prop)
                self.assertEqual(m.GetJumpCodingActive(), active)
                if mode in adds:
                    continue
                self.assertEqual(max_diff(image, ref), 0, "mode %s" % mode)
                adds[mode] = sum(counted(m, m.DIAGNOSTIC_JUMP_ADDITIONS))
                pr = counted(m, m.DIAGNOSTIC_JUMP_RUNS)
                runs[mode] = sum(pr)
                samples[mode] = sum(counted(m, m.DIAGNOSTIC_SAMPLES))
                if mode == "4":
                    entered = counted(m, m.DIAGNOSTIC_INTERVALS)
                    self.assertTrue(all(r <= i for r, i in zip(pr, entered)))
        self.assertEqual(samples["5"], samples["0"])
        self.assertLess(adds["5"], adds["4"])
        self.assertGreater(runs["5"], runs["4"])
        m = bvhvolume.vtkBVHVolumeMapper()
        m.SetExactSamplePositions(False)
        render(m, self.image, prop)
        multiply = (sum(counted(m, m.DIAGNOSTIC_JUMP_ADDITIONS)),
                    sum(counted(m, m.DIAGNOSTIC_JUMP_RUNS)))
        print("jumps (additions, runs): every addition %s, binade runs %s, one run %s, "
              "spread (in the loop) %s, multiply-add %s; samples %d"
              % ((adds["0"], runs["0"]), (adds["3"], runs["3"]), (adds["4"], runs["4"]),
                 (adds["5"], runs["5"]), multiply, samples["0"]))
        self.assertEqual(samples["3"], samples["0"])
        self.assertEqual(samples["4"], samples["0"])
        self.assertGreater(adds["0"], samples["0"])  # stent: more steps jumped than sampled
        self.assertEqual(runs["0"], 0)
        self.assertLess(adds["3"] + runs["3"], adds["0"] // 4)
        self.assertGreater(runs["3"], 0)
        self.assertGreater(runs["4"], 0)
        self.assertLess(adds["4"], adds["0"])
        self.assertEqual(multiply, (0, 0))

    def test_toggle_and_auto_off(self):
        prop = make_property(self.lo, self.hi)
        m = bvhvolume.vtkBVHVolumeMapper()
        scene = Scene(m, self.image, prop)
        a = scene.render()
        self.assertTrue(m.GetSkippingActive())
        m.SetEmptySpaceSkipping(False)
        b = scene.render()
        self.assertFalse(m.GetSkippingActive())
        self.assertIn("off", m.GetSkippingStatus())
        self.assertLessEqual(max_diff(a, b), 2)
        m.SetEmptySpaceSkipping(True)
        # All-opaque transfer function: every region active, skipping turns itself off.
        dense = make_property(self.lo, self.hi, 0.0, 0.0, 0.5)
        dense.GetScalarOpacity().RemoveAllPoints()
        dense.GetScalarOpacity().AddPoint(self.lo, 0.5)
        dense.GetScalarOpacity().AddPoint(self.hi, 0.5)
        render(m, self.image, dense)
        self.assertFalse(m.GetSkippingActive())
        self.assertIn("regions are active", m.GetSkippingStatus())

    def test_partitions_fall_back(self):
        prop = make_property(self.lo, self.hi)
        stock = vtkOpenGLGPUVolumeRayCastMapper()
        stock.SetPartitions(2, 1, 1)
        ref = render(stock, self.image, prop)
        m = bvhvolume.vtkBVHVolumeMapper()
        m.SetPartitions(2, 1, 1)
        scene = Scene(m, self.image, prop)
        first = scene.render()
        second = scene.render()
        self.assertLessEqual(max_diff(first, ref), 2)
        self.assertLessEqual(max_diff(second, ref), 2)
        self.assertFalse(m.GetSkippingActive())
        self.assertIn("partitioned", m.GetSkippingStatus())

    def test_shader_failure_falls_back(self):
        # A GL that rejects the skipping shader (BVHV_TEST_BREAK_SHADER=1
        # adds an #error, as a driver's compiler would refuse it) gets VTK's
        # compile error and the stock image in the same frame, not a black
        # one; skipping stays off for that mapper, and the next frames print
        # nothing more.
        prop = make_property(self.lo, self.hi)
        ref = render(vtkOpenGLGPUVolumeRayCastMapper(), self.image, prop)
        errors = []
        out = vtkOutputWindow.GetInstance()
        tag = out.AddObserver("ErrorEvent", lambda o, e: errors.append(e))
        try:
            with probe_env("BVHV_TEST_BREAK_SHADER", "1"):
                m = bvhvolume.vtkBVHVolumeMapper()
                scene = Scene(m, self.image, prop)
                first = scene.render()
                failed = len(errors)
                second = scene.render()
        finally:
            out.RemoveObserver(tag)
        self.assertGreater(failed, 0)
        self.assertEqual(len(errors), failed, "the second frame printed errors")
        self.assertEqual(max_diff(first, ref), 0)
        self.assertEqual(max_diff(second, ref), 0)
        self.assertFalse(m.GetSkippingActive())
        self.assertIn("did not compile", m.GetSkippingStatus())
        fresh = bvhvolume.vtkBVHVolumeMapper()
        self.assertEqual(max_diff(render(fresh, self.image, prop), ref), 0)
        self.assertTrue(fresh.GetSkippingActive(), fresh.GetSkippingStatus())

    def test_unsupported_scalar_type_falls_back(self):
        img = vtkImageData()
        img.SetDimensions(16, 16, 16)
        arr = vtkLongLongArray()
        arr.SetNumberOfTuples(16 ** 3)
        for i in range(16 ** 3):
            arr.SetValue(i, i % 97)
        img.GetPointData().SetScalars(arr)
        prop = make_property(0, 96)
        m = bvhvolume.vtkBVHVolumeMapper()
        vtkObject.GlobalWarningDisplayOff()
        try:
            render(m, img, prop)
        finally:
            vtkObject.GlobalWarningDisplayOn()
        self.assertFalse(m.GetSkippingActive())
        self.assertIn("not covered", m.GetSkippingStatus())


if __name__ == "__main__":
    unittest.main(verbosity=2)

# SPDX-License-Identifier: BSD-3-Clause
"""Scenes around the volume. Several volumes in one renderer: apart and
overlapping, each with its own mapper or one mapper shared by two vtkVolumes
with different transfer functions (also differing in interpolation, shading,
gradient opacity or colours, and an interpolation edit between frames: the
shared mapper keeps one 3D texture; also the two volumes in two windows), one
vtkVolumeProperty shared by both, and
our mapper beside a stock one. A volume with a translucent sphere through it,
with and without depth peeling for volumes (ParaView's render view peels by
default; VTK's dual depth peeling pass then adds its own code to the volume
shader). Inputs whose extent does not start at 0 (vtkExtractVOI's output, a
shifted extent). (vtkRectilinearGrid inputs: TestBVHVolumeRectilinear.py.)
Hardware selection (vtkHardwareSelector
cell ids; ParaView's "Select Cells On" a volume) and vtkVolumePicker. A
multisampled window, RenderToImage (the colour and depth
images) and ComputeNormalFromOpacity. Every frame equals the same scene drawn with stock mappers
only (max diff 0, printed), and skipping is on.

  PYTHONPATH=build/vtk92/python xvfb-run -a /usr/bin/python3 Testing/Python/TestBVHVolumeScenes.py
"""
import unittest

from vtkmodules.vtkCommonCore import vtkUnsignedCharArray
from vtkmodules.vtkCommonDataModel import vtkImageData, vtkPiecewiseFunction
from vtkmodules.vtkFiltersSources import vtkSphereSource
from vtkmodules.vtkImagingCore import vtkExtractVOI, vtkImageAppendComponents, vtkImageShiftScale
from vtkmodules.vtkCommonDataModel import vtkDataObject
from vtkmodules.vtkRenderingCore import (vtkActor, vtkHardwareSelector, vtkPolyDataMapper,
                                         vtkRenderer, vtkRenderWindow, vtkVolume)
from vtkmodules.vtkRenderingVolume import vtkVolumePicker
from vtkmodules.vtkRenderingVolumeOpenGL2 import vtkOpenGLGPUVolumeRayCastMapper

import bvhvolume

from TestBVHVolumeAPI import StentCase, make_property, max_diff

SIZE = 160
STOCK = vtkOpenGLGPUVolumeRayCastMapper
OURS = bvhvolume.vtkBVHVolumeMapper


def offscreen(samples=0):
    """An offscreen SIZE² window (`samples` multisamples) and its renderer."""
    window = vtkRenderWindow()
    window.SetOffScreenRendering(1)
    window.SetMultiSamples(samples)
    window.SetSize(SIZE, SIZE)
    ren = vtkRenderer()
    window.AddRenderer(ren)
    return window, ren


def pixels(window):
    """The window's RGBA bytes."""
    px = vtkUnsignedCharArray()
    window.GetRGBACharPixelData(0, 0, SIZE - 1, SIZE - 1, 0, px)
    return bytes(memoryview(px))


class Scenes(StentCase):
    @classmethod
    def setUpClass(cls):
        super().setUpClass()
        cls.window, cls.renderer = offscreen()

    def mapper(self, kind, image=None):
        m = kind()
        m.SetInputData(image or self.image)
        m.SetAutoAdjustSampleDistances(0)
        m.SetSampleDistance(0.8)
        return m

    def frames(self, kinds, offset, shared_mapper=False, shared_property=False, count=2,
               second=None):
        """Two volumes, the second moved by `offset` along x, mappers of
        `kinds`; `count` frames from a fixed camera (the second one moved);
        `second` applied to the second volume's property."""
        ren = self.renderer
        ren.RemoveAllViewProps()
        ren.SetUseDepthPeeling(0)
        props = [make_property(self.lo, self.hi, 0.3, 0.5, 0.3)]
        props.append(props[0] if shared_property else make_property(self.lo, self.hi, 0.1, 0.2, 0.05))
        if second:
            second(props[1])
        mappers = [self.mapper(kinds[0])]
        mappers.append(mappers[0] if shared_mapper else self.mapper(kinds[1]))
        for i in range(2):
            v = vtkVolume()
            v.SetMapper(mappers[i])
            v.SetProperty(props[i])
            v.SetPosition(offset * i, 0, 0)
            ren.AddVolume(v)
        return self.orbit(count), mappers

    def orbit(self, count):
        """`count` frames from a fixed start camera, each next one turned 25 deg."""
        ren = self.renderer
        cam = ren.GetActiveCamera()
        cam.SetPosition(0, 0, 1)
        cam.SetFocalPoint(0, 0, 0)
        cam.SetViewUp(0, 1, 0)
        ren.ResetCamera()
        cam.Azimuth(30)
        cam.Elevation(20)
        out = []
        for f in range(count):
            if f:
                cam.Azimuth(25)
            ren.ResetCameraClippingRange()
            self.window.Render()
            out.append(pixels(self.window))
        return out

    def single(self, kind, image, peel=False, sphere=False, ramp=(0.3, 0.5, 0.3), setup=None):
        """One volume of `image` (opacity `ramp` for make_property, `setup`
        applied to the mapper); optionally a translucent sphere through its
        centre and depth peeling (for volumes too) on."""
        ren = self.renderer
        ren.RemoveAllViewProps()
        ren.SetUseDepthPeeling(peel)
        ren.SetUseDepthPeelingForVolumes(peel)
        ren.SetMaximumNumberOfPeels(8)
        ren.SetOcclusionRatio(0.0)
        m = self.mapper(kind, image)
        if setup:
            setup(m)
        v = vtkVolume()
        v.SetMapper(m)
        v.SetProperty(make_property(self.lo, self.hi, *ramp))
        ren.AddVolume(v)
        if sphere:
            src = vtkSphereSource()
            src.SetCenter(image.GetCenter())
            src.SetRadius(40)
            src.SetThetaResolution(32)
            src.SetPhiResolution(32)
            pm = vtkPolyDataMapper()
            pm.SetInputConnection(src.GetOutputPort())
            a = vtkActor()
            a.SetMapper(pm)
            a.GetProperty().SetOpacity(0.4)
            a.GetProperty().SetColor(0.2, 0.5, 1.0)
            ren.AddActor(a)
        return self.orbit(2), m

    def check_single(self, label, image, **kw):
        ref, _ = self.single(STOCK, image, **kw)
        ims, m = self.single(OURS, image, **kw)
        drawn = sum(1 for a in ref[0][3::4] if a)
        diffs = [max_diff(a, b) for a, b in zip(ims, ref)]
        print("%-44s frames max diff %s, %d pixels drawn; %s, %d of %d regions active" % (
            label, diffs, drawn, m.GetSkippingStatus(), m.GetNumberOfActiveRegions(),
            m.GetNumberOfRegions()))
        self.assertGreater(drawn, 500, label)
        self.assertEqual(diffs, [0] * len(diffs), label)
        self.assertTrue(m.GetSkippingActive(), "%s: %s" % (label, m.GetSkippingStatus()))
        return ref[0]

    def check(self, label, kinds, offset, **kw):
        ref, _ = self.frames((STOCK, STOCK), offset, **kw)
        ims, mappers = self.frames(kinds, offset, **kw)
        drawn = sum(1 for a in ref[0][3::4] if a)
        diffs = [max_diff(a, b) for a, b in zip(ims, ref)]
        ours = [m for m in mappers if isinstance(m, OURS)]
        print("%-44s frames max diff %s, %d pixels drawn; %s" % (
            label, diffs, drawn, ", ".join(m.GetSkippingStatus() for m in ours)))
        self.assertGreater(drawn, 500, label)
        self.assertEqual(diffs, [0] * len(diffs), label)
        for m in ours:
            self.assertTrue(m.GetSkippingActive(), "%s: %s" % (label, m.GetSkippingStatus()))
        return mappers

    def test_own_mappers(self):
        for offset, where in ((150, "apart"), (50, "overlapping")):
            self.check("two mappers, %s" % where, (OURS, OURS), offset)
            self.check("two mappers, one property, %s" % where, (OURS, OURS), offset,
                       shared_property=True)

    def test_shared_mapper(self):
        # One mapper draws two volumes whose opacity differs: the activity
        # follows the volume being drawn, each time.
        for offset, where in ((150, "apart"), (50, "overlapping")):
            m = self.check("one mapper, two TFs, %s" % where, (OURS, OURS), offset,
                           shared_mapper=True, count=3)[0]
            # Each volume keeps its own bits, clusters, BVH and node texture:
            # one rebuild and one upload per volume, none in the next frames
            # (before 2026-12-21 each volume re-clustered every frame).
            self.assertEqual(m.GetActivityPasses(), 2)
            self.assertEqual(m.GetClusteringPasses(), 2)
            self.assertEqual(m.GetBVHUploads(), 2)
            # A deleted volume's state goes at the mapper's next render.
            host, gpu = m.GetHostMemoryBytes(), m.GetGPUMemoryBytes()
            props = self.renderer.GetViewProps()
            second = props.GetItemAsObject(1)
            self.renderer.RemoveVolume(second)
            del second
            self.window.Render()
            print("one mapper, two TFs, %s: host %d -> %d B, GPU %d -> %d B after deleting a volume"
                  % (where, host, m.GetHostMemoryBytes(), gpu, m.GetGPUMemoryBytes()))
            self.assertLess(m.GetHostMemoryBytes(), host)
            self.assertLess(m.GetGPUMemoryBytes(), gpu)
            self.assertEqual(m.GetClusteringPasses(), 2)  # the other volume's state stays
            self.assertTrue(m.GetSkippingActive(), m.GetSkippingStatus())
            self.check("one mapper, one property, %s" % where, (OURS, OURS), offset,
                       shared_mapper=True, shared_property=True)

    def test_shared_mapper_properties_differ(self):
        # A shared mapper keeps one 3D texture for the volumes it draws (VTK
        # itself makes a new one for each volume, each frame): the texture's
        # interpolation and the transfer-function tables must follow the
        # volume being drawn.
        def gradient_opacity(p):
            g = vtkPiecewiseFunction()
            g.AddPoint(0, 0.0)
            g.AddPoint(40, 1.0)
            p.SetGradientOpacity(g)

        variants = (("nearest", lambda p: p.SetInterpolationTypeToNearest()),
                    ("shaded", lambda p: p.ShadeOn()),
                    ("gradient opacity", gradient_opacity),
                    ("other colours", lambda p: p.GetRGBTransferFunction().AddRGBPoint(
                        0.5 * (self.lo + self.hi), 0.1, 0.9, 0.2)))
        for label, second in variants:
            self.check("one mapper, second volume %s" % label, (OURS, OURS), 50,
                       shared_mapper=True, count=3, second=second)
        # Two independent components, the second volume weighting the first
        # one 0 (its TF tables per component rebuilt on every switch).
        both = vtkImageAppendComponents()
        both.AddInputData(self.image)
        half = vtkImageShiftScale()
        half.SetInputData(self.image)
        half.SetScale(0.5)
        both.AddInputConnection(half.GetOutputPort())
        both.Update()

        def weights(p):
            p.SetComponentWeight(0, 0.0)
            p.SetScalarOpacity(1, p.GetScalarOpacity(0))
            p.SetColor(1, p.GetRGBTransferFunction(0))

        saved, self.image = self.image, both.GetOutput()
        try:
            self.check("one mapper, 2 components, second weights 0/1", (OURS, OURS), 50,
                       shared_mapper=True, count=3, second=weights)
        finally:
            self.image = saved
        # The second volume's interpolation edited, then drawn alone (the
        # kept texture takes the edit), then both again: the first volume
        # must not be drawn with the second one's interpolation.
        images = []
        for kinds in ((STOCK, STOCK), (OURS, OURS)):
            shown = self.frames(kinds, 50, shared_mapper=True, count=1)[0]
            props = self.renderer.GetViewProps()
            first, second = props.GetItemAsObject(0), props.GetItemAsObject(1)
            second.GetProperty().SetInterpolationTypeToNearest()
            first.VisibilityOff()
            shown += self.orbit(1)
            first.VisibilityOn()
            images.append(shown + self.orbit(2))
        diffs = [max_diff(a, b) for a, b in zip(*images)]
        print("%-44s frames max diff %s" % ("one mapper, an edit drawn alone, then both", diffs))
        self.assertEqual(diffs, [0, 0, 0, 0])

    def test_shared_mapper_isosurface_without_contours(self):
        # Isosurface blending, three volumes through one mapper, the middle
        # one without contours (VTK draws nothing for it and leaves before
        # its texture update): the third volume's nearest interpolation must
        # not be taken for what the kept texture holds.
        def run(kind):
            ren = self.renderer
            ren.RemoveAllViewProps()
            ren.SetUseDepthPeeling(0)
            m = self.mapper(kind)
            m.SetBlendModeToIsoSurface()
            for i, (nearest, contour) in enumerate(((False, True), (True, False), (True, True))):
                p = make_property(self.lo, self.hi, 0.3, 0.5, 0.8)
                if nearest:
                    p.SetInterpolationTypeToNearest()
                if contour:
                    p.GetIsoSurfaceValues().SetValue(0, self.lo + 0.45 * (self.hi - self.lo))
                v = vtkVolume()
                v.SetMapper(m)
                v.SetProperty(p)
                v.SetPosition(150 * i, 0, 0)
                ren.AddVolume(v)
            return self.orbit(3), m

        ref, _ = run(STOCK)
        ims, m = run(OURS)
        diffs = [max_diff(a, b) for a, b in zip(ims, ref)]
        drawn = sum(1 for a in ref[0][3::4] if a)
        print("%-44s frames max diff %s, %d pixels drawn; %s" % (
            "one mapper, isosurfaces, one without contours", diffs, drawn, m.GetSkippingStatus()))
        self.assertGreater(drawn, 300)
        self.assertEqual(diffs, [0, 0, 0])

    def test_shared_mapper_two_windows(self):
        # One mapper, two volumes with different TFs, each in its own window
        # (two GL contexts), drawn in turn: the kept 3D texture and the node
        # textures must follow the context.
        def run(kind):
            m = self.mapper(kind)
            out, keep = [], []
            for i, ramp in enumerate(((0.3, 0.5, 0.3), (0.1, 0.2, 0.05))):
                w, r = offscreen()
                v = vtkVolume()
                v.SetMapper(m)
                v.SetProperty(make_property(self.lo, self.hi, *ramp))
                r.AddVolume(v)
                r.ResetCamera()
                r.GetActiveCamera().Azimuth(30 + 40 * i)
                keep.append((w, r, v))
            for f in range(3):
                for w, r, _ in keep:
                    r.GetActiveCamera().Azimuth(15)
                    r.ResetCameraClippingRange()
                    w.Render()
                    out.append(pixels(w))
            status = m.GetSkippingStatus() if kind is OURS else "stock"
            for w, _, _ in keep:
                w.Finalize()
            return out, status

        ref, _ = run(STOCK)
        ims, status = run(OURS)
        diffs = [max_diff(a, b) for a, b in zip(ims, ref)]
        drawn = sum(1 for a in ref[0][3::4] if a)
        print("%-44s frames max diff %s, %d pixels drawn; %s" % (
            "one mapper, two volumes in two windows", diffs, drawn, status))
        self.assertGreater(drawn, 500)
        self.assertEqual(diffs, [0] * 6)
        self.assertEqual(status, "on")

    def test_beside_stock(self):
        # The skipping code reaches only our mapper's shader, also when the
        # stock mapper draws with the same vtkVolumeProperty.
        for kinds in ((STOCK, OURS), (OURS, STOCK)):
            for shared in (False, True):
                label = "%s + %s, %s" % (kinds[0].__name__[:9], kinds[1].__name__[:9],
                                         "one property" if shared else "two properties")
                self.check(label, kinds, 50, shared_property=shared)

    def test_translucent_geometry_and_depth_peeling(self):
        plain = self.check_single("volume", self.image)
        with_sphere = self.check_single("volume + translucent sphere", self.image, sphere=True)
        peeled = self.check_single("volume + sphere, depth peeling for volumes", self.image,
                                   peel=True, sphere=True)
        # The sphere is drawn, and peeling changes how it blends with the volume.
        self.assertGreater(max_diff(plain, with_sphere), 0)
        self.assertGreater(max_diff(with_sphere, peeled), 0)
        self.check_single("volume, depth peeling, no geometry", self.image, peel=True)

    def test_extents_not_starting_at_zero(self):
        voi = vtkExtractVOI()
        voi.SetInputData(self.image)
        voi.SetVOI(20, 110, 10, 120, 30, 230)
        voi.Update()
        sub = vtkImageData()
        sub.DeepCopy(voi.GetOutput())
        self.assertEqual(sub.GetExtent(), (20, 110, 10, 120, 30, 230))
        self.check_single("vtkExtractVOI (20..110, 10..120, 30..230)", sub)
        self.check_single("  with the sphere and depth peeling", sub, peel=True, sphere=True)
        shifted = vtkImageData()
        shifted.DeepCopy(self.image)
        shifted.SetExtent(-64, 63, 100, 227, 7, 262)
        self.check_single("extent (-64..63, 100..227, 7..262)", shifted)

    def test_cropping_region_flags(self):
        # Every named cropping mode (TestRegressionImages covers SubVolume).
        b = self.image.GetBounds()
        planes = [b[0] + 0.3 * (b[1] - b[0]), b[0] + 0.7 * (b[1] - b[0]),
                  b[2] + 0.25 * (b[3] - b[2]), b[2] + 0.6 * (b[3] - b[2]),
                  b[4] + 0.2 * (b[5] - b[4]), b[4] + 0.8 * (b[5] - b[4])]
        for name in ("SubVolume", "Fence", "InvertedFence", "Cross", "InvertedCross"):
            def crop(m):
                m.CroppingOn()
                m.SetCroppingRegionPlanes(planes)
                getattr(m, "SetCroppingRegionFlagsTo" + name)()
            ref, _ = self.single(STOCK, self.image, ramp=(0.2, 0.3, 0.4), setup=crop)
            ims, m = self.single(OURS, self.image, ramp=(0.2, 0.3, 0.4), setup=crop)
            diffs = [max_diff(a, b) for a, b in zip(ims, ref)]
            drawn = sum(1 for a in ref[0][3::4] if a)
            print("%-44s frames max diff %s, %d pixels drawn; %s" % (
                "cropping " + name, diffs, drawn, m.GetSkippingStatus()))
            self.assertGreater(drawn, 50, name)
            self.assertEqual(diffs, [0, 0], name)
            self.assertTrue(m.GetSkippingActive(), name)

    def test_negative_spacing(self):
        # VTK's ray caster takes the sign of the spacing into its texture
        # matrices; the boxes follow the same index space.
        for spacing in ((-1, 1, 1), (1, -0.5, 1), (-1, -1, -2)):
            image = vtkImageData()
            image.DeepCopy(self.image)
            image.SetSpacing(spacing)
            self.check_single("spacing %s" % (spacing,), image)

    def test_multisampling_render_to_image_normals_from_opacity(self):
        from vtkmodules.util.numpy_support import vtk_to_numpy

        def run(kind, samples=0, to_image=False, opacity_normals=False):
            w, ren = offscreen(samples)
            m = self.mapper(kind)
            m.SetRenderToImage(to_image)
            prop = make_property(self.lo, self.hi)
            if opacity_normals:
                m.SetComputeNormalFromOpacity(True)
                prop.ShadeOn()
            v = vtkVolume()
            v.SetMapper(m)
            v.SetProperty(prop)
            ren.AddVolume(v)
            ren.ResetCamera()
            ren.GetActiveCamera().Azimuth(30)
            ren.ResetCameraClippingRange()
            w.Render()
            w.Render()
            images = [pixels(w)]
            if to_image:
                for get in (m.GetColorImage, m.GetDepthImage):
                    im = vtkImageData()
                    get(im)
                    images.append(vtk_to_numpy(im.GetPointData().GetScalars()).tobytes())
            return images, m

        cases = [("8x multisampled window", dict(samples=8)),
                 ("RenderToImage: window, colour, depth", dict(to_image=True))]
        if hasattr(STOCK, "SetComputeNormalFromOpacity"):  # VTK 9.2
            cases.append(("ComputeNormalFromOpacity, shaded", dict(opacity_normals=True)))
        for label, kw in cases:
            ref, _ = run(STOCK, **kw)
            ims, m = run(OURS, **kw)
            diffs = [max_diff(a, b) for a, b in zip(ims, ref)]
            print("%-44s max diff %s; %s" % (label, diffs, m.GetSkippingStatus()))
            self.assertEqual(diffs, [0] * len(ref), label)
            self.assertTrue(m.GetSkippingActive(), label)
            shown = ref[1] if len(ref) > 1 else ref[0][3::4]
            self.assertGreater(sum(1 for a in shown if a), 500, label)

    def test_selection_and_picking(self):
        # The selector's cell ids come from where each ray ends; a skipping
        # ray that leaves through empty space ends elsewhere (523 of 588
        # selected cells differed on this scene before selection passes
        # rendered the stock rays).
        def select(kind):
            _, m = self.single(kind, self.image)
            ren = self.renderer
            sel = vtkHardwareSelector()
            sel.SetRenderer(ren)
            sel.SetArea(0, 0, SIZE - 1, SIZE - 1)
            sel.SetFieldAssociation(vtkDataObject.FIELD_ASSOCIATION_CELLS)
            out = sel.Select()
            cells = []
            for i in range(out.GetNumberOfNodes()):
                ids = out.GetNode(i).GetSelectionList()
                cells += [ids.GetValue(j) for j in range(ids.GetNumberOfTuples())]
            picker = vtkVolumePicker()
            picks = []
            for x in range(0, SIZE, 8):
                for y in range(0, SIZE, 8):
                    picker.Pick(x, y, 0, ren)
                    picks.append((picker.GetCellId(), picker.GetPickPosition()))
            # After the selection, an ordinary frame (skipping on for ours).
            self.window.Render()
            return sorted(cells), picks, pixels(self.window), m

        ref_cells, ref_picks, ref_after, _ = select(STOCK)
        cells, picks, after, m = select(OURS)
        hits = sum(1 for c, _ in ref_picks if c >= 0)
        print("%-44s %d cells selected (stock %d), %d differ; %d of %d picks hit, picks equal %s; "
              "the frame after: max diff %d, %s" % (
                  "hardware selection + vtkVolumePicker", len(cells), len(ref_cells),
                  len(set(cells) ^ set(ref_cells)), hits, len(ref_picks), picks == ref_picks,
                  max_diff(after, ref_after), m.GetSkippingStatus()))
        self.assertGreater(len(ref_cells), 100)
        self.assertEqual(cells, ref_cells)
        self.assertGreater(hits, 3)
        self.assertEqual(picks, ref_picks)
        self.assertEqual(max_diff(after, ref_after), 0)
        self.assertTrue(m.GetSkippingActive(), m.GetSkippingStatus())


if __name__ == "__main__":
    unittest.main(verbosity=2)

# SPDX-License-Identifier: BSD-3-Clause
"""Several volumes in one renderer: apart and overlapping, each with its own
mapper or one mapper shared by two vtkVolumes with different transfer
functions, one vtkVolumeProperty shared by both, and our mapper beside a
stock one. Every frame equals the same scene drawn with stock mappers only
(max diff 0, printed), and skipping is on.

  PYTHONPATH=build/vtk92/python xvfb-run -a /usr/bin/python3 Testing/Python/TestBVHVolumeScenes.py
"""
import unittest

from vtkmodules.vtkCommonCore import vtkUnsignedCharArray
from vtkmodules.vtkRenderingCore import vtkRenderer, vtkRenderWindow, vtkVolume
from vtkmodules.vtkRenderingVolumeOpenGL2 import vtkOpenGLGPUVolumeRayCastMapper

import bvhvolume

from TestBVHVolumeAPI import StentCase, make_property, max_diff

SIZE = 160
STOCK = vtkOpenGLGPUVolumeRayCastMapper
OURS = bvhvolume.vtkBVHVolumeMapper


class Scenes(StentCase):
    @classmethod
    def setUpClass(cls):
        super().setUpClass()
        cls.window = vtkRenderWindow()
        cls.window.SetOffScreenRendering(1)
        cls.window.SetMultiSamples(0)
        cls.window.SetSize(SIZE, SIZE)
        cls.renderer = vtkRenderer()
        cls.window.AddRenderer(cls.renderer)

    def mapper(self, kind):
        m = kind()
        m.SetInputData(self.image)
        m.SetAutoAdjustSampleDistances(0)
        m.SetSampleDistance(0.8)
        return m

    def frames(self, kinds, offset, shared_mapper=False, shared_property=False, count=2):
        """Two volumes, the second moved by `offset` along x, mappers of
        `kinds`; `count` frames from a fixed camera (the second one moved)."""
        ren = self.renderer
        ren.RemoveAllViewProps()
        props = [make_property(self.lo, self.hi, 0.3, 0.5, 0.3)]
        props.append(props[0] if shared_property else make_property(self.lo, self.hi, 0.1, 0.2, 0.05))
        mappers = [self.mapper(kinds[0])]
        mappers.append(mappers[0] if shared_mapper else self.mapper(kinds[1]))
        for i in range(2):
            v = vtkVolume()
            v.SetMapper(mappers[i])
            v.SetProperty(props[i])
            v.SetPosition(offset * i, 0, 0)
            ren.AddVolume(v)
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
            px = vtkUnsignedCharArray()
            self.window.GetRGBACharPixelData(0, 0, SIZE - 1, SIZE - 1, 0, px)
            out.append(bytes(memoryview(px)))
        return out, mappers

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
            self.assertGreaterEqual(m.GetActivityPasses(), 2)
            self.check("one mapper, one property, %s" % where, (OURS, OURS), offset,
                       shared_mapper=True, shared_property=True)

    def test_beside_stock(self):
        # The skipping code reaches only our mapper's shader, also when the
        # stock mapper draws with the same vtkVolumeProperty.
        for kinds in ((STOCK, OURS), (OURS, STOCK)):
            for shared in (False, True):
                label = "%s + %s, %s" % (kinds[0].__name__[:9], kinds[1].__name__[:9],
                                         "one property" if shared else "two properties")
                self.check(label, kinds, 50, shared_property=shared)


if __name__ == "__main__":
    unittest.main(verbosity=2)

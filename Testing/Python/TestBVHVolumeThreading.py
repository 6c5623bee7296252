# SPDX-License-Identifier: BSD-3-Clause
"""Python test of vtkBVHVolumeMapper's Threading setting (what runs the CPU
passes) under vtkSMPTools' Sequential and STDThread backends; the scene and
helpers are TestBVHVolumeAPI's.

  PYTHONPATH=build/vtk92/python xvfb-run -a /usr/bin/python3 Testing/Python/TestBVHVolumeThreading.py
"""
import unittest

from vtkmodules.vtkCommonCore import vtkSMPTools
from vtkmodules.vtkRenderingVolumeOpenGL2 import vtkOpenGLGPUVolumeRayCastMapper

import bvhvolume

from TestBVHVolumeAPI import Scene, StentCase, make_property, max_diff, render


class Threading(StentCase):

    def test_threading(self):
        # Threading: AUTO (default) runs the CPU passes on the core's own
        # threads where vtkSMPTools is Sequential (ParaView 5.11's VTK, the
        # one this is most often built against) and on vtkSMPTools where its
        # backend is parallel; VTK_SMP always on vtkSMPTools. Whatever runs
        # them, the boxes, the BVH, the cost model's counts and the image are
        # the same.
        M = bvhvolume.vtkBVHVolumeMapper
        self.assertEqual(M().GetThreading(), M.THREADING_AUTO)
        before = vtkSMPTools.GetBackend()
        prop = make_property(self.lo, self.hi)
        ref = render(vtkOpenGLGPUVolumeRayCastMapper(), self.image, prop)
        seen = {}
        try:
            for backend in ("Sequential", "STDThread"):
                vtkSMPTools.SetBackend(backend)
                if vtkSMPTools.GetBackend() != backend:
                    continue  # not built into this VTK
                for mode in (M.THREADING_AUTO, M.THREADING_VTK_SMP):
                    for cost in (False, True):
                        m = M()
                        m.SetThreading(mode)
                        m.SetRegionSize(0 if cost else 4)
                        m.SetRegionSizeByCost(cost)
                        text = m.GetThreadingDescription()
                        own = mode == M.THREADING_AUTO and backend == "Sequential"
                        self.assertEqual(text.startswith("own std::thread loop"), own, text)
                        if not own:
                            self.assertIn("vtkSMPTools (%s" % backend, text)
                        scene = Scene(m, self.image, prop)
                        im = scene.render()
                        self.assertEqual(max_diff(im, ref), 0, text)
                        # A data edit: the region grid again, on the same threads.
                        self.image.GetPointData().GetScalars().Modified()
                        self.assertEqual(max_diff(scene.render(), ref), 0, text)
                        shape = (m.GetEffectiveRegionSize()[0], m.GetNumberOfActiveRegions(),
                                 m.GetNumberOfClusters(), m.GetNumberOfBVHNodes(),
                                 m.GetEstimatedSamples(), m.GetEstimatedNodeVisits())
                        seen.setdefault(cost, set()).add(shape)
                        print("threading %s, cost model %s: %s" % (
                            "AUTO" if mode == M.THREADING_AUTO else "VTK_SMP", cost, text))
        finally:
            vtkSMPTools.SetBackend(before)
        for cost, shapes in seen.items():
            self.assertEqual(len(shapes), 1, "cost model %s: %s" % (cost, shapes))
        self.assertIn("Threading: AUTO", str(M()))


if __name__ == "__main__":
    unittest.main(verbosity=2)

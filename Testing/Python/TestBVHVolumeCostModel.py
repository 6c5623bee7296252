# SPDX-License-Identifier: BSD-3-Clause
"""Python tests of vtkBVHVolumeMapper's region-size cost model
(RegionSizeByCost, CostModelNodeWeight): its per-renderer defaults, that
the image is the stock one for any size it picks, that its CPU counts match
the shader's, and when it chooses again (CostModelEditInterval: not on
every frame of a TF drag; CostModelInBackground: a TF edit's choice on a
worker thread). Split from TestBVHVolumeAPI.py,
whose helpers it uses.

Run with the VTK the module was built against, e.g.
  PYTHONPATH=build/vtk92/python xvfb-run -a /usr/bin/python3 Testing/Python/TestBVHVolumeCostModel.py
BVHV_GL_CLASS=hardware checks the defaults a GPU gets (CTest's
Python.CostModel.HardwareDefaults).
"""
import os
import sys
import unittest

from vtkmodules.vtkRenderingVolumeOpenGL2 import vtkOpenGLGPUVolumeRayCastMapper

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from TestBVHVolumeAPI import (Scene, StentCase, bvhvolume, make_property,  # noqa: E402
                              max_diff, pixel_counts, render)


class CostModel(StentCase):
    def test_region_size_by_cost(self):
        # The cost model (RegionSizeByCost): the image is the stock one for
        # whatever size it picks; its CPU counts match the shader's exact
        # diagnostic counts for that size; the node weight moves the choice
        # the way it must (0: fewest samples, the smallest candidate on this
        # sparse volume; 1000: fewest nodes, the largest); it re-chooses on a
        # TF edit, not on a re-render or a camera move; RegionSize > 0 wins.
        prop = make_property(self.lo, self.hi)
        ref = render(vtkOpenGLGPUVolumeRayCastMapper(), self.image, prop)
        m = bvhvolume.vtkBVHVolumeMapper()
        # The defaults: -1, per renderer: on with node weight 3.48 on
        # hardware GL (BVHV_GL_CLASS=hardware here), off on llvmpipe.
        self.assertEqual(m.GetRegionSizeByCost(), -1)
        self.assertEqual(m.GetCostModelNodeWeight(), -1.0)
        hardware = os.environ.get("BVHV_GL_CLASS") == "hardware"
        scene = Scene(m, self.image, prop)
        self.assertEqual(max_diff(scene.render(), ref), 0)
        self.assertTrue(m.GetSkippingActive(), m.GetSkippingStatus())
        self.assertEqual(m.GetLastRegionChoiceTime() > 0.0, hardware)
        default_size = m.GetEffectiveRegionSize()[0]
        if not hardware:
            self.assertEqual(default_size, 8)  # the automatic size on this volume
        # Automatic weight = the class's fitted weight: the same choice and estimates.
        w = bvhvolume.vtkBVHVolumeMapper()
        w.RegionSizeByCostOn()
        w.SetCostModelNodeWeight(3.48 if hardware else 1.24)
        Scene(w, self.image, prop).render()
        m.RegionSizeByCostOn()  # on llvmpipe: the first choice, with weight -1
        Scene(m, self.image, prop).render()  # w's view (a Scene turns its camera once)
        self.assertEqual(m.GetEffectiveRegionSize()[0], w.GetEffectiveRegionSize()[0])
        self.assertEqual(m.GetEstimatedSamples(), w.GetEstimatedSamples())
        self.assertEqual(m.GetEstimatedNodeVisits(), w.GetEstimatedNodeVisits())
        chosen = {}
        for weight in (0.0, 1.24, 3.48, 1000.0):
            m = bvhvolume.vtkBVHVolumeMapper()
            m.RegionSizeByCostOn()
            m.SetCostModelNodeWeight(weight)
            scene = Scene(m, self.image, prop)
            im = scene.render()
            self.assertTrue(m.GetSkippingActive(), m.GetSkippingStatus())
            self.assertEqual(max_diff(im, ref), 0, "node weight %g" % weight)
            size = m.GetEffectiveRegionSize()[0]
            self.assertIn(size, (4, 8, 16, 32))
            self.assertGreater(m.GetLastRegionChoiceTime(), 0.0)
            # The chosen size's grid is the cost model's, not built again.
            self.assertEqual(m.GetRegionGridBuilds(), 0)
            samples = sum(pixel_counts(m, self.image, prop, m.DIAGNOSTIC_SAMPLES))
            nodes = sum(pixel_counts(m, self.image, prop, m.DIAGNOSTIC_BVH_NODES))
            est_s, est_n = m.GetEstimatedSamples(), m.GetEstimatedNodeVisits()
            print("node weight %g: %d^3 in %.1f ms; samples %.0f estimated, %d exact; nodes %.0f "
                  "estimated, %d exact" % (weight, size, m.GetLastRegionChoiceTime(), est_s,
                                           samples, est_n, nodes))
            self.assertLess(abs(est_s - samples), 0.05 * samples)
            # Within 5% (measured 0.3-0.7%): before the shader's queries
            # stopped at the volume's exit they walked on to the far plane
            # through the widened boundary boxes, 6-10% more nodes here.
            self.assertLess(abs(est_n - nodes), 0.05 * nodes)
            chosen[weight] = size
        self.assertEqual(chosen[0.0], 4)
        self.assertEqual(chosen[1000.0], 32)
        # No new choice on a re-render, a camera move or a colour edit; one on an opacity edit.
        t = m.GetLastRegionChoiceTime()
        grids = m.GetRegionGridBuilds()
        scene.camera.Azimuth(40)
        scene.render()
        prop.GetRGBTransferFunction().AddRGBPoint(0.5 * (self.lo + self.hi), 1.0, 0.0, 0.0)
        scene.render()
        self.assertEqual(m.GetLastRegionChoiceTime(), t)
        self.assertEqual(m.GetRegionGridBuilds(), grids)
        prop.GetScalarOpacity().AddPoint(self.lo + 0.2 * (self.hi - self.lo), 0.0)
        m.SetCostModelNodeWeight(0.0)
        scene.render()
        self.assertNotEqual(m.GetLastRegionChoiceTime(), t)
        self.assertEqual(m.GetEffectiveRegionSize()[0], 4)
        self.assertEqual(m.GetRegionGridBuilds(), 0)  # 32^3 -> 4^3: the chooser's grid
        self.assertEqual(max_diff(render(m, self.image, prop),
                                  render(vtkOpenGLGPUVolumeRayCastMapper(), self.image, prop)), 0)
        # A fixed RegionSize is kept, and the candidates' grids are released.
        host = m.GetHostMemoryBytes()
        m.SetRegionSize(16)
        scene.render()
        self.assertEqual(m.GetEffectiveRegionSize()[0], 16)
        self.assertLess(m.GetHostMemoryBytes(), host / 2)
    def test_edit_interval(self):
        # CostModelEditInterval: while the opacity changes from frame to
        # frame, the last size is kept (the image is stock's all the same);
        # the first frame whose opacity is the frame before's chooses; 0
        # chooses on every edit; other settings choose at once.
        prop = make_property(self.lo, self.hi)
        m = bvhvolume.vtkBVHVolumeMapper()
        self.assertEqual(m.GetCostModelEditInterval(), 0.5)
        m.SetCostModelEditInterval(-1.0)  # clamped
        self.assertEqual(m.GetCostModelEditInterval(), 0.0)
        self.assertIn("CostModelEditInterval", str(m))
        m.RegionSizeByCostOn()
        m.CostModelInBackgroundOff()  # each choice on its frame (test_background)
        m.SetCostModelEditInterval(3600.0)  # every edit below is "in a drag"
        m.SetCostModelNodeWeight(1000.0)  # node visits dominate: 32^3 on this volume
        scene = Scene(m, self.image, prop)
        scene.render()
        # The reference is a stock mapper edited in step: VTK 9.1's stock
        # image after these in-place edits differs from a fresh stock
        # mapper's on the same TF (max diff 254; ours equals the edited one).
        stock = Scene(vtkOpenGLGPUVolumeRayCastMapper(), self.image, prop)
        stock.render()
        self.assertEqual(m.GetEffectiveRegionSize()[0], 32)
        t = m.GetLastRegionChoiceTime()
        self.assertGreater(t, 0.0)
        self.assertEqual(m.GetRegionChoicesDeferred(), 0)
        opacity = prop.GetScalarOpacity()
        span = self.hi - self.lo
        for i in range(3):  # a drag: each frame's opacity differs from the one before
            opacity.AddPoint(self.lo + (0.31 + 0.02 * i) * span, 0.0)  # into the ramp
            im = scene.render()
            self.assertEqual(m.GetLastRegionChoiceTime(), t, "edit %d chose" % i)
            self.assertEqual(m.GetRegionChoicesDeferred(), i + 1)
            self.assertEqual(m.GetEffectiveRegionSize()[0], 32)
            self.assertTrue(m.GetSkippingActive(), m.GetSkippingStatus())
            self.assertEqual(max_diff(im, stock.render()), 0, "edit %d" % i)
        scene.render()  # the drag ended: the same opacity as the frame before
        self.assertNotEqual(m.GetLastRegionChoiceTime(), t)
        self.assertEqual(m.GetRegionChoicesDeferred(), 3)
        t = m.GetLastRegionChoiceTime()
        scene.render()  # nothing changed: no choice
        self.assertEqual(m.GetLastRegionChoiceTime(), t)
        # Another setting with the edit: at once.
        opacity.AddPoint(self.lo + 0.2 * span, 0.0)
        m.SetCostModelNodeWeight(0.0)
        scene.render()
        self.assertNotEqual(m.GetLastRegionChoiceTime(), t)
        self.assertEqual(m.GetEffectiveRegionSize()[0], 4)
        self.assertEqual(m.GetRegionChoicesDeferred(), 3)
        # 0: every edit chooses.
        m.SetCostModelEditInterval(0.0)
        for i in range(2):
            t = m.GetLastRegionChoiceTime()
            opacity.AddPoint(self.lo + (0.21 + 0.01 * i) * span, 0.0)
            scene.render()
            self.assertNotEqual(m.GetLastRegionChoiceTime(), t, "edit %d" % i)
        self.assertEqual(m.GetRegionChoicesDeferred(), 3)

    def test_background(self):
        # CostModelInBackground (default on): an edit whose only change is
        # the opacity starts the choice on a worker; the edit's frame keeps
        # the last size (the image is stock's), the first frame after the
        # worker is done takes the size and the counts a choice on the
        # frame (CostModelInBackground off) gets for the same TF; any other
        # change waits for the worker and chooses on its frame.
        def ramp(fn, start):
            fn.RemoveAllPoints()
            fn.AddPoint(self.lo, 0.0)
            fn.AddPoint(self.lo + start * (self.hi - self.lo), 0.0)
            fn.AddPoint(self.lo + (start + 0.2) * (self.hi - self.lo), 0.3)
            fn.AddPoint(self.hi, 0.3)
        prop = make_property(self.lo, self.hi)
        ramp(prop.GetScalarOpacity(), 0.1)
        mappers = []
        for background in (True, False):
            m = bvhvolume.vtkBVHVolumeMapper()
            self.assertTrue(m.GetCostModelInBackground())
            self.assertIn("CostModelInBackground: On", str(m))
            m.SetCostModelInBackground(background)
            m.RegionSizeByCostOn()
            m.SetCostModelNodeWeight(3.48)
            m.SetCostModelEditInterval(0.0)
            # Skipping stays on for these ramps (the first one's samples with
            # skipping and node visits come within 1% of those without,
            # where the cost model would turn it off).
            m.SetMaxActiveFraction(1.0)
            mappers.append((m, Scene(m, self.image, prop)))
        (m, scene), (ref, ref_scene) = mappers
        # The reference is a stock mapper edited in step (test_edit_interval).
        stock = Scene(vtkOpenGLGPUVolumeRayCastMapper(), self.image, prop)
        self.assertEqual(max_diff(scene.render(), stock.render()), 0)
        ref_scene.render()
        # The first choice has no last size to keep: on its frame.
        self.assertEqual(m.GetRegionChoices(), 1)
        self.assertEqual(m.GetRegionChoicesInBackground(), 0)
        self.assertEqual(m.GetEffectiveRegionSize()[0], 32)  # this ramp: 32^3
        self.assertEqual(m.GetEstimatedSamples(), ref.GetEstimatedSamples())
        ramp(prop.GetScalarOpacity(), 0.2)  # this one: 8^3
        im = scene.render()
        self.assertEqual(m.GetRegionChoicesInBackground(), 1)
        self.assertEqual(m.GetEffectiveRegionSize()[0], 32, "the edit's frame: the last size")
        self.assertTrue(m.GetSkippingActive(), m.GetSkippingStatus())
        self.assertEqual(max_diff(im, stock.render()), 0)
        m.WaitForRegionChoice()
        im = scene.render()
        ref_scene.render()
        self.assertEqual(ref.GetRegionChoices(), 2)
        self.assertEqual(ref.GetRegionChoicesInBackground(), 0)
        self.assertEqual(ref.GetEffectiveRegionSize()[0], 8)
        self.assertEqual(m.GetRegionChoices(), 2)
        self.assertEqual(m.GetEffectiveRegionSize()[0], 8, "the worker's size")
        self.assertEqual(m.GetEstimatedSamples(), ref.GetEstimatedSamples())
        self.assertEqual(m.GetEstimatedNodeVisits(), ref.GetEstimatedNodeVisits())
        self.assertGreater(m.GetLastRegionChoiceTime(), 0.0)
        self.assertEqual(m.GetRegionGridBuilds(), 0)  # 32^3 -> 8^3: the chooser's grid
        self.assertEqual(max_diff(im, stock.render()), 0)
        scene.render()  # nothing changed: no choice
        self.assertEqual(m.GetRegionChoices(), 2)
        # A setting with the edit: no worker, the choice on its frame.
        ramp(prop.GetScalarOpacity(), 0.1)
        m.SetCostModelNodeWeight(1000.0)
        scene.render()
        self.assertEqual(m.GetRegionChoices(), 3)
        self.assertEqual(m.GetRegionChoicesInBackground(), 1)
        self.assertEqual(m.GetEffectiveRegionSize()[0], 32)
        # An edit starts a worker; a data change before the next frame waits
        # for it (its choice counts) and chooses on the frame for the new data.
        ramp(prop.GetScalarOpacity(), 0.2)
        scene.render()
        self.assertEqual(m.GetRegionChoicesInBackground(), 2)
        self.image.GetPointData().GetScalars().Modified()
        im = scene.render()
        self.assertEqual(m.GetRegionChoices(), 5)
        self.assertEqual(m.GetRegionChoicesInBackground(), 2)
        self.assertEqual(max_diff(im, stock.render()), 0)
        # Off: the edit's frame chooses.
        m.CostModelInBackgroundOff()
        ramp(prop.GetScalarOpacity(), 0.3)
        scene.render()
        self.assertEqual(m.GetRegionChoices(), 6)
        self.assertEqual(m.GetRegionChoicesInBackground(), 2)
        # An edit, then the mapper deleted with its worker running.
        m.CostModelInBackgroundOn()
        ramp(prop.GetScalarOpacity(), 0.2)
        scene.render()
        self.assertEqual(m.GetRegionChoicesInBackground(), 3)
        del m, scene, mappers
        stock.render()  # takes the volume out of the renderer: the mapper goes


if __name__ == "__main__":
    unittest.main(verbosity=2)

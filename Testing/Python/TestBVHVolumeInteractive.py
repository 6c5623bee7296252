# SPDX-License-Identifier: BSD-3-Clause
"""Python tests of the interactive path: AutoAdjustSampleDistances on (as
ParaView's "BVH Volume" sets it while the camera moves), VTK's reduction
factor setting the step frame by frame; the cost model's estimates for that
step, and its rule that turns skipping off where the walk costs more than
the samples it saves. Split from TestBVHVolumeAPI.py, whose helpers it uses.

Run with the VTK the module was built against, e.g.
  PYTHONPATH=build/vtk92/python xvfb-run -a /usr/bin/python3 Testing/Python/TestBVHVolumeInteractive.py
BVHV_GL_CLASS=hardware checks the defaults a GPU gets (CTest's
Python.Interactive.HardwareDefaults).
"""
import os
import sys
import unittest

from vtkmodules.vtkRenderingVolumeOpenGL2 import vtkOpenGLGPUVolumeRayCastMapper

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from TestBVHVolumeAPI import (Scene, StentCase, bvhvolume, drawn_counts,  # noqa: E402
                              make_property, max_diff)


class Interactive(StentCase):

    def cost_model_scene(self, prop, sample_distance):
        """A mapper with the cost model on, choosing on the frame, in its own
        scene of the stent at `sample_distance`."""
        m = bvhvolume.vtkBVHVolumeMapper()
        m.SetRegionSizeByCost(1)
        m.CostModelInBackgroundOff()
        scene = Scene(m, self.image, prop)
        m.SetSampleDistance(sample_distance)
        return m, scene

    def test_auto_adjust_sample_distances(self):
        """The interactive path (ParaView turns AutoAdjustSampleDistances on
        while the camera moves): VTK's reduction factor sets the sample
        distance every frame; the skipping follows it frame by frame, keeps
        the stock mapper's image and drops no positive-opacity sample.
        Minimum = maximum image sample distance pins the factor (VTK clamps
        it to 1 / that distance once a frame has been timed), so both
        mappers take the same sequence: 1, 0.5, 0.2, 0.5, 1."""
        prop = make_property(self.lo, self.hi)
        clamps = (1, 1, 2, 5, 2, 1)  # the first frame is untimed: factor 1

        def frames(mapper, diagnostic=None):
            scene = Scene(mapper, self.image, prop)
            mapper.SetAutoAdjustSampleDistances(1)
            out = []
            for c in clamps:
                mapper.SetMinimumImageSampleDistance(c)
                mapper.SetMaximumImageSampleDistance(c)
                scene.camera.Azimuth(7)
                out.append(diagnostic(scene) if diagnostic else scene.render())
            return out

        stock = frames(vtkOpenGLGPUVolumeRayCastMapper())
        m = bvhvolume.vtkBVHVolumeMapper()
        ours = frames(m)
        self.assertTrue(m.GetSkippingActive(), m.GetSkippingStatus())
        diffs = [max_diff(a, b) for a, b in zip(ours, stock)]
        print("auto-adjusted sample distances %s: max diff against stock %s" % (clamps, diffs))
        for d in diffs:
            self.assertLessEqual(d, 2)
        self.assertTrue(all(sum(f[3::4]) > 0 for f in ours))

        m = bvhvolume.vtkBVHVolumeMapper()
        samples = [sum(c) for c in frames(m, lambda s: drawn_counts(s.mapper, s.mapper.DIAGNOSTIC_SAMPLES, s.render))]
        m = bvhvolume.vtkBVHVolumeMapper()
        missed = [sum(c) for c in frames(m, lambda s: drawn_counts(s.mapper, s.mapper.DIAGNOSTIC_MISSED_SAMPLES, s.render))]
        m = bvhvolume.vtkBVHVolumeMapper()
        m.SetEmptySpaceSkipping(False)
        every = [sum(c) for c in frames(m, lambda s: drawn_counts(s.mapper, s.mapper.DIAGNOSTIC_SAMPLES, s.render))]
        print("samples taken %s, without skipping %s, missed %s" % (samples, every, missed))
        self.assertEqual(missed, [0] * len(clamps))
        # The factor reached the sampling: coarser for 0.5 and 0.2, back after.
        self.assertLess(samples[2], samples[1] * 0.75)
        self.assertLess(samples[3], samples[2] * 0.75)
        self.assertLess(samples[3], samples[4])
        self.assertLess(samples[4], samples[5])
        for s, e in zip(samples, every):
            self.assertLess(s, e // 2)

    def test_cost_model_takes_the_auto_adjusted_step(self):
        """With AutoAdjustSampleDistances on VTK ignores SampleDistance and
        steps the smallest spacing over the reduction factor; the cost model
        estimates (and chooses the region size) for that step: the same
        estimate as a fixed SampleDistance of that step, not the one of the
        SampleDistance it ignores (before 2026-12-24 it took SampleDistance:
        ten times too many samples against its node visits at factor 0.2;
        stent here: 4^3 regions instead of 32^3)."""
        prop = make_property(self.lo, self.hi)
        smallest = min(self.image.GetSpacing())

        def estimate(setup):
            m, scene = self.cost_model_scene(prop, 0.5 * smallest)
            m.SetCostModelEditInterval(0)
            setup(m)
            for _ in range(5):  # the factor is pinned from the second frame, read a frame later
                scene.render()
            self.assertTrue(m.GetSkippingActive(), m.GetSkippingStatus())
            return m.GetEstimatedSamples(), m.GetEffectiveRegionSize()[0]

        def pinned(m):
            m.SetAutoAdjustSampleDistances(1)
            m.SetMinimumImageSampleDistance(5)
            m.SetMaximumImageSampleDistance(5)

        still = estimate(lambda m: None)  # SampleDistance half the smallest spacing
        fixed = estimate(lambda m: m.SetSampleDistance(5 * smallest))
        auto = estimate(pinned)  # SampleDistance as `still`'s, ignored
        print("cost model estimate (samples, region): SampleDistance 0.5 voxel %s, 5 voxels %s, "
              "auto-adjusted at factor 0.2 %s" % (still, fixed, auto))
        self.assertEqual(auto, fixed)
        self.assertNotEqual(auto, still)

    def test_cost_model_turns_skipping_off_where_it_loses(self):
        """Where the cost model's samples + node visits exceed 0.9 of its
        samples without skipping (coarse steps: a few samples a ray, the walk costs
        more than they save) skipping turns itself off; at finer steps it
        stays on. Stent, 128^2: off at ten voxels, on at 0.5, 2 and 5; the
        stock image either way."""
        prop = make_property(self.lo, self.hi)
        smallest = min(self.image.GetSpacing())
        for voxels, on in ((0.5, True), (2, True), (5, True), (10, False)):
            m, scene = self.cost_model_scene(prop, voxels * smallest)
            scene.render()
            img = scene.render()
            s, n, every = (m.GetEstimatedSamples(), m.GetEstimatedNodeVisits(),
                           m.GetEstimatedSamplesWithoutSkipping())
            print("%g voxels: %d samples + %d node visits against %d without skipping: %s"
                  % (voxels, s, n, every, m.GetSkippingStatus()))
            self.assertGreater(every, s)
            self.assertEqual(s + n <= 0.9 * every, on)
            self.assertEqual(m.GetSkippingActive(), on, m.GetSkippingStatus())
            if not on:
                self.assertTrue(m.GetSkippingStatus().startswith("off: the cost model estimates"),
                                m.GetSkippingStatus())
            stock = vtkOpenGLGPUVolumeRayCastMapper()
            ref = Scene(stock, self.image, prop)
            stock.SetSampleDistance(voxels * smallest)
            ref.camera.DeepCopy(scene.camera)
            ref.posed = True
            self.assertLessEqual(max_diff(img, ref.render()), 2)
        # MaxActiveFraction 1 keeps skipping on (as for the active-fraction rule).
        m, scene = self.cost_model_scene(prop, 10 * smallest)
        m.SetMaxActiveFraction(1.0)
        scene.render()
        scene.render()
        self.assertTrue(m.GetSkippingActive(), m.GetSkippingStatus())
        # Without the cost model (RegionSizeByCost off) the rule has no
        # estimates and skipping stays on.
        m = bvhvolume.vtkBVHVolumeMapper()
        m.SetRegionSizeByCost(0)
        scene = Scene(m, self.image, prop)
        m.SetSampleDistance(10 * smallest)
        scene.render()
        self.assertTrue(m.GetSkippingActive(), m.GetSkippingStatus())

if __name__ == "__main__":
    unittest.main(verbosity=2)

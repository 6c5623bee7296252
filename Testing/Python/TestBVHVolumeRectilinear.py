# SPDX-License-Identifier: BSD-3-Clause
"""vtkRectilinearGrid inputs: skipped over in the grid's own coordinates
(vtkBVHVolumeRectilinear.h), VTK's per-sample coordinate lookup done as a
binary search (vtkBVHVolumeRectilinearFS.glsl). Growing, random and
exponential spacing; composite (also shaded), MIP and isosurface; 4 views
each: skipping equals every sample taken by the same shader (max diff 0) and
skips no sample with positive opacity. Cell scalars and decreasing
coordinates render as the stock mapper, without skipping.

  PYTHONPATH=build/vtk92/python xvfb-run -a /usr/bin/python3 Testing/Python/TestBVHVolumeRectilinear.py
"""
import unittest

import numpy as np
from vtkmodules.util.numpy_support import numpy_to_vtk
from vtkmodules.vtkCommonDataModel import vtkRectilinearGrid
from vtkmodules.vtkFiltersCore import vtkPointDataToCellData
from vtkmodules.vtkRenderingCore import vtkVolume

from TestBVHVolumeAPI import StentCase, make_property, max_diff
import TestBVHVolumeScenes as scenes
from TestBVHVolumeScenes import OURS, STOCK, offscreen


def software_gl(window):
    """Whether `window`'s GL (it has rendered) is Mesa's software rasteriser."""
    caps = window.ReportCapabilities() or ""
    return any(name in caps for name in ("llvmpipe", "softpipe"))


class Rectilinear(StentCase):
    @classmethod
    def setUpClass(cls):
        super().setUpClass()
        cls.window, cls.renderer = offscreen()

    # Scenes' mapper settings and camera orbit (not its tests).
    mapper = scenes.Scenes.mapper
    orbit = scenes.Scenes.orbit

    def rectilinear(self, kind):
        """The stent on a vtkRectilinearGrid with `kind` spacing."""
        grid = vtkRectilinearGrid()
        dims = self.image.GetDimensions()
        grid.SetDimensions(dims)
        rng = np.random.default_rng(3)
        for axis, setter in enumerate((grid.SetXCoordinates, grid.SetYCoordinates,
                                       grid.SetZCoordinates)):
            n = dims[axis]
            steps = {"growing": np.linspace(0.5, 1.5, n), "random": rng.uniform(0.2, 2.0, n),
                     "exponential": np.exp(np.linspace(-1.5, 1.5, n))}[kind]
            setter(numpy_to_vtk(np.concatenate([[-20.0], -20.0 + np.cumsum(steps[1:])]), deep=True))
        grid.GetPointData().SetScalars(self.image.GetPointData().GetScalars())
        return grid

    def rectilinear_frames(self, kind, grid, blend, shade=False, diagnostic=0, counts=False,
                           moved=False):
        """4 views of `grid` drawn by a mapper of `kind` (the vtkVolume moved
        and turned when `moved`); the mapper too."""
        ren = self.renderer
        ren.RemoveAllViewProps()
        ren.SetUseDepthPeeling(0)
        m = self.mapper(kind, grid)
        m.SetBlendMode(blend)
        if diagnostic:
            m.SetDiagnosticMode(diagnostic)
            m.SetDiagnosticCounts(counts)
        prop = make_property(self.lo, self.hi, 0.3, 0.5, 0.3)
        prop.SetShade(shade)
        prop.GetIsoSurfaceValues().SetValue(0, self.lo + 0.4 * (self.hi - self.lo))
        v = vtkVolume()
        if moved:
            v.SetPosition(40, -15, 10)
            v.RotateWXYZ(25, 1, 2, 0.5)
        v.SetMapper(m)
        v.SetProperty(prop)
        ren.AddVolume(v)
        return self.orbit(4), m

    def test_skipping_equals_every_sample(self):
        # A vtkRectilinearGrid is skipped in its own coordinates (node bounds
        # mapped through them, vtkBVHVolumeRectilinear.h), and VTK's
        # per-sample walk over the coordinates becomes a binary search with
        # the same texel reads and arithmetic (vtkBVHVolumeRectilinearFS.glsl).
        # Growing, random and exponential spacing; composite (also shaded),
        # MIP and isosurface; 4 views each. Skipping equals every sample taken
        # by the same shader (DIAGNOSTIC_WALK_ONLY draws the normal image)
        # exactly, and no sample with positive opacity is skipped
        # (DIAGNOSTIC_MISSED_SAMPLES, 0 in every pixel). The stock mapper's
        # image is printed, and asserted equal on hardware GL only: on Mesa
        # its walk over the coordinates comes out for the wrong axis (an x
        # index of 167 on the 128-point axis; llvmpipe and softpipe disagree
        # with each other too), so it is no reference there.
        walk = OURS.DIAGNOSTIC_WALK_ONLY
        for spacing in ("growing", "random", "exponential"):
            grid = self.rectilinear(spacing)
            for blend, shade, label in ((0, False, "composite"), (0, True, "composite, shaded"),
                                        (1, False, "MIP"), (5, False, "isosurface")):
                every, _ = self.rectilinear_frames(OURS, grid, blend, shade, walk)
                ims, m = self.rectilinear_frames(OURS, grid, blend, shade)
                ref, _ = self.rectilinear_frames(STOCK, grid, blend, shade)
                software = software_gl(self.window)
                diffs = [max_diff(a, b) for a, b in zip(ims, every)]
                stock = [max_diff(a, b) for a, b in zip(ims, ref)]
                drawn = sum(1 for a in every[0][3::4] if a)
                name = "vtkRectilinearGrid, %s spacing, %s" % (spacing, label)
                print("%-58s max diff %s to every sample, %s to stock%s; %d pixels; %s, %d of %d "
                      "regions active" % (name, diffs, stock, " (software GL)" if software else "",
                                          drawn, m.GetSkippingStatus(),
                                          m.GetNumberOfActiveRegions(), m.GetNumberOfRegions()))
                self.assertGreater(drawn, 300, name)
                self.assertEqual(m.GetSkippingStatus(), "on", name)
                self.assertLess(m.GetNumberOfActiveRegions(), m.GetNumberOfRegions() // 4, name)
                self.assertEqual(diffs, [0] * 4, name)
                if not software:
                    self.assertEqual(stock, [0] * 4, name)
            # A moved and turned vtkVolume: VTK's lookup compares positions
            # after the volume's matrix with the coordinates, and so do the
            # BVH's rays (the image is not the unmoved grid's; the same rule).
            every, _ = self.rectilinear_frames(OURS, grid, 0, False, walk, moved=True)
            ims, m = self.rectilinear_frames(OURS, grid, 0, False, moved=True)
            diffs = [max_diff(a, b) for a, b in zip(ims, every)]
            drawn = sum(1 for a in every[0][3::4] if a)
            print("%-58s max diff %s to every sample; %d pixels; %s" % (
                "vtkRectilinearGrid, %s spacing, moved volume" % spacing, diffs, drawn,
                m.GetSkippingStatus()))
            self.assertGreater(drawn, 100, spacing)
            self.assertEqual(m.GetSkippingStatus(), "on", spacing)
            self.assertEqual(diffs, [0] * 4, spacing)
            for moved in (False, True):
                missed, _ = self.rectilinear_frames(OURS, grid, 0, False,
                                                    OURS.DIAGNOSTIC_MISSED_SAMPLES, True, moved)
                total = sum(px[i] + 256 * px[i + 1] + 65536 * px[i + 2]
                            for px in missed for i in range(0, len(px), 4))
                name = "vtkRectilinearGrid, %s spacing%s" % (spacing, ", moved" if moved else "")
                print("%-58s samples skipping missed: %d" % (name, total))
                self.assertEqual(total, 0, name)

    def test_not_covered(self):
        # Cell scalars on a rectilinear grid (the stock lookup divides by the
        # point count: its samples are not the cells') and coordinates that do
        # not increase render as the stock mapper does, without skipping.
        grid = self.rectilinear("growing")
        down = vtkRectilinearGrid()
        down.DeepCopy(grid)
        xs = np.array([down.GetXCoordinates().GetValue(i)
                       for i in range(down.GetXCoordinates().GetNumberOfTuples())])
        down.SetXCoordinates(numpy_to_vtk(xs[::-1].copy(), deep=True))
        p2c = vtkPointDataToCellData()
        p2c.SetInputData(grid)
        p2c.Update()
        cells = p2c.GetOutput()
        for data, why in ((down, "strictly increase"), (cells, "cell scalars")):
            ref, _ = self.rectilinear_frames(STOCK, data, 0)
            ims, m = self.rectilinear_frames(OURS, data, 0)
            diffs = [max_diff(a, b) for a, b in zip(ims, ref)]
            print("%-58s max diff %s; %s" % ("vtkRectilinearGrid, " + why, diffs,
                                             m.GetSkippingStatus()))
            self.assertFalse(m.GetSkippingActive())
            self.assertIn(why, m.GetSkippingStatus())
            self.assertEqual(diffs, [0] * 4)


if __name__ == "__main__":
    unittest.main(verbosity=2)

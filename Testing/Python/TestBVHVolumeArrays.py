# SPDX-License-Identifier: BSD-3-Clause
"""Which array the mapper renders: point or cell data, the active scalars or
an array picked by name or index (vtkVolumeMapper::SetScalarMode and
SelectScalarArray, as ParaView's "Volume" representation sets them), and
switching arrays between renders. Each image is compared with the stock GPU
mapper's under the same selection (max diff 0), skipping on, and the region
grid is checked to follow the selected array. Independent components with
weights (vtkVolumeProperty::SetComponentWeight, as ParaView's component
colouring sets them): a component of weight 0 makes no region active in the
blend modes whose shader sums components times weights.

  PYTHONPATH=build/vtk92/python xvfb-run -a /usr/bin/python3 Testing/Python/TestBVHVolumeArrays.py
"""
import unittest

import numpy as np

from vtkmodules.util.numpy_support import numpy_to_vtk, vtk_to_numpy
from vtkmodules.vtkCommonCore import vtkUnsignedShortArray
from vtkmodules.vtkCommonDataModel import vtkImageData, vtkPiecewiseFunction
from vtkmodules.vtkRenderingCore import vtkColorTransferFunction, vtkVolumeProperty
from vtkmodules.vtkFiltersCore import vtkPointDataToCellData
from vtkmodules.vtkRenderingVolumeOpenGL2 import vtkOpenGLGPUVolumeRayCastMapper

import bvhvolume

from TestBVHVolumeAPI import Scene, StentCase, make_property, max_diff


def decoy_like(array, name):
    """An array of the same size holding 0 everywhere but at its first voxel,
    which holds the maximum of `array` (so the data range, and with it VTK's
    opacity table, is the same): where it is rendered instead of `array`,
    only the regions around that voxel are active."""
    d = vtkUnsignedShortArray()
    d.SetName(name)
    d.SetNumberOfTuples(array.GetNumberOfTuples())
    d.Fill(0)
    d.SetValue(0, int(array.GetRange()[1]))
    return d


def select(mapper, mode, array):
    """vtkVolumeMapper's selection: `mode` is "default", "point", "cell",
    "pointfield" or "cellfield"; `array` a name or an index (field modes)."""
    {"default": mapper.SetScalarModeToDefault,
     "point": mapper.SetScalarModeToUsePointData,
     "cell": mapper.SetScalarModeToUseCellData,
     "pointfield": mapper.SetScalarModeToUsePointFieldData,
     "cellfield": mapper.SetScalarModeToUseCellFieldData}[mode]()
    if array is not None:
        mapper.SelectScalarArray(array)


class Arrays(StentCase):
    @classmethod
    def setUpClass(cls):
        super().setUpClass()
        stent = cls.image.GetPointData().GetScalars()
        stent.SetName("stent")
        # Point data: the active scalars are a decoy of zeros, "stent" is the
        # second array.
        cls.points = vtkImageData()
        cls.points.CopyStructure(cls.image)
        pd = cls.points.GetPointData()
        pd.SetScalars(decoy_like(stent, "zeros"))
        pd.AddArray(stent)
        # Cell data only: the stent averaged onto the 127x127x255 cells, and
        # a decoy of zeros as the second cell array.
        p2c = vtkPointDataToCellData()
        p2c.SetInputData(cls.image)
        p2c.Update()
        cls.cells = vtkImageData()
        cls.cells.CopyStructure(cls.image)
        cells = p2c.GetOutput().GetCellData().GetArray("stent")
        cls.cells.GetCellData().SetScalars(cells)
        cls.cells.GetCellData().AddArray(decoy_like(cells, "zeros"))

    def compare(self, image, mode, array, stent, shade=False):
        """Renders `image` with the stock mapper and with ours under one
        selection (`stent`: the selection is the stent, else a decoy);
        returns our mapper."""
        prop = make_property(self.lo, self.hi)
        prop.SetShade(shade)
        stock = vtkOpenGLGPUVolumeRayCastMapper()
        select(stock, mode, array)
        ref = Scene(stock, image, prop).render()
        m = bvhvolume.vtkBVHVolumeMapper()
        select(m, mode, array)
        im = Scene(m, image, prop).render()
        what = "%s %r shade %s: %s" % (mode, array, shade, m.GetSkippingStatus())
        print("%-10s %-7r shade %d: %d of %d regions active, max diff %d"
              % (mode, array, shade, m.GetNumberOfActiveRegions(), m.GetNumberOfRegions(),
                 max_diff(im, ref)))
        self.assertEqual(max_diff(im, ref), 0, what)
        if stent:
            self.assertTrue(m.GetSkippingActive(), what)
            self.assertGreater(m.GetNumberOfActiveRegions(), 0, what)
            self.assertLess(m.GetNumberOfActiveRegions(), m.GetNumberOfRegions(), what)
            self.assertGreater(sum(1 for a in ref[3::4] if a), 100, what)  # something is drawn
        else:
            self.assertTrue(m.GetSkippingActive(), what)
            self.assertGreater(m.GetNumberOfActiveRegions(), 0, what)
            self.assertLessEqual(m.GetNumberOfActiveRegions(), 64, what)
        return m

    def test_point_arrays(self):
        self.compare(self.points, "default", None, stent=False)
        self.compare(self.points, "pointfield", "stent", stent=True)
        self.compare(self.points, "pointfield", 1, stent=True)
        self.compare(self.points, "pointfield", "zeros", stent=False)
        self.compare(self.points, "pointfield", "stent", stent=True, shade=True)

    def test_cell_arrays(self):
        # VTK's mapper samples cell data in a texture of the cell dimensions;
        # the region grid is over the same 127x127x255 voxels.
        m = self.compare(self.cells, "default", None, stent=True)
        regions = m.GetNumberOfRegions()
        self.compare(self.cells, "cell", None, stent=True)
        self.compare(self.cells, "cellfield", "stent", stent=True, shade=True)
        self.compare(self.cells, "cellfield", "zeros", stent=False)
        # The same region size over 127x127x255 cells as over 128^3x256
        # points: the same region count here (both round up).
        p = self.compare(self.points, "pointfield", "stent", stent=True)
        self.assertEqual(p.GetEffectiveRegionSize(), m.GetEffectiveRegionSize())
        rs = m.GetEffectiveRegionSize()[0]
        expect = 1
        for n in (127, 127, 255):
            expect *= (n + rs - 1) // rs
        if m.GetTightBoxes():
            expect *= 8  # the grid holds half-edge regions
        self.assertIn(regions, (expect,), "regions of the cell grid")

    def test_switching_arrays(self):
        # One mapper: the selected array changes between renders; the grid is
        # rebuilt from the new array and the image follows the stock mapper.
        prop = make_property(self.lo, self.hi)
        stock = vtkOpenGLGPUVolumeRayCastMapper()
        m = bvhvolume.vtkBVHVolumeMapper()
        # The renderer builds its grids itself (with the cost model, the
        # default on hardware GL, they come from its candidates, not counted).
        m.SetRegionSizeByCost(0)
        ours = Scene(m, self.points, prop)
        theirs = Scene(stock, self.points, prop)
        builds = m.GetRegionGridBuilds()
        for name, stent in (("stent", True), ("zeros", False), ("stent", True), (1, True)):
            for mapper in (m, stock):
                select(mapper, "pointfield", name)
            im, ref = ours.render(), theirs.render()
            self.assertEqual(max_diff(im, ref), 0, name)
            self.assertEqual(m.GetNumberOfActiveRegions() > 64, stent, name)
        self.assertGreaterEqual(m.GetRegionGridBuilds() - builds, 3)

    def test_component_weights(self):
        # Three independent components: the stent, the stent moved 30 voxels
        # along x, and noise over the whole volume (every region active).
        stent = vtk_to_numpy(self.image.GetPointData().GetScalars()).astype(np.uint16)
        dims = self.image.GetDimensions()
        moved = np.roll(stent.reshape(dims[::-1]), 30, axis=2).ravel()
        noise = np.random.default_rng(3).integers(0, 2000, stent.size).astype(np.uint16)
        image = vtkImageData()
        image.CopyStructure(self.image)
        array = numpy_to_vtk(np.stack([stent, moved, noise], axis=1), deep=True,
                             array_type=vtkUnsignedShortArray().GetDataType())
        image.GetPointData().SetScalars(array)

        def prop(weights, shade=False, gradient=False):
            p = vtkVolumeProperty()
            p.IndependentComponentsOn()
            p.SetInterpolationTypeToLinear()
            p.SetShade(shade)
            for c in range(3):
                o = vtkPiecewiseFunction()
                for x, y in ((0, 0), (700, 0), (1000, 0.3), (2000, 0.3)):
                    o.AddPoint(x, y)
                col = vtkColorTransferFunction()
                col.AddRGBPoint(0, 0, 0, 0)
                col.AddRGBPoint(2000, 1, 0.5 + 0.2 * c, 0.3 * c)
                p.SetScalarOpacity(c, o)
                p.SetColor(c, col)
                p.SetComponentWeight(c, weights[c])
                if gradient:
                    g = vtkPiecewiseFunction()
                    g.AddPoint(0, 0.2)
                    g.AddPoint(500, 1.0)
                    p.SetGradientOpacity(c, g)
            return p

        M = bvhvolume.vtkBVHVolumeMapper
        blends = (("composite", M.COMPOSITE_BLEND), ("maximum", M.MAXIMUM_INTENSITY_BLEND),
                  ("minimum", M.MINIMUM_INTENSITY_BLEND), ("average", M.AVERAGE_INTENSITY_BLEND),
                  ("additive", M.ADDITIVE_BLEND))
        for blend_name, blend in blends:
            cases = [((1, 0, 0), False, False), ((0, 1, 0), False, False),
                     ((1, 1, 0), False, False), ((0, 0, 0), False, False),
                     ((0.5, 0, 1), False, False)]
            if blend == M.COMPOSITE_BLEND:
                cases += [((0, 1, 0), True, False), ((1, 0, 0), True, True)]
            active = {}
            for weights, shade, gradient in cases:
                p = prop(weights, shade, gradient)
                stock = vtkOpenGLGPUVolumeRayCastMapper()
                stock.SetBlendMode(blend)
                ref = Scene(stock, image, p).render()
                m = M()
                m.SetBlendMode(blend)
                im = Scene(m, image, p).render()
                what = "%s weights %s shade %d gradient opacity %d: %s, %d of %d regions active" % (
                    blend_name, weights, shade, gradient, m.GetSkippingStatus(),
                    m.GetNumberOfActiveRegions(), m.GetNumberOfRegions())
                print("%s, max diff %d" % (what, max_diff(im, ref)))
                self.assertEqual(max_diff(im, ref), 0, what)
                active[weights] = m.GetNumberOfActiveRegions()
                if blend_name in ("composite", "maximum", "additive") and weights in ((1, 0, 0), (0, 1, 0)):
                    self.assertTrue(m.GetSkippingActive(), what)
            if blend_name in ("composite", "maximum", "additive"):
                # The weighted components decide: each stent its own regions,
                # both together at least as many as either.
                self.assertNotEqual(active[(1, 0, 0)], active[(0, 1, 0)], blend_name)
                self.assertGreaterEqual(active[(1, 1, 0)], max(active[(1, 0, 0)], active[(0, 1, 0)]))


if __name__ == "__main__":
    unittest.main(verbosity=2)

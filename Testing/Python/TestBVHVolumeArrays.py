# SPDX-License-Identifier: BSD-3-Clause
"""Which array the mapper renders: point or cell data, the active scalars or
an array picked by name or index (vtkVolumeMapper::SetScalarMode and
SelectScalarArray, as ParaView's "Volume" representation sets them), and
switching arrays between renders. Each image is compared with the stock GPU
mapper's under the same selection (max diff 0), skipping on, and the region
grid is checked to follow the selected array.

  PYTHONPATH=build/vtk92/python xvfb-run -a /usr/bin/python3 Testing/Python/TestBVHVolumeArrays.py
"""
import unittest

from vtkmodules.vtkCommonCore import vtkUnsignedShortArray
from vtkmodules.vtkCommonDataModel import vtkImageData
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


if __name__ == "__main__":
    unittest.main(verbosity=2)

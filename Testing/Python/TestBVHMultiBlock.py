# SPDX-License-Identifier: BSD-3-Clause
"""vtkBVHMultiBlockVolumeMapper: a vtkMultiBlockDataSet of images (the stent
in two halves; also as a vtkPartitionedDataSet) renders as
vtkMultiBlockVolumeMapper renders it, max diff printed, before and after a TF edit, with every block skipping and fewer
samples than with skipping off; the Prototype's settings reach every block;
the factory override is in place only during its Render() (one installed
before stays); bad calls get a VTK error, not a crash.

  PYTHONPATH=build/vtk92/python xvfb-run -a /usr/bin/python3 Testing/Python/TestBVHMultiBlock.py
"""
import os
import sys
import unittest

from vtkmodules.vtkCommonCore import vtkCommand
from vtkmodules.vtkCommonDataModel import vtkMultiBlockDataSet, vtkPartitionedDataSet, vtkPolyData
from vtkmodules.vtkImagingCore import vtkExtractVOI
from vtkmodules.vtkRenderingCore import vtkCamera, vtkRenderer, vtkVolume
from vtkmodules.vtkRenderingVolume import vtkGPUVolumeRayCastMapper
from vtkmodules.vtkRenderingVolumeOpenGL2 import vtkMultiBlockVolumeMapper, vtkSmartVolumeMapper

import bvhvolume

sys.path.insert(0, os.path.dirname(__file__))
from TestBVHVolumeAPI import Scene, StentCase, drawn_counts, make_property, max_diff  # noqa: E402

FACTORY = bvhvolume.vtkBVHVolumeObjectFactory
MultiBlock = bvhvolume.vtkBVHMultiBlockVolumeMapper


class ErrorCatcher:
    """Counts the ErrorEvents of a VTK object (and keeps them off stderr)."""

    def __init__(self, obj):
        self.messages = []
        obj.AddObserver(vtkCommand.ErrorEvent, self)

    def __call__(self, obj, event, data=None):
        self.messages.append(event)


def halves(image):
    """The image as two blocks split at the middle x plane (sharing it)."""
    dims = image.GetDimensions()
    blocks = vtkMultiBlockDataSet()
    mid = dims[0] // 2
    for i, (x0, x1) in enumerate(((0, mid), (mid, dims[0] - 1))):
        voi = vtkExtractVOI()
        voi.SetInputData(image)
        voi.SetVOI(x0, x1, 0, dims[1] - 1, 0, dims[2] - 1)
        voi.Update()
        blocks.SetBlock(i, voi.GetOutput())
    return blocks


class BlockScene(Scene):
    """Scene's view of a multi-block mapper (whose smart mappers take their
    sample distance from the spacing)."""

    def __init__(self, mapper, blocks, prop):
        self.mapper = mapper
        mapper.SetInputDataObject(blocks)
        mapper.SetRequestedRenderMode(vtkSmartVolumeMapper.GPURenderMode)
        self.volume = vtkVolume()
        self.volume.SetMapper(mapper)
        self.volume.SetProperty(prop)
        self.camera = vtkCamera()


def rendered(mapper):
    return [mapper.GetRenderedMapper(i) for i in range(mapper.GetNumberOfRenderedMappers())]


class MultiBlockTest(StentCase):
    def setUp(self):
        self.blocks = halves(self.image)
        self.prop = make_property(self.lo, self.hi)

    def tearDown(self):
        FACTORY.RemoveOverride()

    def test_equals_stock_with_skipping(self):
        stock = BlockScene(vtkMultiBlockVolumeMapper(), self.blocks, self.prop)
        mapper = MultiBlock()
        ours = BlockScene(mapper, self.blocks, self.prop)
        a, b = stock.render(), ours.render()
        self.assertFalse(FACTORY.IsOverrideInstalled())
        self.assertEqual(vtkGPUVolumeRayCastMapper().GetClassName(), "vtkOpenGLGPUVolumeRayCastMapper")
        self.assertEqual(mapper.GetNumberOfBlockMappers(), 4)  # full + low resolution per block
        drawn = rendered(mapper)
        self.assertEqual(len(drawn), 2)
        for m in drawn:
            self.assertTrue(m.GetSkippingActive(), m.GetSkippingStatus())
        first = max_diff(a, b)
        active = [m.GetNumberOfActiveRegions() for m in drawn]
        passes = [m.GetActivityPasses() for m in drawn]

        # A TF edit: each block's activity is rebuilt.
        self.prop.GetScalarOpacity().AddPoint(self.lo + 0.2 * (self.hi - self.lo), 0.0)
        self.prop.GetScalarOpacity().AddPoint(self.lo + 0.25 * (self.hi - self.lo), 0.5)
        a2, b2 = stock.render(), ours.render()
        self.assertNotEqual(a, a2)
        drawn = rendered(mapper)
        self.assertEqual(len(drawn), 2)
        for m in drawn:
            self.assertTrue(m.GetSkippingActive(), m.GetSkippingStatus())
        self.assertGreater(sum(m.GetActivityPasses() for m in drawn), sum(passes))
        second = max_diff(a2, b2)

        proto = mapper.GetPrototype()
        skipping = sum(drawn_counts(proto, proto.DIAGNOSTIC_SAMPLES, ours.render))
        proto.EmptySpaceSkippingOff()
        every = sum(drawn_counts(proto, proto.DIAGNOSTIC_SAMPLES, ours.render))
        for m in rendered(mapper):
            self.assertFalse(m.GetSkippingActive())
        proto.EmptySpaceSkippingOn()
        print("vtkBVHMultiBlockVolumeMapper, stent in 2 blocks (128x128 window): max diff "
              "against vtkMultiBlockVolumeMapper %d, after a TF edit %d; active regions %s of %s "
              "per block; samples drawn %d with skipping, %d without (%.2fx)"
              % (first, second, active, [m.GetNumberOfRegions() for m in drawn],
                 skipping, every, every / max(skipping, 1)))
        self.assertGreater(sum(b[3::4]), 0)
        self.assertLessEqual(first, 2)
        self.assertLessEqual(second, 2)
        self.assertGreater(skipping, 0)
        self.assertLess(skipping, every)

    def test_partitioned_dataset(self):
        """A vtkPartitionedDataSet of the same two images (what ParaView
        hands its volume mappers)."""
        parts = vtkPartitionedDataSet()
        for i in range(2):
            parts.SetPartition(i, self.blocks.GetBlock(i))
        a = BlockScene(vtkMultiBlockVolumeMapper(), parts, self.prop).render()
        mapper = MultiBlock()
        b = BlockScene(mapper, parts, self.prop).render()
        drawn = rendered(mapper)
        print("vtkPartitionedDataSet of 2 images: max diff %d against vtkMultiBlockVolumeMapper, "
              "%d partitions drawn, skipping %s" % (max_diff(a, b), len(drawn),
                                                    [m.GetSkippingActive() for m in drawn]))
        self.assertGreater(sum(a[3::4]), 0)
        self.assertEqual(len(drawn), 2)
        for m in drawn:
            self.assertTrue(m.GetSkippingActive(), m.GetSkippingStatus())
        self.assertLessEqual(max_diff(a, b), 2)

    def test_prototype_settings_reach_the_blocks(self):
        mapper = MultiBlock()
        mapper.GetPrototype().SetRegionSize(16)
        mapper.GetPrototype().SetClusteringMethodToSatCubes()
        scene = BlockScene(mapper, self.blocks, self.prop)
        scene.render()  # the blocks' first render already has the settings
        for m in rendered(mapper):
            self.assertEqual(m.GetEffectiveRegionSize(), (16, 16, 16))
            self.assertEqual(m.GetClusteringMethod(), m.SAT_CUBES)
            self.assertEqual(m.GetRegionGridBuilds(), 1)
        shared = bvhvolume.vtkBVHVolumeMapper()
        shared.SetRegionSize(8)
        mapper.SetPrototype(shared)
        scene.render()
        for m in rendered(mapper):
            self.assertEqual(m.GetEffectiveRegionSize(), (8, 8, 8))
            self.assertEqual(m.GetClusteringMethod(), m.GREEDY_BOXES)

    def test_an_installed_override_stays(self):
        FACTORY.InstallOverride()
        BlockScene(MultiBlock(), self.blocks, self.prop).render()
        self.assertTrue(FACTORY.IsOverrideInstalled())

    def test_block_mapper_outlives_the_mapper(self):
        mapper = MultiBlock()
        BlockScene(mapper, self.blocks, self.prop).render()
        block = mapper.GetRenderedMapper(0)
        del mapper
        # It renders alone once the multi-block mapper is gone.
        image = Scene(block, self.image, self.prop).render()
        self.assertGreater(sum(image[3::4]), 0)

    def test_bad_calls(self):
        mapper = MultiBlock()
        errors = ErrorCatcher(mapper)
        mapper.SetPrototype(None)
        self.assertIsNotNone(mapper.GetPrototype())
        mapper.Render(vtkRenderer(), vtkVolume())  # no input
        self.assertIsNone(mapper.GetRenderedMapper(0))
        self.assertIsNone(mapper.GetBlockMapper(-1))
        self.assertEqual(len(errors.messages), 4)

    def test_blocks_that_are_not_images(self):
        """Two polydata blocks beside an image: vtkMultiBlockVolumeMapper
        crashes (VTK 9.1, 9.2); ours reports an error once and draws nothing."""
        blocks = vtkMultiBlockDataSet()
        blocks.SetBlock(0, vtkPolyData())
        blocks.SetBlock(1, vtkPolyData())
        blocks.SetBlock(2, self.image)
        mapper = MultiBlock()
        errors = ErrorCatcher(mapper)
        scene = BlockScene(mapper, blocks, self.prop)
        first = scene.render()
        scene.render()
        self.assertEqual(len(errors.messages), 1)
        self.assertEqual(sum(first[3::4]), 0)
        self.assertEqual(mapper.GetNumberOfRenderedMappers(), 0)
        # The input fixed: drawn again.
        blocks.SetBlock(0, self.blocks.GetBlock(0))
        blocks.SetBlock(1, self.blocks.GetBlock(1))
        blocks.SetBlock(2, None)
        self.assertGreater(sum(scene.render()[3::4]), 0)
        self.assertEqual(mapper.GetNumberOfRenderedMappers(), 2)


if __name__ == "__main__":
    unittest.main(verbosity=2)

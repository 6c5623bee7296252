# SPDX-License-Identifier: BSD-3-Clause
"""The opt-in object-factory override (vtkBVHVolumeObjectFactory): after
InstallOverride(), vtkGPUVolumeRayCastMapper() and vtkSmartVolumeMapper's GPU
mapper are vtkBVHVolumeMapper; the smart mapper's image equals a stock smart
mapper's on the stent, before and after a TF edit, with skipping on and fewer
samples; a vtkMultiBlockVolumeMapper's blocks are skipped too;
RemoveOverride() restores VTK's own factory.

  PYTHONPATH=build/vtk92/python xvfb-run -a /usr/bin/python3 Testing/Python/TestBVHVolumeFactory.py
"""
import os
import sys
import unittest

from vtkmodules.vtkCommonCore import vtkObjectFactory
from vtkmodules.vtkCommonDataModel import vtkMultiBlockDataSet
from vtkmodules.vtkImagingCore import vtkExtractVOI
from vtkmodules.vtkRenderingCore import vtkCamera, vtkVolume
from vtkmodules.vtkRenderingVolume import vtkGPUVolumeRayCastMapper
from vtkmodules.vtkRenderingVolumeOpenGL2 import vtkMultiBlockVolumeMapper, vtkSmartVolumeMapper

import bvhvolume

sys.path.insert(0, os.path.dirname(__file__))
from TestBVHVolumeAPI import Scene, StentCase, drawn_counts, make_property, max_diff  # noqa: E402

FACTORY = bvhvolume.vtkBVHVolumeObjectFactory
STOCK = "vtkOpenGLGPUVolumeRayCastMapper"


def registered_factories():
    out = []
    factories = vtkObjectFactory.GetRegisteredFactories()
    factories.InitTraversal()
    f = factories.GetNextItem()
    while f is not None:
        out.append(f)
        f = factories.GetNextItem()
    return out


def stock_override_flags():
    """The enable flag of every registered override of
    vtkGPUVolumeRayCastMapper by VTK's OpenGL mapper."""
    return [f.GetEnableFlag("vtkGPUVolumeRayCastMapper", STOCK)
            for f in registered_factories()
            if f.HasOverride("vtkGPUVolumeRayCastMapper", STOCK)]


def ours_registered():
    return sum(1 for f in registered_factories() if f.IsA("vtkBVHVolumeObjectFactory"))


def smart_scene(image, prop):
    smart = vtkSmartVolumeMapper()
    smart.SetRequestedRenderModeToGPU()
    # Scene fixes the sample distance; the smart mapper passes it on.
    return smart, Scene(smart, image, prop)


class BlockScene(Scene):
    """Scene's view of a vtkMultiBlockVolumeMapper (which has no sample
    distance settings: its smart mappers take theirs from the spacing)."""

    def __init__(self, blocks, prop):
        self.mapper = vtkMultiBlockVolumeMapper()
        self.mapper.SetInputDataObject(blocks)
        self.mapper.SetRequestedRenderMode(vtkSmartVolumeMapper.GPURenderMode)
        self.volume = vtkVolume()
        self.volume.SetMapper(self.mapper)
        self.volume.SetProperty(prop)
        self.camera = vtkCamera()


def made_mappers():
    return [FACTORY.GetMapper(i) for i in range(FACTORY.GetNumberOfMappers())]


def sample_total(scene, gpu):
    """Samples the frame takes, from the DIAGNOSTIC_SAMPLES counts."""
    return sum(drawn_counts(gpu, gpu.DIAGNOSTIC_SAMPLES, scene.render))


class Factory(StentCase):
    def tearDown(self):
        FACTORY.RemoveOverride()

    def test_install_and_remove(self):
        self.assertFalse(FACTORY.IsOverrideInstalled())
        self.assertEqual(vtkGPUVolumeRayCastMapper().GetClassName(), STOCK)
        flags = stock_override_flags()
        self.assertTrue(flags and all(flags), flags)

        FACTORY.InstallOverride()
        FACTORY.InstallOverride()  # idempotent
        self.assertTrue(FACTORY.IsOverrideInstalled())
        self.assertEqual(ours_registered(), 1)
        m = vtkGPUVolumeRayCastMapper()
        self.assertEqual(m.GetClassName(), "vtkBVHVolumeMapper")
        self.assertIsInstance(m, bvhvolume.vtkBVHVolumeMapper)
        self.assertTrue(m.GetEmptySpaceSkipping())
        self.assertFalse(any(stock_override_flags()))
        # vtkSmartVolumeMapper makes two GPU mappers (full and low resolution).
        before = made_mappers()
        smart = vtkSmartVolumeMapper()
        self.assertEqual(len(made_mappers()), len(before) + 2)
        del smart
        self.assertEqual(made_mappers(), before)
        self.assertIsNone(FACTORY.GetMapper(len(before)))

        FACTORY.RemoveOverride()
        FACTORY.RemoveOverride()  # idempotent
        self.assertFalse(FACTORY.IsOverrideInstalled())
        self.assertEqual(ours_registered(), 0)
        self.assertEqual(stock_override_flags(), flags)
        self.assertEqual(vtkGPUVolumeRayCastMapper().GetClassName(), STOCK)
        # A mapper made while it was installed stays what it is.
        self.assertEqual(m.GetClassName(), "vtkBVHVolumeMapper")

    def test_smart_mapper_renders_the_stock_image_with_skipping(self):
        prop = make_property(self.lo, self.hi)
        made = len(made_mappers())
        stock_smart, stock = smart_scene(self.image, prop)
        self.assertEqual(len(made_mappers()), made)
        FACTORY.InstallOverride()
        smart, ours = smart_scene(self.image, prop)
        full, low = made_mappers()[-2:]

        a, b = stock.render(), ours.render()
        self.assertEqual(stock_smart.GetLastUsedRenderMode(), smart.GPURenderMode)
        self.assertEqual(smart.GetLastUsedRenderMode(), smart.GPURenderMode)
        # The one that rendered (the full-resolution one).
        self.assertGreater(full.GetBVHBuilds(), 0)
        self.assertEqual(low.GetBVHBuilds(), 0)
        gpu = full
        self.assertGreater(sum(b[3::4]), 0)
        self.assertTrue(gpu.GetSkippingActive(), gpu.GetSkippingStatus())
        first = max_diff(a, b)
        passes = gpu.GetActivityPasses()

        # A TF edit through the property the smart mapper was given.
        prop.GetScalarOpacity().AddPoint(self.lo + 0.2 * (self.hi - self.lo), 0.0)
        prop.GetScalarOpacity().AddPoint(self.lo + 0.25 * (self.hi - self.lo), 0.5)
        a2, b2 = stock.render(), ours.render()
        self.assertGreater(gpu.GetActivityPasses(), passes)
        self.assertTrue(gpu.GetSkippingActive(), gpu.GetSkippingStatus())
        second = max_diff(a2, b2)
        self.assertNotEqual(a, a2)  # the edit changed the image

        skipping = sample_total(ours, gpu)
        gpu.EmptySpaceSkippingOff()
        every = sample_total(ours, gpu)
        gpu.EmptySpaceSkippingOn()
        print("vtkSmartVolumeMapper, stent 128x128: ours vs stock max diff %d, after a TF edit %d; "
              "samples %d with skipping, %d without (%.2fx), %d of %d regions active"
              % (first, second, skipping, every, every / max(skipping, 1),
                 gpu.GetNumberOfActiveRegions(), gpu.GetNumberOfRegions()))
        self.assertLessEqual(first, 2)
        self.assertLessEqual(second, 2)
        self.assertGreater(skipping, 0)
        self.assertLess(skipping, every)

    def test_multiblock_volume_mapper_blocks(self):
        """vtkMultiBlockVolumeMapper makes a vtkSmartVolumeMapper per block
        when it first renders: with the override, each block is skipped."""
        prop = make_property(self.lo, self.hi)
        dims = self.image.GetDimensions()
        blocks = vtkMultiBlockDataSet()
        for i, (z0, z1) in enumerate(((0, dims[2] // 2), (dims[2] // 2, dims[2] - 1))):
            voi = vtkExtractVOI()
            voi.SetInputData(self.image)
            voi.SetVOI(0, dims[0] - 1, 0, dims[1] - 1, z0, z1)
            voi.Update()
            blocks.SetBlock(i, voi.GetOutput())
        a = BlockScene(blocks, prop).render()
        made = len(made_mappers())
        FACTORY.InstallOverride()
        b = BlockScene(blocks, prop).render()
        gpus = made_mappers()[made:]
        rendered = [m for m in gpus if m.GetBVHBuilds() > 0]
        print("vtkMultiBlockVolumeMapper, stent in 2 blocks: %d mappers made, %d rendered, "
              "skipping %s; max diff %d against stock"
              % (len(gpus), len(rendered), [m.GetSkippingActive() for m in rendered], max_diff(a, b)))
        self.assertEqual(len(rendered), 2)
        for m in rendered:
            self.assertTrue(m.GetSkippingActive(), m.GetSkippingStatus())
        self.assertGreater(sum(b[3::4]), 0)
        self.assertLessEqual(max_diff(a, b), 2)


if __name__ == "__main__":
    unittest.main(verbosity=2)

"""'BVH Volume' renders partitioned and multi-block images as 'Volume' does.

cthead.mha as two partitions (its halves in z, from a Programmable Source):
'BVH Volume' (a vtkBVHMultiBlockVolumeMapper: a vtkSmartVolumeMapper per
partition whose GPU mapper is vtkBVHVolumeMapper) against ParaView's own
'Volume' (stock mappers) in the same view: max |diff| <= 2/255, printed.
Checks that both partitions skip, that the statistics are the sums over the
two, that the Region Size property reaches both partitions, that an opacity
edit reruns their passes and still gives the stock image, that the
factory override is not left installed, and that the display follows its
source's output from partitions to one image and back. The same for a
vtkMultiBlockDataSet of the two images.
"""
import os
import sys

import bvhv_pvtest as T
from paraview import simple


def extra(p):
    p.add_argument("--bvhvolume-python", default="", help="folder holding the bvhvolume package")


args = T.parse_args(extra)
if args.plugin:
    T.load_plugin(args.plugin)
if args.bvhvolume_python:
    sys.path.insert(0, args.bvhvolume_python)
import bvhvolume  # noqa: E402  (the same libvtkBVHVolumeRendering the plugin loaded)

c = T.Checker()
halves = T.partitioned_halves(os.path.join(args.data, "cthead.mha"))
scene = T.Scene(args, "BVH Volume", halves)
view, display, name, rng = scene.view, scene.display, scene.name, scene.range
view.CameraPosition = [-300.0, -600.0, 250.0]
view.CameraFocalPoint = [122.0, 122.0, 80.0]
view.CameraViewUp = [0.0, 0.0, 1.0]
view.ResetCamera()


def both(display=display, view=view):
    """'BVH Volume', then 'Volume' (stock) of the same display and view."""
    display.Representation = "BVH Volume"
    simple.Render(view)
    ours = T.capture(view)
    s = T.stats(display)
    display.Representation = "Volume"
    simple.Render(view)
    stock = T.capture(view)
    display.Representation = "BVH Volume"
    return ours, stock, s


ours, stock, s = both()
print("BVH Volume, 2 partitions:", T.format_stats(s))
T.save_png(ours, os.path.join(args.out, "partitioned_bvh.png"))
T.save_png(stock, os.path.join(args.out, "partitioned_volume.png"))
c.check(T.nonblack(stock) > 0.05, "the stock image shows the volume (%.1f%% non-black)"
        % (100 * T.nonblack(stock)))
c.image_equal("2 partitions: 'BVH Volume' vs 'Volume'", ours, stock)
c.check(s["SkippingActive"] == 1, "both partitions skip: '%s'" % s["SkippingStatus"])
c.check(s["SkippingStatus"].startswith("2 partitions drawn"), "status names 2 partitions")
c.check(0 < s["NumberOfActiveRegions"] < s["NumberOfRegions"],
        "active regions %s of %s (the sums over both)" % (s["NumberOfActiveRegions"], s["NumberOfRegions"]))
c.check(not bvhvolume.vtkBVHVolumeObjectFactory.IsOverrideInstalled(),
        "the factory override is not left installed")

# Region Size reaches both partitions' mappers (cthead 256x256x(113/2+1) at
# 16: 16*16*4 regions per half; at the default the grid is finer).
display.RegionSize = 16
simple.Render(view)
s16 = T.stats(display)
print("Region Size 16:", T.format_stats(s16))
c.check(list(s16["EffectiveRegionSize"]) == [16, 16, 16], "region size %s" % s16["EffectiveRegionSize"])
# The default size: 8 here, or the cost model's choice (hardware GL).
before = s["EffectiveRegionSize"][0]
c.check(before == 16 or (s16["NumberOfRegions"] < s["NumberOfRegions"]) == (before < 16),
        "regions at 16 against %d^3: %s against %s" % (before, s16["NumberOfRegions"],
                                                       s["NumberOfRegions"]))
display.RegionSize = 0

# An opacity edit: the partitions' passes rerun; still the stock image.
T.set_tf(display, name, 0.35, 0.45, scalar_range=rng)
ours2, stock2, s2 = both()
print("after an opacity edit:", T.format_stats(s2))
# (or, on hardware GL, took the state the cost model computed for the edit)
c.check(s2["ActivityPasses"] + s2["ClustersFromCostModel"]
        > s16["ActivityPasses"] + s16["ClustersFromCostModel"],
        "the edit reran the activity passes (%s -> %s, from the cost model %s -> %s)"
        % (s16["ActivityPasses"], s2["ActivityPasses"], s16["ClustersFromCostModel"],
           s2["ClustersFromCostModel"]))
c.check(s2["NumberOfActiveRegions"] != s["NumberOfActiveRegions"], "the active regions changed")
c.check(T.diff(ours, ours2)[0] > 0, "the edit changed the image")
c.image_equal("after the edit: 'BVH Volume' vs 'Volume'", ours2, stock2)

# The same source switched to one image, then back: the display's mapper
# follows the data type (the image mapper, then the partitions' again).
script = halves.Script
halves.OutputDataSetType = "vtkImageData"
# (An image source must announce its extent, or the pipeline asks it for none.)
halves.ScriptRequestInformation = """
from vtkmodules.vtkIOImage import vtkMetaImageReader
from vtkmodules.vtkCommonExecutionModel import vtkStreamingDemandDrivenPipeline as SDDP
r = vtkMetaImageReader()
r.SetFileName(%r)
r.UpdateInformation()
self.GetOutputInformation(0).Set(SDDP.WHOLE_EXTENT(), r.GetOutputInformation(0).Get(SDDP.WHOLE_EXTENT()), 6)
""" % os.path.join(args.data, "cthead.mha")
halves.Script = """
from vtkmodules.vtkIOImage import vtkMetaImageReader
r = vtkMetaImageReader()
r.SetFileName(%r)
r.Update()
self.GetOutput().ShallowCopy(r.GetOutput())
""" % os.path.join(args.data, "cthead.mha")
halves.UpdatePipeline()
ours3, stock3, s3 = both()
print("switched to vtkImageData:", T.format_stats(s3))
c.check(not s3["SkippingStatus"].startswith("2 partitions"), "one image: the image mapper's status ('%s')"
        % s3["SkippingStatus"])
c.check(s3["SkippingActive"] == 1, "one image: skipping on")
c.check(T.nonblack(stock3) > 0.05, "one image: the stock image shows the volume (%.1f%% non-black)"
        % (100 * T.nonblack(stock3)))
c.image_equal("one image: 'BVH Volume' vs 'Volume'", ours3, stock3)
halves.OutputDataSetType = "vtkPartitionedDataSet"
halves.ScriptRequestInformation = ""
halves.Script = script
halves.UpdatePipeline()
ours4, stock4, s4 = both()
c.check(s4["SkippingStatus"].startswith("2 partitions drawn"), "back to partitions: '%s'" % s4["SkippingStatus"])
c.check(T.nonblack(stock4) > 0.05, "back to partitions: the stock image shows the volume")
c.image_equal("back to 2 partitions: 'BVH Volume' vs 'Volume'", ours4, stock4)

# A vtkMultiBlockDataSet of the same two images (the superclass caches it as
# a vtkPartitionedDataSet): before 2026-12-21 'BVH Volume' drew nothing.
blocks = T.partitioned_halves(os.path.join(args.data, "cthead.mha"), multiblock=True)
mb = T.Scene(args, "BVH Volume", blocks)
mb.view.CameraPosition = view.CameraPosition
mb.view.CameraFocalPoint = view.CameraFocalPoint
mb.view.CameraViewUp = view.CameraViewUp
mb.view.ResetCamera()
ours5, stock5, s5 = both(mb.display, mb.view)
print("vtkMultiBlockDataSet of 2 images:", T.format_stats(s5))
c.check(T.nonblack(stock5) > 0.05, "multi-block: the stock image shows the volume")
c.check(s5["SkippingStatus"].startswith("2 partitions drawn") and s5["SkippingActive"] == 1,
        "multi-block: both blocks skip ('%s')" % s5["SkippingStatus"])
c.image_equal("multi-block: 'BVH Volume' vs 'Volume'", ours5, stock5)
c.finish()

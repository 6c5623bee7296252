"""'BVH Volume' renders a vtkPartitionedDataSet of images as 'Volume' does.

cthead.mha as two partitions (its halves in z, from a Programmable Source):
'BVH Volume' (a vtkBVHMultiBlockVolumeMapper: a vtkSmartVolumeMapper per
partition whose GPU mapper is vtkBVHVolumeMapper) against ParaView's own
'Volume' (stock mappers) in the same view: max |diff| <= 2/255, printed.
Checks that both partitions skip, that the statistics are the sums over the
two, that the Region Size property reaches both partitions, that an opacity
edit reruns their passes and still gives the stock image, and that the
factory override is not left installed.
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


def both():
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
c.check(s16["NumberOfRegions"] < s["NumberOfRegions"], "fewer regions at 16 (%s < %s)"
        % (s16["NumberOfRegions"], s["NumberOfRegions"]))
display.RegionSize = 0

# An opacity edit: the partitions' passes rerun; still the stock image.
T.set_tf(display, name, 0.35, 0.45, scalar_range=rng)
ours2, stock2, s2 = both()
print("after an opacity edit:", T.format_stats(s2))
c.check(s2["ActivityPasses"] > s16["ActivityPasses"], "the edit reran the activity passes (%s -> %s)"
        % (s16["ActivityPasses"], s2["ActivityPasses"]))
c.check(s2["NumberOfActiveRegions"] != s["NumberOfActiveRegions"], "the active regions changed")
c.check(T.diff(ours, ours2)[0] > 0, "the edit changed the image")
c.image_equal("after the edit: 'BVH Volume' vs 'Volume'", ours2, stock2)
c.finish()

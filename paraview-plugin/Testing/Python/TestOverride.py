"""BVHV_OVERRIDE_GPU_MAPPER=1: ParaView's own 'Volume' renders with vtkBVHVolumeMapper.

Run with the variable set (CTest does) and the plugin loaded. ParaView's
'Volume' (vtkImageVolumeRepresentation) draws through a
vtkMultiBlockVolumeMapper, which makes a vtkSmartVolumeMapper per image or
partition at its first render; with the override their GPU mappers are
vtkBVHVolumeMapper (vtkBVHVolumeObjectFactory). Checks, on cthead.mha: the
override is installed when the plugin loads; 'Volume' then skips, and its
image equals 'Volume' drawn by the stock mapper after RemoveOverride() in a
new view (max |diff| <= 2/255); the same for a vtkPartitionedDataSet of two
halves of the volume, each partition with its own skipping mapper
(bvhv_pv_partitioned tests 'BVH Volume' on the same data).
"""
import os
import sys

import bvhv_pvtest as T
from paraview import simple


def extra(p):
    p.add_argument("--bvhvolume-python", default="", help="folder holding the bvhvolume package")


args = T.parse_args(extra)
c = T.Checker()
c.check(os.environ.get("BVHV_OVERRIDE_GPU_MAPPER") == "1", "BVHV_OVERRIDE_GPU_MAPPER=1 is set")
if args.plugin:
    T.load_plugin(args.plugin)
if args.bvhvolume_python:
    sys.path.insert(0, args.bvhvolume_python)
import bvhvolume  # noqa: E402  (the same libvtkBVHVolumeRendering the plugin loaded)

F = bvhvolume.vtkBVHVolumeObjectFactory
c.check(F.IsOverrideInstalled(), "the plugin installed the override when it loaded")


def made():
    return [F.GetMapper(i) for i in range(F.GetNumberOfMappers())]


def rendered_since(before):
    return [m for m in made()[before:] if m.GetBVHBuilds() + m.GetClustersFromCostModel() > 0]


def volume_view(source):
    view = T.Scene(args, "Volume", source).view
    view.CameraPosition = [-300.0, -600.0, 250.0]
    view.CameraFocalPoint = [122.0, 122.0, 80.0]
    view.CameraViewUp = [0.0, 0.0, 1.0]
    view.ResetCamera()
    simple.Render(view)
    return view, T.capture(view)


def ours_then_stock(label, source, expect_mappers):
    F.InstallOverride()
    before = len(made())
    _, ours = volume_view(source)
    mappers = rendered_since(before)
    status = [(m.GetSkippingStatus(), m.GetNumberOfActiveRegions(), m.GetNumberOfRegions())
              for m in mappers]
    print("%s, override on: %d vtkBVHVolumeMapper rendered: %s" % (label, len(mappers), status))
    c.check(len(mappers) == expect_mappers, "%s: %d vtkBVHVolumeMapper rendered (expected %d)"
            % (label, len(mappers), expect_mappers))
    # (No all()/sum() here: the Programmable Source's script runs in this
    # interpreter's namespace and star-imports numpy_interface.algorithms.)
    off = [m for m in mappers if not m.GetSkippingActive()]
    c.check(len(mappers) > 0 and len(off) == 0, "%s: skipping on" % label)
    F.RemoveOverride()
    count = len(made())
    _, stock = volume_view(source)
    c.check(len(made()) == count, "%s: after RemoveOverride 'Volume' uses the stock mapper" % label)
    T.save_png(ours, os.path.join(args.out, "%s_override.png" % label))
    T.save_png(stock, os.path.join(args.out, "%s_stock.png" % label))
    c.check(T.nonblack(stock) > 0.05, "%s: the stock image shows the volume (%.1f%% non-black)"
            % (label, 100 * T.nonblack(stock)))
    c.image_equal("%s: 'Volume' with the override vs stock" % label, ours, stock)


path = os.path.join(args.data, "cthead.mha")
ours_then_stock("cthead", T.open_volume(path), 1)

# Two partitions: the volume's lower and upper halves in z (sharing a slice).
halves = T.partitioned_halves(path)
ours_then_stock("cthead_partitioned", halves, 2)

c.finish()

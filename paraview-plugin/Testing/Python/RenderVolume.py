"""Renders one volume with a chosen representation and saves the image.

Run by pvbatch (1 or N MPI ranks: ParaView splits the image data across the
ranks, each rank renders its piece, IceT composites), by pvpython connected
to a pvserver, or alone. Used by TestDistributed.py.
  --volume cthead.mha|frog.mha --representation "BVH Volume"|Volume
  --image OUT.png [--connect HOST:PORT] [--fxaa 0|1] [--lattice 0|1]
With --print-stats every rank prints its own statistics line after each
render (PrintStatistics on the representation).
"""
import os
import sys

import bvhv_pvtest as T
from paraview import simple
from paraview import servermanager as sm


def extra(p):
    p.add_argument("--volume", default="cthead.mha")
    p.add_argument("--representation", default="BVH Volume")
    p.add_argument("--image", required=True)
    p.add_argument("--connect", default="")
    p.add_argument("--print-stats", action="store_true")
    p.add_argument("--plugin-remote", action="store_true",
                   help="load the plugin on the server too (pvserver sessions, pvbatch)")
    p.add_argument("--fxaa", type=int, default=-1,
                   help="the view's UseFXAA (default: ParaView's setting, on in 5.11)")
    p.add_argument("--lattice", type=int, default=-1,
                   help="'BVH Volume' WholeVolumeLattice (default: the property's default, on)")


args = T.parse_args(extra)
if args.connect:
    host, port = args.connect.rsplit(":", 1)
    simple.Connect(host, int(port))
if args.plugin:
    T.load_plugin(args.plugin, remote=args.plugin_remote)

reader = T.open_volume(os.path.join(args.data, args.volume))
name = T.scalar_name(reader)
rng = reader.PointData[name].GetRange()
info = reader.GetDataInformation()
print("data: %s extent %s, %d points, %d process(es) on the server side"
      % (args.volume, info.GetExtent(), info.GetNumberOfPoints(),
         sm.ActiveConnection.GetNumberOfDataPartitions()), flush=True)

view = T.make_view(args.size)
if args.fxaa >= 0:
    view.UseFXAA = args.fxaa
display = simple.Show(reader, view)
display.Representation = args.representation
simple.ColorBy(display, ("POINTS", name))
if args.volume.startswith("frog"):
    # Labels 0..29: hide the background (0) and show the tissues.
    T.set_tf(display, name, 0.02, 0.05, peak=0.6, scalar_range=rng)
else:
    T.set_tf(display, name, 0.15, 0.25, scalar_range=rng)
if args.representation == "BVH Volume" and args.lattice >= 0:
    display.WholeVolumeLattice = args.lattice
if args.representation == "BVH Volume" and args.print_stats:
    display.PrintStatistics = 1
view.ResetCamera()
view.CameraPosition = [-1.0, -2.0, 1.0]
view.CameraFocalPoint = [0.0, 0.0, 0.0]
view.CameraViewUp = [0.0, 0.0, 1.0]
view.ResetCamera()
simple.Render(view)
image = T.capture(view)
T.save_png(image, args.image)
print("image: %s, %.1f%% non-black" % (args.image, 100 * T.nonblack(image)), flush=True)
if os.environ.get("BVHV_OVERRIDE_GPU_MAPPER") == "1" and os.environ.get("BVHV_PYTHON_PACKAGE_DIR"):
    # This process's (rank 0's) mappers made by the override.
    sys.path.insert(0, os.environ["BVHV_PYTHON_PACKAGE_DIR"])
    import bvhvolume
    F = bvhvolume.vtkBVHVolumeObjectFactory
    made = [F.GetMapper(i) for i in range(F.GetNumberOfMappers())]
    drawn = [m for m in made if m.GetBVHBuilds() + m.GetClustersFromCostModel() > 0]
    print("override on rank 0: %d vtkBVHVolumeMapper rendered, skipping %s"
          % (len(drawn), [int(m.GetSkippingActive()) for m in drawn]), flush=True)
if args.representation == "BVH Volume":
    print("statistics (data-server root):", T.format_stats(T.stats(display)), flush=True)
    # Collective on all ranks that hold data; rank 0 keeps one line per rank.
    display.SMProxy.InvokeCommand("GatherStatistics")
    display.UpdatePropertyInformation()
    print("per-rank statistics (gathered):", flush=True)
    print(display.GetPropertyValue("AllRanksStatistics").rstrip(), flush=True)

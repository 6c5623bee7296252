"""'BVH Volume' = 'Volume' when colouring by a vector array: Magnitude and each
component (X, Y, Z), on point and cell data, switched back and forth.

ParaView hands the colour map's vector mode to vtkSmartVolumeMapper, which
renders Magnitude from a vtkImageMagnitude copy and a component by putting the
first transfer functions on it with weight 1 (the others 0). The "BVH Volume"
representation does the same for vtkBVHVolumeMapper; before 2026-12-21 it
rendered the raw 3-component array (max diff 179/255).
"""
import os

import bvhv_pvtest as T
from paraview import simple

args = T.parse_args()
if args.plugin:
    T.load_plugin(args.plugin)
c = T.Checker()

scene = T.Scene(args, "Volume")
reader, name, view = scene.reader, scene.name, scene.view
simple.Hide(reader, view)
# A vector whose components and magnitude differ: x = the CT value, y = half
# of it plus 100, z = 2000 minus a quarter of it.
calc = simple.Calculator(Input=reader, ResultArrayName="vec",
                         Function="iHat*%s+jHat*(%s*0.5+100)+kHat*(2000-0.25*%s)" % (name, name, name))
cells = simple.PointDatatoCellData(Input=calc)
view.CameraPosition = [-300.0, -600.0, 250.0]
view.CameraFocalPoint = [122.0, 122.0, 80.0]
view.CameraViewUp = [0.0, 0.0, 1.0]

images = {}
for source, assoc in ((calc, "POINTS"), (cells, "CELLS")):
    source.UpdatePipeline()
    display = simple.Show(source, view)
    display.Representation = "Volume"
    view.ResetCamera()
    info = (source.PointData if assoc == "POINTS" else source.CellData)["vec"]
    for mode, comp in (("Magnitude", -1), ("X", 0), ("Y", 1), ("Magnitude", -1), ("Z", 2)):
        simple.ColorBy(display, (assoc, "vec", mode))
        T.set_tf(display, "vec", 0.15, 0.25, scalar_range=info.GetRange(comp))
        display.Representation = "Volume"
        simple.Render(view)
        ref = T.capture(view)
        display.Representation = "BVH Volume"
        simple.Render(view)
        bvh = T.capture(view)
        s = T.stats(display)
        label = "%s vec %s" % (assoc, mode)
        print("%s: %s" % (label, T.format_stats(s)))
        T.save_png(bvh, os.path.join(args.out, "vec_%s_%s_bvh.png" % (assoc, mode)))
        c.check(T.nonblack(ref) > 0.05, "%s: the reference image shows the volume" % label)
        c.image_equal("%s: BVH Volume vs Volume" % label, bvh, ref)
        images.setdefault((assoc, mode), ref)
    simple.Hide(source, view)

# The modes render differently, so the comparisons above tell them apart.
for assoc in ("POINTS", "CELLS"):
    for a, b in (("Magnitude", "X"), ("X", "Y"), ("Y", "Z")):
        mx, _, _ = T.diff(images[(assoc, a)], images[(assoc, b)])
        c.check(mx > 10, "%s: Volume's %s and %s images differ (max %d/255)" % (assoc, a, b, mx))
c.finish()

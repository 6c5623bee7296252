"""'BVH Volume' renders the same pixels as ParaView's 'Volume' (max |diff| <= 2/255).

Real CT volume (cthead.mha, MetaImage reader), a transfer function that hides
the air, composite blending with and without shading, isosurface blending,
cropping, slice blending (no skipping there), and skipping off; then a
second point array and cell data, each coloured by name; a rectilinear grid.
"""
import os
import time

import bvhv_pvtest as T
from paraview import simple

args = T.parse_args()
if args.plugin:
    T.load_plugin(args.plugin)
c = T.Checker()

scene = T.Scene(args, "Volume")
reader, name, rng = scene.reader, scene.name, scene.range
view, display = scene.view, scene.display
c.check(T.has_bvh_volume(display), "'BVH Volume' is offered for image data")
view.CameraPosition = [-300.0, -600.0, 250.0]
view.CameraFocalPoint = [122.0, 122.0, 80.0]
view.CameraViewUp = [0.0, 0.0, 1.0]
view.ResetCamera()


def render(representation, **props):
    display.Representation = representation
    for k, v in props.items():
        setattr(display, k, v)
    t = time.time()
    simple.Render(view)
    dt = time.time() - t
    return T.capture(view), dt


cases = [
    ("composite", dict(BlendMode="Composite", Shade=0)),
    ("composite+shade", dict(BlendMode="Composite", Shade=1)),
    # ParaView 5.11 offers Composite, Isosurface and Slice blending.
    ("isosurface", dict(BlendMode="Isosurface", Shade=1,
                        IsosurfaceValues=[rng[0] + 0.35 * (rng[1] - rng[0])])),
    ("cropping", dict(BlendMode="Composite", Shade=0, UseCropping=1,
                      CroppingOrigin=[40.0, 30.0, 20.0], CroppingScale=[0.6, 0.7, 0.8])),
    ("slice", dict(BlendMode="Slice", Shade=0, UseCropping=0)),
]
for label, props in cases:
    ref, t_ref = render("Volume", **props)
    bvh, t_bvh = render("BVH Volume", EmptySpaceSkipping=1, **props)
    s = T.stats(display)
    T.save_png(ref, os.path.join(args.out, "cthead_%s_volume.png" % label))
    T.save_png(bvh, os.path.join(args.out, "cthead_%s_bvh.png" % label))
    print("%s: Volume %.2f s, BVH Volume %.2f s; %s" % (label, t_ref, t_bvh, T.format_stats(s)))
    c.check(T.nonblack(ref) > 0.05, "%s: the reference image shows the volume (%.1f%% non-black)"
            % (label, 100 * T.nonblack(ref)))
    c.image_equal("%s: BVH Volume vs Volume" % label, bvh, ref)
    if label in ("composite", "cropping"):
        c.check(s["SkippingActive"] == 1, "%s: skipping active (%s)" % (label, s["SkippingStatus"]))
    if label == "slice":
        c.check(s["SkippingActive"] == 0, "slice: no skipping (%s)" % s["SkippingStatus"])
    off, _ = render("BVH Volume", EmptySpaceSkipping=0, **props)
    c.image_equal("%s: BVH Volume, skipping off, vs Volume" % label, off, ref)
    display.EmptySpaceSkipping = 1

# The slice plane is shared: moving it from Python moves both.
display.SliceFunction.Origin = [100.0, 140.0, 60.0]
display.SliceFunction.Normal = [0.0, 1.0, 0.3]
ref, _ = render("Volume", BlendMode="Slice")
bvh, _ = render("BVH Volume", BlendMode="Slice")
c.image_equal("slice plane moved: BVH Volume vs Volume", bvh, ref)
simple.Hide(reader, view)

# Other arrays than the reader's one point array: a second point array
# (Calculator: 2 x scalars + 5000, another range, so reading the first
# array under its TF would show another image) and
# cell data (Point Data to Cell Data: ParaView's volume mappers render cell
# scalars in a texture of the cell dimensions). Each is coloured by name
# (SelectScalarArray), with its own TF hiding the low values.
calc = simple.Calculator(Input=reader, ResultArrayName="scaled", Function="2*%s+5000" % name)
p2c = simple.PointDatatoCellData(Input=reader)
for label, source, assoc, array in (("second point array", calc, "POINTS", "scaled"),
                                    ("cell data", p2c, "CELLS", name)):
    source.UpdatePipeline()
    info = (source.PointData if assoc == "POINTS" else source.CellData)[array]
    arange = info.GetRange()
    display = simple.Show(source, view)
    display.Representation = "Volume"
    simple.ColorBy(display, (assoc, array))
    T.set_tf(display, array, 0.15, 0.25, scalar_range=arange)
    ref, _ = render("Volume", BlendMode="Composite", Shade=1)
    bvh, _ = render("BVH Volume", EmptySpaceSkipping=1)
    s = T.stats(display)
    print("%s (%s '%s', range %s): %s" % (label, assoc, array, arange, T.format_stats(s)))
    T.save_png(bvh, os.path.join(args.out, "cthead_%s_bvh.png" % label.replace(" ", "_")))
    c.check(T.nonblack(ref) > 0.05, "%s: the reference image shows the volume" % label)
    c.check(s["SkippingActive"] == 1, "%s: skipping active (%s)" % (label, s["SkippingStatus"]))
    c.image_equal("%s: BVH Volume vs Volume" % label, bvh, ref)
    simple.Hide(source, view)

# A vtkRectilinearGrid (cthead's voxels on coordinates 0.6..1.4 apart):
# "BVH Volume" skips over it in its coordinates (since 2026-12-21; before,
# skipping was off there). On Mesa (llvmpipe) VTK's own per-sample walk over
# the coordinates comes out wrong (vtkBVHVolumeRectilinearFS.glsl), so the
# "Volume" image is no reference there: the difference is printed and the
# images must be equal on hardware GL only; Python.Rectilinear checks the skipping
# image against every sample taken by the same shader.
rect = simple.ProgrammableSource(OutputDataSetType="vtkRectilinearGrid", Script="""
import numpy as np
from vtkmodules.vtkIOImage import vtkMetaImageReader
from vtkmodules.util.numpy_support import numpy_to_vtk
r = vtkMetaImageReader()
r.SetFileName(%r)
r.Update()
img = r.GetOutput()
dims = img.GetDimensions()
out = self.GetOutput()
out.SetDimensions(dims)
for axis, setter in enumerate((out.SetXCoordinates, out.SetYCoordinates, out.SetZCoordinates)):
    steps = np.linspace(0.6, 1.4, dims[axis])
    setter(numpy_to_vtk(np.concatenate([[0.0], np.cumsum(steps[1:])]), deep=True))
out.GetPointData().SetScalars(img.GetPointData().GetScalars())
""" % os.path.join(args.data, "cthead.mha"))
rect.UpdatePipeline()
display = simple.Show(rect, view)
display.Representation = "Volume"
simple.ColorBy(display, ("POINTS", name))
T.set_tf(display, name, 0.15, 0.25, scalar_range=rect.PointData[name].GetRange())
view.ResetCamera()
ref, _ = render("Volume", BlendMode="Composite", Shade=0)
bvh, _ = render("BVH Volume", EmptySpaceSkipping=1)
s = T.stats(display)
print("rectilinear grid: %s" % T.format_stats(s))
c.check(T.nonblack(ref) > 0.05, "rectilinear grid: the reference image shows the volume")
c.check(s["SkippingActive"] == 1, "rectilinear grid: skipping active (%s)" % s["SkippingStatus"])
c.check(T.nonblack(bvh) > 0.05, "rectilinear grid: the BVH Volume image shows the volume")
caps = view.GetRenderWindow().ReportCapabilities() or ""
if "llvmpipe" in caps or "softpipe" in caps:
    mx, mean, frac = T.diff(bvh, ref)
    print("rectilinear grid: BVH Volume vs Volume on software GL (not compared): max |diff| %d/255, "
          "%.3f%% of pixels differ" % (mx, 100 * frac))
else:
    c.image_equal("rectilinear grid: BVH Volume vs Volume", bvh, ref)

c.finish()

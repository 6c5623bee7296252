"""The statistics properties of 'BVH Volume' report the mapper's figures.

Renders cthead.mha with 'BVH Volume', then renders the same data with the
same vtkVolumeProperty inputs (ParaView's own colour and opacity transfer
function objects) through a standalone vtkBVHVolumeMapper (the bvhvolume
Python package, no ParaView) and requires the same regions, active regions,
clusters and BVH nodes. Also checks LastRebuildTime = activity + clustering
+ BVH build and that the counters move with renders, and that the Threading
property reaches the mapper: ThreadingDescription names the mapper's own
threads in Auto under a Sequential vtkSMPTools backend (ParaView's) and
vtkSMPTools in VTK SMP, with the same boxes either way.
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
c = T.Checker()

scene = T.Scene(args, "BVH Volume")
reader, name, rng = scene.reader, scene.name, scene.range
view, display, lut, pwf = scene.view, scene.display, scene.lut, scene.pwf
# The statistics below are each edit's own frame's: with the cost model
# (hardware GL's default) its choice runs on the edit's frame, not on a
# worker whose size a later frame takes (TestBVHVolumeCostModel.py tests that).
display.CostModelInBackground = 0
simple.Render(view)
s = T.stats(display)
print("BVH Volume statistics:", T.format_stats(s))
for key in ("NumberOfRegions", "NumberOfActiveRegions", "NumberOfClusters", "NumberOfBVHNodes"):
    c.check(isinstance(s[key], int) and s[key] > 0, "%s = %s" % (key, s[key]))
c.check(0 < s["NumberOfActiveRegions"] < s["NumberOfRegions"], "some regions are empty")
c.check(abs(s["LastRebuildTime"] - (s["LastActivityTime"] + s["LastClusteringTime"] +
                                    s["LastBVHBuildTime"])) < 1e-9,
        "LastRebuildTime %.4f ms = activity + clustering + BVH" % s["LastRebuildTime"])
c.check(s["SkippingStatus"] != "not rendered yet" and s["NumberOfRenders"] >= 1,
        "status after a render: '%s', renders %s" % (s["SkippingStatus"], s["NumberOfRenders"]))

# The same figures from a standalone mapper fed with ParaView's own TF objects.
if args.bvhvolume_python:
    sys.path.insert(0, args.bvhvolume_python)
import bvhvolume  # noqa: E402

c.check(not bvhvolume.vtkBVHVolumeObjectFactory.IsOverrideInstalled(),
        "without BVHV_OVERRIDE_GPU_MAPPER the plugin leaves vtkGPUVolumeRayCastMapper alone")
from vtkmodules.vtkIOImage import vtkMetaImageReader  # noqa: E402
from vtkmodules.vtkRenderingCore import vtkVolume, vtkVolumeProperty, vtkRenderer, vtkRenderWindow  # noqa: E402
import vtkmodules.vtkRenderingOpenGL2  # noqa: E402,F401

ctf_object = lut.GetClientSideObject()
pwf_object = pwf.GetClientSideObject()
image_reader = vtkMetaImageReader()
image_reader.SetFileName(os.path.join(args.data, "cthead.mha"))
mapper = bvhvolume.vtkBVHVolumeMapper()
mapper.SetInputConnection(image_reader.GetOutputPort())
mapper.SetUseJittering(1)
mapper.SetLockSampleDistanceToInputSpacing(1)
mapper.SetAutoAdjustSampleDistances(0)
prop = vtkVolumeProperty()
prop.SetColor(ctf_object)
prop.SetScalarOpacity(pwf_object)
prop.SetInterpolationTypeToLinear()
volume = vtkVolume()
volume.SetMapper(mapper)
volume.SetProperty(prop)
renderer = vtkRenderer()
renderer.AddVolume(volume)
window = vtkRenderWindow()
window.SetOffScreenRendering(1)
window.SetSize(*args.size)
window.AddRenderer(renderer)
renderer.ResetCamera()
window.Render()
standalone = dict(
    NumberOfRegions=mapper.GetNumberOfRegions(),
    NumberOfActiveRegions=mapper.GetNumberOfActiveRegions(),
    NumberOfClusters=mapper.GetNumberOfClusters(),
    NumberOfBVHNodes=mapper.GetNumberOfBVHNodes(),
    EffectiveRegionSize=list(mapper.GetEffectiveRegionSize()),
    SkippingActive=int(mapper.GetSkippingActive()))
print("standalone vtkBVHVolumeMapper:", standalone)
for key, value in standalone.items():
    got = list(s[key]) if key == "EffectiveRegionSize" else s[key]
    c.check(got == value, "%s: property %s, standalone mapper %s" % (key, got, value))
window.Finalize()

# Counters follow renders: an unchanged scene re-renders without any pass.
simple.Render(view)
s2 = T.stats(display)
c.check(s2["NumberOfRenders"] > s["NumberOfRenders"], "NumberOfRenders %s -> %s"
        % (s["NumberOfRenders"], s2["NumberOfRenders"]))
c.check(s2["ActivityPasses"] == s["ActivityPasses"] and s2["ClusteringPasses"] == s["ClusteringPasses"],
        "re-render of an unchanged scene runs no pass (%s/%s)" % (s2["ActivityPasses"], s2["ClusteringPasses"]))

# Threading: the property reaches the mapper; the boxes do not change.
from vtkmodules.vtkCommonCore import vtkSMPTools  # noqa: E402
backend = vtkSMPTools.GetBackend()


def threading_description():
    display.UpdatePropertyInformation()
    return display.GetPropertyValue("ThreadingDescription")


auto = threading_description()
print("vtkSMPTools backend %s; Threading %s: %s" % (backend, display.Threading, auto))
c.check(display.Threading == "Auto", "Threading is Auto by default (%s)" % display.Threading)
expect_own = backend == "Sequential"
c.check(auto.startswith("own std::thread loop") == expect_own,
        "Auto under the %s backend: '%s'" % (backend, auto))


def render_ramp(start):
    """An opacity ramp from start (fraction of the range) to 0.8 at the top:
    an edit that reruns every pass."""
    # The cost model (hardware GL) may hand over the state it chose for the
    # edit's TF instead of the passes running.
    def work(s):
        return s["ActivityPasses"] + s["ClustersFromCostModel"]
    before = work(T.stats(display))
    T.set_tf(display, name, start, 1.0, scalar_range=rng)
    simple.Render(view)
    after = T.stats(display)
    c.check(work(after) > before, "the opacity edit to %.2f ran the passes" % start)
    return after


display.Threading = "VTK SMP"
s3 = render_ramp(0.3)
smp = threading_description()
print("Threading VTK SMP: %s;" % smp, T.format_stats(s3))
c.check(smp.startswith("vtkSMPTools (%s" % backend), "VTK SMP: '%s'" % smp)
display.Threading = "Auto"
render_ramp(0.5)
s4 = render_ramp(0.3)
print("Threading Auto: %s;" % threading_description(), T.format_stats(s4))
for key in ("NumberOfActiveRegions", "NumberOfClusters", "NumberOfBVHNodes"):
    c.check(s3[key] == s4[key], "%s: VTK SMP %s, Auto %s" % (key, s3[key], s4[key]))
c.finish()

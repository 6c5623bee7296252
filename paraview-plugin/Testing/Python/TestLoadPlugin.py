"""The plugin loads and 'BVH Volume' renders (pvpython, pvbatch, PV_PLUGIN_PATH).

With --plugin the script calls LoadPlugin itself; without it, the plugin
must already be loaded (PV_PLUGIN_PATH pointing at the plugin's folder).
Renders ParaView's Wavelet source (image data) as 'BVH Volume'.
"""
import bvhv_pvtest as T
from paraview import simple
from paraview import servermanager as sm


def extra(p):
    p.add_argument("--expect-autoload", action="store_true",
                   help="check that PV_PLUGIN_PATH loaded the plugin (no LoadPlugin)")


args = T.parse_args(extra)
c = T.Checker()
pxm = sm.ProxyManager().SMProxyManager
definitions = pxm.GetProxyDefinitionManager()


def defined():
    return definitions.HasDefinition("representations", "BVHVolumeRepresentation")


if args.expect_autoload:
    c.check(defined(), "PV_PLUGIN_PATH loaded the plugin before the script ran")
else:
    c.check(not defined(), "not loaded before LoadPlugin")
    T.load_plugin(args.plugin)
    c.check(defined(), "LoadPlugin(%s) defines representations/BVHVolumeRepresentation" % args.plugin)

source = simple.Wavelet(WholeExtent=[-32, 31, -32, 31, -32, 31])
view = T.make_view([200, 200])
display = simple.Show(source, view)
c.check(T.has_bvh_volume(display), "'BVH Volume' is a representation type of image data: %s"
        % display.GetProperty("Representation").Available)
display.Representation = "BVH Volume"
simple.ColorBy(display, ("POINTS", "RTData"))
rng = source.PointData["RTData"].GetRange()
T.set_tf(display, "RTData", 0.5, 0.7, scalar_range=rng)
view.ResetCamera()
simple.Render(view)
image = T.capture(view)
s = T.stats(display)
print("Wavelet 64^3:", T.format_stats(s))
c.check(T.nonblack(image) > 0.02, "the volume is drawn (%.1f%% non-black)" % (100 * T.nonblack(image)))
c.check(s["NumberOfRenders"] >= 1 and s["NumberOfRegions"] > 0,
        "the BVH mapper rendered (%s renders, %s regions)" % (s["NumberOfRenders"], s["NumberOfRegions"]))
display.Representation = "Volume"
simple.Render(view)
c.image_equal("Wavelet: BVH Volume vs Volume", image, T.capture(view))
c.finish()

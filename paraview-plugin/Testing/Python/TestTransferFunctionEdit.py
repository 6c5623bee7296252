"""Transfer-function and mapper-setting edits made from Python take effect.

'BVH Volume' on cthead.mha: an opacity edit changes the image and the
statistics (fewer active regions, a new clustering); the edited image still
equals 'Volume' with the same edit; an edit that keeps the zero set of the
opacity (peak 0.8 -> 0.5) and a colour-only edit change the image but
re-cluster nothing; RegionSize and ClusteringMethod edits show up in the
statistics and keep the image; IntervalsPerQuery keeps the image;
DiagnosticMode replaces it and back (the Missed Samples verification all
black); EmptySpaceSkipping off keeps it.
"""
import os

import bvhv_pvtest as T
from paraview import simple

args = T.parse_args()
if args.plugin:
    T.load_plugin(args.plugin)
c = T.Checker()

scene = T.Scene(args, "BVH Volume")
reader, name, rng = scene.reader, scene.name, scene.range
view, display, lut, pwf = scene.view, scene.display, scene.lut, scene.pwf
c.check(display.CostModelInBackground == 1,
        "CostModelInBackground is on by default (%s)" % display.CostModelInBackground)
# The pass counts below are each edit's own frame's: with the cost model
# (hardware GL's default) its choice runs on the edit's frame, not on a
# worker whose size a later frame takes (TestBVHVolumeCostModel.py tests that).
display.CostModelInBackground = 0


def render(representation="BVH Volume"):
    display.Representation = representation
    simple.Render(view)
    image = T.capture(view)
    return image, (T.stats(display) if representation == "BVH Volume" else None)


def new_state(before, after):
    """A new per-TF state between two statistics: computed (an activity pass
    and a clustering) or copied from the cost model's chosen candidate."""
    computed = (after["ActivityPasses"] > before["ActivityPasses"]
                and after["ClusteringPasses"] > before["ClusteringPasses"])
    return computed or after["ClustersFromCostModel"] > before["ClustersFromCostModel"]


img1, s1 = render()
print("TF1 (skin, 15%..25%):", T.format_stats(s1))
c.check(s1["SkippingActive"] == 1, "TF1: skipping active")

# 1. Opacity edit: only bone (35%..45%).
T.set_tf(display, name, 0.35, 0.45, scalar_range=rng)
img2, s2 = render()
print("TF2 (bone, 35%..45%):", T.format_stats(s2))
mx, mean, frac = T.diff(img1, img2)
c.check(mx > 50 and frac > 0.05, "opacity edit changes the image (max |diff| %d, %.1f%% of pixels)"
        % (mx, 100 * frac))
# As a fraction: with the cost model (hardware GL's default) the region
# size may change with the edit (a grid of another size).
c.check(s2["NumberOfActiveRegions"] / s2["NumberOfRegions"]
        < s1["NumberOfActiveRegions"] / s1["NumberOfRegions"],
        "opacity edit changes the statistics: active regions %d of %d -> %d of %d"
        % (s1["NumberOfActiveRegions"], s1["NumberOfRegions"],
           s2["NumberOfActiveRegions"], s2["NumberOfRegions"]))
c.check(s2["NumberOfClusters"] != s1["NumberOfClusters"],
        "clusters %d -> %d" % (s1["NumberOfClusters"], s2["NumberOfClusters"]))
# A new per-TF state: computed (an activity pass and a clustering), or, where
# the cost model chose the size on this frame (the edit came more than
# CostModelEditInterval after the last choice, which a loaded machine's slow
# frames make happen), copied from the chosen candidate (ClustersFromCostModel).
c.check(new_state(s1, s2),
        "a new activity pass and clustering, or a state copied from the cost model "
        "(activity/clustering %s/%s -> %s/%s, copied %s -> %s)"
        % (s1["ActivityPasses"], s1["ClusteringPasses"], s2["ActivityPasses"], s2["ClusteringPasses"],
           s1["ClustersFromCostModel"], s2["ClustersFromCostModel"]))
ref2, _ = render("Volume")
c.image_equal("TF2: BVH Volume vs Volume", img2, ref2)

# 2. Same zero set, lower peak: new image, same bits, no re-clustering.
display.Representation = "BVH Volume"
T.set_tf(display, name, 0.35, 0.45, peak=0.4, scalar_range=rng)
img3, s3 = render()
print("TF3 (bone, peak 0.4):", T.format_stats(s3))
mx, _, frac = T.diff(img2, img3)
c.check(mx > 10, "peak edit changes the image (max |diff| %d)" % mx)
# The same grid (region counts: EffectiveRegionSize comes back as the live
# property, not a copy).
if s3["NumberOfRegions"] == s2["NumberOfRegions"]:
    c.check(s3["NumberOfActiveRegions"] == s2["NumberOfActiveRegions"]
            and s3["ClusteringPasses"] == s2["ClusteringPasses"] and s3["BVHBuilds"] == s2["BVHBuilds"],
            "peak edit keeps the active regions (%d) and re-clusters nothing (clustering passes %s -> %s, "
            "BVH builds %s -> %s)" % (s3["NumberOfActiveRegions"], s2["ClusteringPasses"],
                                      s3["ClusteringPasses"], s2["BVHBuilds"], s3["BVHBuilds"]))
else:
    # The cost model (hardware GL's default) prices the rays, which a lower
    # peak lets go deeper: it may choose another region size for the same
    # zero set, and then the state is that size's, computed or copied.
    c.check(new_state(s2, s3),
            "peak edit: the cost model chose another region size (%d -> %d regions), a state of "
            "that size (activity/clustering %s/%s -> %s/%s, copied %s -> %s)"
            % (s2["NumberOfRegions"], s3["NumberOfRegions"],
               s2["ActivityPasses"], s2["ClusteringPasses"], s3["ActivityPasses"],
               s3["ClusteringPasses"], s2["ClustersFromCostModel"], s3["ClustersFromCostModel"]))
ref3, _ = render("Volume")
c.image_equal("TF3: BVH Volume vs Volume", img3, ref3)

# 3. Colour-only edit.
display.Representation = "BVH Volume"
lut.ApplyPreset("Grayscale", True)
lut.RescaleTransferFunction(rng[0], rng[1])
img4, s4 = render()
print("TF4 (colour only):", T.format_stats(s4))
mx, _, frac = T.diff(img3, img4)
c.check(mx > 10, "colour edit changes the image (max |diff| %d)" % mx)
c.check(s4["ClusteringPasses"] == s3["ClusteringPasses"] and s4["BVHBuilds"] == s3["BVHBuilds"],
        "colour edit re-clusters nothing (clustering passes %s -> %s, activity passes %s -> %s)"
        % (s3["ClusteringPasses"], s4["ClusteringPasses"], s3["ActivityPasses"], s4["ActivityPasses"]))
ref4, _ = render("Volume")
c.image_equal("TF4: BVH Volume vs Volume", img4, ref4)

# 4. Mapper settings from Python.
display.Representation = "BVH Volume"
display.RegionSize = 16
img5, s5 = render()
print("RegionSize 16:", T.format_stats(s5))
c.check(list(s5["EffectiveRegionSize"]) == [16, 16, 16] and s5["NumberOfRegions"] < s4["NumberOfRegions"],
        "RegionSize=16 takes effect: region %s, regions %d -> %d"
        % (s5["EffectiveRegionSize"], s4["NumberOfRegions"], s5["NumberOfRegions"]))
c.image_equal("RegionSize 16 vs Volume", img5, ref4)
display.ClusteringMethod = "SAT Cubes"
img6, s6 = render()
print("SAT cubes:", T.format_stats(s6))
c.check(s6["NumberOfClusters"] != s5["NumberOfClusters"],
        "ClusteringMethod=SAT Cubes takes effect: clusters %d (greedy) vs %d (SAT)"
        % (s5["NumberOfClusters"], s6["NumberOfClusters"]))
c.image_equal("SAT cubes vs Volume", img6, ref4)
c.check(display.TightBoxes == 1, "TightBoxes is on by default (%s)" % display.TightBoxes)
display.TightBoxes = 0
imgT, sT = render()
print("TightBoxes off:", T.format_stats(sT))
c.check(sT["NumberOfRegions"] < s6["NumberOfRegions"] and sT["NumberOfClusters"] > 0,
        "TightBoxes = 0 takes effect: regions %d -> %d (whole-edge activity grid), clusters %d"
        % (s6["NumberOfRegions"], sT["NumberOfRegions"], sT["NumberOfClusters"]))
c.image_equal("TightBoxes off vs Volume", imgT, ref4)
display.TightBoxes = 1
c.check(display.RegionSizeByCost == "Automatic" and display.CostModelNodeWeight == -1.0,
        "RegionSizeByCost is Automatic (on for hardware GL) and the node weight per GL by default"
        " (%s, %s)" % (display.RegionSizeByCost, display.CostModelNodeWeight))
c.check(display.CostModelEditInterval == 0.5,
        "CostModelEditInterval is 0.5 s by default (%s)" % display.CostModelEditInterval)
display.CostModelEditInterval = 0.0  # a choice on every edit, as before 2026-12-22
display.RegionSize = 0
display.RegionSizeByCost = "On"
display.CostModelNodeWeight = 1000.0  # node visits dominate: the largest candidate
imgC, sC = render()
print("RegionSizeByCost, node weight 1000:", T.format_stats(sC))
c.check(list(sC["EffectiveRegionSize"]) == [32, 32, 32],
        "RegionSizeByCost with node weight 1000 picks 32^3 (%s)" % (sC["EffectiveRegionSize"],))
c.image_equal("RegionSizeByCost vs Volume", imgC, ref4)
display.RegionSizeByCost = "Automatic"
display.CostModelNodeWeight = -1.0
display.CostModelEditInterval = 0.5
display.RegionSize = 16
display.IntervalsPerQuery = 4
img8, _ = render()
c.image_equal("IntervalsPerQuery 4 vs Volume", img8, ref4)
display.DiagnosticMode = "BVH Nodes Visited"
img9, _ = render()
mx, _, frac = T.diff(img9, ref4)
c.check(mx > 10, "DiagnosticMode takes effect: the heat map differs from the rendering (max |diff| %d)"
        % mx)
# The verification image: every sample taken, the positive-opacity ones
# skipping would drop counted; with scale 1 any one of them is white, on the
# black background nothing else is drawn. The samples image of the same
# scale shows that the diagnostic draws at all.
display.DiagnosticScale = 1.0
display.DiagnosticMode = "Samples Taken"
imgS, _ = render()
display.DiagnosticMode = "Missed Samples (Verification)"
imgM, _ = render()
display.DiagnosticMode = "Intervals Entered"
imgI, _ = render()
print("diagnostics, scale 1: samples %.1f%%, missed %.4f%%, intervals %.1f%% of pixels non-black"
      % (100 * T.nonblack(imgS), 100 * T.nonblack(imgM), 100 * T.nonblack(imgI)))
c.check(T.nonblack(imgS) > 0.05, "Samples Taken draws the rays (%.1f%% non-black)"
        % (100 * T.nonblack(imgS)))
c.check(T.nonblack(imgM) == 0.0, "Missed Samples is all black: no positive-opacity sample skipped"
        " (%.4f%% non-black)" % (100 * T.nonblack(imgM)))
c.check(T.nonblack(imgI) > 0.05, "Intervals Entered draws the rays that entered an interval"
        " (%.1f%% non-black)" % (100 * T.nonblack(imgI)))
display.DiagnosticScale = 64.0
display.DiagnosticMode = "Off"
img10, _ = render()
c.image_equal("DiagnosticMode back to Off vs Volume", img10, ref4)
display.EmptySpaceSkipping = 0
img7, s7 = render()
c.check(s7["SkippingActive"] == 0, "EmptySpaceSkipping=0 takes effect (%s)" % s7["SkippingStatus"])
c.image_equal("skipping off vs Volume", img7, ref4)

c.finish()

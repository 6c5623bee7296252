"""Run inside the ParaView GUI (paraview --script=GuiScreenshot.py): loads the
plugin, shows cthead.mha as 'BVH Volume', renders, and writes a marker file
so that TestGui.py can take a screenshot of the whole GUI (Properties panel
with 'BVH Volume' chosen and the BVH groups shown).
Environment: BVHV_PLUGIN, BVHV_DATA_DIR, BVHV_TEST_OUT."""
import os

from paraview import simple

out = os.environ.get("BVHV_TEST_OUT", ".")
os.makedirs(out, exist_ok=True)
lines = []
try:
    simple.LoadPlugin(os.environ["BVHV_PLUGIN"], remote=False, ns=None)
    reader = simple.OpenDataFile(os.path.join(os.environ["BVHV_DATA_DIR"], "cthead.mha"))
    simple.RenameSource("cthead.mha", reader)
    simple.SetActiveSource(reader)
    view = simple.GetActiveViewOrCreate("RenderView")
    display = simple.Show(reader, view)
    lines.append("available: %s" % display.GetProperty("Representation").Available)
    display.Representation = "BVH Volume"
    name = reader.PointData.keys()[0]
    simple.ColorBy(display, ("POINTS", name))
    lo, hi = reader.PointData[name].GetRange()
    pwf = simple.GetOpacityTransferFunction(name)
    a, b = lo + 0.15 * (hi - lo), lo + 0.25 * (hi - lo)
    pwf.Points = [lo, 0.0, 0.5, 0.0, a, 0.0, 0.5, 0.0, b, 0.8, 0.5, 0.0, hi, 0.8, 0.5, 0.0]
    simple.GetColorTransferFunction(name).ApplyPreset("Cool to Warm", True)
    view.ResetCamera()
    view.CameraPosition = [-300.0, -600.0, 250.0]
    view.CameraFocalPoint = [122.0, 122.0, 80.0]
    view.CameraViewUp = [0.0, 0.0, 1.0]
    view.ResetCamera()
    simple.Render(view)
    display.UpdatePropertyInformation()
    lines.append("representation: %s" % display.GetPropertyValue("Representation"))
    lines.append("skipping: %s (%s) regions %s active %s clusters %s rebuild_ms %s" % (
        display.SkippingActive, display.SkippingStatus, display.NumberOfRegions,
        display.NumberOfActiveRegions, display.NumberOfClusters, display.LastRebuildTime))
    simple.SaveScreenshot(os.path.join(out, "gui_renderview.png"), view)
    lines.append("ok")
except Exception as e:  # reported through the marker file
    lines.append("error: %r" % (e,))
with open(os.path.join(out, "gui_ready.txt"), "w") as f:
    f.write("\n".join(lines) + "\n")

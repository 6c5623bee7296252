#!/usr/bin/env python3
"""Interactive view of a real volume with bvhvolume.vtkBVHVolumeMapper.

    env PYTHONPATH=build/vtk92/python /usr/bin/python3 Examples/interactive.py \\
        [--volume data/ch2better.nii.gz] [--tf auto] [--blend composite]

Mouse: VTK's trackball camera. Keys:
    e      empty-space skipping on/off
    d      diagnostic mode: off -> BVH nodes per pixel -> samples per pixel
           (-> samples that read a positive opacity, where the mapper has it)
    + / -  shift the opacity ramp up / down by --tf-step (default 10%) of the
           scalar range (a TF edit: prints the mapper's rebuild counters and
           times; unchanged activity bits re-cluster nothing)
    r      region size 8 -> 16 -> 32 -> 8 (rebuilds the region grid)
    s      print the mapper's statistics
    q      quit
After each key the new frame time and the mapper's statistics are printed.

--offscreen-test (for CI, e.g. under xvfb-run): renders 3 frames, sends every
key above through the interactor's key path, prints the statistics, exits 0
(1 when a key raised, skipping never turned on, or the first frame with
skipping off differs from it with skipping on by more than 2/255).
"""
import argparse
import os
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import render_png as rp  # noqa: E402  (presets, reader, bvhvolume import)

import numpy as np  # noqa: E402

import vtkmodules.vtkInteractionStyle  # noqa: E402,F401
from vtkmodules.vtkCommonCore import vtkVersion  # noqa: E402
from vtkmodules.vtkInteractionStyle import vtkInteractorStyleTrackballCamera  # noqa: E402
from vtkmodules.vtkRenderingCore import (vtkRenderer, vtkRenderWindow,  # noqa: E402
                                         vtkRenderWindowInteractor, vtkVolume)

import bvhvolume  # noqa: E402

REGION_SIZES = (8, 16, 32)
DIAGNOSTICS = ("off", "BVH nodes per pixel", "samples per pixel",
               "samples with a positive opacity per pixel")


class Viewer:
    def __init__(self, args):
        self.args = args
        self.image = rp.read_volume(args.volume)
        self.preset = rp.auto_preset(args.volume) if args.tf == "auto" else args.tf
        self.range = self.image.GetPointData().GetScalars().GetRange()
        self.shift = 0.0  # opacity ramp shift, fraction of the scalar range
        self.region_index = -1  # -1: automatic until 'r' is pressed
        self.failures = 0

        self.prop, avg_range, _ = rp.make_property(self.image, self.preset, args.blend, args.shade)
        self.base_opacity = [self._node(i) for i in range(self.prop.GetScalarOpacity().GetSize())]
        self.mapper = bvhvolume.vtkBVHVolumeMapper()
        sample_distance = args.sample_distance or min(self.image.GetSpacing())
        rp.configure_mapper(self.mapper, self.image, args.blend, avg_range, sample_distance)
        self.mapper.SetEmptySpaceSkipping(True)
        dims, spacing = self.image.GetDimensions(), self.image.GetSpacing()
        half_diagonal = sum(((d - 1) * s) ** 2 for d, s in zip(dims, spacing)) ** 0.5 / sample_distance / 2.0
        self.diag_scales = (0.0, 256.0, half_diagonal, 32.0)
        # Mode 3 (useful samples) where this build of the mapper has it.
        self.diag_modes = 4 if hasattr(self.mapper, "DIAGNOSTIC_USEFUL_SAMPLES") else 3

        self.volume = vtkVolume()
        self.volume.SetMapper(self.mapper)
        self.volume.SetProperty(self.prop)
        self.renderer = vtkRenderer()
        self.renderer.SetBackground(0.1, 0.1, 0.12)
        self.renderer.AddVolume(self.volume)
        self.window = vtkRenderWindow()
        self.window.SetSize(args.size, args.size)
        self.window.SetMultiSamples(0)
        self.window.AddRenderer(self.renderer)
        rp.make_camera(self.renderer)

        self.interactor = vtkRenderWindowInteractor()
        self.interactor.SetRenderWindow(self.window)
        self.style = vtkInteractorStyleTrackballCamera()
        self.interactor.SetInteractorStyle(self.style)
        # An observer of CharEvent on the style replaces the style's own key
        # handling (whose 'e' would exit and 'r' reset the camera); keys we do
        # not use go back to it.
        self.style.AddObserver("CharEvent", self.on_char)
        self.update_title()

    # -- transfer function -------------------------------------------------
    def _node(self, i):
        node = [0.0] * 4
        self.prop.GetScalarOpacity().GetNodeValue(i, node)
        return node

    def apply_shift(self):
        """Moves every interior opacity node by shift * range (a TF edit)."""
        r0, r1 = self.range
        f = self.prop.GetScalarOpacity()
        f.RemoveAllPoints()
        last = len(self.base_opacity) - 1
        for i, (x, y, mid, sharp) in enumerate(self.base_opacity):
            if 0 < i < last:
                x = min(max(x + self.shift * (r1 - r0), r0), r1)
            f.AddPoint(x, y, mid, sharp)

    # -- actions -------------------------------------------------------------
    def act(self, key):
        m = self.mapper
        if key == "e":
            m.SetEmptySpaceSkipping(not m.GetEmptySpaceSkipping())
            what = "empty-space skipping %s" % ("on" if m.GetEmptySpaceSkipping() else "off")
        elif key == "d":
            mode = (m.GetDiagnosticMode() + 1) % self.diag_modes
            if mode:
                m.SetDiagnosticScale(self.args.diagnostic_scale or self.diag_scales[mode])
            m.SetDiagnosticMode(mode)
            what = "diagnostic mode %d (%s%s)" % (
                mode, DIAGNOSTICS[mode], ", scale %g" % m.GetDiagnosticScale() if mode else "")
        elif key in ("+", "-"):
            step = self.args.tf_step
            self.shift += step if key == "+" else -step
            self.apply_shift()
            f = self.prop.GetScalarOpacity()
            xs = [self._node(i)[0] for i in range(1, f.GetSize() - 1)]
            what = "opacity ramp shifted by %+.0f%% of the range: interior nodes at %s" % (
                100.0 * self.shift, ", ".join("%g" % x for x in xs))
        elif key == "r":
            self.region_index = (self.region_index + 1) % len(REGION_SIZES)
            m.SetRegionSize(REGION_SIZES[self.region_index])
            what = "region size %d" % REGION_SIZES[self.region_index]
        elif key == "s":
            what = "statistics"
        else:
            return False
        before = self.counters()
        ms = self.render()
        self.update_title()
        print("[%s] frame %.1f ms" % (what, ms))
        if key in ("+", "-", "r"):
            delta = [b - a for a, b in zip(before, self.counters())]
            print("    this edit ran: region grid +%d, activity +%d, clustering +%d, BVH +%d, "
                  "uploads +%d" % tuple(delta))
        self.print_stats(key in ("+", "-", "r"))
        return True

    def counters(self):
        m = self.mapper
        return (m.GetRegionGridBuilds(), m.GetActivityPasses(), m.GetClusteringPasses(),
                m.GetBVHBuilds(), m.GetBVHUploads())

    def on_char(self, style, _event):
        iren = self.interactor
        key = iren.GetKeyCode() or ""
        sym = iren.GetKeySym() or ""
        key = {"plus": "+", "KP_Add": "+", "equal": "+", "minus": "-", "KP_Subtract": "-"}.get(sym, key)
        if key == "=":
            key = "+"
        try:
            handled = self.act(key)
        except Exception as exc:  # an observer must not raise into VTK
            self.failures += 1
            print("key %r failed: %s: %s" % (key, type(exc).__name__, exc))
            return
        if not handled:
            style.OnChar()  # VTK's own keys: q quits, w wireframe, ...

    def send_key(self, key, keysym):
        """Presses a key through the interactor, as the keyboard would."""
        self.interactor.SetKeyEventInformation(0, 0, key, 0, keysym)
        self.interactor.InvokeEvent("KeyPressEvent")
        self.interactor.InvokeEvent("CharEvent")
        self.interactor.InvokeEvent("KeyReleaseEvent")

    # -- output --------------------------------------------------------------
    def render(self):
        t0 = time.perf_counter()
        self.window.Render()
        self.window.WaitForCompletion()
        return 1000.0 * (time.perf_counter() - t0)

    def update_title(self):
        m = self.mapper
        self.window.SetWindowName(
            "BVHVolume: ESS %s, region %s, diagnostic %d, ramp %+.0f%%  (e d + - r s q)" % (
                "on" if m.GetEmptySpaceSkipping() else "off",
                REGION_SIZES[self.region_index] if self.region_index >= 0 else "auto",
                m.GetDiagnosticMode(), 100.0 * self.shift))

    def print_stats(self, rebuild=True):
        for line in rp.mapper_stats(self.mapper):
            if rebuild or not line.startswith(("times", "passes")):
                print("    " + line)

    # -- runs ----------------------------------------------------------------
    def run(self):
        print(__doc__.split("Mouse:")[1].split("--offscreen-test")[0].rstrip())
        self.interactor.Initialize()
        print("first frame %.1f ms" % self.render())
        self.print_stats()
        self.interactor.Start()
        self.close()
        return 0

    def offscreen_test(self):
        self.interactor.Initialize()
        times = [self.render() for _ in range(3)]
        print("3 frames: %s ms" % ", ".join("%.1f" % t for t in times))
        self.print_stats()
        skipped = self.mapper.GetSkippingActive()
        # The same frame with skipping off must be the same image.
        with_ess, _ = rp.grab_window(self.window)
        self.mapper.SetEmptySpaceSkipping(False)
        self.render()
        without_ess, _ = rp.grab_window(self.window)
        self.mapper.SetEmptySpaceSkipping(True)
        self.render()
        diff = int(np.abs(with_ess.astype(np.int16) - without_ess.astype(np.int16)).max())
        print("skipping on vs off, same frame: max |pixel difference| %d (of 255)" % diff)
        if diff > 2:
            self.failures += 1
        keys = [("e", "e"), ("e", "e")] + [("d", "d")] * self.diag_modes + [
                ("+", "plus"), ("+", "plus"), ("+", "plus"), ("+", "plus"),
                ("-", "minus"), ("-", "minus"), ("-", "minus"), ("-", "minus"),
                ("r", "r"), ("r", "r"), ("r", "r"), ("s", "s")]
        for key, sym in keys:
            print("key '%s'" % key)
            self.send_key(key, sym)
            skipped = skipped or self.mapper.GetSkippingActive()
        ok = skipped and self.failures == 0
        print("offscreen test %s (skipping was %s, %d failure(s))" % (
            "OK" if ok else "FAILED", "on" if skipped else "never on", self.failures))
        self.close()
        return 0 if ok else 1

    def close(self):
        # No TerminateApp() here: Start() has returned (or never ran), and on
        # X it sends an event to the window, which after Finalize() is gone
        # (BadWindow aborts the process).
        self.mapper.ReleaseGraphicsResources(self.window)
        self.window.Finalize()


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                 formatter_class=argparse.RawDescriptionHelpFormatter,
                                 epilog=__doc__.split("\n\n", 2)[2])
    ap.add_argument("--volume", default=rp.DEFAULT_VOLUME, help="volume file (default %(default)s)")
    ap.add_argument("--size", type=int, default=768, help="window edge in pixels (default 768)")
    ap.add_argument("--blend", choices=rp.BLENDS, default="composite")
    ap.add_argument("--tf", choices=["auto"] + sorted(rp.PRESETS), default="auto")
    ap.add_argument("--shade", action="store_true")
    ap.add_argument("--sample-distance", type=float, default=0.0,
                    help="world units per step (default: the smallest voxel spacing)")
    ap.add_argument("--diagnostic-scale", type=float, default=0.0,
                    help="DiagnosticScale for 'd' (default 256 nodes / half the diagonal in samples)")
    ap.add_argument("--tf-step", type=float, default=0.10,
                    help="opacity ramp shift per +/- key, fraction of the scalar range (default 0.10)")
    ap.add_argument("--offscreen-test", action="store_true",
                    help="render 3 frames, apply every key programmatically, exit")
    args = ap.parse_args(argv)
    if args.offscreen_test:
        args.size = min(args.size, 256)
    try:
        viewer = Viewer(args)
    except ValueError as exc:
        print("error: %s" % exc, file=sys.stderr)
        return 2
    print("VTK %s; volume %s, tf %s, blend %s" % (
        vtkVersion.GetVTKVersion(), args.volume, viewer.preset, args.blend))
    if args.offscreen_test:
        viewer.window.SetOffScreenRendering(1)
        return viewer.offscreen_test()
    return viewer.run()


if __name__ == "__main__":
    sys.exit(main())

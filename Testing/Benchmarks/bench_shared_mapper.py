# SPDX-License-Identifier: BSD-3-Clause
"""One vtkBVHVolumeMapper shared by two vtkVolumes with different transfer
functions, against each volume with its own mapper: frame time side by side.

For each real volume: one offscreen window, one renderer holding four
vtkVolumes of the image, two of them (TF A and TF B) drawn by one shared
mapper and two (the same TFs, the same places) by a mapper each. The pairs
are shown in turn, one frame each, the camera turned 10 degrees after each
pair of frames, so both see the same machine load. TF B is TF A with its
points moved up by 3 * EDIT_SHIFT of the scalar range: the activity bits
differ. Printed per volume: the median frame time of each scene, their
ratio, the shared mapper's activity / clustering passes and node uploads
over the frames, and the max |pixel difference| between the scenes (the
images must be equal). `--stock` runs the same with VTK's
vtkOpenGLGPUVolumeRayCastMapper (no passes to count).

  PYTHONPATH=build/vtk92/python xvfb-run -a /usr/bin/python3 \\
      Testing/Benchmarks/bench_shared_mapper.py [--size 128] [--frames 15] [--volumes a,b] \\
      [--upsample 2] [--stock]
"""
import argparse
import os
import statistics
import sys
import time

from vtkmodules.vtkImagingCore import vtkImageResize
from vtkmodules.vtkRenderingCore import vtkVolume
import vtkmodules.vtkRenderingOpenGL2  # noqa: F401
from vtkmodules.vtkRenderingVolumeOpenGL2 import vtkOpenGLGPUVolumeRayCastMapper

import bvhvolume

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from bvhv_bench_lib.common import DATA, EDIT_SHIFT, VOLUMES  # noqa: E402
from bench_mapper import max_diff, offscreen, pixels, read, transfer  # noqa: E402


def render(window, volumes):
    """Renders `volumes` alone (shown for this frame only); returns the ms."""
    for v in volumes:
        v.VisibilityOn()
    t0 = time.perf_counter()
    window.Render()
    ms = 1e3 * (time.perf_counter() - t0)
    for v in volumes:
        v.VisibilityOff()
    return ms


def scene(image, size, props, kind):
    """The window and {"shared": (mappers, volumes), "own": (...)}; every
    volume hidden."""
    window, ren = offscreen(size)
    width = image.GetBounds()[1] - image.GetBounds()[0]

    def mapper():
        m = kind()
        m.SetInputData(image)
        m.SetAutoAdjustSampleDistances(0)
        return m

    shared = mapper()
    scenes = {"shared": ([shared, shared], []), "own": ([mapper(), mapper()], [])}
    for mappers, volumes in scenes.values():
        for i, (m, p) in enumerate(zip(mappers, props)):
            v = vtkVolume()
            v.SetMapper(m)
            v.SetProperty(p)
            v.SetPosition(1.1 * width * i, 0, 0)
            v.VisibilityOff()
            ren.AddVolume(v)
            volumes.append(v)
    b = list(image.GetBounds())
    b[1] += 1.1 * width
    ren.ResetCamera(b)
    ren.GetActiveCamera().Elevation(20)
    return window, ren, scenes


def run(name, args):
    fname, start, full, alpha = VOLUMES[name]
    image = read(os.path.join(DATA, fname))
    if args.upsample > 1:
        r = vtkImageResize()
        r.SetInputData(image)
        r.SetOutputDimensions(*[args.upsample * d for d in image.GetDimensions()])
        r.Update()
        image = r.GetOutput()
    lo, hi = image.GetScalarRange()
    props = [transfer(lo, hi, start, full, alpha),
             transfer(lo, hi, start + 3 * EDIT_SHIFT, full + 3 * EDIT_SHIFT, alpha)]
    kind = vtkOpenGLGPUVolumeRayCastMapper if args.stock else bvhvolume.vtkBVHVolumeMapper
    window, ren, scenes = scene(image, args.size, props, kind)
    times = {k: [] for k in scenes}
    last = {}
    for _, volumes in scenes.values():  # first frames: grids, textures, shaders
        render(window, volumes)
    shared = scenes["shared"][0][0]

    def counts():
        if args.stock:
            return (0, 0, 0)
        return (shared.GetActivityPasses(), shared.GetClusteringPasses(), shared.GetBVHUploads())

    before = counts()
    for f in range(args.frames):
        for k, (_, volumes) in scenes.items():
            times[k].append(render(window, volumes))
            last[k] = pixels(window, args.size)
        ren.GetActiveCamera().Azimuth(10)
    after = counts()
    med = {k: statistics.median(t) for k, t in times.items()}
    passes = "-" if args.stock else "/".join(str(a - b) for a, b in zip(after, before))
    status = "stock" if args.stock else ", ".join(
        m.GetSkippingStatus() for m in (shared,) + tuple(scenes["own"][0]))
    print("| %s %s | %d | %.2f | %.2f | %.2f | %s | %d | %s |" % (
        name, "x".join(map(str, image.GetDimensions())), args.frames, med["shared"], med["own"],
        med["shared"] / med["own"], passes, max_diff(last["shared"], last["own"]), status),
        flush=True)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--size", type=int, default=128)
    ap.add_argument("--frames", type=int, default=15)
    ap.add_argument("--volumes", default="stent,cthead,ch2better")
    ap.add_argument("--upsample", type=int, default=1,
                    help="resample each volume to this many times its dimensions (vtkImageResize)")
    ap.add_argument("--stock", action="store_true", help="VTK's GPU mapper instead of ours")
    args = ap.parse_args()
    print("| volume | frames | shared mapper ms (median) | own mappers ms | shared / own "
          "| shared: activity/clustering passes/uploads | max diff | skipping |")
    print("|---|---|---|---|---|---|---|---|")
    for name in args.volumes.split(","):
        if name not in VOLUMES:
            ap.error("unknown volume %r (one of %s)" % (name, ", ".join(VOLUMES)))
        run(name, args)


if __name__ == "__main__":
    main()

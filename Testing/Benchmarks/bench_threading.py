# SPDX-License-Identifier: BSD-3-Clause
"""What the mapper's Threading setting buys: its CPU passes on the core's own
threads (THREADING_AUTO where vtkSMPTools is Sequential) against vtkSMPTools
(THREADING_VTK_SMP), side by side in one run.

For each real volume (its "hide the background" TF from bvhv_bench), one
render window and two vtkBVHVolumeMappers, one with the automatic region
size and one with the cost model on (its choice runs every CPU pass for
four region sizes). Each repeat is an opacity edit (the TF's points move by
EDIT_SHIFT of the range, so the activity bits change) rendered by both, and
then a data edit (the image marked modified: the region grid is rebuilt);
the Threading mode alternates per repeat, so both modes see the same
machine load. Printed per volume and
mode: medians of the region grid pass, of the TF-edit rebuild (activity +
clustering + BVH) and of the cost model's choice, in ms, and whether both
modes built the same clusters and BVH nodes (they must: the passes are
deterministic).

  PYTHONPATH=build/vtk92/python xvfb-run -a /usr/bin/python3 \\
      Testing/Benchmarks/bench_threading.py [--size 256] [--repeats 10] [--volumes a,b]
"""
import argparse
import os
import statistics
import sys

from vtkmodules.vtkCommonCore import vtkSMPTools
import vtkmodules.vtkRenderingOpenGL2  # noqa: F401
import vtkmodules.vtkRenderingVolumeOpenGL2  # noqa: F401

import bvhvolume

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from bvhv_bench_lib.common import DATA, EDIT_SHIFT, VOLUMES  # noqa: E402
from bench_mapper import edit_scene, read, transfer  # noqa: E402

MODES = (("auto", bvhvolume.vtkBVHVolumeMapper.THREADING_AUTO),
         ("vtk_smp", bvhvolume.vtkBVHVolumeMapper.THREADING_VTK_SMP))


def run_volume(name, args):
    fname, start, full, alpha = VOLUMES[name]
    image = read(os.path.join(DATA, fname))
    lo, hi = image.GetScalarRange()
    # "plain": the automatic region size (its own grid pass, rebuild);
    # "cost": the cost model on (its choice). One shown at a time.
    window, pair = edit_scene(image, args.size, transfer(lo, hi, start, full, alpha))

    def render(cost, shift):
        m, v = pair[cost]
        v.SetProperty(transfer(lo, hi, start + shift, full + shift, alpha))
        v.VisibilityOn()
        window.Render()
        v.VisibilityOff()
        return m

    for cost in (False, True):
        render(cost, 0.0)
    times = {label: {"grid": [], "rebuild": [], "choice": [], "shape": set()}
             for label, _ in MODES}
    for i in range(2 * args.repeats):
        label, mode = MODES[i % 2]
        for m, _ in pair.values():
            m.SetThreading(mode)
        t = times[label]
        shift = EDIT_SHIFT if (i // 2) % 2 == 0 else 0.0
        m = render(False, shift)  # an opacity edit: activity, clusters, BVH
        t["rebuild"].append(m.GetLastActivityTime() + m.GetLastClusteringTime()
                            + m.GetLastBVHBuildTime())
        t["shape"].add((shift, m.GetEffectiveRegionSize()[0], m.GetNumberOfClusters(),
                        m.GetNumberOfBVHNodes()))
        t["choice"].append(render(True, shift).GetLastRegionChoiceTime())
        image.GetPointData().GetScalars().Modified()  # a data edit: the region grid again
        t["grid"].append(render(False, shift).GetLastRegionGridTime())
        render(True, shift)  # the cost model's grids too, so its next choice is an edit's
    same = times["auto"]["shape"] == times["vtk_smp"]["shape"]
    m = pair[False][0]
    m.SetThreading(MODES[0][1])
    rows = []
    for label, _ in MODES:
        t = times[label]
        rows.append("| %s | %s | %.1f | %.1f | %.1f | %s |" % (
            name, label, statistics.median(t["grid"]), statistics.median(t["rebuild"]),
            statistics.median(t["choice"]), "yes" if same else "NO"))
    return rows, m.GetThreadingDescription(), same


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--size", type=int, default=256)
    ap.add_argument("--repeats", type=int, default=10)
    ap.add_argument("--volumes", default="stent,cthead,lung1,frog,ch2better")
    args = ap.parse_args()
    if args.repeats < 1:
        ap.error("--repeats must be at least 1")
    for name in args.volumes.split(","):
        if name not in VOLUMES:
            ap.error("unknown volume %r (one of %s)" % (name, ", ".join(VOLUMES)))
    print("vtkSMPTools backend: %s (%d threads)" % (
        vtkSMPTools.GetBackend(), vtkSMPTools.GetEstimatedNumberOfThreads()))
    print("| volume | threading | grid ms | TF-edit rebuild ms | cost-model choice ms "
          "| same clusters and nodes |")
    print("|---|---|---|---|---|---|")
    all_same = True
    for name in args.volumes.split(","):
        rows, auto, same = run_volume(name, args)
        all_same = all_same and same
        print("\n".join(rows), flush=True)
    print("auto ran on: %s" % auto)
    return 0 if all_same else 1


if __name__ == "__main__":
    sys.exit(main())

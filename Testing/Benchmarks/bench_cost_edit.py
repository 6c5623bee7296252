# SPDX-License-Identifier: BSD-3-Clause
"""What an opacity edit costs with RegionSizeByCost on, against it off.

For each real volume (its "hide the background" TF from bvhv_bench), one
render window, one vtkBVHVolumeMapper: a first render, then EDITS opacity
edits, each moving the TF's points up or down by EDIT_SHIFT of the scalar
range (the activity bits change at every edit), each followed by one render.
The same edits run with the cost model off and on, alternating per edit on
two mappers of the same window, so both see the same machine load. Printed
per volume: the size the cost model chose, its first choice and the median
choice per edit (GetLastRegionChoiceTime), and the median time of an edit's
render with the cost model off and on (the edit's rebuild included).

  PYTHONPATH=build/vtk92/python xvfb-run -a /usr/bin/python3 \
      Testing/Benchmarks/bench_cost_edit.py [--size 256] [--edits 20] [--volumes a,b]
"""
import argparse
import os
import statistics
import sys
import time

import vtkmodules.vtkRenderingOpenGL2  # noqa: F401
import vtkmodules.vtkRenderingVolumeOpenGL2  # noqa: F401

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from bvhv_bench_lib.common import DATA, EDIT_SHIFT, VOLUMES  # noqa: E402
from bench_mapper import edit_scene, read, transfer  # noqa: E402


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--size", type=int, default=256)
    ap.add_argument("--edits", type=int, default=20)
    ap.add_argument("--volumes", default="stent,cthead,lung1,frog,ch2better")
    args = ap.parse_args()
    if args.edits < 2:
        ap.error("--edits must be at least 2")

    print("| volume | chosen | first choice ms | choice per edit ms (median) "
          "| edit + render ms, cost model off | on |")
    print("|---|---|---|---|---|---|")
    for name in args.volumes.split(","):
        if name not in VOLUMES:
            ap.error("unknown volume %r (one of %s)" % (name, ", ".join(VOLUMES)))
        fname, start, full, alpha = VOLUMES[name]
        image = read(os.path.join(DATA, fname))
        lo, hi = image.GetScalarRange()
        window, pair = edit_scene(image, args.size, transfer(lo, hi, start, full, alpha))
        runs = {cost: (m, v, [], []) for cost, (m, v) in pair.items()}
        for cost in (False, True):
            m, v, _, _ = runs[cost]
            v.VisibilityOn()
            window.Render()  # first render: the volume's grid and texture
            v.VisibilityOff()
        first = runs[True][0].GetLastRegionChoiceTime()
        for i in range(args.edits):
            shift = EDIT_SHIFT if i % 2 == 0 else 0.0
            for cost in (False, True):
                m, v, frames, choices = runs[cost]
                v.SetProperty(transfer(lo, hi, start + shift, full + shift, alpha))
                v.VisibilityOn()
                t = time.perf_counter()
                window.Render()
                frames.append((time.perf_counter() - t) * 1e3)
                v.VisibilityOff()
                choices.append(m.GetLastRegionChoiceTime())
        m_on = runs[True][0]
        print("| %s | %s | %.1f | %.1f | %.1f | %.1f |" % (
            name, "%d^3" % m_on.GetEffectiveRegionSize()[0], first, statistics.median(runs[True][3]),
            statistics.median(runs[False][2]), statistics.median(runs[True][2])), flush=True)


if __name__ == "__main__":
    main()

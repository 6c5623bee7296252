# SPDX-License-Identifier: BSD-3-Clause
"""bvhv_bench: the benchmark suite (issue 5): error against run time.

Renders real volumes over a fixed camera orbit with, side by side in one
process and interleaved view by view, VTK's stock GPU ray caster
(vtkOpenGLGPUVolumeRayCastMapper), VTK's CPU fixed-point ray caster
(vtkFixedPointVolumeRayCastMapper) and vtkBVHVolumeMapper with skipping off
and on (region sizes 8..128, both clusterings), across sample distances and
image sample distances. Per configuration it records the first-frame time,
the median and spread of the frame time, the rebuild after a transfer-function
edit (activity, clustering, BVH, upload), the exact samples taken / samples
that read a positive opacity / BVH nodes visited (the mapper's diagnostic
counts), the memory skipping holds, and the image error against a
high-quality reference (RMSE, PSNR, max abs, SSIM). It also runs the core
rebuild table (bvhv_core_table) on resampled grids up to 16.8 M regions.

Writes into --out: runs.csv and runs.json (every run), core.csv, summary.md,
plots/*.png, images/*.npz (small copies of the images for the image grid).

  # run (under Xvfb; one render window for the whole run)
  PYTHONPATH=build/vtk92/python xvfb-run -a -s "-screen 0 2100x2100x24" \\
      /usr/bin/python3 Testing/Benchmarks/bvhv_bench.py --quick --out /tmp/bq   # ~3 min
  ... bvhv_bench.py --out DIR      # full matrix (52 min on this 2-core VM, llvmpipe)
  # report only (no VTK needed): Markdown + plots again from CSV/JSON, e.g. a GPU run
  /usr/bin/python3 Testing/Benchmarks/bvhv_bench.py --report DIR

What is sampled how (full mode) is printed at the start and written into
summary.md.
"""
# The suite's parts live in bvhv_bench_lib/ beside this file: common.py
# (constants, paths, helpers), matrix.py (the groups of configurations),
# scene.py (volumes, TFs, mappers, the render window, references), sweep.py
# (the timed runs, the core table), results.py (CSV schema, runs.csv /
# runs.json / core.csv), report.py (summary.md) and plots.py.
import argparse
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
if HERE not in sys.path:
    sys.path.insert(0, HERE)  # bvhv_bench_lib, whatever the working directory

from bvhv_bench_lib.common import VOLUMES  # noqa: E402
from bvhv_bench_lib.report import report  # noqa: E402


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--out", default="bvhv_bench_out", help="output folder")
    ap.add_argument("--quick", action="store_true",
                    help="2 volumes, 512^2, 6 views, sample distances 1 and 0.5, region sizes 8 and 32 (minutes)")
    ap.add_argument("--tiny", action="store_true", help="smoke test: 1 volume, 2 views, tiny window")
    ap.add_argument("--report", metavar="DIR", help="only regenerate summary.md and plots from DIR's CSV/JSON")
    ap.add_argument("--volumes", help="comma-separated (%s; NAMEx2 = upsampled 2x per axis)" % ",".join(VOLUMES))
    ap.add_argument("--sizes", help="window sizes, comma-separated (full: 512,1024)")
    ap.add_argument("--big-sizes-volumes", default="cthead,stent,frog",
                    help="full mode: volumes also rendered at the larger window sizes")
    ap.add_argument("--groups", help="only these groups (main, sample-distance, region-size, tf-band, "
                    "tf-opaque, window-N)")
    ap.add_argument("--views", type=int, default=0, help="quick/tiny: views of the orbit")
    ap.add_argument("--ref-factor", type=float, default=8.0,
                    help="reference sample distance = finest tested / this (default 8)")
    ap.add_argument("--no-ref-check", dest="ref_check", action="store_false",
                    help="skip rendering the reference's first view with the stock mapper too")
    ap.add_argument("--resume", action="store_true", help="keep the groups already in OUT/runs.json")
    ap.add_argument("--no-fixed", action="store_true", help="leave out vtkFixedPointVolumeRayCastMapper")
    ap.add_argument("--no-core", action="store_true", help="leave out the core rebuild table")
    ap.add_argument("--core-table", help="path of bvhv_core_table (default build/vtk92/...)")
    ap.add_argument("--platform", default="llvmpipe", help="label of the platform in the CSV")
    args = ap.parse_args()
    if args.report:
        return report(args.report)
    if args.tiny:
        args.volumes = (args.volumes or "stent").split(",")
        args.sizes = [int(s) for s in (args.sizes or "96").split(",")]
        args.views = args.views or 2
        args.ref_factor = min(args.ref_factor, 4.0)
    elif args.quick:
        args.volumes = (args.volumes or "stent,cthead").split(",")
        args.sizes = [int(s) for s in (args.sizes or "512").split(",")]
        args.views = args.views or 6
    else:
        args.volumes = (args.volumes or "cthead,ch2better,frog,stent,lung1,ctheadx2").split(",")
        args.sizes = [int(s) for s in (args.sizes or "512,1024").split(",")]
    for v in args.volumes:
        if (v[:-2] if v.endswith("x2") else v) not in VOLUMES:
            ap.error("unknown volume %s" % v)
    os.makedirs(args.out, exist_ok=True)
    from bvhv_bench_lib.sweep import run_bench  # VTK: not needed for --report
    return run_bench(args)


if __name__ == "__main__":
    sys.exit(main())

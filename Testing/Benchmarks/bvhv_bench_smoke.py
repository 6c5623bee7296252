# SPDX-License-Identifier: BSD-3-Clause
"""CTest smoke test of the benchmark suite: runs bvhv_bench.py --tiny (one
volume, 2 views, a 96^2 window, about half a minute) into OUT and checks that
it wrote its files and that the numbers are sane:

- runs.csv, runs.json, core.csv, summary.md and the plots exist;
- vtkBVHVolumeMapper with skipping on and off has the same image error as the
  stock mapper at the same sample distance, and max |diff| 0 from it;
- skipping takes no more samples than the stock ray caster, and at least the
  samples that read a positive opacity;
- frame times are positive, errors finite (RMSE >= 0, SSIM in (0, 1]), and a
  finer sample distance is no worse than a coarser one for the stock mapper;
- the TF edit re-ran activity; the core table has rows.

Then it corrupts a copy of the CSV (skipping-on RMSE changed) and checks that
the checks catch it, so the test can fail.

  bvhv_bench_smoke.py OUT [--core-table PATH] [bench args...]
"""
import csv
import math
import os
import shutil
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))


def num(x):
    try:
        return float(x)
    except (TypeError, ValueError):
        return None


def check(out):
    errs = []
    for f in ("runs.csv", "runs.json", "core.csv", "summary.md", "plots/error_vs_time.png",
              "plots/rebuild_vs_regions.png", "plots/samples.png"):
        p = os.path.join(out, f)
        if not os.path.exists(p) or os.path.getsize(p) == 0:
            errs.append("missing or empty: %s" % f)
    if errs:
        return errs
    with open(os.path.join(out, "runs.csv")) as f:
        rows = list(csv.DictReader(f))
    if len(rows) < 5:
        errs.append("only %d runs" % len(rows))
    stock = {(r["group"], r["sd"], r["isd"]): r for r in rows if r["renderer"] == "stock"}
    for r in rows:
        name = "%s/%s" % (r["group"], r["config"])
        if not (num(r["median_ms"]) or 0) > 0 or not (num(r["first_ms"]) or 0) > 0:
            errs.append("%s: frame time not positive" % name)
        if r["rmse"] != "":
            rmse, ssim = num(r["rmse"]), num(r["ssim"])
            if rmse is None or not math.isfinite(rmse) or rmse < 0:
                errs.append("%s: RMSE %s" % (name, r["rmse"]))
            if ssim is None or not 0 < ssim <= 1:
                errs.append("%s: SSIM %s" % (name, r["ssim"]))
        if r["renderer"] != "bvh":
            continue
        s = stock.get((r["group"], r["sd"], r["isd"]))
        if s is None:
            continue
        if r["rmse"] != s["rmse"]:
            errs.append("%s: RMSE %s differs from the stock mapper's %s" % (name, r["rmse"], s["rmse"]))
        if r["maxdiff_vs_stock"] not in ("0", ""):
            errs.append("%s: max |diff| from stock %s" % (name, r["maxdiff_vs_stock"]))
        taken, st = num(r["samples_taken"]), num(s["samples_taken"])
        if taken is not None and st is not None:
            if r["ess"] == "1" and taken > st:
                errs.append("%s: %d samples taken > stock's %d" % (name, taken, st))
            if r["ess"] == "0" and taken != st:
                errs.append("%s: skipping off takes %d samples, stock %d" % (name, taken, st))
        useful = num(r["samples_useful"])
        if useful is not None and taken is not None and useful > taken:
            errs.append("%s: %d useful samples > %d taken" % (name, useful, taken))
        if r["ess"] == "1":
            if r["skipping"] != "1":
                errs.append("%s: skipping not active (%s)" % (name, r["status"]))
            if not (num(r["regions"]) or 0) > 0 or not (num(r["host_bytes"]) or 0) > 0:
                errs.append("%s: no regions / memory" % name)
            if r["edit_activity_ms"] == "":
                errs.append("%s: no TF-edit rebuild times" % name)
    # pairs ESS on/off at the same sample distance
    on = {(r["group"], r["sd"], r["isd"]): r for r in rows
          if r["renderer"] == "bvh" and r["ess"] == "1" and r["region_req"] == "0"}
    off = [r for r in rows if r["renderer"] == "bvh" and r["ess"] == "0"]
    if not off or not on:
        errs.append("no BVH runs with skipping on and off")
    for r in off:
        o = on.get((r["group"], r["sd"], r["isd"]))
        if o and o["rmse"] != r["rmse"]:
            errs.append("ESS on RMSE %s != ESS off RMSE %s at sd %s" % (o["rmse"], r["rmse"], r["sd"]))
    st = sorted((num(r["sd"]), num(r["rmse"])) for r in rows
                if r["renderer"] == "stock" and r["rmse"] != "" and num(r["isd"]) == 1)
    for (sd1, e1), (sd2, e2) in zip(st, st[1:]):
        if e1 > e2 + 1e-9:
            errs.append("stock: RMSE %.4f at sd %g > %.4f at sd %g" % (e1, sd1, e2, sd2))
    with open(os.path.join(out, "core.csv")) as f:
        if len(list(csv.DictReader(f))) < 1:
            errs.append("core table empty")
    return errs


def main():
    if len(sys.argv) < 2:
        print(__doc__)
        return 2
    out = sys.argv[1]
    shutil.rmtree(out, ignore_errors=True)
    cmd = [sys.executable, os.path.join(HERE, "bvhv_bench.py"), "--tiny", "--out", out] + sys.argv[2:]
    print(" ".join(cmd), flush=True)
    rc = subprocess.call(cmd)
    if rc != 0:
        print("FAIL: bvhv_bench.py exited %d" % rc)
        return 1
    errs = check(out)
    for e in errs:
        print("FAIL: " + e)
    if errs:
        return 1
    # the checks can fail: a copy with skipping-on's error changed must be caught
    bad = out + "_corrupt"
    shutil.rmtree(bad, ignore_errors=True)
    shutil.copytree(out, bad)
    with open(os.path.join(out, "runs.csv")) as f:
        rows = list(csv.DictReader(f))
        fields = list(rows[0].keys())
    for r in rows:
        if r["renderer"] == "bvh" and r["ess"] == "1" and r["rmse"]:
            r["rmse"] = "%.4f" % (float(r["rmse"]) + 0.5)
            break
    with open(os.path.join(bad, "runs.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=fields)
        w.writeheader()
        w.writerows(rows)
    caught = check(bad)
    shutil.rmtree(bad, ignore_errors=True)
    if not caught:
        print("FAIL: the checks did not catch a corrupted skipping-on RMSE")
        return 1
    print("checks catch a corrupted CSV (%s)" % caught[0])
    print("OK: %d runs checked in %s" % (len(rows), out))
    return 0


if __name__ == "__main__":
    sys.exit(main())

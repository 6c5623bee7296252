# SPDX-License-Identifier: BSD-3-Clause
"""bvhv_bench's report: summary.md (and the plots) from a run's results.

report(DIR) reads DIR's runs.json, or runs.csv (+ core.csv, meta.json) from a
GPU run, blanks what a run cannot have measured (the counts of a run whose
skipping turned itself off, BVH and upload times of an edit that
re-clustered nothing), adds each run's speedup over the stock run at the
same sample distances, draws the plots (plots.py) and writes summary.md:
what was sampled how, the main configuration, the sample-distance, TF and
window sweeps, the region sizes and clusterings, the core rebuild table
against the paper's, and the checks seen in the run (images equal to the
stock mapper's, no more samples than the stock ray caster). No VTK needed.
"""
import math
import os

from .common import EDIT_SHIFT, ORBIT, _hms, _ordered, log
from .plots import make_plots
from .results import load_results


def _stock_of(runs, r):
    """The stock run at r's sample distances: of r's group (rendered interleaved
    with it) if there is one, else of another group of the same volume, TF and
    window (then "main")."""
    same = [s for s in runs if s["renderer"] == "stock" and s["volume"] == r["volume"]
            and s["tf"] == r["tf"] and s["window"] == r["window"]]
    same.sort(key=lambda s: (s["group"] != r["group"], s["group"] != "main"))
    for s in same:
        if s["sd"] == r["sd"] and s["isd"] == r["isd"]:
            return s
    return None


def _geo(xs):
    xs = [x for x in xs if x and x > 0]
    return math.exp(sum(math.log(x) for x in xs) / len(xs)) if xs else float("nan")


def _f(v, fmt="%.1f"):
    return "" if v is None or v == "" else (fmt % v if isinstance(v, (int, float)) else str(v))


def _label(r):
    if r["renderer"] == "stock":
        return "stock GPU"
    if r["renderer"] == "fixed":
        return "fixed point (CPU)"
    if not r["ess"]:
        return "BVH, ESS off"
    reg = r.get("region_req") or "auto"
    s = "BVH, ESS on (r%s%s, %s)" % (reg, "" if r.get("region_req") else "=%s" % (r.get("region") or "?"),
                                     r.get("clustering") or "greedy")
    return s


def report(d):
    meta, runs, core = load_results(d)
    os.makedirs(os.path.join(d, "plots"), exist_ok=True)
    for r in runs:
        if r["renderer"] == "bvh" and r.get("ess") == 1 and r.get("skipping") == 0:
            # skipping turned itself off: no diagnostic image was drawn, the
            # "counts" of such a run (before the runner skipped them) are pixels
            r["samples_taken"] = r["samples_useful"] = r["nodes_visited"] = None
        if r.get("edit_reclustered") == 0:
            # the edit left the activity bits as they were: nothing was re-clustered,
            # so neither BVH nor upload ran (older runs kept the passes' last times)
            r["edit_bvh_ms"] = r["edit_upload_ms"] = 0.0
    for r in runs:
        s = _stock_of(runs, r)
        r["speedup"] = (s["median_ms"] / r["median_ms"]) if s and r.get("median_ms") else None
    plots = make_plots(d, meta, runs, core)
    md = summary_md(meta, runs, core, plots)
    with open(os.path.join(d, "summary.md"), "w") as f:
        f.write(md)
    log("report: %s/summary.md, %d plots" % (d, len(plots)))
    return 0


def summary_md(meta, runs, core, plots):
    L = []
    L.append("# bvhv_bench results (%s mode, %s)" % (meta.get("mode", "?"), meta.get("platform", "?")))
    L.append("")
    L.append("- date: %s; commit %s%s; VTK %s" % (meta.get("date", "?"), meta.get("commit", "?"),
                                                 " (working tree differed)" if meta.get("dirty") else "",
                                                 meta.get("vtk", "?")))
    L.append("- machine: %s, %s, %s cores; GL: %s (%s)" % (meta.get("os", "?"), meta.get("cpu", "?"),
                                                          meta.get("cores", "?"), meta.get("gl_renderer", "?"),
                                                          meta.get("gl_version", "?")))
    if meta.get("elapsed_s"):
        L.append("- run time: %s; command: `%s`" % (_hms(meta["elapsed_s"]), meta.get("command", "")))
    L.append("- camera: " + meta.get("orbit_note", "a %d-view orbit (10 degrees apart, 20 degrees elevation, "
             "camera reset to the volume); frame time = `Render()` + `WaitForCompletion()` (glFinish), every "
             "configuration of a group rendered at a view before the next view (interleaved); median and IQR "
             "over the group's views." % meta.get("orbit", ORBIT)) +
             " First frame = the first render after the mapper got its input (texture upload, shader build, "
             "region grid, activity, clustering, BVH, upload).")
    L.append("- error: against a reference rendered at 1/%s of the finest sample distance of the group "
             "(at most 0.25 voxel), image sample distance 1, no jitter, same camera and window; RGB over black; "
             "RMSE and max |diff| in 8-bit levels, PSNR in dB, SSIM (skimage, mean over the error views). "
             "The reference is rendered by vtkBVHVolumeMapper with skipping on, which is bit-identical to the "
             "stock mapper at the same settings; checked against the stock mapper on one view of the first "
             "reference of each volume (max |ours - stock| at the reference settings: %s)." % (meta.get("ref_factor", "?"),
                                           _checks(meta.get("reference_checks"))))
    L.append("- samples: exact per-frame totals from the mapper's diagnostic counts, first view of the group; "
             "the stock ray caster's samples are counted by vtkBVHVolumeMapper with skipping off (the stock "
             "shader); 'useful' = samples that read a positive opacity. TF edit: the opacity points move up "
             "by %g%% of the scalar range; one render; the mapper's last activity / clustering / BVH / upload "
             "times (clustering, BVH and upload 0 when the edit left the activity bits unchanged)." % (EDIT_SHIFT * 100))
    L.append("")
    if meta.get("groups"):
        L.append("## What was sampled how")
        L.append("")
        L.append("| group | volume | TF | window | views | error views | configurations |")
        L.append("|---|---|---|---|---|---|---|")
        for g in meta["groups"]:
            L.append("| %s | %s | %s | %d² | %d | %d | %s |" % (g["name"], g["volume"], g["tf"], g["window"],
                                                                len(g["views"]), len(g["error_views"]),
                                                                ", ".join(g["configs"])))
        L.append("")
    for p in plots:
        L.append("![%s](plots/%s)" % (p, p))
    L.append("")

    # headline
    main = [r for r in runs if r["group"] == "main"]
    vols = _ordered(r["volume"] for r in main)
    sp, spf = [], []
    L.append("## Main configuration (TF hides the background, sample distance 0.5 voxel)")
    L.append("")
    L.append("| volume | window | renderer | views | first ms | median ms | IQR ms | speedup vs stock | RMSE | PSNR dB | max abs | SSIM | = stock | samples taken | useful | nodes | active | clusters | ESS KiB |")
    L.append("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    for v in vols:
        rs = [r for r in main if r["volume"] == v and r["sd"] == 0.5 and r["isd"] == 1]
        fixed = next((r for r in rs if r["renderer"] == "fixed"), None)
        for r in rs:
            if r["renderer"] == "bvh" and r["ess"] and not r.get("region_req") and r.get("clustering") == "greedy":
                sp.append(r["speedup"])
                if fixed:
                    spf.append(fixed["median_ms"] / r["median_ms"])
            L.append(_row(r))
    L.append("")
    if sp:
        L.append("Geometric mean over %d volumes (main configuration): ESS on is **%.2fx** faster than the stock "
                 "GPU mapper%s." % (len(sp), _geo(sp), (" and **%.2fx** faster than the fixed-point CPU mapper"
                                                        % _geo(spf)) if spf else ""))
        L.append("")
    for match, title in ((lambda g: g == "sample-distance", "Sample distances and image sample distances"),
                         (lambda g: g == "tf-band", "Narrow-band TF"),
                         (lambda g: g == "tf-opaque", "All-opaque TF (skipping turns itself off)"),
                         (lambda g: g.startswith("window-"), "Larger windows")):
        rs = [r for r in runs if match(r["group"])]
        if not rs:
            continue
        L.append("## " + title)
        L.append("")
        L.append("| volume | window | renderer | sd | isd | views | first ms | median ms | IQR ms | speedup vs stock | RMSE | PSNR dB | max abs | SSIM | = stock | samples taken | useful | nodes | active | clusters | ESS KiB |")
        L.append("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|")
        for r in rs:
            L.append(_row(r, sd=True))
        L.append("")
    rs = [r for r in runs if r["renderer"] == "bvh" and r["ess"] and (r["group"] == "region-size" or (
        r["group"] == "main" and r.get("region_req")))]
    if rs:
        L.append("## Region sizes and clusterings (ESS on, sample distance 0.5 voxel)")
        L.append("")
        L.append("| volume | region | clustering | regions | active | clusters | BVH nodes | median ms | speedup vs stock | samples taken | first-frame grid+act+clu+bvh+up ms | TF edit: act+clu+bvh+up ms | edit frame ms | host KiB | GPU KiB |")
        L.append("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|")
        for r in rs:
            L.append("| %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s |" % (
                r["volume"], r.get("region"), r.get("clustering"), _f(r.get("regions"), "%d"),
                _pct(r), _f(r.get("clusters"), "%d"), _f(r.get("bvh_nodes"), "%d"), _f(r["median_ms"]),
                _f(r["speedup"], "%.2fx"), _mega(r.get("samples_taken")),
                "+".join(_f(r.get(k), "%.2f") for k in ("grid_ms", "build_activity_ms", "build_clustering_ms",
                                                         "build_bvh_ms", "build_upload_ms")),
                "+".join(_f(r.get(k), "%.2f") for k in ("edit_activity_ms", "edit_clustering_ms", "edit_bvh_ms",
                                                         "edit_upload_ms")),
                _f(r.get("edit_frame_ms")), _f(_kib(r.get("host_bytes")), "%.0f"), _f(_kib(r.get("gpu_bytes")), "%.0f")))
        L.append("")
    if core:
        L.append("## Rebuild cost against region count (core, bvhv_core_table, ch2better and grids resampled from it)")
        L.append("")
        L.append("| grid | region | regions | active | T_act ms | SAT clusters | T_SAT ms | greedy clusters | T_greedy ms | BVH nodes | T_bvh ms | greedy total ms |")
        L.append("|---|---|---|---|---|---|---|---|---|---|---|---|")
        for c in core:
            L.append("| %s | %d | {:,} | {:,} | %.3f | {:,} | %.2f | {:,} | %.2f | {:,} | %.2f | %.2f |".format(
                c["regions"], c["active"], c["sat_clusters"], c["greedy_clusters"], c["bvh_nodes"])
                % (c["grid"], c["region"], c["act_ms"], c["sat_ms"], c["greedy_ms"], c["bvh_ms"], c["greedy_total_ms"]))
        L.append("")
        L.append("The paper (Xeon E5-1620 v2 + RTX 2080), Supernova at 16,777,216 regions: T_tf 27.68 ms + "
                 "T_cluster 1090.02 ms; Flower at 2,097,152 regions: 7.48 + 112.46 ms.")
        L.append("")
    # invariants seen in this run
    bad = []
    for r in runs:
        if r["renderer"] == "bvh" and r.get("maxdiff_vs_stock") not in (None, "", 0):
            bad.append("%s %s %s: max |diff| vs stock %s" % (r["volume"], r["group"], r["config"], r["maxdiff_vs_stock"]))
    L.append("## Checks")
    L.append("")
    n = sum(1 for r in runs if r["renderer"] == "bvh" and r.get("maxdiff_vs_stock") not in (None, ""))
    L.append("- vtkBVHVolumeMapper images equal to the stock mapper's at the same settings: %d of %d compared runs%s"
             % (n - len(bad), n, (" — differ: " + "; ".join(bad)) if bad else " (max |diff| 0 on every error view)."))
    more = [r for r in runs if r["renderer"] == "bvh" and r["ess"] and r.get("samples_taken") not in (None, "")
            and _stock_of(runs, r) and _stock_of(runs, r).get("samples_taken") not in (None, "")
            and r["samples_taken"] > _stock_of(runs, r)["samples_taken"]]
    L.append("- runs where ESS on took more samples than the stock ray caster: %d." % len(more))
    L.append("")
    return "\n".join(L) + "\n"


def _checks(c):
    if not c:
        return "not checked"
    vals = [v for v in c.values() if v is not None]
    return ("max %d over %d references" % (max(vals), len(vals))) if vals else "not checked"


def _pct(r):
    if not r.get("regions"):
        return ""
    return "%.1f%%" % (100.0 * r["active"] / r["regions"])


def _mega(v):
    return "" if v in (None, "") else "%.3g M" % (v / 1e6)


def _kib(v):
    return None if v in (None, "") else v / 1024.0


def _row(r, sd=False):
    cells = [r["volume"], "%d²" % r["window"], _label(r)]
    if sd:
        cells += [_f(r["sd"], "%g"), _f(r["isd"], "%g")]
    ess_kib = None
    if r.get("host_bytes") not in (None, ""):
        ess_kib = (r["host_bytes"] + (r.get("gpu_bytes") or 0)) / 1024.0
    eq = r.get("maxdiff_vs_stock")
    cells += [_f(r["views"], "%d"), _f(r["first_ms"], "%.0f"), _f(r["median_ms"]),
              "%s–%s" % (_f(r["p25_ms"]), _f(r["p75_ms"])), _f(r["speedup"], "%.2fx"),
              _f(r.get("rmse"), "%.3f"), _f(r.get("psnr"), "%.2f"), _f(r.get("maxabs"), "%d"),
              _f(r.get("ssim"), "%.4f"), ("yes" if eq == 0 else ("max %s" % eq)) if eq not in (None, "") else "",
              _mega(r.get("samples_taken")), _mega(r.get("samples_useful")), _mega(r.get("nodes_visited")),
              _pct(r), _f(r.get("clusters"), "%d"), _f(ess_kib, "%.0f")]
    return "| " + " | ".join(str(c) for c in cells) + " |"

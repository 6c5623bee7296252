# SPDX-License-Identifier: BSD-3-Clause
"""bvhv_bench's timed sweep: every group rendered, measured and written out.

run_bench() renders the matrix (matrix.py) group by group in one render
window (scene.py). Per group: the reference images (if the group measures
error), then its configurations side by side in one renderer, one visible at
a time: the first frame of each (set-up included: texture upload, shader,
region grid, activity, clustering, BVH, upload), then the orbit interleaved
(every configuration at a view before the next view), the exact diagnostic
counts on the first view (samples taken, samples that read a positive
opacity, BVH nodes visited; the stock ray caster's samples counted by
vtkBVHVolumeMapper with skipping off, which runs the stock shader), then a TF
edit (the opacity points move up by EDIT_SHIFT; one render; the mapper's pass
times). One CSV row per configuration (results.FIELDS); runs.csv and
runs.json are rewritten after every group, so a partial run is usable
(--resume keeps its finished groups); small copies of the first view's
images go into images/*.npz for the image grid. Then run_core() runs the
core rebuild table (bvhv_core_table) and the report is written.

Imports VTK and bvhvolume (through scene.py): --report does not load this
module.
"""
import datetime
import json
import os
import platform
import re
import statistics
import subprocess
import sys
import time

import numpy as np
from vtkmodules.vtkCommonCore import vtkVersion
from vtkmodules.vtkRenderingCore import vtkVolume

from .common import DATA, EDIT_SHIFT, ORBIT, REPO, VOLUMES, _cpu_name, _git, _hms, _os_name, _r, log
from .matrix import build_matrix, config, group_cost
from .report import report
from .results import FIELDS, write_runs
from .scene import Scene, errors, make_mapper, make_property, opacity_points, solo


def run_bench(args):
    out = args.out
    os.makedirs(os.path.join(out, "images"), exist_ok=True)
    groups = build_matrix(args)
    if args.groups:
        keep = args.groups.split(",")
        groups = [g for g in groups if g["name"] in keep]
    total_cost = sum(group_cost(g) for g in groups)
    nconf = sum(len(g["configs"]) for g in groups)

    scene = Scene(args)
    window, renderer = scene.window, scene.renderer
    gl = window.ReportCapabilities()
    gl_renderer = re.search(r"OpenGL renderer string:\s*(.*)", gl)
    gl_version = re.search(r"OpenGL version string:\s*(.*)", gl)
    meta = {
        "date": datetime.datetime.utcnow().strftime("%Y-%m-%d %H:%M UTC"),
        "mode": "tiny" if args.tiny else ("quick" if args.quick else "full"),
        "platform": args.platform,
        "host": platform.node(), "os": _os_name(), "cpu": _cpu_name(),
        "cores": os.cpu_count(),
        "gl_renderer": gl_renderer.group(1).strip() if gl_renderer else "?",
        "gl_version": gl_version.group(1).strip() if gl_version else "?",
        "vtk": vtkVersion.GetVTKVersion(),
        "commit": _git("rev-parse", "--short", "HEAD"),
        "dirty": bool(_git("status", "--porcelain", "--untracked-files=no")),
        "command": " ".join(sys.argv),
        "orbit": ORBIT, "ref_factor": args.ref_factor,
        "groups": [{k: (g[k] if k != "configs" else [c["config"] for c in g["configs"]])
                    for k in ("name", "volume", "tf", "window", "views", "error_views", "configs")}
                   for g in groups],
    }
    meta["device"] = meta["gl_renderer"]
    log("bvhv_bench %s: %d groups, %d configurations; %s; VTK %s; commit %s%s"
        % (meta["mode"], len(groups), nconf, meta["gl_renderer"], meta["vtk"], meta["commit"],
           " (dirty)" if meta["dirty"] else ""))
    for i, g in enumerate(groups):
        log("  group %d: %s %s tf=%s %d^2, %d views (%d for error): %s"
            % (i + 1, g["volume"], g["name"], g["tf"], g["window"], len(g["views"]),
               len(g["error_views"]), ", ".join(c["config"] for c in g["configs"])))

    rows = []
    done = set()
    if args.resume and os.path.exists(os.path.join(out, "runs.json")):
        # keep the groups a previous (interrupted) run finished
        with open(os.path.join(out, "runs.json")) as f:
            rows = json.load(f)["runs"]
        done = {(r["volume"], r["group"], r["tf"], r["window"]) for r in rows}
        log("resume: %d runs of %d groups kept from %s/runs.json" % (len(rows), len(done), out))
    done_cost = 0.0
    t_start = time.perf_counter()
    ci = 0
    for gi, g in enumerate(groups):
        vname, tf, size = g["volume"], g["tf"], g["window"]
        if (vname, g["name"], tf, size) in done:
            done_cost += group_cost(g)
            ci += len(g["configs"])
            continue
        base = vname[:-2] if vname.endswith("x2") else vname
        spec = VOLUMES[base]
        image = scene.load(vname)
        lo, hi = image.GetScalarRange()
        dims = "x".join(str(d) for d in image.GetDimensions())
        elapsed = time.perf_counter() - t_start
        eta = elapsed / done_cost * (total_cost - done_cost) if done_cost > 0 else float("nan")
        log("[group %d/%d, configs %d..%d of %d] %s %s tf=%s %d^2 %s: %d configs x %d views; "
            "elapsed %s, ETA %s" % (gi + 1, len(groups), ci + 1, ci + len(g["configs"]), nconf, vname,
                                    g["name"], tf, size, dims, len(g["configs"]), len(g["views"]),
                                    _hms(elapsed), _hms(eta)))
        finest = min(c["sd"] for c in g["configs"])
        if args.quick or args.tiny:
            finest = 0.25 if not args.tiny else 0.5
        else:
            finest = min(finest, 0.25)
        ref = scene.reference(vname, tf, size, g["error_views"], image, lo, hi, spec, finest) \
            if g["error_views"] else None

        bounds = scene.setup_camera(image, size)
        entries = []
        for cf in g["configs"]:
            m = make_mapper(cf, image)
            prop = make_property(tf, lo, hi, spec)
            vol = vtkVolume()
            vol.SetMapper(m)
            vol.SetProperty(prop)
            vol.SetVisibility(0)
            renderer.AddVolume(vol)
            entries.append({"cf": cf, "m": m, "vol": vol, "prop": prop, "times": [], "imgs": {}})
        vols = [e["vol"] for e in entries]
        # first frame: set-up included (texture upload, shader, region grid, BVH)
        scene.set_view(bounds, g["views"][0])
        for e in entries:
            solo(vols, e["vol"])
            e["first"] = scene.render()
            m = e["m"]
            if e["cf"]["renderer"] == "bvh" and e["cf"]["ess"]:
                e["build"] = (m.GetLastRegionGridTime(), m.GetLastActivityTime(), m.GetLastClusteringTime(),
                              m.GetLastBVHBuildTime(), m.GetLastUploadTime())
        # the orbit, interleaved: every configuration at a view before the next view
        for k, view in enumerate(g["views"]):
            scene.set_view(bounds, view)
            for e in entries:
                solo(vols, e["vol"])
                e["times"].append(scene.render())
                if view in g["error_views"]:
                    e["imgs"][view] = scene.pixels(size)[..., :3].copy()
            if (k + 1) % 6 == 0 or k + 1 == len(g["views"]):
                log("    view %d/%d done (%s elapsed)" % (k + 1, len(g["views"]), _hms(time.perf_counter() - t_start)))
        # diagnostic counts, first view
        v0 = g["views"][0]
        scene.set_view(bounds, v0)
        stock_counts = {}
        for e in entries:
            cf, m = e["cf"], e["m"]
            if not g.get("counts") or cf["renderer"] == "fixed" or cf["isd"] != 1:
                continue  # (with ImageSampleDistance != 1 the count image is scaled up, filtered: not exact)
            solo(vols, e["vol"])
            key = (cf["sd"], cf["isd"])
            if cf["renderer"] == "stock":
                # the stock ray caster's samples: our mapper with skipping off
                # runs the stock shader and counts them
                cm = make_mapper(config("bvh", sd=cf["sd"], isd=cf["isd"], ess=False), image)
                e["vol"].SetMapper(cm)
                e["samples"] = scene.count_image(e["vol"], cm, 2, size)
                stock_counts[key] = e["samples"]
                e["vol"].SetMapper(m)
                cm.ReleaseGraphicsResources(window)
                continue
            if cf["ess"] and not m.GetSkippingActive():
                continue  # skipping turned itself off: no diagnostic image to count
            e["samples"] = scene.count_image(e["vol"], m, 2, size)
            if cf["ess"]:
                if m.GetSkippingActive():
                    e["useful"] = scene.count_image(e["vol"], m, 3, size)
                    e["nodes"] = scene.count_image(e["vol"], m, 1, size)
                else:
                    e["useful"] = None
        # TF edit: move the opacity points, render once, read the pass times
        if g.get("rebuild"):
            for e in entries:
                cf, m = e["cf"], e["m"]
                if cf["renderer"] != "bvh" or not cf["ess"]:
                    continue
                solo(vols, e["vol"])
                passes = m.GetClusteringPasses()
                builds, uploads = m.GetBVHBuilds(), m.GetBVHUploads()
                o = e["prop"].GetScalarOpacity()
                o.RemoveAllPoints()
                for x, y in opacity_points(tf, lo, hi, spec, shift=EDIT_SHIFT):
                    o.AddPoint(x, y)
                e["edit_frame"] = scene.render()
                # a pass that did not run keeps its last time: 0 then
                e["edit"] = (m.GetLastActivityTime(), m.GetLastClusteringTime(),
                             m.GetLastBVHBuildTime() if m.GetBVHBuilds() > builds else 0.0,
                             m.GetLastUploadTime() if m.GetBVHUploads() > uploads else 0.0,
                             m.GetClusteringPasses() - passes)
        # rows
        stock_imgs = {(e["cf"]["sd"], e["cf"]["isd"]): e["imgs"] for e in entries if e["cf"]["renderer"] == "stock"}
        for e in entries:
            cf, m = e["cf"], e["m"]
            t = sorted(e["times"])
            q = statistics.quantiles(t, n=4, method="inclusive") if len(t) >= 2 else [t[0], t[0], t[0]]
            row = {f: "" for f in FIELDS}
            row.update(platform=args.platform, device=meta["device"], group=g["name"], volume=vname,
                       dims=dims, tf=tf, window=size, views=len(t), error_views=len(e["imgs"]),
                       first_ms=_r(e["first"]), median_ms=_r(statistics.median(t)), p25_ms=_r(q[0]),
                       p75_ms=_r(q[2]), min_ms=_r(t[0]), max_ms=_r(t[-1]))
            row.update({k: cf[k] for k in ("renderer", "config", "ess", "region_req", "clustering", "sd", "isd")})
            if ref is not None and e["imgs"]:
                rmse, psnr, mx, ssim = errors(e["imgs"], ref["img"])
                row.update(rmse=_r(rmse, 4), psnr=_r(psnr, 3), maxabs=mx, ssim=_r(ssim, 5), ref_sd=_r(ref["sd"], 5))
                si = stock_imgs.get((cf["sd"], cf["isd"]))
                if si and cf["renderer"] != "stock":
                    row["maxdiff_vs_stock"] = max(int(np.abs(si[v].astype(int) - e["imgs"][v].astype(int)).max())
                                                  for v in e["imgs"])
                elif si:
                    row["maxdiff_vs_stock"] = 0
            if "samples" in e:
                row["samples_taken"] = int(e["samples"].sum())
            if e.get("useful") is not None:
                row["samples_useful"] = int(e["useful"].sum())
                row["nodes_visited"] = int(e["nodes"].sum())
            if cf["renderer"] == "bvh":
                row.update(skipping=int(m.GetSkippingActive()), status=m.GetSkippingStatus(),
                           host_bytes=m.GetHostMemoryBytes(), gpu_bytes=m.GetGPUMemoryBytes())
                if cf["ess"]:
                    row.update(region=m.GetEffectiveRegionSize()[0], regions=m.GetNumberOfRegions(),
                               active=m.GetNumberOfActiveRegions(), clusters=m.GetNumberOfClusters(),
                               bvh_nodes=m.GetNumberOfBVHNodes())
                    if "build" in e:
                        b = e["build"]
                        row.update(grid_ms=_r(b[0], 3), build_activity_ms=_r(b[1], 3),
                                   build_clustering_ms=_r(b[2], 3), build_bvh_ms=_r(b[3], 3),
                                   build_upload_ms=_r(b[4], 3))
                    if "edit" in e:
                        a = e["edit"]
                        row.update(edit_frame_ms=_r(e["edit_frame"]), edit_activity_ms=_r(a[0], 3),
                                   edit_clustering_ms=_r(a[1], 3) if a[4] else 0.0,
                                   edit_bvh_ms=_r(a[2], 3), edit_upload_ms=_r(a[3], 3), edit_reclustered=a[4])
            rows.append(row)
            log("    %-28s first %7.0f  median %7.1f ms (IQR %.1f..%.1f)%s%s%s"
                % (cf["config"], e["first"], statistics.median(t), q[0], q[2],
                   "  RMSE %.3f SSIM %.4f" % (float(row["rmse"]), float(row["ssim"])) if row["rmse"] != "" else "",
                   "  samples %.2fM" % (row["samples_taken"] / 1e6) if row["samples_taken"] != "" else "",
                   "  edit %s+%s+%s+%s ms" % (row["edit_activity_ms"], row["edit_clustering_ms"],
                                              row["edit_bvh_ms"], row["edit_upload_ms"])
                   if row["edit_activity_ms"] != "" else ""))
        # images for the grid (small copies)
        if g.get("images") and ref is not None:
            v = g["error_views"][0]
            store = {"reference": ref["img"][v]}
            for e in entries:
                cf = e["cf"]
                if cf["sd"] != 0.5 or cf["isd"] != 1 or v not in e["imgs"]:
                    continue
                if cf["renderer"] in ("stock", "fixed"):
                    store[cf["renderer"]] = e["imgs"][v]
                elif cf["ess"] and cf["region_req"] == 0 and cf["clustering"] == "greedy":
                    store["bvh"] = e["imgs"][v]
                    if "samples" in e:
                        store["samples_bvh"] = e["samples"].astype(np.uint32)
                    if e.get("useful") is not None:
                        store["samples_useful"] = e["useful"].astype(np.uint32)
                        store["nodes_bvh"] = e["nodes"].astype(np.uint32)
                elif cf["renderer"] == "stock":
                    pass
            for e in entries:
                if e["cf"]["renderer"] == "stock" and "samples" in e and e["cf"]["sd"] == 0.5:
                    store["samples_stock"] = e["samples"].astype(np.uint32)
            step = max(1, size // 256)
            small = {k: a[::step, ::step] for k, a in store.items()}
            np.savez_compressed(os.path.join(out, "images", "%s_%s_%d.npz" % (vname, tf, size)), **small)
        for e in entries:
            e["m"].ReleaseGraphicsResources(window)
        renderer.RemoveAllViewProps()
        entries.clear()
        done_cost += group_cost(g)
        ci += len(g["configs"])
        write_runs(out, rows, meta)  # after every group: a partial run is usable

    meta["elapsed_s"] = round(time.perf_counter() - t_start, 1)
    meta["reference_checks"] = {"%s/%s/%d" % k: v["check"] for k, v in scene.refs.items() if v["check"] is not None}
    core = []
    if not args.no_core:
        core = run_core(args)
    write_runs(out, rows, meta, core)
    meta["elapsed_s"] = round(time.perf_counter() - t_start, 1)
    write_runs(out, rows, meta, core)
    log("rendering and core table done in %s" % _hms(meta["elapsed_s"]))
    report(out)
    return 0


def run_core(args):
    """bvhv_core_table on ch2better and on grids resampled from it."""
    exe = args.core_table or os.path.join(REPO, "build", "vtk92", "Testing", "Benchmarks", "bvhv_core_table")
    if not os.path.exists(exe):
        log("no %s: core table skipped" % exe)
        return []
    if args.tiny:
        runs = [("ch2better", ["--sizes", "32,16", "--repeats", "1"])]
    elif args.quick:
        runs = [("ch2better", ["--sizes", "64,32,16,8", "--repeats", "3"])]
    else:
        runs = [("ch2better", ["--sizes", "128,64,32,16,8", "--repeats", "5"]),
                ("1024^3", ["--resample", "1024", "--sizes", "64,32,16,8", "--repeats", "3"]),
                ("2048^3", ["--resample", "2048", "--sizes", "16,8", "--repeats", "3"])]
    rows = []
    for grid, extra in runs:
        cmd = [exe, "--volume", "ch2better"] + extra
        log("core table: %s" % " ".join(cmd))
        t = time.perf_counter()
        env = dict(os.environ, BVHV_DATA_DIR=DATA)
        out = subprocess.run(cmd, capture_output=True, text=True, env=env)
        log("    %.0f s, exit %d" % (time.perf_counter() - t, out.returncode))
        for line in out.stdout.splitlines():
            cells = [c.strip() for c in line.strip().strip("|").split("|")]
            if len(cells) < 12 or not cells[0].isdigit():
                continue
            num = lambda s: float(s.split()[0].replace(",", ""))  # noqa: E731
            rows.append(dict(platform=args.platform, grid=grid, region=int(cells[0]), regions=int(num(cells[1])),
                             active=int(num(cells[2])), act_ms=num(cells[3]), sat_clusters=int(num(cells[4])),
                             sat_ms=num(cells[5]), greedy_clusters=int(num(cells[6])), greedy_ms=num(cells[7]),
                             bvh_nodes=int(num(cells[8])), bvh_ms=num(cells[9]), greedy_total_ms=num(cells[10]),
                             grid_build_ms=num(cells[11])))
            log("    " + line)
    return rows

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
import argparse
import csv
import datetime
import json
import math
import os
import platform
import re
import statistics
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.normpath(os.path.join(HERE, "..", ".."))
DATA = os.environ.get("BVHV_DATA_DIR", os.path.join(REPO, "data"))

# Volume file and its "hide the background" TF: zero up to `start` (fraction
# of the scalar range), ramp to `alpha` at `full`, flat to the top
# (bench_mapper.py's, chosen by eye). "band": a tent of half-width BAND_HALF
# around `full` (one tissue / material). "opaque": 0.5 everywhere above the
# minimum (every region active: skipping turns itself off).
VOLUMES = {
    "ch2better": ("ch2better.nii.gz", 0.35, 0.60, 0.10),
    "mni152": ("mni152_2009a.nii.gz", 0.30, 0.60, 0.10),
    "inia19": ("inia19-t1-brain.nii.gz", 0.30, 0.60, 0.10),
    "cthead": ("cthead.mha", 0.45, 0.60, 0.15),
    "frog": ("frog.mha", 0.10, 0.30, 0.10),
    "lung1": ("lung1_image.nrrd", 0.42, 0.55, 0.10),
    "stent": ("stent.mha", 0.40, 0.60, 0.15),
}
BAND_HALF = 0.04
BAND_ALPHA = 0.4
EDIT_SHIFT = 0.03  # TF edit: the TF's points move up by 3% of the scalar range
ORBIT = 36          # the orbit: 36 views, 10 degrees apart, 20 degrees elevation

# Paper figures (Ganter & Manzke, HPG 2019; Xeon E5-1620 v2 + RTX 2080), from
# /work/shared/DESIGN.md: regions, T_tf ms, T_cluster ms.
PAPER = {
    "Flower 1024^3": [(512, 0.01, 0.05), (4096, 0.08, 0.37), (32768, 0.73, 1.89),
                      (262144, 1.58, 17.63), (2097152, 7.48, 112.46)],
    "Supernova 2048^3": [(4096, 0.03, 0.08), (32768, 0.14, 1.67), (262144, 0.60, 13.00),
                         (2097152, 5.98, 107.33), (16777216, 27.68, 1090.02)],
}

FIELDS = [
    "platform", "device", "group", "volume", "dims", "tf", "window", "renderer", "config",
    "ess", "region_req", "region", "clustering", "sd", "isd", "views", "error_views", "ref_sd",
    "first_ms", "median_ms", "p25_ms", "p75_ms", "min_ms", "max_ms",
    "rmse", "psnr", "maxabs", "ssim", "maxdiff_vs_stock",
    "samples_taken", "samples_useful", "nodes_visited",
    "skipping", "status", "regions", "active", "clusters", "bvh_nodes",
    "grid_ms", "build_activity_ms", "build_clustering_ms", "build_bvh_ms", "build_upload_ms",
    "edit_frame_ms", "edit_activity_ms", "edit_clustering_ms", "edit_bvh_ms", "edit_upload_ms",
    "edit_reclustered", "host_bytes", "gpu_bytes",
]
CORE_FIELDS = ["platform", "grid", "region", "regions", "active", "act_ms", "sat_clusters",
               "sat_ms", "greedy_clusters", "greedy_ms", "bvh_nodes", "bvh_ms", "greedy_total_ms",
               "grid_build_ms"]


def log(msg):
    print(msg, flush=True)


# =============================================================== matrix ====

def config(renderer, sd=0.5, isd=1.0, ess=None, region=0, clustering="greedy"):
    if renderer == "bvh" and ess is None:
        ess = True
    c = {"renderer": renderer, "sd": sd, "isd": isd, "ess": int(bool(ess)) if renderer == "bvh" else "",
         "region_req": region if renderer == "bvh" else "",
         "clustering": clustering if renderer == "bvh" and ess else ""}
    if renderer == "bvh":
        name = "bvh-on" if ess else "bvh-off"
        if ess:
            name += " r%s %s" % (region or "auto", clustering)
    else:
        name = renderer
    name += " sd%g" % sd + (" isd%g" % isd if isd != 1 else "")
    c["config"] = name
    return c


def build_matrix(args):
    """Groups of configurations rendered interleaved over the same views."""
    six = list(range(0, ORBIT, ORBIT // 6))  # 0, 60, ..., 300 degrees
    groups = []
    if args.quick or args.tiny:
        sds = [1.0, 0.5]
        regions = [8, 32] if args.quick else [16]
        main_views = list(range(0, ORBIT, ORBIT // args.views)) if args.views else six
        err_views = main_views[:3] if args.tiny else main_views
        for v in args.volumes:
            for w in args.sizes:
                base = dict(volume=v, tf="hide", window=w, views=main_views, error_views=err_views)
                cfgs = [config("stock", sd=s) for s in sds] + [config("bvh", sd=s) for s in sds]
                cfgs += [config("bvh", sd=0.5, ess=False)]
                cfgs += [config("stock", sd=0.5, isd=2.0), config("bvh", sd=0.5, isd=2.0)]
                if not args.no_fixed:
                    cfgs += [config("fixed", sd=s) for s in sds]
                cfgs += [config("bvh", sd=0.5, region=r, clustering=c) for r in regions
                         for c in ("sat", "greedy")]
                groups.append(dict(base, name="main", configs=cfgs, counts=True, rebuild=True,
                                   images=not args.tiny))
                if args.quick:
                    groups.append(dict(base, name="tf-band", tf="band", views=six[:3], error_views=six[:3],
                                       configs=[config("stock"), config("bvh")], counts=True,
                                       rebuild=False, images=False))
        return groups

    sweep_sds = [2.0, 1.0, 0.25]
    fixed = [] if args.no_fixed else ["fixed"]
    for v in args.volumes:
        big = v.endswith("x2")
        for w in args.sizes:
            if w != args.sizes[0] and v not in args.big_sizes_volumes.split(","):
                continue  # larger windows only for some volumes (llvmpipe time)
            base = dict(volume=v, tf="hide", window=w, error_views=six, images=False)
            if w == args.sizes[0]:
                # main configuration: the whole orbit
                cfgs = [config("stock"), config("bvh", ess=False), config("bvh")] + \
                       [config(r) for r in fixed]
                groups.append(dict(base, name="main", views=list(range(0, ORBIT, 3 if big else 1)), configs=cfgs,
                                   counts=True, rebuild=True, images=True))
                # sample distances and image sample distances (6 views)
                cfgs = []
                for r in ["stock", "bvh"] + fixed:
                    cfgs += [config(r, sd=s) for s in sweep_sds]
                    cfgs += [config(r, sd=s, isd=2.0) for s in (1.0, 0.5)]
                groups.append(dict(base, name="sample-distance", views=six, configs=cfgs,
                                   counts=True, rebuild=False))
                # region sizes x clusterings (6 views), stock in the same interleave
                sizes = [16, 32, 64, 128] if big else [8, 16, 32, 64, 128]
                cfgs = [config("stock")] + [config("bvh", region=r, clustering=c)
                                            for r in sizes for c in ("sat", "greedy")]
                groups.append(dict(base, name="region-size", views=six, error_views=[],
                                   configs=cfgs, counts=True, rebuild=True))
                if not big:
                    # the scientist's other TFs (6 views)
                    for tf in ("band", "opaque"):
                        cfgs = [config("stock"), config("bvh", ess=False), config("bvh")] + \
                               [config(r) for r in fixed]
                        groups.append(dict(base, name="tf-" + tf, tf=tf, views=six, configs=cfgs,
                                           counts=tf != "opaque", rebuild=tf != "opaque"))
            else:
                # larger windows: main renderers, 6 views
                cfgs = [config("stock"), config("bvh"), config("bvh", sd=1.0), config("stock", sd=1.0)] + \
                       [config(r) for r in fixed]
                groups.append(dict(base, name="window-%d" % w, views=six, configs=cfgs,
                                   counts=True, rebuild=False))
    return groups


def group_cost(g):
    """Rough relative cost for the ETA (stock-equivalent frames at 512^2, 0.5 voxel)."""
    c = 0.0
    px = (g["window"] / 512.0) ** 2
    for cf in g["configs"]:
        f = 0.5 / cf["sd"] / (cf["isd"] ** 2)
        if cf["renderer"] != "stock" and g["tf"] != "opaque":
            f *= 0.45
        if g["tf"] == "opaque":
            f *= 0.15
        c += (len(g["views"]) + 1 + (3 if g.get("counts") else 0)) * f
    c += len(g["error_views"]) * 4.0 * (0.15 if g["tf"] == "opaque" else 1.0)
    return c * px * (2.0 if g["volume"].endswith("x2") else 1.0)


# ============================================================ rendering ====

def run_bench(args):
    import numpy as np
    import vtkmodules.vtkRenderingOpenGL2  # noqa: F401
    import vtkmodules.vtkRenderingVolumeOpenGL2  # noqa: F401
    from vtkmodules.vtkCommonCore import vtkUnsignedCharArray, vtkVersion
    from vtkmodules.vtkCommonDataModel import vtkPiecewiseFunction
    from vtkmodules.vtkIOImage import vtkMetaImageReader, vtkNIFTIImageReader, vtkNrrdReader
    from vtkmodules.vtkImagingCore import vtkImageResample
    from vtkmodules.vtkRenderingCore import (vtkCamera, vtkColorTransferFunction, vtkRenderer,
                                             vtkRenderWindow, vtkVolume, vtkVolumeProperty)
    from vtkmodules.vtkRenderingVolume import vtkFixedPointVolumeRayCastMapper
    from vtkmodules.vtkRenderingVolumeOpenGL2 import vtkOpenGLGPUVolumeRayCastMapper
    from vtkmodules.util.numpy_support import vtk_to_numpy
    import bvhvolume

    out = args.out
    os.makedirs(os.path.join(out, "images"), exist_ok=True)
    groups = build_matrix(args)
    if args.groups:
        keep = args.groups.split(",")
        groups = [g for g in groups if g["name"] in keep]
    total_cost = sum(group_cost(g) for g in groups)
    nconf = sum(len(g["configs"]) for g in groups)

    window = vtkRenderWindow()
    window.SetOffScreenRendering(1)
    window.SetMultiSamples(0)
    window.SetSize(64, 64)
    renderer = vtkRenderer()
    renderer.SetBackground(0, 0, 0)
    window.AddRenderer(renderer)
    window.Render()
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

    images_cache = {}

    def load(name):
        if name in images_cache:
            return images_cache[name]
        base = name[:-2] if name.endswith("x2") else name
        path = os.path.join(DATA, VOLUMES[base][0])
        r = vtkMetaImageReader() if path.endswith(".mha") else (
            vtkNrrdReader() if path.endswith(".nrrd") else vtkNIFTIImageReader())
        r.SetFileName(path)
        r.Update()
        img = r.GetOutput()
        if name.endswith("x2"):
            rs = vtkImageResample()
            rs.SetInputData(img)
            rs.SetMagnificationFactors(2, 2, 2)
            rs.SetInterpolationModeToLinear()
            rs.Update()
            img = rs.GetOutput()
        images_cache.clear()
        images_cache[name] = img
        return img

    def opacity_points(tf, lo, hi, spec, shift=0.0):
        _, start, full, alpha = spec
        span = hi - lo
        if tf == "hide":
            pts = [(lo, 0.0), (lo + (start + shift) * span, 0.0), (lo + (full + shift) * span, alpha), (hi, alpha)]
        elif tf == "band":
            c = full + shift
            pts = [(lo, 0.0), (lo + (c - BAND_HALF) * span, 0.0), (lo + c * span, BAND_ALPHA),
                   (lo + (c + BAND_HALF) * span, 0.0), (hi, 0.0)]
        else:  # opaque
            pts = [(lo, 0.0), (lo + (0.01 + shift) * span, 0.5), (hi, 0.5)]
        return pts

    def make_property(tf, lo, hi, spec):
        p = vtkVolumeProperty()
        o = vtkPiecewiseFunction()
        for x, y in opacity_points(tf, lo, hi, spec):
            o.AddPoint(x, y)
        c = vtkColorTransferFunction()
        c.AddRGBPoint(lo, 0.2, 0.1, 0.1)
        c.AddRGBPoint(lo + 0.5 * (hi - lo), 0.9, 0.6, 0.4)
        c.AddRGBPoint(hi, 1.0, 1.0, 0.9)
        p.SetScalarOpacity(o)
        p.SetColor(c)
        p.SetInterpolationTypeToLinear()
        return p

    def make_mapper(cf, image):
        if cf["renderer"] == "stock":
            m = vtkOpenGLGPUVolumeRayCastMapper()
        elif cf["renderer"] == "fixed":
            m = vtkFixedPointVolumeRayCastMapper()
        else:
            m = bvhvolume.vtkBVHVolumeMapper()
            m.SetEmptySpaceSkipping(bool(cf["ess"]))
            if cf["ess"]:
                m.SetRegionSize(int(cf["region_req"]))
                if cf["clustering"] == "sat":
                    m.SetClusteringMethodToSatCubes()
                else:
                    m.SetClusteringMethodToGreedyBoxes()
        m.SetInputData(image)
        m.SetAutoAdjustSampleDistances(0)
        m.SetSampleDistance(cf["sd"] * min(image.GetSpacing()))
        m.SetImageSampleDistance(cf["isd"])
        return m

    base_cam = vtkCamera()

    def set_view(bounds, view):
        cam = renderer.GetActiveCamera()
        cam.DeepCopy(base_cam)
        cam.Azimuth(view * 360.0 / ORBIT)
        renderer.ResetCameraClippingRange(bounds)

    def setup_camera(image, size):
        window.SetSize(size, size)
        bounds = image.GetBounds()
        cam = vtkCamera()
        renderer.SetActiveCamera(cam)
        renderer.ResetCamera(bounds)
        cam.Elevation(20)
        cam.OrthogonalizeViewUp()
        base_cam.DeepCopy(cam)
        return bounds

    def render():
        t = time.perf_counter()
        window.Render()
        window.WaitForCompletion()
        return (time.perf_counter() - t) * 1e3

    def pixels(size):
        a = vtkUnsignedCharArray()
        window.GetRGBACharPixelData(0, 0, size - 1, size - 1, 0, a)
        px = vtk_to_numpy(a).reshape(size, size, 4)[::-1]
        return px

    def count_image(vol, m, mode, size):
        """Exact per-pixel count of a diagnostic mode (24-bit in RGB)."""
        m.SetDiagnosticMode(mode)
        m.SetDiagnosticCounts(True)
        render()
        px = pixels(size).astype(np.int64)
        m.SetDiagnosticMode(0)
        m.SetDiagnosticCounts(False)
        c = px[..., 0] + 256 * px[..., 1] + 65536 * px[..., 2]
        c[px[..., 3] == 0] = 0
        return c

    def solo(vols, keep):
        for v in vols:
            v.SetVisibility(1 if v is keep else 0)

    refs = {}
    checked = set()  # volumes whose reference was checked against the stock mapper

    def reference(vname, tf, size, views, image, lo, hi, spec, finest):
        """Reference images: sample distance finest/ref_factor, no jitter, ISD 1.
        Rendered with vtkBVHVolumeMapper with skipping on (bit-identical to the
        stock mapper, checked here on the first view), since it is faster."""
        key = (vname, tf, size)
        have = refs.setdefault(key, {"img": {}, "check": None, "ms": []})
        need = [v for v in views if v not in have["img"]]
        if not need:
            return have
        ref_sd = finest / args.ref_factor
        bounds = setup_camera(image, size)
        cf = config("bvh", sd=ref_sd)
        m = make_mapper(cf, image)
        vol = vtkVolume()
        vol.SetMapper(m)
        vol.SetProperty(make_property(tf, lo, hi, spec))
        renderer.AddVolume(vol)
        for v in need:
            set_view(bounds, v)
            have["ms"].append(render())
            have["img"][v] = pixels(size)[..., :3].copy()
        if have["check"] is None and args.ref_check and vname not in checked:
            checked.add(vname)
            s = vtkOpenGLGPUVolumeRayCastMapper()
            s.SetInputData(image)
            s.SetAutoAdjustSampleDistances(0)
            s.SetSampleDistance(ref_sd * min(image.GetSpacing()))
            vol.SetMapper(s)
            set_view(bounds, need[0])
            t = render()
            stock_px = pixels(size)[..., :3]
            have["check"] = int(np.abs(stock_px.astype(int) - have["img"][need[0]].astype(int)).max())
            log("    reference %s %s %d^2 sd %.4g: ours %.0f ms/view, stock %.0f ms; max |ours - stock| = %d"
                % (vname, tf, size, ref_sd, statistics.median(have["ms"]), t, have["check"]))
            s.ReleaseGraphicsResources(window)
        m.ReleaseGraphicsResources(window)
        renderer.RemoveAllViewProps()
        have["sd"] = ref_sd
        return have

    def errors(imgs, ref_imgs):
        from skimage.metrics import structural_similarity
        se, n, mx, ss = 0.0, 0, 0, []
        for v, im in imgs.items():
            r = ref_imgs[v]
            d = im.astype(np.float64) - r.astype(np.float64)
            se += float((d * d).sum())
            n += d.size
            mx = max(mx, int(np.abs(d).max()))
            ss.append(structural_similarity(im, r, channel_axis=2, data_range=255))
        rmse = math.sqrt(se / n)
        psnr = 20 * math.log10(255.0 / rmse) if rmse > 0 else float("inf")
        return rmse, psnr, mx, statistics.mean(ss)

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
        image = load(vname)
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
        ref = reference(vname, tf, size, g["error_views"], image, lo, hi, spec, finest) \
            if g["error_views"] else None

        bounds = setup_camera(image, size)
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
        set_view(bounds, g["views"][0])
        for e in entries:
            solo(vols, e["vol"])
            e["first"] = render()
            m = e["m"]
            if e["cf"]["renderer"] == "bvh" and e["cf"]["ess"]:
                e["build"] = (m.GetLastRegionGridTime(), m.GetLastActivityTime(), m.GetLastClusteringTime(),
                              m.GetLastBVHBuildTime(), m.GetLastUploadTime())
        # the orbit, interleaved: every configuration at a view before the next view
        for k, view in enumerate(g["views"]):
            set_view(bounds, view)
            for e in entries:
                solo(vols, e["vol"])
                e["times"].append(render())
                if view in g["error_views"]:
                    e["imgs"][view] = pixels(size)[..., :3].copy()
            if (k + 1) % 6 == 0 or k + 1 == len(g["views"]):
                log("    view %d/%d done (%s elapsed)" % (k + 1, len(g["views"]), _hms(time.perf_counter() - t_start)))
        # diagnostic counts, first view
        v0 = g["views"][0]
        set_view(bounds, v0)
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
                e["samples"] = count_image(e["vol"], cm, 2, size)
                stock_counts[key] = e["samples"]
                e["vol"].SetMapper(m)
                cm.ReleaseGraphicsResources(window)
                continue
            if cf["ess"] and not m.GetSkippingActive():
                continue  # skipping turned itself off: no diagnostic image to count
            e["samples"] = count_image(e["vol"], m, 2, size)
            if cf["ess"]:
                if m.GetSkippingActive():
                    e["useful"] = count_image(e["vol"], m, 3, size)
                    e["nodes"] = count_image(e["vol"], m, 1, size)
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
                e["edit_frame"] = render()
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
    meta["reference_checks"] = {"%s/%s/%d" % k: v["check"] for k, v in refs.items() if v["check"] is not None}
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


def write_runs(out, rows, meta, core=None):
    with open(os.path.join(out, "runs.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=FIELDS)
        w.writeheader()
        w.writerows(rows)
    if core is not None:
        with open(os.path.join(out, "core.csv"), "w", newline="") as f:
            w = csv.DictWriter(f, fieldnames=CORE_FIELDS)
            w.writeheader()
            w.writerows(core)
    with open(os.path.join(out, "runs.json"), "w") as f:
        json.dump({"meta": meta, "runs": rows, "core": core or []}, f, indent=1)


# =============================================================== report ====

def _num(v):
    if v is None or v == "":
        return None
    if isinstance(v, (int, float)):
        return v
    try:
        f = float(v)
        return int(f) if re.fullmatch(r"-?\d+", str(v)) else f
    except ValueError:
        return v


def load_results(d):
    """runs.json if there, else runs.csv (+ core.csv, meta.json): a GPU run's CSV works too."""
    pj = os.path.join(d, "runs.json")
    if os.path.exists(pj):
        with open(pj) as f:
            j = json.load(f)
        runs = [{k: _num(v) for k, v in r.items()} for r in j["runs"]]
        core = [{k: _num(v) for k, v in r.items()} for r in j.get("core", [])]
        return j.get("meta", {}), runs, core
    meta = {}
    if os.path.exists(os.path.join(d, "meta.json")):
        with open(os.path.join(d, "meta.json")) as f:
            meta = json.load(f)
    with open(os.path.join(d, "runs.csv")) as f:
        runs = [{k: _num(v) for k, v in r.items()} for r in csv.DictReader(f)]
    core = []
    if os.path.exists(os.path.join(d, "core.csv")):
        with open(os.path.join(d, "core.csv")) as f:
            core = [{k: _num(v) for k, v in r.items()} for r in csv.DictReader(f)]
    return meta, runs, core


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


def _ordered(it):
    seen = []
    for x in it:
        if x not in seen:
            seen.append(x)
    return seen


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


def _pareto(points):
    """Lower-left front of (time, error) points."""
    pts = sorted(points)
    front, best = [], float("inf")
    for t, e in pts:
        if e < best:
            front.append((t, e))
            best = e
    return front


def make_plots(d, meta, runs, core):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np
    plots = []
    pdir = os.path.join(d, "plots")
    title_tail = " — %s, %s" % (meta.get("platform", ""), meta.get("date", ""))
    colors = {"stock": "tab:blue", "fixed": "tab:green", "bvh-off": "tab:gray", "bvh": "tab:red"}

    def fam(r):
        if r["renderer"] == "bvh":
            return "bvh" if r["ess"] else "bvh-off"
        return r["renderer"]

    names = {"stock": "stock GPU", "fixed": "fixed point (CPU)", "bvh-off": "BVH, ESS off", "bvh": "BVH, ESS on"}

    # 1. error vs frame time, per volume and window (TF hide)
    keys = _ordered((r["volume"], r["window"]) for r in runs
                    if r["tf"] == "hide" and r.get("rmse") not in (None, "") and r["group"] != "region-size")
    if keys:
        n = len(keys)
        cols = min(3, n)
        rows_ = (n + cols - 1) // cols
        fig, axes = plt.subplots(rows_, cols, figsize=(4.2 * cols, 3.4 * rows_), squeeze=False)
        for ax, (v, w) in zip(axes.flat, keys):
            rs = [r for r in runs if r["volume"] == v and r["window"] == w and r["tf"] == "hide"
                  and r.get("rmse") not in (None, "")]
            for fm in ("stock", "bvh-off", "fixed", "bvh"):
                pts = [(r["median_ms"], max(r["rmse"], 1e-3), r) for r in rs if fam(r) == fm]
                if fm == "bvh":
                    pts = [p for p in pts if not p[2].get("region_req")]
                if not pts:
                    continue
                ax.scatter([p[0] for p in pts], [p[1] for p in pts], s=14, color=colors[fm],
                           marker="x" if fm == "bvh-off" else "o", label=names[fm], zorder=3)
                fr = _pareto([(p[0], p[1]) for p in pts])
                if fm != "bvh-off":
                    ax.plot([p[0] for p in fr], [p[1] for p in fr], color=colors[fm], lw=1.2)
                for t, e, r in pts:
                    if fm in ("stock", "bvh"):
                        ax.annotate("%g%s" % (r["sd"], "/%g" % r["isd"] if r["isd"] != 1 else ""), (t, e),
                                    fontsize=6, color=colors[fm], xytext=(2, 2), textcoords="offset points")
            ax.set_xscale("log")
            ax.set_yscale("log")
            ax.set_title("%s, %d²" % (v, w), fontsize=9)
            ax.set_xlabel("median frame time ms", fontsize=8)
            ax.set_ylabel("RMSE vs reference (8-bit)", fontsize=8)
            ax.tick_params(labelsize=7)
            ax.grid(True, which="both", alpha=0.3)
        for ax in list(axes.flat)[n:]:
            ax.axis("off")
        axes.flat[0].legend(fontsize=7)
        fig.suptitle("Error vs frame time; labels: sample distance in voxels[/image sample distance]; "
                     "lines: Pareto front per renderer\n" + title_tail.strip(" —"), fontsize=8)
        fig.tight_layout()
        fig.savefig(os.path.join(pdir, "error_vs_time.png"), dpi=80)
        plt.close(fig)
        plots.append("error_vs_time.png")

    # 2. speedup vs region size
    rs = [r for r in runs if r["renderer"] == "bvh" and r.get("speedup") and r.get("ess") == 1 and r.get("region_req")
          and r["sd"] == 0.5 and r["isd"] == 1 and r["tf"] == "hide"
          and (r["group"] == "region-size" or not any(q["group"] == "region-size" for q in runs))]
    if rs:
        fig, ax = plt.subplots(figsize=(6, 4))
        for i, v in enumerate(_ordered(r["volume"] for r in rs)):
            c = plt.cm.tab10(i)
            for cl, ls in (("greedy", "-"), ("sat", "--")):
                pts = sorted((r["region_req"], r["speedup"]) for r in rs if r["volume"] == v and r["clustering"] == cl)
                if pts:
                    ax.plot([p[0] for p in pts], [p[1] for p in pts], ls, marker="o", ms=3, color=c,
                            label="%s %s" % (v, "greedy boxes" if cl == "greedy" else "SAT cubes"))
        ax.set_xscale("log", base=2)
        ax.set_xticks([8, 16, 32, 64, 128])
        ax.set_xticklabels(["8", "16", "32", "64", "128"])
        ax.axhline(1.0, color="k", lw=0.8)
        ax.set_xlabel("region size (voxels per edge)")
        ax.set_ylabel("speedup over stock GPU mapper (median)")
        ax.set_title("Speedup vs region size (sd 0.5 voxel, %s)%s" % (
            ", ".join("%d²" % w for w in _ordered(r["window"] for r in rs)), title_tail), fontsize=8)
        ax.legend(fontsize=6, ncol=2)
        ax.grid(True, alpha=0.3)
        fig.tight_layout()
        fig.savefig(os.path.join(pdir, "speedup_vs_region_size.png"), dpi=90)
        plt.close(fig)
        plots.append("speedup_vs_region_size.png")

    # 3. rebuild time vs region count
    mr = [r for r in runs if r["renderer"] == "bvh" and r["ess"] and r.get("edit_activity_ms") not in (None, "")
          and r.get("regions")]
    if core or mr:
        fig, ax = plt.subplots(figsize=(6.5, 4.5))
        if core:
            # one line per source grid (ch2better as read; resampled grids joined), zeros left out (log axes)
            series = {}
            for c in core:
                series.setdefault("ch2better" if c["grid"] == "ch2better" else "resampled", []).append(c)
            for gname, cs in series.items():
                cs = sorted(cs, key=lambda c: c["regions"])
                ls = "-" if gname == "ch2better" else "--"
                tag = " (core, %s)" % ("ch2better" if gname == "ch2better" else "1024^3/2048^3")
                for key, mk, col, lab in (("act_ms", "o", "tab:orange", "ours: activity"),
                                          ("sat_ms", "s", "tab:purple", "ours: SAT-cube clustering"),
                                          ("greedy_ms", "^", "tab:red", "ours: greedy clustering"),
                                          ("bvh_ms", "v", "tab:brown", "ours: BVH build"),
                                          ("greedy_total_ms", None, "k", "ours: act+greedy+BVH")):
                    pts = [(c["regions"], c[key]) for c in cs if c[key] and c[key] > 0]
                    if pts:
                        ax.plot([p[0] for p in pts], [p[1] for p in pts], ls, marker=mk, ms=3, color=col,
                                lw=1.5 if mk is None else 1.0, label=lab + tag)
        if mr:
            ax.scatter([r["regions"] for r in mr],
                       [max(1e-2, (r["edit_activity_ms"] or 0) + (r["edit_clustering_ms"] or 0) + (r["edit_bvh_ms"] or 0)
                            + (r["edit_upload_ms"] or 0)) for r in mr],
                       s=10, color="tab:cyan", label="mapper TF edit: act+clu+BVH+upload", zorder=4)
        for name, mk in (("Flower 1024^3", "D"), ("Supernova 2048^3", "*")):
            p = PAPER[name]
            ax.plot([q[0] for q in p], [q[1] for q in p], mk, ls=":", color="tab:gray", ms=5,
                    label="paper %s: T_tf" % name.split()[0])
            ax.plot([q[0] for q in p], [q[2] for q in p], mk, ls="-.", color="tab:pink", ms=5, mfc="none",
                    label="paper %s: T_cluster" % name.split()[0])
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel("regions")
        ax.set_ylabel("ms")
        ax.set_title("Rebuild after a TF edit vs region count%s" % title_tail, fontsize=8)
        ax.legend(fontsize=6)
        ax.grid(True, which="both", alpha=0.3)
        fig.tight_layout()
        fig.savefig(os.path.join(pdir, "rebuild_vs_regions.png"), dpi=90)
        plt.close(fig)
        plots.append("rebuild_vs_regions.png")

    # 4. samples: stock vs ESS on vs useful (main groups)
    main = [r for r in runs if r["group"] == "main" and r["sd"] == 0.5 and r["isd"] == 1]
    vs = [v for v in _ordered(r["volume"] for r in main)]
    bars = []
    for v in vs:
        st = next((r for r in main if r["volume"] == v and r["renderer"] == "stock"), None)
        on = next((r for r in main if r["volume"] == v and r["renderer"] == "bvh" and r["ess"]
                   and not r.get("region_req")), None)
        if st and on and st.get("samples_taken") not in (None, "") and on.get("samples_useful") not in (None, ""):
            bars.append((v, st["samples_taken"], on["samples_taken"], on["samples_useful"]))
    if bars:
        fig, ax = plt.subplots(figsize=(6, 3.5))
        x = np.arange(len(bars))
        ax.bar(x - 0.27, [b[1] / 1e6 for b in bars], 0.27, label="stock: samples taken", color="tab:blue")
        ax.bar(x, [b[2] / 1e6 for b in bars], 0.27, label="BVH ESS on: samples taken", color="tab:red")
        ax.bar(x + 0.27, [b[3] / 1e6 for b in bars], 0.27, label="samples with opacity > 0", color="tab:olive")
        ax.set_xticks(x)
        ax.set_xticklabels([b[0] for b in bars], fontsize=8)
        ax.set_ylabel("million samples per frame")
        ax.set_title("Samples taken vs needed (first view, sd 0.5)%s" % title_tail, fontsize=8)
        ax.legend(fontsize=7)
        fig.tight_layout()
        fig.savefig(os.path.join(pdir, "samples.png"), dpi=90)
        plt.close(fig)
        plots.append("samples.png")

    # 5. image grid: renders and depth-complexity images
    idir = os.path.join(d, "images")
    files = sorted(f for f in os.listdir(idir) if f.endswith(".npz")) if os.path.isdir(idir) else []
    if files:
        cols = [("reference", "reference"), ("stock", "stock GPU"), ("bvh", "BVH ESS on"),
                ("fixed", "fixed point"), ("absdiff_fixed", "|fixed - ref| x4"),
                ("samples_stock", "samples: stock"), ("samples_bvh", "samples: ESS on"),
                ("samples_useful", "samples: opacity > 0"), ("nodes_bvh", "BVH nodes visited")]
        fig, axes = plt.subplots(len(files), len(cols), figsize=(1.45 * len(cols), 1.55 * len(files)), squeeze=False)
        for i, f in enumerate(files):
            z = np.load(os.path.join(idir, f))
            arrs = {k: z[k] for k in z.files}
            if "fixed" in arrs:
                arrs["absdiff_fixed"] = np.clip(4 * np.abs(arrs["fixed"].astype(int) - arrs["reference"].astype(int)),
                                                0, 255).astype(np.uint8)
            smax = max([arrs[k].max() for k in ("samples_stock", "samples_bvh") if k in arrs] + [1])
            for j, (k, t) in enumerate(cols):
                ax = axes[i][j]
                ax.set_xticks([])
                ax.set_yticks([])
                if i == 0:
                    ax.set_title(t, fontsize=6)
                if j == 0:
                    ax.set_ylabel(f[:-4].replace("_", " "), fontsize=6)
                if k not in arrs:
                    continue
                a = arrs[k]
                if a.ndim == 3:
                    ax.imshow(a)
                else:
                    vmax = smax if k.startswith("samples") else max(1, a.max())
                    ax.imshow(a, cmap="inferno", vmin=0, vmax=vmax)
                    ax.text(2, a.shape[0] - 4, "max %d" % a.max(), color="w", fontsize=4)
        fig.suptitle("First view; counts per pixel share one colour scale per row (samples)" + title_tail, fontsize=7)
        fig.tight_layout()
        fig.savefig(os.path.join(pdir, "image_grid.png"), dpi=110)
        plt.close(fig)
        plots.append("image_grid.png")
    return plots


# ================================================================ utils ====

def _r(x, nd=2):
    return round(float(x), nd)


def _hms(s):
    if s != s or s is None:
        return "?"
    s = int(s)
    return "%d:%02d:%02d" % (s // 3600, s // 60 % 60, s % 60)


def _git(*a):
    try:
        return subprocess.run(["git", "-C", REPO] + list(a), capture_output=True, text=True).stdout.strip()
    except OSError:
        return "?"


def _os_name():
    try:
        with open("/etc/os-release") as f:
            for line in f:
                if line.startswith("PRETTY_NAME="):
                    return line.split("=", 1)[1].strip().strip('"')
    except OSError:
        pass
    return platform.platform()


def _cpu_name():
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("model name"):
                    return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor()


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
    return run_bench(args)


if __name__ == "__main__":
    sys.exit(main())

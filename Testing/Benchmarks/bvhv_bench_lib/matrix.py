# SPDX-License-Identifier: BSD-3-Clause
"""bvhv_bench's matrix: which configurations are rendered, grouped how.

A configuration is one renderer (stock: vtkOpenGLGPUVolumeRayCastMapper;
fixed: vtkFixedPointVolumeRayCastMapper; bvh: vtkBVHVolumeMapper, skipping
off or on with a region size and a clustering) at one sample distance and
image sample distance. A group is the configurations rendered interleaved
over the same views of one volume, TF and window, with the views the image
error is measured on. --quick and --tiny give a few small groups; the full
matrix gives per volume the main configuration over the whole orbit, the
sample-distance and region-size sweeps and the other TFs over 6 views, and
the larger windows for some volumes. group_cost() weighs a group for the ETA.
"""
from .common import ORBIT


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

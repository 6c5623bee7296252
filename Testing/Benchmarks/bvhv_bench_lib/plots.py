# SPDX-License-Identifier: BSD-3-Clause
"""bvhv_bench's plots (matplotlib, Agg) into DIR/plots/.

error_vs_time.png: image error against median frame time per volume and
window, with each renderer's Pareto front; speedup_vs_region_size.png: ESS on
over the stock mapper per region size and clustering; rebuild_vs_regions.png:
the core table's and the mapper's rebuild times against region count, with
the paper's figures; samples.png: samples taken by the stock ray caster and
by ESS on against the samples that read a positive opacity;
image_grid.png: the first view's images (images/*.npz) and count images.
"""
import os

from .common import PAPER, _ordered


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

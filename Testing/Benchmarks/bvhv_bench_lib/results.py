# SPDX-License-Identifier: BSD-3-Clause
"""bvhv_bench's result files: the CSV schema, writing and reading them.

Writes into --out: runs.csv and runs.json (every run; runs.json also holds
the run's meta data and the core table), core.csv (the core rebuild table).
FIELDS is runs.csv's schema (bvhv_egl_bench --csv writes the same on the GPU
machine), CORE_FIELDS core.csv's. load_results() reads runs.json if there,
else runs.csv (+ core.csv, meta.json), so --report works on a GPU run's CSV.
"""
import csv
import json
import os
import re

FIELDS = [
    "platform", "device", "group", "volume", "dims", "tf", "window", "renderer", "config",
    "ess", "region_req", "region", "clustering", "sd", "isd", "views", "error_views", "ref_sd",
    "first_ms", "median_ms", "p25_ms", "p75_ms", "min_ms", "max_ms",
    "rmse", "psnr", "maxabs", "ssim", "maxdiff_vs_stock",
    "samples_taken", "samples_useful", "nodes_visited",
    "skipping", "status", "regions", "active", "clusters", "bvh_nodes",
    "grid_ms", "build_activity_ms", "build_clustering_ms", "build_bvh_ms", "build_upload_ms",
    "edit_frame_ms", "edit_activity_ms", "edit_clustering_ms", "edit_bvh_ms", "edit_upload_ms",
    "edit_reclustered", "edit_choice_bg", "edit_next_frame_ms", "host_bytes", "gpu_bytes",
]
CORE_FIELDS = ["platform", "grid", "region", "regions", "active", "act_ms", "sat_clusters",
               "sat_ms", "greedy_clusters", "greedy_ms", "bvh_nodes", "bvh_ms", "greedy_total_ms",
               "grid_build_ms"]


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

# SPDX-License-Identifier: BSD-3-Clause
"""bvhv_bench's shared constants and small helpers (no VTK here).

The repository and data paths (BVHV_DATA_DIR, else REPO/data), the volumes
and the parameters of their transfer functions, the orbit, the TF edit, the
paper's rebuild figures (for the rebuild plot), log(), and the formatting
and machine-description helpers the other parts share.
"""
import os
import platform
import subprocess

HERE = os.path.dirname(os.path.abspath(__file__))  # Testing/Benchmarks/bvhv_bench_lib
REPO = os.path.normpath(os.path.join(HERE, "..", "..", ".."))
DATA = os.environ.get("BVHV_DATA_DIR", os.path.join(REPO, "data"))

# Volume file and its "hide the background" TF: zero up to `start` (fraction
# of the scalar range), ramp to `alpha` at `full`, flat to the top
# (chosen by eye; bench_mapper.py reads this table too). "band": a tent of half-width BAND_HALF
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


def log(msg):
    print(msg, flush=True)


def _ordered(it):
    seen = []
    for x in it:
        if x not in seen:
            seen.append(x)
    return seen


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

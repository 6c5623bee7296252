# SPDX-License-Identifier: BSD-3-Clause
"""bvhv_egl_bench's variants and --csv on stent, 48^2, Mesa's surfaceless EGL:
the images equal stock's, the TF-edit frame is timed in the orbit's own
pipeline and leaves the row's statistics those of the orbit's TF, the empty
rows carry the window's own frame, and the fragment-exit probe draws the
background only; --interactive's auto-adjusted frames; --blend.

  python3 test_egl_bench.py BVHV_EGL_BENCH DATA_DIR
"""
import csv
import os
import re
import subprocess
import sys
import tempfile
import unittest

BENCH, DATA = sys.argv[1], sys.argv[2]
COMMON = ["--platform", "surfaceless", "--data", DATA, "--size", "48", "--volumes", "stent"]


def bench(*args):
    p = subprocess.run([BENCH] + COMMON + list(args), stdout=subprocess.PIPE,
                       stderr=subprocess.STDOUT, universal_newlines=True, timeout=600)
    return p.returncode, p.stdout


def rows(text):
    """variant -> the row's cells, from the variants table."""
    out = {}
    for line in text.splitlines():
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if len(cells) == 18 and cells[0] == "stent" and cells[1] == "48":
            out[cells[2]] = cells
    return out


class EglBench(unittest.TestCase):
    def test_variants(self):
        # --no-counts: the row's statistics are read right after the orbit
        # (and its edit), with no counting render in between.
        rc, out = bench("--views", "2", "--no-dense", "--no-counts",
                        "--variants", "base,base+edit,lohi,empty,x1+empty")
        self.assertEqual(rc, 0, out)
        r = rows(out)
        for v in ("base", "base+edit", "lohi", "empty", "x1+empty"):
            self.assertIn(v, r, out)
            self.assertEqual(r[v][7], "0", "max diff of %s\n%s" % (v, out))
        # region, active, clusters, nodes: the orbit's TF, not the edited one
        self.assertEqual(r["base+edit"][8:12], r["base"][8:12], out)
        m = re.search(r"\(base\+edit: TF edit \(opacity \+3% of the range\), same pipeline: frame "
                      r"([0-9.]+) ms \(the same view before the edit ([0-9.]+) ms\)", out)
        self.assertIsNotNone(m, out)
        self.assertGreater(float(m.group(1)), 0.0)
        self.assertIn("| stent | 48 | no volume (the window's own frame) |", out)

    def test_blend(self):
        # --blend sets every mapper's blend mode: the header says which, the
        # images agree (max diff 0 in the tables' rows, fast positions left
        # out), and the two modes' stock images differ (the mode reached the
        # mapper). An unknown name is refused.
        images = {}
        for mode in ("mip", "iso"):
            with tempfile.TemporaryDirectory() as d:
                rc, out = bench("--views", "1", "--no-dense", "--no-counts", "--blend", mode,
                                "--dump", d)
                self.assertEqual(rc, 0, out)
                self.assertIn("x min spacing, %s blend" % mode, out)
                seen = 0
                for line in out.splitlines():
                    cells = [c.strip() for c in line.strip().strip("|").split("|")]
                    if len(cells) == 19 and cells[0] == "stent" and cells[2] in (
                            "BVH, ESS off", "BVH, ESS on (exact positions)"):
                        self.assertEqual(cells[7], "0", "%s, %s\n%s" % (mode, cells[2], out))
                        seen += 1
                self.assertEqual(seen, 2, out)
                with open(os.path.join(d, "stent_48_stock.png"), "rb") as f:
                    images[mode] = f.read()
        self.assertNotEqual(images["mip"], images["iso"])
        rc, out = bench("--blend", "sum")
        self.assertEqual(rc, 2, out)
        self.assertIn("--blend: composite, mip, minip, average or iso, got sum", out)

    def test_interactive(self):
        # 0.5 frames/s: 2 s a frame allowed, every frame at factor 1 (the
        # smallest spacing); 1000 frames/s: none can be met, the factor drops.
        rc, out = bench("--views", "3", "--interactive", "0.5,1000")
        self.assertEqual(rc, 0, out)
        got = {}
        for line in out.splitlines():
            cells = [c.strip() for c in line.strip().strip("|").split("|")]
            if len(cells) == 12 and cells[0] == "stent" and cells[1] == "48":
                got[(cells[2], cells[3])] = cells
        self.assertEqual(len(got), 4, out)
        for who in ("stock", "ours, skipping"):
            slow = got[("0.5", who)]
            self.assertEqual(slow[7], "1: 3", out)
            self.assertEqual(slow[9], "1.0", out)
            fast = got[("1000", who)]
            factors = [float(f.split(":")[0]) for f in fast[7].split(", ")]
            self.assertTrue(factors and max(factors) < 1.0, out)
        # the same factor, the same samples: the same image
        self.assertEqual(got[("0.5", "ours, skipping")][10], "0 (3 frames)", out)
        self.assertRegex(got[("1000", "ours, skipping")][10], r"^(0 \(\d frames\)|no frame)$", out)

    def test_csv_edit(self):
        with tempfile.TemporaryDirectory() as d:
            path = os.path.join(d, "runs.csv")
            rc, out = bench("--views", "1", "--csv", path, "--csv-only", "--csv-regions", "8",
                            "--csv-sd", "0.5")
            self.assertEqual(rc, 0, out)
            with open(path) as f:
                table = list(csv.DictReader(f))
        edited = [t for t in table if t["edit_frame_ms"]]
        self.assertTrue(edited, out)
        _, variants = bench("--views", "1", "--no-dense", "--no-counts", "--variants", "base")
        base = rows(variants)["base"]
        for t in edited:
            self.assertGreater(float(t["edit_frame_ms"]), 0.0)
            if t["region_req"] in ("0", "8") and t["clustering"] == "greedy":
                # the row's activity is the orbit's TF's (the variants table's base row)
                share = "%.1f%%" % (100.0 * int(t["active"]) / int(t["regions"]))
                self.assertEqual(share, base[9], t)


if __name__ == "__main__":
    unittest.main(argv=sys.argv[:1], verbosity=2)

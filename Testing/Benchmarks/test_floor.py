# SPDX-License-Identifier: BSD-3-Clause
"""floor.py on a variants table with figures worked out by hand."""
import io
import os
import sys
import unittest

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import floor  # noqa: E402

HEADER = ("| volume | size | variant | first | median | min | speedup | maxdiff | region | active "
          "| clusters | nodes | samples | nodes visited | nodes needed | intervals | rebuild ms "
          "| useful |\n|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n")


def row(volume, variant, median, samples="", useful="", size=1024):
    return "| %s | %d | %s | 1.0 | %s | 1.0 | 1.00 | 0 | 8 | 1%% | 1 | 1 | %s | 1 | 1 | 1 | 0.1 | %s |\n" % (
        volume, size, variant, median, samples, useful)


TABLE = ("### variants, window 1024^2\n\n" + HEADER
         # stock: 100 M samples in 10 ms = 10 G samples/s; 1 M useful -> 0.1 ms
         + row("stent", "stock", 10.0, "100000000", "1000000")
         # 20 M samples -> 2 ms floor; 5 ms = 2.5x it, 50x the useful floor, 2x stock
         + row("stent", "base", 5.0, "20000000")
         + row("stent", "off", 10.5)
         # listed twice: the median of 4 and 6 ms
         + row("stent", "r4", 4.0, "10000000") + row("stent", "r4", 6.0, "10000000")
         + row("ch2better", "stock", 30.0, "150000000", "50000000")
         + row("ch2better", "base", 31.0, "140000000")
         + "(base: jump coding 3, node layout 1)\n")


class Floor(unittest.TestCase):
    def setUp(self):
        self.rows = {(f["volume"], f["variant"]): f
                     for f in floor.floors(floor.parse(io.StringIO(TABLE)))}

    def test_rate_and_floors(self):
        f = self.rows[("stent", "base")]
        self.assertAlmostEqual(f["rate"], 1e7)  # samples per ms
        self.assertAlmostEqual(f["floor"], 2.0)
        self.assertAlmostEqual(f["over_floor"], 2.5)
        self.assertAlmostEqual(f["useful_floor"], 0.1)
        self.assertAlmostEqual(f["over_useful"], 50.0)
        self.assertAlmostEqual(f["speedup"], 2.0)
        self.assertAlmostEqual(f["target"], 2.5)

    def test_repeats_take_the_median(self):
        self.assertAlmostEqual(self.rows[("stent", "r4")]["ms"], 5.0)
        self.assertAlmostEqual(self.rows[("stent", "r4")]["floor"], 1.0)

    def test_rows_without_counts(self):
        f = self.rows[("stent", "off")]
        self.assertIsNone(f["samples"])
        self.assertIsNone(f["floor"])
        self.assertAlmostEqual(f["over_useful"], 105.0)

    def test_old_tables_without_stock_counts(self):
        # Before 2026-12-20: no useful column, no samples on the stock row.
        old = HEADER.replace(" | useful |", " |").replace("|---|---|---|\n", "|---|---|\n")
        old += "".join(r.replace(" |  |\n", " |\n") for r in (
            row("stent", "stock", 10.0), row("stent", "base", 5.0, "20000000")))
        rows = floor.floors(floor.parse(io.StringIO(old)))
        self.assertEqual(len(rows), 1)
        self.assertAlmostEqual(rows[0]["speedup"], 2.0)
        self.assertIsNone(rows[0]["rate"])
        self.assertIsNone(rows[0]["floor"])

    def test_report_summary(self):
        out = io.StringIO()
        floor.report(floor.floors(floor.parse(io.StringIO(TABLE)), {"base"}), out)
        text = out.getvalue()
        self.assertIn("| stent | 1024² | base | 10.00 | 10.00 | 5.00 | 2.00x | 20.00 M | 2.00 | 2.5x |",
                      text)
        # sparse geomean over stent alone; ch2better 30 / 31
        self.assertIn("| base | 1024² | 2.00x (1) | 0.97x |", text)
        self.assertNotIn("| r4 |", text)


# Stock frames of 1 ms fixed + 0.1 ms per M empty + 0.4 ms per M useful samples.
CLASSES = ("### variants, window 1024^2\n\n" + HEADER
           + row("stent", "stock", 11.3, "100000000", "1000000")  # 1 + 9.9 + 0.4
           + row("stent", "empty", 1.0)
           + row("stent", "base", 6.6, "20000000")  # floor 1 + 1.9 + 0.4 = 3.3
           + row("ch2better", "stock", 31.0, "150000000", "50000000")  # 1 + 10 + 20
           + row("ch2better", "empty", 1.0)
           + row("ch2better", "base", 31.0, "140000000"))  # floor 1 + 9 + 20 = 30


class ClassFloor(unittest.TestCase):
    def setUp(self):
        self.groups = floor.parse(io.StringIO(CLASSES))
        self.rows = floor.floors(self.groups, {"base"})

    def test_fixed_cost_from_the_empty_rows_or_given(self):
        self.assertEqual(floor.fixed_costs(self.groups), {1024: 1.0})
        self.assertEqual(floor.fixed_costs(self.groups, {1024: 2.0}), {1024: 2.0})
        self.assertEqual(floor.fixed_costs(floor.parse(io.StringIO(TABLE))), {})

    def test_costs_and_floors(self):
        costs = floor.add_class_floors(self.rows, self.groups, {1024: 1.0})
        a, b = costs[1024]
        self.assertAlmostEqual(a * 1e6, 0.1)
        self.assertAlmostEqual(b * 1e6, 0.4)
        f = {r["volume"]: r for r in self.rows}
        self.assertAlmostEqual(f["stent"]["stock_fit"], 11.3)
        self.assertAlmostEqual(f["stent"]["class_floor"], 3.3)
        self.assertAlmostEqual(f["stent"]["over_class"], 2.0)
        self.assertAlmostEqual(f["ch2better"]["class_floor"], 30.0)

    def test_no_fit_from_one_stock_row(self):
        one = floor.parse(io.StringIO(TABLE.replace("ch2better", "stent2").replace(
            "| stent2 | 1024 | stock |", "| stent2 | 1024 | none |")))
        self.assertEqual(floor.class_costs(one, {1024: 1.0}), {})

    def test_report(self):
        costs = floor.add_class_floors(self.rows, self.groups, {1024: 1.0})
        out = io.StringIO()
        floor.report_classes(self.rows, costs, {1024: 1.0}, out)
        text = out.getvalue()
        self.assertIn("| 1024² | 1.00 | 0.1000 | 0.4000 |", text)
        self.assertIn("| stent | 1024² | base | 11.30 | 11.30 | 6.60 | 3.30 | 2.00x | 3.30 |", text)


if __name__ == "__main__":
    unittest.main()

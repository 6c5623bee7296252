# SPDX-License-Identifier: BSD-3-Clause
"""How far each variant of a bvhv_egl_bench --variants run is from its floor.

Reads the variants tables (one per window) of one or more bench.md files
(scripts/gpu/run_on_device.sh writes them; the stock row must carry the
stock loop's samples and the useful ones, which the bench prints with
counts on since 2026-12-20) and prints, per volume and window:

- rate: the stock mapper's samples / its median frame time, what the GPU
  sustains on the stock ray loop;
- floor (ours): the variant's own samples at that rate, the time if
  skipping cost nothing beyond the samples it takes;
- floor (useful): only the samples that read a positive opacity at that
  rate, the floor of any lossless renderer at this step;
- the 4x target (stock / 4) and the variant's speedup.

Then the geometric mean speedup per variant over the sparse volumes (every
volume but ch2better, the dense one) and ch2better's own, against the
targets of issue 7 (>= 4x sparse, <= 3% slower dense).

With a frame's fixed cost per window (--fixed 1024=1.07,2048=3.1 in ms, or
the median of the `empty` variant's rows where the tables have them), a
floor by sample class as well (since 2026-12-23): VTK's composite loop
colours, shades and blends only the samples that read a positive opacity,
so a stock frame is modelled as fixed + a * empty samples + b * useful
samples, a and b fitted by least squares over the stock rows of a window
(each stock row's fit is printed beside it); a variant's class floor is
fixed + a * (its samples - useful) + b * useful: what its frame would take
if skipping cost nothing beyond the samples it takes, each at its class's
cost. (The bench's counts are the first view's, its times medians over the
views: both floors take them as they come.)

  python3 Testing/Benchmarks/floor.py OUT/a/bench.md OUT/b/bench.md [--variants base,r4]
      [--fixed 1024=1.07,2048=3.1]
"""
import argparse
import statistics
import sys

DENSE = "ch2better"


def parse(lines):
    """Rows of the variants tables: {(volume, window): {variant: [rows]}}."""
    groups = {}
    header = None
    for line in lines:
        if not line.startswith("|"):
            continue
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if cells[:3] == ["volume", "size", "variant"]:
            header = cells
            continue
        if header is None or len(cells) != len(header) or cells[0].startswith("---"):
            continue
        row = dict(zip(header, cells))
        key = (row["volume"], int(row["size"]))
        groups.setdefault(key, {}).setdefault(row["variant"], []).append(row)
    return groups


def number(row, column):
    """The cell as a float, or None when empty, absent or not a number."""
    text = (row.get(column) or "").split(" ")[0]
    try:
        return float(text)
    except ValueError:
        return None


def median_ms(rows):
    """A variant listed more than once (base,q0,base,q0): the median of its medians."""
    values = [v for v in (number(r, "median") for r in rows) if v is not None]
    return statistics.median(values) if values else None


def floors(groups, wanted=None):
    """Per (volume, window, variant): the figures of the floor table."""
    out = []
    for (volume, window), rows in sorted(groups.items()):
        if "stock" not in rows:
            continue
        stock = rows["stock"][0]
        stock_ms = median_ms(rows["stock"])
        stock_samples = number(stock, "samples")
        useful = number(stock, "useful")
        rate = stock_samples / stock_ms if stock_ms and stock_samples else None  # samples per ms
        for name, repeats in rows.items():
            if name.startswith(("stock", "no volume")) or (wanted and name not in wanted):
                continue
            ms = median_ms(repeats)
            samples = number(repeats[0], "samples")
            f = {"volume": volume, "window": window, "variant": name, "stock_ms": stock_ms,
                 "ms": ms, "speedup": stock_ms / ms if ms else None, "rate": rate,
                 "samples": samples, "useful": useful, "target": stock_ms / 4.0}
            f["floor"] = samples / rate if rate and samples is not None else None
            f["useful_floor"] = useful / rate if rate and useful is not None else None
            f["over_floor"] = ms / f["floor"] if f["floor"] else None
            f["over_useful"] = ms / f["useful_floor"] if f["useful_floor"] else None
            out.append(f)
    return out


def fixed_costs(groups, given=None):
    """The fixed cost of a frame per window (ms): `given`, else the median of
    the `empty` variant's medians at that window (absent: no class floor)."""
    out = dict(given or {})
    empties = {}
    for (volume, window), rows in groups.items():
        if window not in out and "empty" in rows:
            empties.setdefault(window, []).append(median_ms(rows["empty"]))
    for window, values in empties.items():
        values = [v for v in values if v is not None]
        if values:
            out[window] = statistics.median(values)
    return out


def class_costs(groups, fixed):
    """Per window: (a, b), ms per empty and per useful sample, fitted by least
    squares to stock_ms - fixed = a * (samples - useful) + b * useful over the
    window's stock rows with counts; absent where fewer than two rows or a
    singular fit."""
    sums = {}
    for (volume, window), rows in groups.items():
        if window not in fixed or "stock" not in rows:
            continue
        n, u = number(rows["stock"][0], "samples"), number(rows["stock"][0], "useful")
        ms = median_ms(rows["stock"])
        if n is None or u is None or ms is None:
            continue
        e, y = n - u, ms - fixed[window]
        s = sums.setdefault(window, [0.0] * 6)  # ee, eu, uu, ey, uy, count
        for i, v in enumerate((e * e, e * u, u * u, e * y, u * y, 1.0)):
            s[i] += v
    out = {}
    for window, (ee, eu, uu, ey, uy, count) in sums.items():
        det = ee * uu - eu * eu
        if count >= 2 and det > 1e-9 * ee * uu:
            out[window] = ((ey * uu - uy * eu) / det, (uy * ee - ey * eu) / det)
    return out


def add_class_floors(rows, groups, fixed):
    """Sets each row's class floor, ms / class floor and its stock row's fit;
    returns the fitted costs per window."""
    costs = class_costs(groups, fixed)
    for f in rows:
        f["class_floor"] = f["stock_fit"] = f["over_class"] = None
        ab = costs.get(f["window"])
        n = number(groups[(f["volume"], f["window"])]["stock"][0], "samples")
        if ab is None or f["useful"] is None or n is None:
            continue
        a, b = ab
        base = fixed[f["window"]]
        f["stock_fit"] = base + a * (n - f["useful"]) + b * f["useful"]
        if f["samples"] is not None:
            f["class_floor"] = base + a * (f["samples"] - f["useful"]) + b * f["useful"]
            f["over_class"] = f["ms"] / f["class_floor"] if f["ms"] else None
    return costs


def report_classes(rows, costs, fixed, out=sys.stdout):
    out.write("\n| window | fixed ms | ms per M empty samples | ms per M useful samples |\n"
              "|---|---|---|---|\n")
    for window, (a, b) in sorted(costs.items()):
        out.write("| %d² | %.2f | %.4f | %.4f |\n" % (window, fixed[window], a * 1e6, b * 1e6))
    out.write("\n| volume | window | variant | stock ms | stock fit ms | ms | class floor ms "
              "| ms / class floor | ms over it |\n|---|---|---|---|---|---|---|---|---|\n")
    for f in rows:
        if f.get("class_floor") is None:
            continue
        out.write("| %s | %d² | %s | %s | %s | %s | %s | %s | %s |\n" % (
            f["volume"], f["window"], f["variant"], fmt(f["stock_ms"], ".2f"),
            fmt(f["stock_fit"], ".2f"), fmt(f["ms"], ".2f"), fmt(f["class_floor"], ".2f"),
            fmt(f["over_class"], ".2f", "x"),
            fmt(f["ms"] - f["class_floor"] if f["ms"] else None, ".2f")))


def fmt(x, spec, suffix=""):
    return "n/a" if x is None else format(x, spec) + suffix


def geomean(values):
    values = [v for v in values if v]
    return statistics.geometric_mean(values) if values else None


def report(rows, out=sys.stdout):
    out.write("| volume | window | variant | stock ms | stock rate (G samples/s) | ms | speedup "
              "| samples | floor ms (its samples) | ms / floor | useful | floor ms (useful) "
              "| ms / useful floor | 4x target ms |\n")
    out.write("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n")
    for f in rows:
        out.write("| %s | %d² | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s |\n" % (
            f["volume"], f["window"], f["variant"], fmt(f["stock_ms"], ".2f"),
            fmt(f["rate"] and f["rate"] / 1e6, ".2f"), fmt(f["ms"], ".2f"),
            fmt(f["speedup"], ".2f", "x"), fmt(f["samples"] and f["samples"] / 1e6, ".2f", " M"),
            fmt(f["floor"], ".2f"), fmt(f["over_floor"], ".1f", "x"),
            fmt(f["useful"] and f["useful"] / 1e6, ".2f", " M"), fmt(f["useful_floor"], ".2f"),
            fmt(f["over_useful"], ".0f", "x"), fmt(f["target"], ".2f")))
    out.write("\n| variant | window | sparse volumes: geomean speedup (target >= 4x) "
              "| %s: speedup (target >= 0.97x) |\n|---|---|---|---|\n" % DENSE)
    keys = sorted({(f["variant"], f["window"]) for f in rows})
    for variant, window in keys:
        mine = [f for f in rows if f["variant"] == variant and f["window"] == window]
        sparse = [f["speedup"] for f in mine if f["volume"].split("@")[0] != DENSE]
        dense = [f["speedup"] for f in mine if f["volume"] == DENSE]
        out.write("| %s | %d² | %s (%d) | %s |\n" % (
            variant, window, fmt(geomean(sparse), ".2f", "x"), len(sparse),
            fmt(dense[0] if dense else None, ".2f", "x")))


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("bench", nargs="+", help="bench.md files of bvhv_egl_bench --variants runs")
    ap.add_argument("--variants", help="comma-separated variants to show (default: all)")
    ap.add_argument("--fixed", help="a frame's fixed cost per window in ms: 1024=1.07,2048=3.1 "
                    "(default: the empty variant's rows, where present)")
    args = ap.parse_args(argv)
    lines = []
    for path in args.bench:
        with open(path) as f:
            lines.extend(f)
    groups = parse(lines)
    if not groups:
        ap.error("no variants table in " + ", ".join(args.bench))
    wanted = set(args.variants.split(",")) if args.variants else None
    rows = floors(groups, wanted)
    report(rows)
    given = {}
    for item in (args.fixed.split(",") if args.fixed else []):
        window, ms = item.split("=")
        given[int(window)] = float(ms)
    fixed = fixed_costs(groups, given)
    costs = add_class_floors(rows, groups, fixed)
    if costs:
        report_classes(rows, costs, fixed)
    return 0


if __name__ == "__main__":
    sys.exit(main())

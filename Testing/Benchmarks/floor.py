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

  python3 Testing/Benchmarks/floor.py OUT/a/bench.md OUT/b/bench.md [--variants base,r4]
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
    args = ap.parse_args(argv)
    lines = []
    for path in args.bench:
        with open(path) as f:
            lines.extend(f)
    groups = parse(lines)
    if not groups:
        ap.error("no variants table in " + ", ".join(args.bench))
    wanted = set(args.variants.split(",")) if args.variants else None
    report(floors(groups, wanted))
    return 0


if __name__ == "__main__":
    sys.exit(main())

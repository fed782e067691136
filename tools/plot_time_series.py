#!/usr/bin/python3
"""Plot columns of a Talus time_series.csv against time, one panel per column.

The run driver writes <output_dir>/time_series.csv with the columns step, t, dt and then the
scene's own (CFL, Poisson iterations, divergence norm, kinetic energy, particle counts, ...).

Usage:
  /usr/bin/python3 tools/plot_time_series.py OUTPUT_DIR/time_series.csv [COLUMN ...]
      [-o plot.png] [--log COLUMN ...] [--x t]
Without COLUMN every column except step and t is drawn. Columns whose values span more than
three decades and are all positive get a logarithmic axis unless --linear is given.
"""
import argparse
import math
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from talus_csv import read_columns  # noqa: E402


def wants_log(values):
    finite = [v for v in values if math.isfinite(v)]
    return bool(finite) and min(finite) > 0 and max(finite) / min(finite) > 1e3


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("csv", help="time_series.csv of a run")
    parser.add_argument("columns", nargs="*", help="columns to draw (default: all but step and t)")
    parser.add_argument("-o", "--output", help="PNG to write (default: next to the CSV)")
    parser.add_argument("--x", default="t", help="column for the horizontal axis (default t)")
    parser.add_argument("--log", nargs="*", default=[], help="columns to draw on a log axis")
    parser.add_argument("--linear", action="store_true", help="never choose a log axis by itself")
    args = parser.parse_args()

    data = read_columns(args.csv)
    names = list(data)
    if args.x not in data:
        sys.exit(f"{args.csv} has no column '{args.x}'; it has: {', '.join(names)}")
    chosen = args.columns or [n for n in names if n not in ("step", "t", args.x)]
    unknown = [c for c in chosen if c not in data]
    if unknown:
        sys.exit(f"{args.csv} has no column {', '.join(unknown)}; it has: {', '.join(names)}")
    if not chosen:
        sys.exit(f"{args.csv} has no column to draw besides {args.x}")

    fig, axes = plt.subplots(len(chosen), 1, sharex=True, figsize=(7, 1.9 * len(chosen) + 0.8), squeeze=False)
    for ax, name in zip(axes[:, 0], chosen):
        ax.plot(data[args.x], data[name], lw=1.2)
        ax.set_ylabel(name)
        ax.grid(True, alpha=0.3)
        if name in args.log or (not args.linear and wants_log(data[name])):
            ax.set_yscale("log")
    axes[-1, 0].set_xlabel(args.x + (" (s)" if args.x == "t" else ""))
    fig.suptitle(args.csv, fontsize=9)
    fig.tight_layout()
    output = args.output or args.csv.rsplit(".", 1)[0] + ".png"
    fig.savefig(output, dpi=120)
    print(f"wrote {output}")


if __name__ == "__main__":
    main()

#!/usr/bin/python3
"""Lid-driven cavity centre lines of a Talus run against Ghia, Ghia & Shin (1982).

The cavity case writes to its -output_dir
  centerline_u.csv  columns y,u  (u along the vertical centre line x = 0.5)
  centerline_v.csv  columns x,v  (v along the horizontal centre line y = 0.5)
normalised by the lid speed and the cavity size. The reference tables are the ones the
verification tests use (tests/verification/data/, Ghia et al. 1982, J. Comput. Phys. 48,
387-411, Tables I and II).

Usage:
  /usr/bin/python3 tools/plot_cavity.py OUTPUT_DIR --re 100 [-o cavity.png]
  /usr/bin/python3 tools/plot_cavity.py OUTPUT_DIR --re 1000 --label "64x64 QUICK"
Prints the largest deviation from the table (in units of the lid speed) for each line.
"""
import argparse
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from talus_csv import read_columns  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
DATA = os.path.join(os.path.dirname(HERE), "tests", "verification", "data")


def read_csv(path):
    """{column: np.array} of a CSV written by Talus or of a reference table."""
    return {n: np.array(v) for n, v in read_columns(path).items()}


def ascending(x, f):
    """x and f sorted by x (Ghia's tables run from the lid down), as np.interp needs."""
    order = np.argsort(x)
    return x[order], f[order]


def ghia_line(component, re):
    """(coordinate, value) of Ghia's table for u(y) or v(x) at Reynolds number re."""
    coordinate = "y" if component == "u" else "x"
    path = os.path.join(DATA, f"ghia1982_{component}.csv")
    table = read_csv(path)
    column = f"re{re}"
    if column not in table:
        sys.exit(f"{path} has no column {column}; it has {', '.join(table)}")
    return ascending(table[coordinate], table[column])


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("output_dir", help="-output_dir of a cavity run")
    parser.add_argument("--re", type=int, required=True, help="Reynolds number of the run (100, 400, 1000, ...)")
    parser.add_argument("-o", "--output", help="PNG to write (default OUTPUT_DIR/cavity_centerlines.png)")
    parser.add_argument("--label", default="Talus", help="legend label of the run")
    args = parser.parse_args()

    u = read_csv(os.path.join(args.output_dir, "centerline_u.csv"))
    v = read_csv(os.path.join(args.output_dir, "centerline_v.csv"))
    gy, gu = ghia_line("u", args.re)
    gx, gv = ghia_line("v", args.re)
    # Deviation at the tabulated points, interpolating the run linearly between its cells.
    uy, uu = ascending(u["y"], u["u"])
    vx, vv = ascending(v["x"], v["v"])
    du = np.max(np.abs(np.interp(gy, uy, uu) - gu))
    dv = np.max(np.abs(np.interp(gx, vx, vv) - gv))
    print(f"Re={args.re}: max |u - Ghia| = {du:.4f}, max |v - Ghia| = {dv:.4f} (lid speed units)")

    fig, (a, b) = plt.subplots(1, 2, figsize=(10, 4.6))
    a.plot(uu, uy, "-", lw=1.5, label=args.label)
    a.plot(gu, gy, "o", mfc="none", color="k", label="Ghia et al. (1982)")
    a.set_xlabel("u / U_lid at x = 0.5")
    a.set_ylabel("y / L")
    a.set_title(f"vertical centre line, max dev {du:.3f}")
    b.plot(vx, vv, "-", lw=1.5, label=args.label)
    b.plot(gx, gv, "o", mfc="none", color="k", label="Ghia et al. (1982)")
    b.set_xlabel("x / L")
    b.set_ylabel("v / U_lid at y = 0.5")
    b.set_title(f"horizontal centre line, max dev {dv:.3f}")
    for ax in (a, b):
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=8)
    fig.suptitle(f"Lid-driven cavity, Re = {args.re}")
    fig.tight_layout()
    output = args.output or os.path.join(args.output_dir, "cavity_centerlines.png")
    fig.savefig(output, dpi=120)
    print(f"wrote {output}")


if __name__ == "__main__":
    main()

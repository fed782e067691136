"""Reading the CSV files Talus writes (a header line, '#' comment lines), for the scripts in tools/."""
import csv
import math
import os
import sys


def read_columns(path, hint=""):
    """{name: [floats]} in the header's order; a value that is not a number becomes NaN.

    A missing or empty file stops the script with a message (followed by `hint`, if given)."""
    if not os.path.exists(path):
        sys.exit(f"{path} is missing{': ' + hint if hint else ''}")
    with open(path, newline="") as f:
        rows = list(csv.reader(line for line in f if line.strip() and not line.startswith("#")))
    if not rows:
        sys.exit(f"{path} is empty")
    names = [n.strip() for n in rows[0]]
    columns = {n: [] for n in names}
    for row in rows[1:]:
        for name, value in zip(names, row):
            try:
                columns[name].append(float(value))
            except ValueError:
                columns[name].append(math.nan)
    return columns

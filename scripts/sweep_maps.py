#!/usr/bin/env python3
"""Heat maps of a sightline-sweep runs.csv: one metric over two axes, one panel per value of a third.

Usage: sweep_maps.py RUNS.csv [--x AXIS] [--y AXIS] [--facet AXIS] [--metric COLUMN] [--out PNG]
                     [--title TEXT]

The axes default to the CSV's first, second (and third) axis columns (those before `regular`);
the metric to t_settle. A cell whose run left the regular set is drawn black with a cross (and,
for exit_time, carries the exit time); a cell with no value because the errors never settled is
grey with a dash; under exit_time a run that stayed regular is white, marked "ok". Nothing is
drawn as a large number it is not. Exit 0, 2 for a bad CSV or an axis it does not have.
"""
import argparse
import csv
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.colors import LogNorm, Normalize  # noqa: E402

METRICS = ["exit_time", "max_e_pt", "rms_e_pt", "max_e_z", "rms_e_z", "t_settle", "min_abs_s3",
           "radius_min", "radius_max", "peak_f", "peak_tau", "saturated_time"]
LOG_METRICS = {"max_e_pt", "rms_e_pt", "max_e_z", "rms_e_z", "peak_tau", "radius_max"}


def fail(msg):
    print(f"sweep_maps: {msg}", file=sys.stderr)
    sys.exit(2)


def as_number(s):
    try:
        return float(s)
    except ValueError:
        return None


def ordered(values):
    """Distinct values: numerically sorted when all are numbers, else in order of appearance."""
    seen = list(dict.fromkeys(values))
    if all(as_number(v) is not None for v in seen):
        seen.sort(key=float)
    return seen


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("csv")
    ap.add_argument("--x")
    ap.add_argument("--y")
    ap.add_argument("--facet")
    ap.add_argument("--metric", default="t_settle", choices=METRICS)
    ap.add_argument("--out")
    ap.add_argument("--title")
    a = ap.parse_args()
    try:
        with open(a.csv, newline="") as f:
            rows = list(csv.DictReader(f))
            header = rows[0].keys() if rows else []
    except OSError as e:
        fail(f"{a.csv}: {e}")
    if not rows or "regular" not in header:
        fail(f"{a.csv}: not a sightline-sweep runs.csv (no rows, or no 'regular' column)")
    axes = list(header)[: list(header).index("regular")]
    x = a.x or (axes[0] if axes else None)
    y = a.y or (axes[1] if len(axes) > 1 else None)
    facet = a.facet or next((c for c in axes if c not in (x, y)), None)
    for name, col in (("--x", x), ("--y", y), ("--facet", facet)):
        if col is not None and col not in axes:
            fail(f"{name}: '{col}' is not an axis of {a.csv} ({', '.join(axes)})")
    if x is None or y is None:
        fail(f"{a.csv}: a map needs two axes, the sweep has {len(axes)}")
    rest = [c for c in axes if c not in (x, y, facet)]
    for c in rest:
        if len(set(r[c] for r in rows)) > 1:
            fail(f"axis '{c}' varies too: give it as --facet, or sweep it alone")
    xs, ys = ordered([r[x] for r in rows]), ordered([r[y] for r in rows])
    facets = ordered([r[facet] for r in rows]) if facet else [None]

    cells = {}
    for r in rows:
        key = (r[facet] if facet else None, r[x], r[y])
        if key in cells:
            fail(f"two runs at {facet}={key[0]}, {x}={key[1]}, {y}={key[2]}")
        cells[key] = r
    values = [as_number(r[a.metric]) for r in rows if as_number(r[a.metric]) is not None]
    log = a.metric in LOG_METRICS and values and min(values) > 0
    lo = min(values) if values else 0
    hi = max(values) if values else 1
    norm = LogNorm(lo, hi if hi > lo else lo * 10) if log else Normalize(lo, hi if hi > lo else lo + 1)
    cmap = plt.get_cmap("viridis")

    n = len(facets)
    fig, axs = plt.subplots(1, n, figsize=(min(3.6 * n, 16) + 1.4, 3.9), squeeze=False, layout="constrained")
    for ax, fv in zip(axs[0], facets):
        for i, xv in enumerate(xs):
            for j, yv in enumerate(ys):
                r = cells.get((fv, xv, yv))
                if r is None:
                    continue
                v = as_number(r[a.metric])
                left = r["regular"] == "0"
                if a.metric == "exit_time" and not left:
                    ax.add_patch(plt.Rectangle((i - .5, j - .5), 1, 1, color="white", ec="0.8"))
                    ax.text(i, j, "ok", ha="center", va="center", fontsize=7, color="tab:green")
                elif v is not None and not (left and a.metric != "exit_time"):
                    ax.add_patch(plt.Rectangle((i - .5, j - .5), 1, 1, color=cmap(norm(v))))
                    if left:
                        ax.text(i, j, "×", ha="center", va="center", fontsize=9, color="white")
                elif left:
                    ax.add_patch(plt.Rectangle((i - .5, j - .5), 1, 1, color="black"))
                    ax.text(i, j, "×", ha="center", va="center", fontsize=9, color="white")
                else:
                    ax.add_patch(plt.Rectangle((i - .5, j - .5), 1, 1, color="0.75"))
                    ax.text(i, j, "–", ha="center", va="center", fontsize=9, color="0.3")
        ax.set_xlim(-.5, len(xs) - .5)
        ax.set_ylim(-.5, len(ys) - .5)
        step_x = max(1, math.ceil(len(xs) / 8))
        step_y = max(1, math.ceil(len(ys) / 10))
        ax.set_xticks(range(0, len(xs), step_x), [f"{float(v):.3g}" if as_number(v) is not None else v
                                                  for v in xs[::step_x]], fontsize=7, rotation=30)
        ax.set_yticks(range(0, len(ys), step_y), [f"{float(v):.3g}" if as_number(v) is not None else v
                                                  for v in ys[::step_y]], fontsize=7)
        ax.set_xlabel(x, fontsize=8)
        ax.set_ylabel(y, fontsize=8)
        if fv is not None:
            ax.set_title(f"{facet} = {fv}", fontsize=9)
    sm = plt.cm.ScalarMappable(norm=norm, cmap=cmap)
    fig.colorbar(sm, ax=axs[0].tolist(), label=a.metric + (" (log)" if log else ""), shrink=0.9)
    legend = ("×: left the regular set at that time; ok: regular to the end" if a.metric == "exit_time"
              else "black ×: left the regular set; grey –: no value (never settled)")
    fig.suptitle((a.title + "\n" if a.title else "") + f"{a.metric} over {x} × {y}\n{legend}", fontsize=8.5,
                 x=0.01, ha="left")
    out = a.out or os.path.splitext(a.csv)[0] + f"_{a.metric}.png"
    fig.savefig(out, dpi=110, metadata={"Software": None})
    print(out)


if __name__ == "__main__":
    main()

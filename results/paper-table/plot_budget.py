#!/usr/bin/env python3
"""Reward and success rate against training iterations for the runs budget.sh continued.

Reads results/paper-table/budget/cells/<task>_n100_it<I>.json (inkctl eval reports; the table's
n = 100 cell is the 1,000-iteration point where that one is absent) and the table's no-op and
oracle rows of each task, and draws two panels (mean reward +- standard error,
success rate) with ImageMagick's convert (no other dependency: Python's standard library only).
  python3 results/paper-table/plot_budget.py [--cells DIR] [--table DIR] [--out docs/budget.png]
Prints the numbers it drew as a Markdown table.
"""
import argparse
import glob
import json
import os
import re
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
COLOURS = ["#1f5fa8", "#c2410c", "#15803d", "#7c3aed", "#a16207"]


def load(cells):
    runs = {}
    for path in sorted(glob.glob(os.path.join(cells, "*_n100_it*.json"))):
        m = re.match(r"(.+)_n100_it(\d+)\.json$", os.path.basename(path))
        with open(path) as f:
            j = json.load(f)
        runs.setdefault(m.group(1), []).append(
            (int(m.group(2)), j["mean_reward"], j["std_error"], j.get("success_rate", 0.0)))
    return runs


def add_table_points(runs, table):
    """The 1,000-iteration point of a run is the table's n = 100 cell (the same checkpoint on the
    same 100 test episodes; budget.sh checks the two agree), so it stands in where budget.sh has
    not evaluated it again."""
    for task, v in runs.items():
        path = os.path.join(table, "cells", f"{task}_n100.json")
        if all(i != 1000 for i, *_ in v) and os.path.exists(path):
            with open(path) as f:
                j = json.load(f)
            v.append((1000, j["mean_reward"], j["std_error"], j.get("success_rate", 0.0)))
        v.sort()


def reference(table, task, row):
    path = os.path.join(table, "cells", f"{task}_{row}.json")
    if not os.path.exists(path):
        return None
    with open(path) as f:
        return json.load(f)["mean_reward"]


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--cells", default=os.path.join(HERE, "budget", "cells"))
    ap.add_argument("--table", default=HERE)
    ap.add_argument("--out", default=os.path.join(HERE, "..", "..", "docs", "budget.png"))
    a = ap.parse_args()
    runs = load(a.cells)
    add_table_points(runs, a.table)
    if not runs:
        sys.exit(f"plot_budget: no evaluations in {a.cells} (run budget.sh first)")
    iters = sorted({i for v in runs.values() for i, *_ in v})
    W, H, panel_w, top, bottom, left = 1040, 480, 400, 50, 380, 80
    x0s = [left, left + panel_w + 110]

    def x_of(panel, it):  # iterations on a linear axis from 0 to the largest
        return x0s[panel] + panel_w * it / max(iters)

    def y_of(v):  # 0..1 on both panels
        return bottom - (bottom - top) * v

    draw = []
    text = []
    for p, title in enumerate(["mean reward (100 test episodes, +- s.e.)", "success rate (both circuits drawn)"]):
        x0 = x0s[p]
        draw.append(f"line {x0},{bottom} {x0 + panel_w},{bottom}")
        draw.append(f"line {x0},{bottom} {x0},{top}")
        for v in [0, 0.25, 0.5, 0.75, 1.0]:
            y = y_of(v)
            draw.append(f"line {x0 - 5},{y:.1f} {x0},{y:.1f}")
            text.append((x0 - 45, y + 5, f"{v:.2f}", "black"))
        for it in [0] + iters:
            x = x_of(p, it)
            draw.append(f"line {x:.1f},{bottom} {x:.1f},{bottom + 5}")
            text.append((x - 15, bottom + 22, f"{it}", "black"))
        text.append((x0 + panel_w / 2 - 40, bottom + 45, "iterations", "black"))
        text.append((x0, top - 20, title, "black"))
    series = []
    for k, (task, pts) in enumerate(sorted(runs.items())):
        col = COLOURS[k % len(COLOURS)]
        for p, idx in [(0, 1), (1, 3)]:
            poly = " ".join(f"{x_of(p, r[0]):.1f},{y_of(r[idx]):.1f}" for r in pts)
            series.append((col, f"polyline {poly}"))
            for r in pts:
                x, y = x_of(p, r[0]), y_of(r[idx])
                series.append((col, f"circle {x:.1f},{y:.1f} {x + 3:.1f},{y:.1f}"))
                if p == 0:
                    lo, hi = y_of(r[1] - r[2]), y_of(r[1] + r[2])
                    series.append((col, f"line {x:.1f},{lo:.1f} {x:.1f},{hi:.1f}"))
        noop = reference(a.table, task, "noop")
        if noop is not None:  # the no-op level: what doing nothing scores
            y = y_of(noop)
            series.append((col, f"line {x0s[0]:.1f},{y:.1f} {x0s[0] + 14:.1f},{y:.1f}"))
        text.append((left + 280 * k, H - 20, task, col))
    text.append((left, H - 2, "ticks on the left axis: the no-op level of each task (no action at all)", "black"))
    cmd = ["convert", "-size", f"{W}x{H}", "xc:white", "-fill", "none", "-stroke", "black",
           "-strokewidth", "1"]
    for d in draw:
        cmd += ["-draw", d]
    cmd += ["-strokewidth", "2"]
    for col, d in series:
        cmd += ["-stroke", col, "-draw", d]
    cmd += ["-stroke", "none", "-font", "DejaVu-Sans", "-pointsize", "13"]
    for x, y, s, col in text:
        cmd += ["-fill", col, "-draw", f"text {x:.0f},{y:.0f} '{s.replace(chr(39), '')}'"]
    cmd.append(a.out)
    subprocess.run(cmd, check=True)
    print(f"wrote {a.out}\n")
    print("| task | " + " | ".join(f"{i} iterations" for i in iters) + " |")
    print("|---|" + "---|" * len(iters))
    for task, pts in sorted(runs.items()):
        by = {r[0]: r for r in pts}
        cells = [f"{by[i][1]:.3f} +- {by[i][2]:.3f} ({by[i][3] * 100:.0f} %)" if i in by else "-"
                 for i in iters]
        print(f"| {task} | " + " | ".join(cells) + " |")


if __name__ == "__main__":
    main()

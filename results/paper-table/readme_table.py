#!/usr/bin/env python3
"""The README's paper-table rows, from the finished cells (never typed by hand):
    python3 results/paper-table/readme_table.py [TABLE_DIR]
Per task: the no-op, random and oracle rows, then n = 1, 10, 100 (mean reward +- standard error
over the test episodes, success rate, normalised gain), the paper's numbers last. A learned
cell is bold where it reaches the paper's number (two decimals) within one standard error; the
reference rows' +- is left out where it rounds to 0.000. A cell not finished
is "training" while its run folder exists, "-" before."""
import json
import os
import sys

TASKS = ["remove-obstacle", "remove-obstacles", "bridge-forbidden-zone", "bridge-forbidden-zones",
         "draw-above-circuit", "remove-obstacle+bridge-forbidden-zone", "all-in-one"]
PAPER = {"remove-obstacle": (1.00, 1.00, 1.00), "remove-obstacles": (0.94, 0.79, 0.97),
         "bridge-forbidden-zone": (0.98, 0.98, 0.94), "bridge-forbidden-zones": (0.86, 0.90, 0.95),
         "draw-above-circuit": (0.71, 0.87, 0.92),
         "remove-obstacle+bridge-forbidden-zone": (0.74, 0.81, 0.88),
         "all-in-one": (0.30, 0.42, 0.77)}
DEMOS = (1, 10, 100)


def cell(d, task, row):
    f = os.path.join(d, "cells", f"{task}_{row}.json")
    return json.load(open(f)) if os.path.exists(f) else None


def reward(c, se=True):
    s = f"{c['mean_reward']:.3f}"
    if se and round(c["std_error"], 3) > 0:
        s += f" +- {c['std_error']:.3f}"
    return s


def main():
    d = sys.argv[1] if len(sys.argv) > 1 else os.path.dirname(os.path.abspath(__file__))
    print("| task | no-op | random | oracle | n = 1 | n = 10 | n = 100 | paper 1 / 10 / 100 |")
    print("|---|---|---|---|---|---|---|---|")
    for task in TASKS:
        refs = {r: cell(d, task, r) for r in ("noop", "random", "oracle")}
        if not any(refs.values()):
            continue
        cols = []
        for r in ("noop", "random", "oracle"):
            c = refs[r]
            cols.append("-" if c is None else
                        f"{reward(c, r != 'oracle')} ({100 * c['success_rate']:.0f} %)")
        for i, n in enumerate(DEMOS):
            c = cell(d, task, f"n{n}")
            if c is None:
                cols.append("training" if os.path.isdir(os.path.join(d, "runs", f"{task}_n{n}"))
                            else "-")
                continue
            m, se, paper = c["mean_reward"], c["std_error"], PAPER[task][i]
            s = f"{m:.3f} +- {se:.3f}"
            if m + se >= paper - 0.005:  # the paper gives two decimals
                s = f"**{s}**"
            extra = f"{100 * c['success_rate']:.0f} %"
            o, z = refs["oracle"], refs["noop"]
            if o and z and o["mean_reward"] - z["mean_reward"] > 0.01:
                extra += f", g {(m - z['mean_reward']) / (o['mean_reward'] - z['mean_reward']):.2f}"
            cols.append(f"{s} ({extra})")
        cols.append(" / ".join(f"{p:.2f}" for p in PAPER[task]))
        print(f"| {task} | " + " | ".join(cols) + " |")


if __name__ == "__main__":
    main()

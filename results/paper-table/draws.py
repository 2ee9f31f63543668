#!/usr/bin/env python3
"""Summarises draws.sh's single-demonstration cells beside the table's own n = 1 cell.

    python3 results/paper-table/draws.py TASK     (prints a Markdown table)

Per draw: the demonstration's train seed, mean total reward +- standard error over the table's
100 test episodes, success rate, failed picks and how many of them were at an electrode bar,
failed places (after a good pick). For bridge-forbidden-zone also how many ramps went on the line
of the zone (the line the oracle bridges: the electrode line nearest the oracle's place) and their
median (largest) distance from it; for the other tasks how many good picks took an object back
out of the waste zone (a pick spent there leaves an obstacle on a line).
Then the mean over the draws (the table's cell included) +- the standard error across draws:
what "n = 1" scores when the one demonstration is itself drawn at random.
"""
import json
import math
import pathlib
import sys

from readme_table import PAPER  # the paper's numbers, typed once

here = pathlib.Path(__file__).resolve().parent
root = here.parent.parent


def bars(task):
    """Electrode bar rectangles (cx, cy, half x, half y) of the task's shipped scene."""
    scene = json.loads((root / "scenes" / f"{task}.json").read_text())
    out = []
    for b in scene["electrodes"]["bars"]:
        c, s, co = b["center"], math.sin(b["yaw"]), abs(math.cos(b["yaw"]))
        hx = co * b["length"] / 2 + abs(s) * b["width"] / 2
        hy = abs(s) * b["length"] / 2 + co * b["width"] / 2
        out.append((c[0], c[1], hx, hy))
    return out


def waste_zone(task):
    """The waste zone (min x, min y, max x, max y) of the task's shipped scene (the generator's)."""
    z = json.loads((root / "scenes" / f"{task}.json").read_text())["waste_zone"]
    return (*z["min"], *z["max"])


def from_waste(eps, zone):
    """Good picks inside the waste zone: an object taken back out of it."""
    x0, y0, x1, y1 = zone
    n = sum(s.get("pick_status", "ok") == "ok" and x0 <= s["pick"]["x"] <= x1
            and y0 <= s["pick"]["y"] <= y1 for e in eps for s in e["step_log"])
    return f" {n} |"


def at_bar(p, rects, margin=0.01):
    return any(abs(p["x"] - cx) <= hx + margin and abs(p["y"] - cy) <= hy + margin
               for cx, cy, hx, hy in rects)


def nearest(y, lines):
    return min(lines, key=lambda l: abs(l - y))


def on_zone_line(eps, lines):
    """Episodes whose ramp went on the zone's line (nearest line to the place = the oracle's),
    and the median (largest) distance of those ramps from the line (the oracle puts it on the line)."""
    off = []
    for e in eps:
        s = e["step_log"][0]
        y, line = s["place"]["y"], nearest(s["oracle"]["place"]["y"], lines)
        if nearest(y, lines) == line:
            off.append(abs(y - line))
    off.sort()
    med, top = (off[len(off) // 2], off[-1]) if off else (float("nan"), float("nan"))
    return f" {len(off)} / {len(eps)}, {1000 * med:.0f} ({1000 * top:.0f}) mm off it |"


def row(name, seed, cell, rects, lines, zone):
    eps = cell["per_episode"]
    picks = [s for e in eps for s in e["step_log"]]
    failed = [s for s in picks if s.get("pick_status", "ok") != "ok"]
    # Places that failed after a good pick (a failed pick has no place of its own).
    places = sum(s.get("place_status", "ok") != "ok" for s in picks if s not in failed)
    nbar = sum(at_bar(s["pick"], rects) for s in failed)
    r = cell["mean_reward"]
    return r, (f"| {name} | {seed} | {r:.3f} +- {cell['std_error']:.3f} | "
               f"{100 * cell['success_rate']:.0f} % | {len(failed)} / {len(picks)} | {nbar} | {places} |"
               + (on_zone_line(eps, lines) if lines else from_waste(eps, zone)))


def main():
    task = sys.argv[1] if len(sys.argv) > 1 else "remove-obstacles"
    rects = bars(task)
    # Electrode lines (bar centres' y) where the ramp's line is the question.
    zl = sorted({cy for _, cy, _, _ in rects}) if task == "bridge-forbidden-zone" else []
    zone = None if zl else waste_zone(task)
    extra = " ramp on the zone's line |" if zl else " picks from the waste zone |"
    lines = ["| cell | demonstration (train seed) | reward | success | failed picks | at a bar | failed places |" + extra,
             "|---|---|---|---|---|---|---|---|"]
    rewards = []
    table_cell = here / "cells" / f"{task}_n1.json"
    if table_cell.exists():
        r, line = row("table n1", 0, json.loads(table_cell.read_text()), rects, zl, zone)
        rewards.append(r)
        lines.append(line)
    for f in sorted((here / "draws" / "cells").glob(f"{task}_n1_d*.json"),
                    key=lambda p: int(p.stem.rsplit("_d", 1)[1])):
        cell = json.loads(f.read_text())
        # The one demonstration draws.sh trained on (its demos.json, kept in the cell).
        d = f.stem.rsplit("_d", 1)[1]
        seed = cell.get("demonstrations", {}).get("accepted_seeds", ["?"])[0]
        r, line = row(f"draw d{d}", seed, cell, rects, zl, zone)
        rewards.append(r)
        lines.append(line)
    k = len(rewards)
    if k:
        m = sum(rewards) / k
        se = math.sqrt(sum((x - m) ** 2 for x in rewards) / (k - 1) / k) if k > 1 else 0.0
        lines.append(f"| mean of {k} draws | - | {m:.3f} +- {se:.3f} (across draws) | - | - | - | - | - |")
    lines.append(f"\npaper n = 1: {PAPER[task][0]:.2f}")
    print("\n".join(lines))


if __name__ == "__main__":
    main()

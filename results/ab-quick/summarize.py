#!/usr/bin/env python3
"""Markdown table of the A/B runs: per configuration and task the mean total reward +- standard
error over all test episodes of both training seeds (2 x 50), each seed's mean, the success rate
(both circuits drawn; blank where the binary did not record it) and the normalised gain against
the no-op and oracle rows of references/. Usage: results/ab-quick/summarize.py"""
import json, math, os, sys

here = os.path.dirname(os.path.abspath(__file__))
tasks = ["draw-above-circuit", "all-in-one"]
configs = ["base", "all", "env", "env+init", "env+augment", "env+labels"]


def load(path):
    try:
        with open(path) as f:
            return json.load(f)
    except OSError:
        return None


def stats(rewards):
    n = len(rewards)
    m = sum(rewards) / n
    se = math.sqrt(sum((r - m) ** 2 for r in rewards) / (n - 1) / n) if n > 1 else 0.0
    return m, se


ref = {t: {a: load(f"{here}/references/eval_{t}_{a}.json") for a in ("noop", "oracle")} for t in tasks}
print("| config | task | reward (2 x 50 episodes) | seed 0 | seed 1 | success | gain |")
print("|---|---|---|---|---|---|---|")
for c in configs:
    for t in tasks:
        evs = [load(f"{here}/{c}/eval_{t}_s{s}.json") for s in (0, 1)]
        if not any(evs):
            continue
        rewards, succ, per = [], [], []
        for e in evs:
            if not e:
                per.append("-")
                continue
            rs = [p["reward"] for p in e["per_episode"]]
            rewards += rs
            per.append("%.3f +- %.3f" % stats(rs))
            if "success" in e["per_episode"][0]:
                succ += [p["success"] for p in e["per_episode"]]
        m, se = stats(rewards)
        s = "%.0f %%" % (100 * sum(succ) / len(succ)) if succ else ""
        g = ""
        if ref[t]["noop"] and ref[t]["oracle"]:
            n0, o = ref[t]["noop"]["mean_reward"], ref[t]["oracle"]["mean_reward"]
            if o - n0 > 0.01:
                g = "%.2f" % ((m - n0) / (o - n0))
        print(f"| {c} | {t} | {m:.3f} +- {se:.3f} | {per[0]} | {per[1]} | {s} | {g} |")
for t in tasks:
    for a in ("noop", "oracle"):
        e = ref[t][a]
        if e:
            print(f"| {a} | {t} | {e['mean_reward']:.3f} +- {e['std_error']:.3f} (50) | | | "
                  f"{100 * e['success_rate']:.0f} % | |")

#!/usr/bin/env python3
"""Cost at 0.8 over marrt's own cost at 0.5, per instance of the scale protocol.

Usage: ratio.py HALF.jsonl EIGHT.jsonl [EIGHT_BEFORE.jsonl]
HALF: results at 0.5 (docs/reports/2026-12-17-scale/marrt-0.5/results.jsonl); EIGHT: results
at 0.8 (a run of `scripts/scale-protocol.sh --only marrt --separations 0.8`); EIGHT_BEFORE:
an earlier 0.8 run to set beside it (docs/reports/2026-12-17-scale/marrt-0.8/results.jsonl).
Prints solved counts, the mean and maximum ratio, how many exceed 1.3, and the mean per map
and rung."""
import json
import sys
from collections import defaultdict


def load(path):
    out = {}
    for line in open(path):
        d = json.loads(line)
        out[d["name"]] = d
    return out


def rung(name):
    base, k = name.rsplit("-k", 1)
    return base.rsplit("-random-", 1)[0], int(k)


half = load(sys.argv[1])
runs = [(p, load(p)) for p in sys.argv[2:]]
for path, eight in runs:
    solved = sum(1 for d in eight.values() if d["status"] == "solved")
    ratios = {}
    for name, d in eight.items():
        h = half.get(name)
        if d["status"] == "solved" and h and h["status"] == "solved":
            ratios[name] = d["cost"] / h["cost"]
    r = list(ratios.values())
    print(f"{path}: {solved}/{len(eight)} solved; ratio over {len(r)}: mean {sum(r) / len(r):.2f}, "
          f"max {max(r):.2f}, above 1.3: {sum(1 for x in r if x > 1.3)}")
    by = defaultdict(list)
    for name, x in ratios.items():
        by[rung(name)].append(x)
    print("  " + "; ".join(f"{m} {k} {sum(v) / len(v):.2f}" for (m, k), v in sorted(by.items())))

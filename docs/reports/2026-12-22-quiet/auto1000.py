#!/usr/bin/env python3
"""auto against each single configuration at 1000 agents (auto1000.json's run): final cost per
instance and configuration, and auto's cost over the best single configuration's.
Usage: auto1000.py RESULTS.jsonl"""
import json, statistics, sys
from collections import defaultdict

cost = defaultdict(dict)
for line in open(sys.argv[1]):
    d = json.loads(line)
    inst, label = d["key"].split("|")[0].rsplit("/", 1)[-1], d["key"].split("|")[1]
    cost[inst][label] = d["cost"] if d["status"] == "solved" else None
labels = ["auto", "lacam", "pp", "lns", "lns-warm-lacam"]
print("| instance | " + " | ".join(f"`{l}`" for l in labels) + " | auto / best single |")
print("|---|" + "---:|" * (len(labels) + 1))
ratios = []
for inst in sorted(cost):
    c = cost[inst]
    singles = [v for l, v in c.items() if l != "auto" and v is not None]
    r = c.get("auto") / min(singles) if singles and c.get("auto") else None
    if r:
        ratios.append(r)
    cells = [f"{c[l]:,}" if c.get(l) else "–" for l in labels]
    print(f"| {inst} | " + " | ".join(cells) + f" | {r:.3f} |" if r else " | – |")
print(f"\nauto / best single: mean {statistics.mean(ratios):.3f}, max {max(ratios):.3f}, "
      f"within 1 %: {sum(1 for r in ratios if r <= 1.01)} of {len(ratios)}")

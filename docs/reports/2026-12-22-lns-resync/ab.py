"""Pairs ab.sh's A and B solves by instance and seed: excess over the lower bound B / A, and
LNS iterations B / A. Usage: ab.py RESULTS.jsonl"""
import collections
import json
import statistics
import sys

rows = [json.loads(line) for line in open(sys.argv[1])]
pairs = collections.defaultdict(dict)
for r in rows:
    pairs[(r["tag"], r["seed"])][r["v"]] = r
excess, iters = [], []
print("| instance | seed | A cost | B cost | excess B / A | iterations A → B | catch-up work A → B |")
print("|---|---:|---:|---:|---:|---:|---:|")
for (tag, seed), d in sorted(pairs.items()):
    if "A" not in d or "B" not in d:
        continue
    a, b = d["A"], d["B"]
    e = (b["cost"] - b["lb"]) / (a["cost"] - a["lb"])
    excess.append(e)
    it = f"{a['it']} → {b['it']}" if a["it"] else "–"
    if a["it"]:
        iters.append(b["it"] / a["it"])
    print(f"| {tag} | {seed} | {a['cost']} | {b['cost']} | {e:.3f} | {it} | {a['sync']} → {b['sync']} |")
print(f"\nexcess B / A: mean {statistics.mean(excess):.3f}, median {statistics.median(excess):.3f}"
      f" over {len(excess)} pairs", end="")
if iters:
    print(f"; iterations B / A: mean {statistics.mean(iters):.3f}"
          f" (range {min(iters):.2f}–{max(iters):.2f})")
else:
    print()

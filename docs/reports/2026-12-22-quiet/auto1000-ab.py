"""Pairs auto1000-ab.sh's A and B results per instance and round: B/A cost, mean and median."""
import glob, json, os, statistics, sys
out = sys.argv[1]
rows = {}
for f in glob.glob(os.path.join(out, "*.json")):
    side, rest = os.path.basename(f).split("-", 1)
    d = json.loads(open(f).readline())
    rows.setdefault(rest[:-5], {})[side] = d
ratios = []
for k in sorted(rows):
    a, b = rows[k].get("A"), rows[k].get("B")
    if a and b and a["cost"] and b["cost"]:
        ratios.append(b["cost"] / a["cost"])
        print(f"{k}: A {a['cost']} B {b['cost']} B/A {b['cost'] / a['cost']:.3f}  B time_ms_by {b['stats'].get('time_ms_by')}")
print(f"B/A: mean {statistics.mean(ratios):.3f}, median {statistics.median(ratios):.3f}, over {len(ratios)}")

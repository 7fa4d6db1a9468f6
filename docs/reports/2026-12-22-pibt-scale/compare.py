#!/usr/bin/env python3
"""This report's ladders against the quiet report's (binary 18eb7ab): per instance, LaCAM's
first plan (its comp_time) and marrt's at 0.5, marrt's final cost at 0.5 and at 0.8, from
both runs. Usage: compare.py OUT_DIR (this run's ladder output, ladders.sh) QUIET_JSONL."""
import json, os, sys

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "2026-12-22-scale10k"))
out, quiet = sys.argv[1], sys.argv[2]


from result_line import result_line


def lacam(path):
    r = dict(l.strip().split("=", 1) for l in open(path) if "=" in l)
    return (int(r["comp_time"]) / 1e3, int(r["sum_of_loss"])) if r.get("solved") == "1" else None


def now(config, inst):
    base = os.path.join(out, config, inst)
    if config == "lacam":
        return lacam(base + ".out.txt") if os.path.exists(base + ".time") else None
    if not os.path.exists(base + ".time"):
        return None
    r = result_line(base + ".out")
    return (r["first_solution_ms"] / 1e3, r["cost"]) if r["status"] == "solved" else None


before = {}
for l in open(quiet):
    d = json.loads(l)
    r = d["result"]
    if d["config"] == "lacam":
        v = (int(r["comp_time"]) / 1e3, int(r["sum_of_loss"])) if r.get("solved") == "1" else None
    else:
        v = (r["first_solution_ms"] / 1e3, r["cost"]) if r.get("status") == "solved" else None
    before[(d["config"], d["instance"])] = v

f = lambda v: "–" if v is None else f"{v[0]:.1f} s, " + f"{v[1]:,}".replace(",", " ")
print("| instance | LaCAM | `auto` 0.5 before | `auto` 0.5 now | `auto` 0.8 before | `auto` 0.8 now |")
print("|---|---|---|---|---|---|")
insts = sorted({i for (_, i) in before}, key=lambda s: (s.rsplit("-", 2)[0], s.rsplit("-", 2)[1], int(s.rsplit("-", 1)[1])))
for i in insts:
    cells = [f(now("lacam", i)), f(before.get(("new05", i))), f(now("new05", i))]
    if ("new08", i) in before or os.path.exists(os.path.join(out, "new08", i + ".time")):
        cells += [f(before.get(("new08", i))), f(now("new08", i))]
    else:
        cells += ["", ""]
    print(f"| {i} | " + " | ".join(cells) + " |")

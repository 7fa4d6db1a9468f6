#!/usr/bin/env python3
"""Tables of a ladder run (ladder.sh): per instance and configuration, solved, first plan
time (s; LaCAM's and lacam3's own comp_time, which excludes loading, and the process's wall
time), final cost (sum of loss) and peak memory (MB)."""
import json, os, sys, collections

from result_line import result_line


out = sys.argv[1]
rows = collections.OrderedDict()
configs = [c for c in ["new05", "fast05", "old05", "lacam", "lacam3", "new08"] if os.path.isdir(os.path.join(out, c))]
for c in configs:
    for f in sorted(os.listdir(os.path.join(out, c))):
        if not f.endswith(".time"):
            continue
        inst = f[:-5]
        base = os.path.join(out, c, inst)
        try:
            wall, kb, code = open(base + ".time").read().split()[-3:]
        except ValueError:
            continue
        cell = {"wall": float(wall), "mb": int(kb) / 1024}
        if c in ("lacam", "lacam3"):
            kv = {}
            try:
                for line in open(base + ".out.txt"):
                    if "=" in line:
                        k, v = line.strip().split("=", 1)
                        kv[k] = v
            except FileNotFoundError:
                pass
            cell["solved"] = kv.get("solved") == "1"
            cell["cost"] = int(kv["sum_of_loss"]) if cell["solved"] else None
            # LaCAM stops at its first plan: comp_time is it. lacam3's first plan time is
            # not in its output; its comp_time is the whole run.
            cell["first"] = int(kv["comp_time"]) / 1e3 if cell["solved"] and c == "lacam" else None
        else:
            try:
                d = result_line(base + ".out")
            except (ValueError, FileNotFoundError):
                continue
            cell["solved"] = d["status"] == "solved"
            cell["cost"] = d.get("cost")
            cell["first"] = d["first_solution_ms"] / 1e3 if d.get("first_solution_ms") else None
            cell["lb"] = d.get("lower_bound")
        rows.setdefault(inst, {})[c] = cell

def fmt(cell):
    if cell is None:
        return "·"
    if not cell["solved"]:
        return "– (%.0f MB)" % cell["mb"]
    first = "%.1f s, " % cell["first"] if cell.get("first") is not None else ""
    return "%s%s, %.0f MB" % (first, f"{cell['cost']:,}".replace(",", " "), cell["mb"])

print("| instance | " + " | ".join(configs) + " |")
print("|---|" + "---|" * len(configs))
for inst, cells in rows.items():
    print(f"| {inst} | " + " | ".join(fmt(cells.get(c)) for c in configs) + " |")
solved = {c: sum(1 for r in rows.values() if r.get(c, {}).get("solved")) for c in configs}
ran = {c: sum(1 for r in rows.values() if c in r) for c in configs}
print("| solved | " + " | ".join(f"{solved[c]} / {ran[c]}" for c in configs) + " |")

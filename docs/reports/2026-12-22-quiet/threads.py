#!/usr/bin/env python3
"""Tables of threads.sh's runs: per instance, excess over the lower bound (cost - lower_bound)
of `auto` and of `lns -P warm_start=lacam` at one and two threads (each round's own pair, and
their mean), LNS iterations at one and two threads, and lacam3's sum_of_loss with and without
its own multi-threading. Usage: threads.py OUT_DIR/threads"""
import glob, json, os, re, statistics, sys

d = sys.argv[1]
runs = {}
for f in glob.glob(os.path.join(d, "*.json")):
    m = re.match(r"(.*)-(auto|lns)-t(\d)-r(\d+)\.json$", os.path.basename(f))
    if not m:
        continue
    try:
        r = json.loads(open(f).readline())
    except ValueError:
        continue
    runs[(m[1], m[2], int(m[3]), int(m[4]))] = r
insts = sorted({k[0] for k in runs})
def l3(inst, mt):
    kv = {}
    try:
        for line in open(os.path.join(d, f"{inst}-lacam3-{mt}.txt")):
            if "=" in line:
                k, v = line.strip().split("=", 1)
                kv[k] = v
    except FileNotFoundError:
        return None
    return int(kv["sum_of_loss"]) if kv.get("solved") == "1" else None
print("| instance | lower bound | `auto` excess, 1 thread | 2 threads | **2 / 1** | `lns` excess, 1 thread | 2 threads | **2 / 1** | LNS iterations 1 → 2 threads | lacam3 `--no-multi-thread` | lacam3 multi-threaded |")
print("|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|")
ratios = {"auto": [], "lns": []}
iters = []
for inst in insts:
    row = [inst]
    lb = None
    cells = []
    for a in ("auto", "lns"):
        ex = {1: [], 2: []}
        for (i, aa, th, r), res in runs.items():
            if i == inst and aa == a and res.get("status") == "solved":
                lb = res["lower_bound"]
                ex[th].append(res["cost"] - res["lower_bound"])
        if ex[1] and ex[2]:
            m1, m2 = statistics.mean(ex[1]), statistics.mean(ex[2])
            ratios[a].append(m2 / m1)
            cells += [f"{m1:,.0f} ({', '.join(f'{x:,}' for x in ex[1])})", f"{m2:,.0f} ({', '.join(f'{x:,}' for x in ex[2])})", f"**{m2 / m1:.3f}**"]
        else:
            cells += ["–", "–", "–"]
    it = {th: [res["stats"].get("lns_iterations") for (i, aa, t, r), res in runs.items()
                if i == inst and aa == "lns" and t == th and res.get("status") == "solved"] for th in (1, 2)}
    if it[1] and it[2]:
        a1, a2 = statistics.mean(it[1]), statistics.mean(it[2])
        iters.append(a2 / a1)
        cells.append(f"{a1:.0f} → {a2:.0f} ({a2 / a1:.2f}×)")
    else:
        cells.append("–")
    s, m = l3(inst, "single"), l3(inst, "multi")
    cells += [f"{s - lb:,}" if s and lb else "–", f"{m - lb:,}" if m and lb else "–"]
    print(f"| {inst} | {lb:,} | " + " | ".join(cells) + " |")
for a, r in ratios.items():
    if r:
        print(f"\n{a}: mean of the per-instance 2/1 excess ratios {statistics.mean(r):.3f} over {len(r)}")
if iters:
    print(f"lns iterations, two threads / one: mean {statistics.mean(iters):.2f}×")
print("\n(lacam3 columns: its sum_of_loss minus marrt's lower bound, the same quantity as the excess)")

#!/usr/bin/env python3
"""Checks every plan of a protocol results file with `marrt validate`, one scenario at a time
(each line against its scenario's first `num_agents` agents, at the separation it records).
Usage: validate.py MARRT RESULTS.jsonl [DATA_DIR]   (DATA_DIR default data/movingai)"""
import collections, json, os, subprocess, sys, tempfile

marrt, results = sys.argv[1], sys.argv[2]
data = sys.argv[3] if len(sys.argv) > 3 else "data/movingai"
by_scen = collections.defaultdict(list)
for line in open(results):
    d = json.loads(line)
    by_scen[(d["map"], d["scen"])].append(line)
bad = 0
for (m, s), lines in sorted(by_scen.items()):
    with tempfile.NamedTemporaryFile("w", suffix=".jsonl", delete=False) as f:
        f.writelines(lines)
    r = subprocess.run([marrt, "validate", "--map", f"{data}/{m}/{m}.map",
                        "--scen", f"{data}/{m}/{s}.scen", f.name], capture_output=True, text=True)
    os.unlink(f.name)
    verdict = (r.stdout + r.stderr).strip().splitlines()[-1]
    print(f"{s}: exit {r.returncode}: {verdict}")
    bad += r.returncode != 0
print(f"{len(by_scen)} scenarios, {sum(map(len, by_scen.values()))} lines, {bad} with a non-zero exit")

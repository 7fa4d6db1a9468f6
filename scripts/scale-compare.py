#!/usr/bin/env python3
"""Compares marrt's default algorithm with lacam3 on the scale protocol's outputs.

Reads what scripts/scale-protocol.sh wrote under OUT_DIR -- lacam3's outputs
(OUT_DIR/lacam3/MAP/random-K/N.txt: `solved=`, `sum_of_loss=`, `sum_of_loss_lb=`,
`comp_time_initial_solution=`, `comp_time=`) and marrt's result lines
(OUT_DIR/marrt-SEP/results.jsonl, one directory per separation) -- and prints a Markdown
table per map and agent count (solved counts of both, marrt's at 0.8, mean final cost over
the instances both solved at 0.5, median first-plan times) followed by the totals against
each criterion of the scale target:

  1. at separation 0.5 marrt solves at least as many instances as lacam3;
  2. over the instances both solved at 0.5, marrt's mean final `cost` is at most lacam3's
     mean `sum_of_loss` (the same quantity: time steps spent before an agent's final arrival);
  3. over those instances, marrt's median first-plan time is within 1.5x lacam3's;
  4. at separation 0.8 marrt solves at least 95 % of what lacam3 solves at 0.5;
  5. every marrt plan passes the validator.

Criterion 5: marrt's solve validates every plan before it reports it (a rejected plan becomes
`status: "error"`), so the table counts error lines and lines missing from a results file.
With --validate it also re-checks every solved line independently with `marrt validate
--map --scen --agents --separation` (paths, the separation rule and the reported costs), and
lacam3's plans too, at 0.5, reported with its `sum_of_loss` as their cost: a pass confirms
both that they are valid under marrt's rule and that the two costs compared are one quantity.

With --publish DIR it also writes what the repository keeps (docs/reports/<date>-scale/):
DIR/compare.md (this output), DIR/lacam3.jsonl (one summary line per lacam3 run) and, per
separation, DIR/marrt-SEP/ holding results.jsonl without the plans' paths (the plans of a
1000-agent ladder run to hundreds of MB; re-run the protocol to get them) and the
experiment's scale.md and SVG figures.

With --lacam3-summary FILE, lacam3's side comes from a lacam3.jsonl a --publish wrote (the
repository's docs/reports/2026-12-17-scale/lacam3.jsonl) instead of OUT_DIR/lacam3/.

Usage: scripts/scale-compare.py OUT_DIR [--validate] [--marrt BIN] [--publish DIR]
                                [--lacam3-summary FILE]
"""

import argparse
import json
import os
import re
import shutil
import statistics
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
DATA = os.path.join(HERE, "data", "movingai")
BASE_SEP = "0.5"
HIGH_SEP = "0.8"
NAME = re.compile(r"^(?P<map>.+)-random-(?P<k>\d+)-k(?P<n>\d+)$")


def read_lacam3(root):
    """(map, k, n) -> lacam3's fields (ints where numeric) and its wall seconds."""
    runs = {}
    base = os.path.join(root, "lacam3")
    if not os.path.isdir(base):
        return runs
    for map_name in sorted(os.listdir(base)):
        for scen in sorted(os.listdir(os.path.join(base, map_name))):
            k = int(scen.removeprefix("random-"))
            d = os.path.join(base, map_name, scen)
            for f in os.listdir(d):
                if not f.endswith(".txt"):
                    continue
                n = int(f[: -len(".txt")])
                fields = {}
                with open(os.path.join(d, f)) as fh:
                    for line in fh:
                        key, eq, value = line.rstrip("\n").partition("=")
                        if key == "solution":
                            break  # the plan, one line per timestep, follows to the end
                        if not eq or key in ("starts", "goals", "checkpoints"):
                            continue
                        try:
                            fields[key] = int(value)
                        except ValueError:
                            fields[key] = value
                wall = os.path.join(d, f"{n}.wall")
                if os.path.exists(wall):
                    with open(wall) as fh:
                        fields["wall_s"] = float(fh.read().strip() or "nan")
                runs[(map_name, k, n)] = fields
    return runs


def read_lacam3_summary(path):
    """The same as read_lacam3, from the lines publish() wrote."""
    runs = {}
    with open(path) as fh:
        for raw in fh:
            f = json.loads(raw)
            runs[(f.pop("map"), f.pop("scenario"), f.pop("agents"))] = f
    return runs


def read_marrt(root):
    """separation -> (map, k, n) -> result line; and the path of each results file."""
    by_sep, files = {}, {}
    for d in sorted(os.listdir(root)):
        if not d.startswith("marrt-"):
            continue
        sep = d.removeprefix("marrt-")
        path = os.path.join(root, d, "results.jsonl")
        if not os.path.exists(path):
            continue
        files[sep] = path
        lines = {}
        with open(path) as fh:
            for i, raw in enumerate(fh, 1):
                try:
                    r = json.loads(raw)
                except json.JSONDecodeError:
                    print(f"{path} line {i}: not JSON (a torn last line?), skipped", file=sys.stderr)
                    continue
                m = NAME.match(r["name"])
                if not m:
                    sys.exit(f"{path} line {i}: name {r['name']!r} is not MAP-random-K-kN")
                lines[(m["map"], int(m["k"]), int(m["n"]))] = r
        by_sep[sep] = lines
    return by_sep, files


def check(marrt, tmp, line, key, sep):
    """`marrt validate` of one result line on its instance: None, or why it was rejected."""
    map_name, k, n = key
    one = os.path.join(tmp, "line.jsonl")
    with open(one, "w") as fh:
        fh.write(json.dumps(line) + "\n")
    d = os.path.join(DATA, map_name)
    cmd = [marrt, "validate", "--map", os.path.join(d, f"{map_name}.map"),
           "--scen", os.path.join(d, f"{map_name}-random-{k}.scen"),
           "--agents", str(n), "--separation", sep, one]
    p = subprocess.run(cmd, capture_output=True, text=True)
    return None if p.returncode == 0 else (p.stdout + p.stderr).strip()


def validate(marrt, by_sep):
    """Re-checks every solved marrt line; returns the rejections as text."""
    bad = []
    with tempfile.TemporaryDirectory() as tmp:
        for sep, lines in by_sep.items():
            for key, r in sorted(lines.items()):
                if r["status"] == "solved":
                    e = check(marrt, tmp, r, key, sep)
                    if e:
                        bad.append(f"{sep} {r['name']}: {e}")
    return bad


def lacam3_line(root, key, fields):
    """lacam3's plan as a marrt result line reporting `sum_of_loss` as its `cost`."""
    map_name, k, n = key
    paths = [[] for _ in range(n)]
    with open(os.path.join(root, "lacam3", map_name, f"random-{k}", f"{n}.txt")) as fh:
        plan = False
        for line in fh:
            if plan:
                cells = re.findall(r"\((\d+),(\d+)\)", line.partition(":")[2])
                for path, (x, y) in zip(paths, cells):
                    path.append([int(x), int(y)])
            plan = plan or line.startswith("solution=")
    return {"name": f"{map_name}-random-{k}-k{n}", "algorithm": "lacam3", "status": "solved",
            "optimal": False, "cost": fields["sum_of_loss"], "soc": fields["soc"],
            "makespan": fields["makespan"], "lower_bound": None, "first_cost": None,
            "first_solution_ms": None, "best_solution_ms": None, "time_ms": 0.0,
            "paths": paths, "trace": [], "seed": 0, "num_agents": n, "width": None,
            "height": None, "stats": {}, "error": None}


def validate_lacam3(marrt, root, lacam3):
    """Checks lacam3's solved plans at separation 0.5 with `marrt validate`, which also
    confirms that its `sum_of_loss` and `soc` are marrt's `cost` and `soc` of the same plan
    (the comparison's premise); returns (how many were checked, the rejections as text)."""
    bad, solved = [], [(k, f) for k, f in sorted(lacam3.items()) if f.get("solved") == 1]
    with tempfile.TemporaryDirectory() as tmp:
        for key, f in solved:
            e = check(marrt, tmp, lacam3_line(root, key, f), key, BASE_SEP)
            if e:
                bad.append(f"lacam3 {key}: {e}")
    return len(solved), bad


def fmt(x, digits=0):
    return "–" if x is None else f"{x:.{digits}f}"


def ratio(a, b):
    return a / b if a is not None and b else None


def solved_marrt(r):
    return r is not None and r["status"] == "solved"


def solved_lacam3(f):
    return f is not None and f.get("solved") == 1


def compare(lacam3, by_sep, checked, lacam3_checked):
    base = by_sep.get(BASE_SEP, {})
    high = by_sep.get(HIGH_SEP, {})
    keys = sorted(set(lacam3) | set(base) | set(high))
    out = []
    w = out.append
    w("| map | agents | runs | lacam3 solved | marrt 0.5 solved | marrt 0.8 solved "
      "| mean cost lacam3 / marrt (co-solved at 0.5) | ratio | median first plan lacam3 / marrt (ms) "
      "| ratio |")
    w("|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|")
    cells = {}
    for key in keys:
        cells.setdefault((key[0], key[2]), []).append(key)  # (map, agents)
    all_co = []
    for (map_name, n), ks in sorted(cells.items()):
        co = [k for k in ks if solved_lacam3(lacam3.get(k)) and solved_marrt(base.get(k))]
        all_co += co
        lc = statistics.mean(lacam3[k]["sum_of_loss"] for k in co) if co else None
        mc = statistics.mean(base[k]["cost"] for k in co) if co else None
        lf = statistics.median(lacam3[k]["comp_time_initial_solution"] for k in co) if co else None
        mf = statistics.median(base[k]["first_solution_ms"] for k in co) if co else None
        w(f"| {map_name} | {n} | {len(ks)} "
          f"| {sum(solved_lacam3(lacam3.get(k)) for k in ks)} "
          f"| {sum(solved_marrt(base.get(k)) for k in ks)} "
          f"| {sum(solved_marrt(high.get(k)) for k in ks)} "
          f"| {fmt(lc, 1)} / {fmt(mc, 1)} | {fmt(ratio(mc, lc), 3)} "
          f"| {fmt(lf)} / {fmt(mf)} | {fmt(ratio(mf, lf), 3)} |")
    n_l = sum(solved_lacam3(f) for f in lacam3.values())
    n_b = sum(solved_marrt(r) for r in base.values())
    n_h = sum(solved_marrt(r) for r in high.values())
    w("")
    w(f"Instances: {len(keys)} (lacam3 ran {len(lacam3)}, marrt at 0.5 {len(base)}, "
      f"at 0.8 {len(high)}).")
    missing = {s: len(set(keys) - set(lines)) for s, lines in (("lacam3", lacam3),
               ("marrt 0.5", base), ("marrt 0.8", high))}
    if any(missing.values()):
        w("Missing runs (the totals below are not the whole protocol): " + ", ".join(
            f"{s} {m}" for s, m in missing.items() if m) + ".")
    w("")
    w("| criterion | measured | met |")
    w("|---|---|---|")

    def row(text, measured, ok):
        w(f"| {text} | {measured} | {'yes' if ok else 'no'} |")

    row("0.5: marrt solves ≥ lacam3", f"{n_b} against {n_l}", n_b >= n_l)
    if all_co:
        lc = statistics.mean(lacam3[k]["sum_of_loss"] for k in all_co)
        mc = statistics.mean(base[k]["cost"] for k in all_co)
        per = statistics.mean(base[k]["cost"] / lacam3[k]["sum_of_loss"] for k in all_co)
        row(f"0.5: mean final cost ≤ lacam3's, over the {len(all_co)} co-solved",
            f"{mc:.1f} against {lc:.1f}: ratio {mc / lc:.3f} "
            f"(mean of per-instance ratios {per:.3f})", mc <= lc)
        lf = statistics.median(lacam3[k]["comp_time_initial_solution"] for k in all_co)
        mf = statistics.median(base[k]["first_solution_ms"] for k in all_co)
        per = statistics.median(base[k]["first_solution_ms"] /
                                max(lacam3[k]["comp_time_initial_solution"], 1) for k in all_co)
        row("0.5: median first-plan time ≤ 1.5 × lacam3's, over the co-solved",
            f"{mf:.1f} ms against {lf:.1f} ms: ratio {ratio(mf, lf) or 0:.3f} "
            f"(median of per-instance ratios {per:.3f}, lacam3's counted from 1 ms)",
            lf is not None and mf <= 1.5 * lf)
    else:
        row("0.5: mean final cost ≤ lacam3's, over the co-solved", "no co-solved instance", False)
        row("0.5: median first-plan time ≤ 1.5 × lacam3's", "no co-solved instance", False)
    row("0.8: marrt solves ≥ 95 % of lacam3's count at 0.5",
        f"{n_h} against {n_l}: {100 * n_h / n_l if n_l else 0:.1f} %", n_h >= 0.95 * n_l)
    errors = [(s, r["name"], r.get("error")) for s, lines in by_sep.items()
              for r in lines.values() if r["status"] == "error"]
    statuses = ", ".join(
        f"{s}: " + " ".join(f"{st} {c}" for st, c in sorted(
            {st: sum(r["status"] == st for r in lines.values())
             for st in {r["status"] for r in lines.values()}}.items()))
        for s, lines in sorted(by_sep.items()))
    measured = f"status counts {statuses}; {len(errors)} error lines"
    if checked is not None:
        measured += f"; `marrt validate` re-checked every solved line: {len(checked)} rejected"
    if not by_sep:
        measured = "no marrt results"
    row("every marrt plan passes the validator", measured,
        bool(by_sep) and not errors and (checked is None or not checked))
    if lacam3_checked is not None:
        n, bad = lacam3_checked
        row("lacam3's plans pass marrt's validator at 0.5, its sum_of_loss and soc being "
            "marrt's cost and soc of them", f"{n - len(bad)} of {n} solved runs", not bad)
        for line in bad:
            w(f"- rejected: {line}")
    for s, name, e in errors:
        w(f"- error at {s}: {name}: {e}")
    for line in checked or []:
        w(f"- rejected: {line}")
    return "\n".join(out) + "\n"


def publish(dest, table, lacam3, files):
    os.makedirs(dest, exist_ok=True)
    with open(os.path.join(dest, "compare.md"), "w") as fh:
        fh.write(table)
    with open(os.path.join(dest, "lacam3.jsonl"), "w") as fh:
        for (map_name, k, n), f in sorted(lacam3.items()):
            fh.write(json.dumps({"map": map_name, "scenario": k, "agents": n, **f}) + "\n")
    for sep, path in files.items():
        d = os.path.join(dest, f"marrt-{sep}")
        os.makedirs(d, exist_ok=True)
        with open(path) as src, open(os.path.join(d, "results.jsonl"), "w") as dst:
            for raw in src:
                try:
                    r = json.loads(raw)
                except json.JSONDecodeError:
                    continue
                r.pop("paths", None)
                dst.write(json.dumps(r, separators=(",", ":")) + "\n")
        for f in ("scale.md", "scale-success.svg", "scale-cost.svg"):
            if os.path.exists(os.path.join(os.path.dirname(path), f)):
                shutil.copy(os.path.join(os.path.dirname(path), f), os.path.join(d, f))


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("out_dir", help="the directory scripts/scale-protocol.sh wrote into")
    ap.add_argument("--validate", action="store_true",
                    help="re-check every solved marrt line, and lacam3's plans, with `marrt validate`")
    ap.add_argument("--marrt", default=os.path.join(HERE, "target", "release", "marrt"),
                    help="marrt binary for --validate (default target/release/marrt)")
    ap.add_argument("--publish", metavar="DIR",
                    help="also write compare.md, lacam3.jsonl and marrt-SEP/ into DIR")
    ap.add_argument("--lacam3-summary", metavar="FILE",
                    help="read lacam3's side from this lacam3.jsonl instead of OUT_DIR/lacam3/")
    a = ap.parse_args()
    if not os.path.isdir(a.out_dir):
        sys.exit(f"scale-compare.py: {a.out_dir}: no such directory")
    lacam3 = read_lacam3_summary(a.lacam3_summary) if a.lacam3_summary else read_lacam3(a.out_dir)
    by_sep, files = read_marrt(a.out_dir)
    if not lacam3 and not by_sep:
        sys.exit(f"scale-compare.py: {a.out_dir} holds neither lacam3/ nor marrt-SEP/results.jsonl")
    checked = validate(a.marrt, by_sep) if a.validate else None
    lacam3_checked = None
    if a.validate and not a.lacam3_summary:
        lacam3_checked = validate_lacam3(a.marrt, a.out_dir, lacam3)
    table = compare(lacam3, by_sep, checked, lacam3_checked)
    sys.stdout.write(table)
    if a.publish:
        publish(a.publish, table, lacam3, files)


if __name__ == "__main__":
    main()

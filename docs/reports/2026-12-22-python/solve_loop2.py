"""Round 2's Python side of the overhead measurement: as solve_loop.py, without pathlib, and
telling its own time.

    python solve_loop2.py DIR OUT ALGORITHM MAX_ITERATIONS solve|many

`solve` calls marrt.solve once per file, in sorted order (the order of `marrt batch DIR`);
`many` loads them all and hands them to marrt.solve_many on one thread. MAX_ITERATIONS 0
means no cap (the solver's default time limit ends each solve).

solve_loop.py imported pathlib only to list the directory; pathlib brings re, enum, fnmatch
and urllib with it, 43 million instructions at start-up (more than the 38 million of the
interpreter's own start), which is the script's cost, not the binding's. This one lists the
directory with os. On standard error it prints the wall and CPU seconds from just after
`import marrt` to the end, the part a long-running Python program pays per batch.
"""

import os
import sys
import time

import marrt

t0, c0 = time.perf_counter(), time.process_time()
directory, out, algorithm, iterations, mode = sys.argv[1:6]
files = sorted(
    os.path.join(directory, f) for f in os.listdir(directory) if f.endswith(".json")
)
settings = dict(threads=1)
if int(iterations) > 0:
    settings["max_iterations"] = int(iterations)
with open(out, "w") as f:
    if mode == "solve":
        for path in files:
            r = marrt.solve(marrt.Problem.load(path), algorithm, **settings)
            f.write(r.to_json() + "\n")
    else:
        problems = [marrt.Problem.load(path) for path in files]
        for r in marrt.solve_many(problems, algorithm, **settings):
            f.write(r.to_json() + "\n")
wall, cpu = time.perf_counter() - t0, time.process_time() - c0
print(f"loop {wall:.4f} s wall {cpu:.4f} s cpu", file=sys.stderr)

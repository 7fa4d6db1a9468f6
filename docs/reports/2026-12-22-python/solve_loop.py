"""The Python side of the overhead measurement: every instance file of a directory solved
from Python, one result line each written to a file, as `marrt batch` writes them.

    python solve_loop.py DIR OUT ALGORITHM MAX_ITERATIONS solve|many

`solve` calls marrt.solve once per file, in sorted order (the order of `marrt batch DIR`);
`many` loads them all and hands them to marrt.solve_many on one thread.
"""

import sys
from pathlib import Path

import marrt

directory, out, algorithm, iterations, mode = sys.argv[1:6]
files = sorted(Path(directory).glob("*.json"))
settings = dict(threads=1, max_iterations=int(iterations))
with open(out, "w") as f:
    if mode == "solve":
        for path in files:
            r = marrt.solve(marrt.Problem.load(path), algorithm, **settings)
            f.write(r.to_json() + "\n")
    else:
        problems = [marrt.Problem.load(path) for path in files]
        for r in marrt.solve_many(problems, algorithm, **settings):
            f.write(r.to_json() + "\n")

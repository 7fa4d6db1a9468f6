"""Solve a Moving AI instance with marrt, check the plan, and plot it if matplotlib is there.

    python python/examples/movingai.py [MAP SCEN AGENTS]

With no arguments it solves the first 50 agents of the bundled random-32-32-10 scenario
(run it from the repository root) under the classic rule (separation 0.5). The plot, written
to movingai.png, draws the map, each agent's path and its start (circle) and goal (cross).
"""

import sys
from pathlib import Path

import marrt

here = Path(__file__).resolve().parents[2] / "data" / "movingai" / "random-32-32-10"
if len(sys.argv) == 4:
    map_file, scen_file, agents = sys.argv[1], sys.argv[2], int(sys.argv[3])
else:
    map_file, scen_file, agents = here / "random-32-32-10.map", here / "random-32-32-10-random-1.scen", 50

problem = marrt.Problem.from_movingai(map_file, scen_file, agents=agents, separation=0.5)
result = marrt.solve(problem, algorithm="auto", time_limit=2.0, seed=1)
print(problem)
print(result)
if result.status != "solved":
    sys.exit(f"no plan: {result.status} {result.error or ''}")
# The exact validator, from scratch: the plan's cost, or a ValueError naming the violation.
assert marrt.validate(problem, result.paths) == result.cost
print(f"cost {result.cost} (lower bound {result.lower_bound}), makespan {result.makespan}, "
      f"first plan after {result.first_solution_ms:.1f} ms")

try:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
except ImportError:
    print("matplotlib is not installed: no plot")
    sys.exit(0)

blocked = [[c == "@" for c in row] for row in problem.map]
fig, ax = plt.subplots(figsize=(7, 7))
ax.imshow(blocked, cmap="Greys", origin="upper")
for path in result.paths:
    xs, ys = zip(*path)
    (line,) = ax.plot(xs, ys, linewidth=1)
    ax.plot(xs[0], ys[0], "o", color=line.get_color(), markersize=4)
    ax.plot(xs[-1], ys[-1], "x", color=line.get_color(), markersize=5)
ax.set_title(f"{problem.name}: {result.algorithm}, cost {result.cost}")
fig.savefig("movingai.png", dpi=120)
print("wrote movingai.png")

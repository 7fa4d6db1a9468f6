"""An independent check of a plan, in plain Python and exact arithmetic, from the problem
definition (SPEC.md) alone: nothing here comes from marrt but the plan under test.

- Every path starts at its agent's start, ends at its goal, moves one cell up, down, left or
  right or waits at each step, and stays on free cells of the map.
- Separation: agents move in straight lines at constant speed between whole seconds; for every
  pair and step the closest approach, computed exactly (fractions, no sampling), must be
  greater than the separation. With a separation below sqrt(1/2) this is exactly the classic
  vertex + swap rule, which ``classic_conflict`` checks on its own.
- The costs: ``cost`` counts every agent-step except a wait on the agent's own goal; ``soc``
  counts each agent's steps up to its last arrival; ``makespan`` is the latest arrival.
"""

from fractions import Fraction


def read_map(path):
    """The free cells of a Moving AI .map file, as a set of (x, y)."""
    with open(path) as f:
        lines = f.read().splitlines()
    start = lines.index("map") + 1
    free = set()
    for y, row in enumerate(lines[start:]):
        for x, c in enumerate(row):
            if c in ".GS":
                free.add((x, y))
    return free


def read_scen(path, agents):
    """The first ``agents`` (start, goal) pairs of a Moving AI .scen file."""
    with open(path) as f:
        rows = [line.split("\t") for line in f.read().splitlines()[1:] if line.strip()]
    return [((int(r[4]), int(r[5])), (int(r[6]), int(r[7]))) for r in rows[:agents]]


def padded(paths):
    """Every path waiting at its last cell until the longest one ends."""
    steps = max(len(p) for p in paths)
    return [list(p) + [p[-1]] * (steps - len(p)) for p in paths]


def closest_approach_squared(a0, a1, b0, b1):
    """The smallest squared distance of two straight unit-time moves, exactly."""
    r = (a0[0] - b0[0], a0[1] - b0[1])
    v = ((a1[0] - a0[0]) - (b1[0] - b0[0]), (a1[1] - a0[1]) - (b1[1] - b0[1]))
    vv = v[0] * v[0] + v[1] * v[1]
    if vv == 0:
        s = Fraction(0)
    else:
        s = min(max(Fraction(-(r[0] * v[0] + r[1] * v[1]), vv), Fraction(0)), Fraction(1))
    dx, dy = r[0] + s * v[0], r[1] + s * v[1]
    return dx * dx + dy * dy


def classic_conflict(paths):
    """The first vertex or swap conflict of the plan, or None."""
    p = padded(paths)
    for t in range(len(p[0])):
        seen = {}
        for i, path in enumerate(p):
            if path[t] in seen:
                return ("vertex", seen[path[t]], i, t)
            seen[path[t]] = i
        if t + 1 < len(p[0]):
            moves = {(path[t], path[t + 1]): i for i, path in enumerate(p)}
            for (a, b), i in moves.items():
                j = moves.get((b, a))
                if a != b and j is not None:
                    return ("swap", min(i, j), max(i, j), t)
    return None


def check_plan(free, agents, separation, paths):
    """Checks ``paths`` against the map (a set of free (x, y)), the agents' (start, goal)
    pairs and the separation; returns (cost, soc, makespan), or raises AssertionError."""
    assert len(paths) == len(agents), f"{len(paths)} paths for {len(agents)} agents"
    for i, (path, (start, goal)) in enumerate(zip(paths, agents)):
        path = [tuple(c) for c in path]
        assert path, f"agent {i}: an empty path"
        assert path[0] == tuple(start), f"agent {i}: starts at {path[0]}, not {start}"
        assert path[-1] == tuple(goal), f"agent {i}: ends at {path[-1]}, not {goal}"
        for t, c in enumerate(path):
            assert c in free, f"agent {i} at t={t}: {c} is not a free cell"
            if t > 0:
                a = path[t - 1]
                assert abs(a[0] - c[0]) + abs(a[1] - c[1]) <= 1, f"agent {i}: a jump at t={t}"
    p = padded([[tuple(c) for c in path] for path in paths])
    d2 = Fraction(str(separation)) ** 2
    reach = 3  # two unit moves bring agents at most 2 closer; the separation is at most 1 here
    for t in range(len(p[0]) - 1):
        at = {}
        for i, path in enumerate(p):
            at.setdefault(path[t], []).append(i)
        for i, path in enumerate(p):
            x, y = path[t]
            for dx in range(-reach, reach + 1):
                for dy in range(-reach, reach + 1):
                    for j in at.get((x + dx, y + dy), []):
                        if j <= i:
                            continue
                        d = closest_approach_squared(path[t], path[t + 1], p[j][t], p[j][t + 1])
                        assert d > d2, (
                            f"agents {i} and {j} come within {float(d) ** 0.5:.3f} of each other "
                            f"between t={t} and t={t + 1} (separation {separation})"
                        )
    cost = soc = makespan = 0
    for path, (_, goal) in zip(paths, agents):
        path = [tuple(c) for c in path]
        goal = tuple(goal)
        cost += sum(1 for a, b in zip(path, path[1:]) if not (a == goal and b == goal))
        away = [t for t, c in enumerate(path) if c != goal]
        arrival = away[-1] + 1 if away else 0
        soc += arrival
        makespan = max(makespan, arrival)
    return cost, soc, makespan

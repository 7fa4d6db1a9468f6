"""The API as the issue writes it: a Moving AI instance and a numpy grid solved, every plan
checked by marrt.validate and by the independent check of plan_check.py; solve_many in
order; paths_array; the result line; the GIL released during a solve."""

import json
import threading

import pytest

import marrt
import plan_check
from conftest import MAP, REPO, SCEN, grid_obstacles

# Iteration caps, not the clock, end the anytime solves: the results are reproducible.
CAPPED = dict(time_limit=60.0, threads=1, seed=1, max_iterations=2000)


def assert_consistent(r, check, problem):
    """A solved result: its plan valid under both checks, its metrics theirs, its trace and
    its line consistent with its fields."""
    assert r.status == "solved", r.error
    cost, soc, makespan = check(r.paths)
    assert (r.cost, r.soc, r.makespan) == (cost, soc, makespan)
    assert marrt.validate(problem, r.paths) == r.cost
    assert r.lower_bound is not None and r.lower_bound <= r.cost
    assert r.first_solution_ms is not None and r.first_solution_ms <= r.time_ms
    costs = [c for _, c in r.trace]
    assert costs and costs[-1] == r.cost and costs[0] == r.first_cost
    assert all(a > b for a, b in zip(costs, costs[1:])), costs
    line = json.loads(r.to_json())
    assert line["status"] == "solved" and line["cost"] == r.cost
    assert [[tuple(c) for c in p] for p in line["paths"]] == r.paths
    assert line["stats"] == r.stats


def test_a_movingai_instance_is_solved_with_a_valid_plan(movingai_problem, movingai_check):
    p = movingai_problem
    assert (p.num_agents, p.width, p.height, p.separation) == (100, 32, 32, 0.5)
    starts_goals = plan_check.read_scen(SCEN, 100)
    assert list(zip(p.starts, p.goals)) == starts_goals
    r = marrt.solve(p, algorithm="auto", objective="cost", **CAPPED)
    assert_consistent(r, movingai_check, p)
    assert (r.name, r.algorithm, r.seed, r.num_agents) == (p.name, "auto", 1, 100)
    # The same settings and seed give the same plan.
    again = marrt.solve(p, algorithm="auto", objective="cost", **CAPPED)
    assert (again.cost, again.paths) == (r.cost, r.paths)


def test_a_parameter_reaches_its_solver(movingai_problem, movingai_check):
    r = marrt.solve(movingai_problem, algorithm="lacam", params={"draws": 10}, **CAPPED)
    assert_consistent(r, movingai_check, movingai_problem)
    assert r.stats["draws"] == "10"


def test_a_numpy_grid_is_solved_around_its_wall(grid_problem, grid_check):
    q = grid_problem
    assert (q.width, q.height, q.num_agents, q.separation) == (7, 5, 2, 0.8)
    assert q.map[2] == ".@@@@@." and q.starts == [(0, 0), (6, 4)]
    cbs = marrt.solve(q, algorithm="cbs", time_limit=30.0)
    assert_consistent(cbs, grid_check, q)
    assert cbs.optimal
    # Another optimal search agrees on the optimum; an anytime one is never below it.
    od = marrt.solve(q, algorithm="od", time_limit=30.0)
    assert od.optimal and od.cost == cbs.cost
    for algorithm in ["pp", "lacam", "marrt"]:
        r = marrt.solve(q, algorithm=algorithm, **CAPPED)
        assert_consistent(r, grid_check, q)
        assert r.cost >= cbs.cost


def test_the_grid_may_be_nested_lists_of_any_truth_values(grid_check):
    rows = grid_obstacles().astype(int).tolist()
    q = marrt.Problem.from_grid(rows, [(0, 0), (6, 4)], [(6, 4), (0, 0)], separation=0.8)
    assert q.map == marrt.Problem.from_grid(grid_obstacles(), [(0, 0), (6, 4)], [(6, 4), (0, 0)]).map
    assert_consistent(marrt.solve(q, "cbs", time_limit=30.0), grid_check, q)


def test_every_registered_algorithm_solves_the_grid_validly(grid_problem, grid_check):
    names = [a["name"] for a in marrt.algorithms()]
    assert {"ja", "cbs", "marrt", "lacam", "pp", "lns", "auto"} <= set(names)
    for name in names:
        r = marrt.solve(grid_problem, algorithm=name, **CAPPED)
        assert r.algorithm == name
        if r.status == "solved":
            assert_consistent(r, grid_check, grid_problem)
        else:
            assert r.status == "timeout", (name, r.status, r.error)


def test_solve_many_returns_one_result_per_problem_in_order(
    movingai_problem, grid_problem, movingai_check, grid_check
):
    other = marrt.Problem.from_movingai(str(MAP), str(SCEN), agents=20, separation=0.5)
    problems = [movingai_problem, grid_problem, other, grid_problem]
    rs = marrt.solve_many(problems, algorithm="lacam", threads=2, **{
        k: v for k, v in CAPPED.items() if k != "threads"
    })
    assert [r.name for r in rs] == [p.name for p in problems]
    assert [r.num_agents for r in rs] == [100, 2, 20, 2]
    free, agents20 = plan_check.read_map(MAP), plan_check.read_scen(SCEN, 20)
    checks = [movingai_check, grid_check, lambda ps: plan_check.check_plan(free, agents20, 0.5, ps), grid_check]
    for r, p, check in zip(rs, problems, checks):
        assert_consistent(r, check, p)
        # The batch solves each as solve() does.
        one = marrt.solve(p, algorithm="lacam", **CAPPED)
        assert (one.cost, one.paths) == (r.cost, r.paths)
    assert marrt.solve_many([], algorithm="pp") == []


def test_paths_array_pads_every_path_by_waiting_at_its_goal(movingai_problem):
    np = pytest.importorskip("numpy")
    r = marrt.solve(movingai_problem, algorithm="lacam", **CAPPED)
    a = r.paths_array()
    steps = max(len(p) for p in r.paths)
    assert a.shape == (100, steps, 2) and a.dtype == np.int64
    assert steps == r.makespan + 1
    assert any(len(p) < steps for p in r.paths), "no path to pad"
    for i, path in enumerate(r.paths):
        assert [tuple(c) for c in a[i, : len(path)].tolist()] == path
        assert (a[i, len(path):] == np.array(path[-1])).all()
    a[0, 0] = (-1, -1)  # a copy of its own: writable, and the result is unchanged
    assert r.paths_array()[0, 0].tolist() == list(r.paths[0][0])
    # The exact validator takes the array as well.
    assert marrt.validate(movingai_problem, r.paths_array()) == r.cost


def test_no_plan_means_no_paths(grid_problem):
    # One expansion of joint-state A* is too few for any plan of the grid.
    r = marrt.solve(grid_problem, algorithm="ja", time_limit=30.0, max_iterations=1)
    assert r.status == "timeout" and r.paths is None and r.paths_array() is None
    assert r.cost is None and json.loads(r.to_json())["paths"] is None


def test_the_result_line_is_the_command_lines(tmp_path, grid_problem, cli):
    inst = tmp_path / "grid.json"
    inst.write_text(grid_problem.to_json())
    out = cli("solve", inst, "-a", "cbs", "--threads", "1", "--time-limit", "30s")
    assert out.returncode == 0, out.stderr
    line = json.loads(out.stdout)
    mine = json.loads(marrt.solve(grid_problem, "cbs", time_limit=30.0).to_json())
    timing = {"time_ms", "first_solution_ms", "best_solution_ms", "trace", "stats"}
    assert {k: v for k, v in mine.items() if k not in timing} == {
        k: v for k, v in line.items() if k not in timing
    }
    assert set(mine["stats"]) == set(line["stats"])


def test_a_solve_releases_the_gil():
    # MA-RRT* runs to its limit on the swap (it cannot prove its plan optimal there): while
    # it runs, this thread must keep running Python.
    swap = marrt.Problem.load(REPO / "data" / "examples" / "swap.json")
    done = threading.Event()
    results = []
    t = threading.Thread(
        target=lambda: (results.append(marrt.solve(swap, "marrt", time_limit=1.0)), done.set())
    )
    t.start()
    ticks = 0
    while not done.is_set() and ticks < 10**9:
        ticks += 1
    t.join()
    assert results[0].time_ms >= 900, results[0]
    assert ticks > 10_000, f"the main thread ran {ticks} loops during a 1 s solve"

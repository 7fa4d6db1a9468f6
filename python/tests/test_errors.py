"""Bad input raises ValueError with the command line's message: two agents on one start, a
goal on an obstacle, an unknown algorithm or parameter, a bad value; and plans the exact
validator refuses."""

import json
import warnings

import pytest

import marrt
from conftest import MAP, SCEN, grid_obstacles


def grid(starts, goals, **kw):
    return marrt.Problem.from_grid(grid_obstacles(), starts=starts, goals=goals, **kw)


def instance_file(tmp_path, starts, goals):
    """The same input as an instance JSON file, for the command line."""
    rows = ["".join("@" if b else "." for b in row) for row in grid_obstacles().tolist()]
    agents = [{"start": list(s), "goal": list(g)} for s, g in zip(starts, goals)]
    path = tmp_path / "grid.json"
    path.write_text(json.dumps({"name": "grid", "map": rows, "agents": agents, "separation": 0.8}))
    return path


def cli_error(cli, *args):
    out = cli(*args)
    assert out.returncode != 0 and out.stdout == "", (out.returncode, out.stdout)
    return out.stderr


@pytest.mark.parametrize(
    "starts, goals, says",
    [
        ([(0, 0), (0, 0)], [(6, 4), (0, 4)], "agents[0].start and agents[1].start"),
        ([(0, 0), (6, 4)], [(3, 2), (0, 0)], "agents[0].goal: [3, 2] is a blocked cell"),
        ([(0, 0)], [(7, 0)], "agents[0].goal: [7, 0] is outside the 7×5 map"),
    ],
)
def test_a_bad_instance_names_the_agent_and_field_as_the_cli_does(tmp_path, cli, starts, goals, says):
    with pytest.raises(ValueError) as e:
        grid(starts, goals)
    message = str(e.value)
    assert message.startswith("grid: ") and says in message
    # The command line reads the same instance from a file and says the same after its name.
    err = cli_error(cli, "solve", instance_file(tmp_path, starts, goals))
    assert message.removeprefix("grid: ") in err, err


@pytest.mark.parametrize(
    "kwargs, cli_args, says",
    [
        (dict(algorithm="nope"), ["-a", "nope"], "unknown algorithm `nope` (known: ja, "),
        (dict(algorithm="pp", params={"zz": 1}), ["-a", "pp", "-P", "zz=1"], "has no parameter `zz`"),
        (dict(algorithm="lacam", params={"draws": -1}), ["-a", "lacam", "-P", "draws=-1"], "`-1` is not a whole number"),
        (dict(algorithm="lacam", params={"draws": 1.5}), ["-a", "lacam", "-P", "draws=1.5"], "`1.5` is not a whole number"),
        (dict(algorithm="marrt", restarts=0), ["-a", "marrt", "--restarts", "0"], "restarts: must be at least 1"),
        (dict(algorithm="cbs", objective="soc"), ["-a", "cbs", "--objective", "soc"], None),
    ],
)
def test_bad_settings_raise_the_cli_message(tmp_path, cli, kwargs, cli_args, says):
    q = grid([(0, 0), (6, 4)], [(6, 4), (0, 0)])
    try:
        marrt.solve(q, **kwargs)
    except ValueError as e:
        message = str(e)
    else:
        # Not every algorithm refuses every objective: then neither front end refuses it.
        assert says is None
        assert cli("solve", instance_file(tmp_path, q.starts, q.goals), *cli_args).returncode == 0
        return
    if says is not None:
        assert says in message, message
    err = cli_error(cli, "solve", instance_file(tmp_path, q.starts, q.goals), *cli_args)
    assert message in err, err
    # solve_many refuses the same settings before solving anything.
    with pytest.raises(ValueError) as many:
        marrt.solve_many([q], **kwargs)
    assert str(many.value) == message


@pytest.mark.parametrize(
    "kwargs, says",
    [
        (dict(time_limit=-1), "time_limit: `-1`: a duration must be a non-negative finite number"),
        (dict(time_limit="5 parsecs"), "time_limit: `5 parsecs` is not a duration"),
        (dict(time_limit=[1]), "time_limit: must be seconds"),
        (dict(objective="makespan"), "objective: `makespan` is not an objective (write `cost` or `soc`)"),
        (dict(params={"search": [1]}), "params.search: must be a string, number or boolean"),
        (dict(params={"draws": float("nan")}, algorithm="lacam"), "`NaN` is not a whole number"),
    ],
)
def test_bad_keyword_values_name_the_keyword(kwargs, says):
    q = grid([(0, 0), (6, 4)], [(6, 4), (0, 0)])
    kwargs.setdefault("algorithm", "pp")
    with pytest.raises(ValueError) as e:
        marrt.solve(q, **kwargs)
    assert says in str(e.value), str(e.value)


def test_a_bare_time_limit_above_an_hour_warns_as_the_cli_does(tmp_path, cli):
    q = grid([(0, 0), (6, 4)], [(6, 4), (0, 0)])
    with pytest.warns(UserWarning) as caught:
        r = marrt.solve(q, "cbs", time_limit=5000)
    # Still read as seconds, and solved.
    assert json.loads(r.to_json())["stats"]["time_limit_ms"] == 5_000_000 and r.status == "solved"
    [w] = caught
    message = str(w.message)
    assert message.startswith("time_limit: `5000` is a bare number, read as seconds"), message
    assert w.filename == __file__  # the caller's line, not the package's
    err = cli("solve", instance_file(tmp_path, q.starts, q.goals), "-a", "cbs", "--time-limit", "5000").stderr
    assert "--time-limit " + message.removeprefix("time_limit: ") in err, err
    with pytest.warns(UserWarning, match="`7200.5` is a bare number"):
        marrt.solve_many([q], "cbs", time_limit=7200.5)
    # A unit, or an hour at most, is taken as written; a filter can make the warning an error.
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        for quiet in ["5000s", "5000ms", 3600, 1.5]:
            marrt.solve(q, "cbs", time_limit=quiet)
        with pytest.raises(UserWarning, match="read as seconds"):
            marrt.solve(q, "cbs", time_limit=5000)


def test_a_time_limit_may_be_written_as_the_cli_writes_it():
    q = grid([(0, 0), (6, 4)], [(6, 4), (0, 0)])
    r = marrt.solve(q, "marrt", time_limit="150ms")
    assert json.loads(r.to_json())["stats"]["time_limit_ms"] == 150


@pytest.mark.parametrize(
    "call, says",
    [
        (lambda: grid([(0, 0)], [(6, 4), (0, 0)]), "grid: 1 starts but 2 goals"),
        (lambda: grid([(0, 0, 1)], [(6, 4)]), "starts[0]: a cell is (x, y), got 3 numbers"),
        (lambda: grid([(0.5, 0)], [(6, 4)]), "starts[0]: coordinates must be whole numbers"),
        (lambda: grid("ab", [(6, 4)]), "starts: must be a sequence of cells (x, y), got a string"),
        (lambda: grid([(0, 0)], [(6, 4)], separation=float("nan")), "separation must be a positive finite number"),
        (lambda: marrt.Problem.from_grid([[0, 1], [0]], [(0, 0)], [(1, 1)]), "obstacles[1]: 1 values, but obstacles[0] has 2"),
        (lambda: marrt.Problem.from_grid([], [(0, 0)], [(1, 1)]), "the map has no rows"),
        (lambda: marrt.Problem.from_grid(grid_obstacles()[None], [(0, 0)], [(1, 1)]), "obstacles: must be a 2-D array"),
        (lambda: marrt.Problem.from_movingai(str(MAP), str(SCEN), agents=0), "--agents must be at least 1"),
        (lambda: marrt.Problem.from_movingai(str(MAP) + ".missing", str(SCEN), agents=3), "random-32-32-10.map.missing: cannot read"),
        (lambda: marrt.Problem.load(SCEN), "random-32-32-10-random-1.scen:1:1: invalid JSON"),
        (lambda: marrt.solve_many([grid([(0, 0)], [(6, 4)]), "x"], "pp"), "problems[1]: must be a marrt.Problem"),
        (lambda: marrt.solve_many([grid([(0, 0)], [(6, 4)])], "pp", parallel="all"), "parallel: `all` is not a parallel mode"),
    ],
)
def test_bad_arguments_say_what_is_wrong(call, says):
    with pytest.raises(ValueError) as e:
        call()
    assert says in str(e.value), str(e.value)


def test_the_validator_names_what_a_plan_breaks():
    q = grid([(0, 0), (6, 4)], [(6, 4), (0, 0)])
    good = marrt.solve(q, "cbs", time_limit=30.0)
    assert marrt.validate(q, good.paths) == good.cost
    cases = [
        ([good.paths[0]], "1 paths for 2 agents"),
        ([good.paths[0][:-1], good.paths[1]], "agent 0: the path ends at"),
        ([[(0, 0), (2, 0)] + good.paths[0][2:], good.paths[1]], "agent 0"),
        # Both agents swap cells 3 and 4 of the top row: a conflict at any separation.
        ([[(3, 0), (4, 0)], [(4, 0), (3, 0)]], "agent 0"),
    ]
    for paths, says in cases:
        with pytest.raises(ValueError) as e:
            marrt.validate(q, paths)
        assert says in str(e.value), (paths, str(e.value))
    swap = marrt.Problem.from_grid([[0] * 7], [(3, 0), (4, 0)], [(4, 0), (3, 0)], separation=0.5)
    with pytest.raises(ValueError, match="agents 0 and 1"):
        marrt.validate(swap, [[(3, 0), (4, 0)], [(4, 0), (3, 0)]])

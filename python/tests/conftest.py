"""Shared fixtures: the repository's data files, the command line (when built), and the
two test problems of the issue's example (a Moving AI instance, a numpy grid)."""

import os
import subprocess
from pathlib import Path

import pytest

import marrt
import plan_check

REPO = Path(__file__).resolve().parents[2]
MOVINGAI = REPO / "data" / "movingai" / "random-32-32-10"
MAP = MOVINGAI / "random-32-32-10.map"
SCEN = MOVINGAI / "random-32-32-10-random-1.scen"


def grid_obstacles():
    """The issue's 7 x 5 grid: a wall across row 2, open at both ends (indexed [y, x])."""
    np = pytest.importorskip("numpy")
    obstacles = np.zeros((5, 7), dtype=bool)
    obstacles[2, 1:6] = True
    return obstacles


@pytest.fixture
def movingai_problem():
    return marrt.Problem.from_movingai(str(MAP), str(SCEN), agents=100, separation=0.5)


@pytest.fixture
def movingai_check():
    """Checks a plan of the Moving AI problem independently; returns (cost, soc, makespan)."""
    free = plan_check.read_map(MAP)
    agents = plan_check.read_scen(SCEN, 100)

    def check(paths):
        assert plan_check.classic_conflict(paths) is None
        return plan_check.check_plan(free, agents, 0.5, paths)

    return check


@pytest.fixture
def grid_problem():
    return marrt.Problem.from_grid(
        grid_obstacles(), starts=[(0, 0), (6, 4)], goals=[(6, 4), (0, 0)], separation=0.8
    )


@pytest.fixture
def grid_check():
    obstacles = grid_obstacles()
    free = {(x, y) for y in range(5) for x in range(7) if not obstacles[y, x]}
    agents = [((0, 0), (6, 4)), ((6, 4), (0, 0))]
    return lambda paths: plan_check.check_plan(free, agents, 0.8, paths)


@pytest.fixture
def cli():
    """Runs the command line built by `cargo test --release` (or $MARRT_CLI); skips the
    comparison when it is not built, unless $MARRT_CLI names it (as CI does), when a missing
    binary is a failure: a comparison CI relies on must not be skipped silently."""
    named = os.environ.get("MARRT_CLI")
    exe = Path(named or REPO / "target" / "release" / "marrt")
    if not exe.exists():
        if named:
            pytest.fail(f"$MARRT_CLI names {exe}, which does not exist")
        pytest.skip(f"{exe} is not built")

    def run(*args, cwd=None):
        return subprocess.run(
            [str(exe), *map(str, args)], capture_output=True, text=True, cwd=cwd, timeout=120
        )

    return run

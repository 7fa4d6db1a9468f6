"""Type stubs of marrt, the Python package of the marrt solver crate."""

from os import PathLike
from typing import Any, Iterable, Mapping, Optional, Sequence, Tuple, TypedDict, Union

__version__: str

Cell = Tuple[int, int]
"""A grid cell ``(x, y)``: ``x`` the column from the left, ``y`` the row from the top."""

Cells = Union[Sequence[Cell], Any]
"""Cells as a list of pairs, or an ``n x 2`` numpy array."""

Paths = Union[Sequence[Sequence[Cell]], Any]
"""A plan: per agent, its cells at t = 0, 1, ...; or an ``agents x steps x 2`` array."""

TimeLimit = Union[float, int, str]
"""Seconds, or a duration as the command line writes it: ``"5s"``, ``"250ms"``, ``"2m"``."""

ParamValue = Union[str, int, float, bool]

class ParamInfo(TypedDict):
    name: str
    default: str
    accepts: str
    help: str

class AlgorithmInfo(TypedDict):
    name: str
    description: str
    capabilities: str
    objectives: list[str]
    params: list[ParamInfo]

class Problem:
    """A cooperative pathfinding problem: a grid, the agents' starts and goals, the separation,
    and the tables every solve of it shares."""

    @staticmethod
    def from_movingai(
        map: Union[str, PathLike[str]],
        scen: Union[str, PathLike[str]],
        agents: int,
        separation: float = 0.8,
    ) -> Problem:
        """The first ``agents`` agents of a Moving AI scenario on its map. Raises ValueError
        naming the file and line of a bad input."""
    @staticmethod
    def load(path: Union[str, PathLike[str]], separation: Optional[float] = None) -> Problem:
        """An instance JSON file; ``separation`` overrides the file's own."""
    @staticmethod
    def from_grid(
        obstacles: Any,
        starts: Cells,
        goals: Cells,
        separation: float = 0.8,
        name: str = "grid",
    ) -> Problem:
        """A grid from a 2-D array of obstacles indexed ``[y, x]`` (true: blocked) and the
        agents' starts and goals as cells ``(x, y)``. Raises ValueError naming the agent and
        field (``grid: agents[1].goal: [6, 4] is a blocked cell``)."""
    @property
    def name(self) -> str: ...
    @property
    def num_agents(self) -> int: ...
    @property
    def width(self) -> int: ...
    @property
    def height(self) -> int: ...
    @property
    def separation(self) -> float: ...
    @property
    def starts(self) -> list[Cell]: ...
    @property
    def goals(self) -> list[Cell]: ...
    @property
    def map(self) -> list[str]:
        """The grid's rows, top first: ``.`` free, ``@`` blocked."""
    def lower_bound(self) -> Optional[int]:
        """The lower bound on the cost; None when some goal is unreachable."""
    def to_json(self) -> str:
        """The instance as one line of instance JSON, as the command line reads it."""

class SolveResult:
    """The result of one solve: the command line's result line, field by field."""

    @property
    def status(self) -> str:
        """``solved``, ``timeout``, ``infeasible`` or ``error``."""
    @property
    def optimal(self) -> bool: ...
    @property
    def cost(self) -> Optional[int]: ...
    @property
    def soc(self) -> Optional[int]: ...
    @property
    def makespan(self) -> Optional[int]: ...
    @property
    def lower_bound(self) -> Optional[int]: ...
    @property
    def first_cost(self) -> Optional[int]: ...
    @property
    def first_solution_ms(self) -> Optional[float]: ...
    @property
    def best_solution_ms(self) -> Optional[float]: ...
    @property
    def time_ms(self) -> float: ...
    @property
    def paths(self) -> Optional[list[list[Cell]]]:
        """Per agent, its cells ``(x, y)`` from t = 0 to its arrival; None without a plan."""
    def paths_array(self) -> Any:
        """The plan as a numpy ``int64`` array, agents x steps x 2, each path padded by
        waiting at its goal; None without a plan. Needs numpy."""
    @property
    def trace(self) -> list[Tuple[float, int]]:
        """Every improvement ``(ms, cost)``."""
    @property
    def stats(self) -> dict[str, Any]: ...
    @property
    def error(self) -> Optional[str]: ...
    @property
    def name(self) -> str: ...
    @property
    def algorithm(self) -> str: ...
    @property
    def seed(self) -> int: ...
    @property
    def num_agents(self) -> Optional[int]: ...
    def to_json(self) -> str:
        """The result line, exactly as the command line writes it."""

def solve(
    problem: Problem,
    algorithm: str = "auto",
    *,
    time_limit: Optional[TimeLimit] = None,
    seed: Optional[int] = None,
    threads: Optional[int] = None,
    restarts: Optional[int] = None,
    max_iterations: Optional[int] = None,
    max_nodes: Optional[int] = None,
    objective: Optional[str] = None,
    params: Optional[Mapping[str, ParamValue]] = None,
) -> SolveResult:
    """Solves ``problem`` with the registered solver ``algorithm``. ``None`` is the library's
    default (5 s, seed 1, 1 thread, 1 restart, no caps, objective ``cost``). Releases the GIL;
    Ctrl-C cancels the solve and raises KeyboardInterrupt. Bad settings raise ValueError with
    the command line's message; a bare ``time_limit`` above 3600 (seconds) warns, as the
    command line does, with a UserWarning."""

def solve_many(
    problems: Iterable[Problem],
    algorithm: str = "auto",
    *,
    time_limit: Optional[TimeLimit] = None,
    seed: Optional[int] = None,
    threads: Optional[int] = None,
    parallel: str = "auto",
    restarts: Optional[int] = None,
    max_iterations: Optional[int] = None,
    max_nodes: Optional[int] = None,
    objective: Optional[str] = None,
    params: Optional[Mapping[str, ParamValue]] = None,
) -> list[SolveResult]:
    """Solves every problem on the batch engine's pool of ``threads`` threads (all cores when
    0 or None); one result per problem, in order. ``parallel``: ``instances``, ``restarts``
    or ``auto``, as ``marrt batch --parallel``."""

def validate(problem: Problem, paths: Paths) -> int:
    """Checks a plan with the exact validator and returns its cost; raises ValueError naming
    the agent, time and rule a bad plan breaks."""

def algorithms() -> list[AlgorithmInfo]:
    """Every registered solver: name, description, capabilities, objectives, parameters."""

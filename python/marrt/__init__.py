"""marrt: cooperative pathfinding on grids, from Python.

Every marrt solver (optimal, sampling-based, configuration-search and anytime ones, and the
``auto`` portfolio), the exact validator and parallel batches, behind one small API:

    import marrt
    p = marrt.Problem.from_movingai("random-32-32-10.map", "random-32-32-10-random-1.scen",
                                    agents=100, separation=0.5)
    r = marrt.solve(p, algorithm="auto", time_limit=1.0, seed=1)
    assert marrt.validate(p, r.paths) == r.cost

The work is done by the Rust library marrt (the native module ``marrt._marrt``); its
checks, defaults and messages are the command line's. See ``help(marrt.solve)`` and the
package's README for the whole API.
"""

from ._marrt import (
    Problem,
    SolveResult,
    __version__,
    algorithms,
    solve,
    solve_many,
    validate,
)

__all__ = [
    "Problem",
    "SolveResult",
    "__version__",
    "algorithms",
    "solve",
    "solve_many",
    "validate",
]

"""A first valid plan when the quick plan cannot keep a storage capacity (R13).

The list schedulers pick a part up and set it down in one go; a full slot can
need an arm to hold the new module while the other stows the old one in the
slot it has just left, which no quick plan does. Then the rules themselves
find a plan: the task and schedule encodings grounded up to a horizon that
every task with a plan fits in, asked for any answer (no objective). Its
makespan is the upper bound the search starts from, as the quick plan's is.

The horizon: some optimal plan has no tick with every arm idle (asp/nogap.lp),
so it lasts at most its primitives' ticks; it does each job once, with at
most two moves and one tool change before it, and one tool change per arm at
the end.
"""

from __future__ import annotations

from collections.abc import Sequence

import clingo
from clingo import Function, Number, Symbol

from rplanes.bounds.compute import Bounds
from rplanes.decode.replay import decode_starts
from rplanes.errors import NoPlanError
from rplanes.ground.encodings import SCHEDULE_FILES, TASK_FILES, encoding_paths
from rplanes.ground.tasks import TaskGraph
from rplanes.model import Model, StartState
from rplanes.plan import Step

__all__ = ["first_plan", "safe_horizon"]


def safe_horizon(model: Model, graph: TaskGraph, start: StartState) -> int:
    """Return a horizon within which some optimal plan ends, if any plan exists."""
    change = graph.release_ticks + graph.acquire_ticks
    per_job = sum(j.duration + 2 * graph.move_ticks + change for j in graph.jobs.values())
    at_end = len(model.robot.arms) * (graph.move_ticks + change)
    return start.settle_ticks() + per_job + at_end


def first_plan(
    model: Model,
    facts: Sequence[Symbol],
    graph: TaskGraph,
    bounds: Bounds,
    start: StartState,
    *,
    serial: bool = False,
    first_choice: bool = False,
    seconds: float | None = None,
) -> list[Step]:
    """Return some valid plan of the task, or raise NoPlanError: proven when none exists,
    not proven when `seconds` run out first."""
    horizon = safe_horizon(model, graph, start)
    args = [
        "--warn=none",
        "--opt-mode=ignore",
        f"-c serial={int(serial)}",
        f"-c first_choice={int(first_choice)}",
        "-c horizon_is_makespan=0",
    ]
    ctl = clingo.Control(args)
    for path in encoding_paths(TASK_FILES + SCHEDULE_FILES):
        ctl.load(path)
    known = [
        *facts,
        Function("ceiling", [Number(horizon)]),
        *(Function("earliest", [j, Number(e)]) for j, e in bounds.earliest.items()),
    ]
    with ctl.backend() as backend:
        for symbol in known:
            backend.add_rule([backend.add_atom(symbol)])
    ctl.ground([("base", []), *(("step", [Number(t)]) for t in range(horizon + 1))])
    ctl.assign_external(Function("query", [Number(horizon)]), True)
    atoms: list[Symbol] = []

    def keep(found: clingo.Model) -> bool:
        atoms.extend(found.symbols(shown=True))
        return False  # the first answer is enough

    with ctl.solve(on_model=keep, async_=True) as handle:
        if not handle.wait(seconds):
            handle.cancel()
            raise NoPlanError(
                f"no first plan found within {seconds:g} s (the quick plan cannot keep the "
                "storage capacities)",
                proven=False,
            )
        satisfiable = handle.get().satisfiable
    if not satisfiable:
        raise NoPlanError(
            f"no plan keeps the storage capacities within {horizon} ticks, "
            "a horizon that some optimal plan fits in whenever a plan exists",
            proven=True,
        )
    return decode_starts(atoms, graph, start)

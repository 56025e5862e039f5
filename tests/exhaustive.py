"""An exhaustive search within a horizon, for checking what replanning claims proven.

`no_plan_within` grounds the schedule encoding whole, every tick up to the
horizon at once, with no quick plan, no list scheduler, no neighbourhood
search and no triage, and bisects the horizon with satisfiability calls: a
search that exhausts it proves that no plan of the goals from the state ends
by then. It shares the encodings with the solver, not replanning's reasoning
about which goals a fault blocks (rplanes.replan.triage), which it checks.
"""

from __future__ import annotations

import functools
from collections.abc import Sequence

from rplanes.bounds.compute import compute_bounds
from rplanes.errors import NoPlanError
from rplanes.ground.facts import build_facts
from rplanes.ground.tasks import build_task_graph
from rplanes.model import Goal, Model, StartState
from rplanes.search.formulations import FORMULATIONS
from rplanes.search.options import SolveOptions
from rplanes.search.session import Run, bound_facts, ceiling, control, makespan_of_starts
from rplanes.search.strategy import BISECT, plan_strategy
from rplanes.search.task import Clock


def no_plan_within(
    model: Model, goals: Sequence[Goal], start: StartState, horizon: int
) -> bool | None:
    """Say whether no plan of `goals` from `start` ends by tick `horizon` (searched whole);
    None when there is no job to search (only tool changes are left)."""
    facts = build_facts(model, goals, start)
    try:
        graph = build_task_graph(facts)
    except NoPlanError as error:  # the task encodings have no model: no lists at all
        return error.proven
    if not graph.jobs:
        return None
    bounds = compute_bounds(graph, start, False)
    if bounds.lower > horizon:
        return True
    options = SolveOptions(formulation=BISECT, lns=0.0)
    strategy = plan_strategy(0, 0, options)
    ctl = control(options, strategy, [*facts, *bound_facts(bounds), ceiling(horizon)])
    measure = functools.partial(makespan_of_starts, graph)
    run = Run(ctl, Clock.now(None, None), None, measure)
    run.lower, run.upper = bounds.lower, horizon
    run.ground([("base", [])])
    _, _, lower = FORMULATIONS[BISECT](run, bounds.lower, horizon)
    return lower > horizon

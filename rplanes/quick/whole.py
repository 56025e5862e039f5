"""A quick plan from a model and goals alone, for callers outside the search (`rplanes check`)."""

from __future__ import annotations

from collections.abc import Sequence

from rplanes.bounds.compute import compute_bounds
from rplanes.errors import NoPlanError
from rplanes.ground.facts import build_facts
from rplanes.ground.tasks import build_task_graph
from rplanes.model import Goal, Model, StartState, default_start
from rplanes.plan import Plan
from rplanes.quick.greedy import greedy_plan
from rplanes.quick.list_schedule import list_plan


def quick_plan(
    model: Model,
    goals: Sequence[Goal],
    *,
    serial: bool = False,
    first_choice: bool = False,
    start: StartState | None = None,
) -> Plan:
    """Return the plan the search starts from: the serial greedy one, or in parallel
    mode the shorter of it and the two-arm list-scheduled one (the goals resolved)."""
    begin = start or default_start(model)
    graph = build_task_graph(build_facts(model, goals, begin), first_choice)
    bounds = compute_bounds(graph, begin, serial)
    steps = greedy_plan(model, graph, bounds, begin)
    if not serial:
        try:
            parallel = list_plan(model, graph, bounds, begin)
        except NoPlanError:
            if not graph.hand_over:
                raise
            parallel = steps  # a part only a hand-over moves: the list scheduler never hands over
        steps = min((parallel, steps), key=lambda s: max((x.end for x in s), default=0))
    return Plan(model.name, list(goals), steps)

"""A search for tasks too big to ground whole: neighbourhoods in a band around a plan.

The schedule encoding grounds one start atom per job, arm and tick of the
job's window, too many for the memory on big tasks (the ground limit). Here
each job may start only within `radius` ticks of where the plan in hand
starts it, a band narrow enough to stay under the limit; the
large-neighbourhood search (rplanes.search.lns) then shortens the plan inside the
band, and the band is laid again around each shorter plan, until a band
saves nothing or the time is up. The band only narrows the search: every
answer is a plan of the encoding, valid as any, but a horizon refuted in a
band proves nothing, so the result is never called optimal and the lower
bound stays the computed one.
"""

from __future__ import annotations

import functools
import time
from dataclasses import dataclass, replace

from clingo import Number, Symbol

from rplanes.bounds.compute import Bounds
from rplanes.decode.replay import decode_starts, plan_starts
from rplanes.ground.tasks import TaskGraph
from rplanes.plan import Plan, Step
from rplanes.search import lns
from rplanes.search.formulations import neighbourhoods
from rplanes.search.session import (
    Run,
    Shortening,
    bound_facts,
    ceiling,
    control,
    makespan_of_starts,
)
from rplanes.search.strategy import BISECT
from rplanes.search.task import Search
from rplanes.stopping import Stopped


@dataclass
class Banded:
    """The plan the band search ends with and what it cost; each band adds to it."""

    steps: list[Step]
    bands: int = 0
    radius: int = 0
    ground_seconds: float = 0.0
    solve_seconds: float = 0.0


def radius_for(graph: TaskGraph, limit: int) -> int:
    """Return the widest band (ticks each side of a start) whose grounding stays under `limit`."""
    per_tick = sum(len(job.ranks) for job in graph.jobs.values())
    return max(1, (limit // max(1, per_tick) - 1) // 2)


def band(bounds: Bounds, starts: dict[Symbol, int], makespan: int, radius: int) -> Bounds:
    """Return `bounds` with each job's window cut to `radius` ticks around its start."""
    earliest = {j: max(e, starts[j] - radius) for j, e in bounds.earliest.items()}
    tail = {j: max(t, makespan - starts[j] - radius) for j, t in bounds.tail.items()}
    return replace(bounds, earliest=earliest, tail=tail)


def job_starts(atoms: list[Symbol]) -> dict[Symbol, int]:
    """Return the tick each job of `start(A,J,T)` atoms starts."""
    return {a.arguments[1]: a.arguments[2].number for a in lns.starts_of(atoms)}


def banded_search(search: Search, plan: Plan) -> Banded:
    """Shorten `plan` band by band until a band saves nothing or the strategy's `search_until`."""
    task, bounds, strategy = search.task, search.bounds, search.strategy
    assert task.options.ground_limit is not None
    deadline = search.clock.at(strategy.search_until)
    assert deadline is not None
    radius = radius_for(task.graph, task.options.ground_limit)
    result = Banded(plan.steps, radius=radius)
    # each band is one grounding asked many horizons, as the bisecting search's
    settings = replace(strategy, formulation=BISECT)
    measure = functools.partial(makespan_of_starts, task.graph)
    starts = plan_starts(plan, task.graph)
    makespan = measure(starts)
    while makespan > bounds.lower and time.perf_counter() < deadline:
        if search.clock.stopped():
            break
        narrowed = band(bounds, job_starts(starts), makespan, radius)
        known = [*task.facts, *bound_facts(narrowed), ceiling(makespan)]
        ctl = control(task.options, settings, known)
        # a band's refutations prove nothing of the whole: its lower bound is the computed one
        run = Run(ctl, search.clock, deadline, measure, lower=bounds.lower, best_makespan=makespan)
        try:
            run.ground([("base", [])])
            run.ground([("step", [Number(t)]) for t in range(makespan + 1)])
        except Stopped:  # keep the best plan of the bands before
            break
        run.horizon = makespan
        found = neighbourhoods(
            run, Shortening(starts, strategy.lns_seconds), makespan, bounds.lower
        )
        result.bands += 1
        result.ground_seconds += run.ground_seconds
        result.solve_seconds += run.solve_seconds
        if found.makespan >= makespan:
            break
        starts, makespan = found.starts, found.makespan
        result.steps = decode_starts(starts, task.graph, task.start)
    return result

"""Solve goals on a model: the proven-optimal two-arm plan of docs/reference.md, Objectives.

The pipeline: facts -> task graph (ground once) -> bounds and a quick plan ->
the time-stepped schedule in a clingo session (rplanes.search.session), searched in
one of three formulations (rplanes.search.formulations):

- ``incremental``: ground one tick per shot from the lower bound upward and ask
  whether every job fits; the first horizon that fits is the optimal makespan,
  and the same solve call then optimises the lower objective levels.
- ``fixed``: ground every tick up to the quick plan's makespan at once and let
  ``#minimize`` bring the makespan down (branch and bound), from the plan the
  large-neighbourhood search shortened when ``lns`` is on.
- ``bisect``: ground every tick up to the quick plan's makespan at once and
  bisect the horizon between the lower bound and it with satisfiability calls
  (``asp/deadline.lp`` keeps the ticks past the horizon asked empty), after
  shortening the quick plan window by window when asked (``lns``, rplanes.search.lns).

The quick plan is the shorter of a serial greedy plan and, in parallel mode,
a two-arm list-scheduled one (``rplanes.quick.list_schedule``).

docs/benchmarks.md compares them. The default, ``auto``, picks by the size of
the grounding and the gap between the quick plan and the lower bound:
``incremental`` (which proves optima soonest when few horizons lie below
them) for tasks up to a third of the ground limit whose quick plan is within
TOP_DOWN_GAP ticks of the bound; otherwise, on a small task, ``fixed`` after
a large-neighbourhood search from the quick plan, so that one call refutes
the horizon below the shortened plan and optimises the lower levels; on a big
one, where no proof comes within a minute, ``bisect`` after that search;
over the ground limit, the best list-scheduled plan found in the time left
(with ``lns``, also searched in bands around it: rplanes.search.banded).
"""

from __future__ import annotations

import functools
import threading
import time
from collections.abc import Sequence
from dataclasses import replace

from clingo import Symbol

from rplanes.bounds.compute import Bounds, compute_bounds
from rplanes.decode.replay import decode_starts, plan_starts
from rplanes.errors import NoPlanError
from rplanes.ground.facts import build_facts
from rplanes.ground.tasks import TaskGraph, build_task_graph
from rplanes.model import Goal, Model, StartState, default_start
from rplanes.plan import Plan, Step
from rplanes.quick.greedy import greedy_plan
from rplanes.quick.list_schedule import improve_list_plan, list_plan
from rplanes.search.banded import Banded, banded_search
from rplanes.search.formulations import FORMULATIONS
from rplanes.search.options import Progress, SolveOptions, SolveResult, Status
from rplanes.search.session import Run, bound_facts, ceiling, control, hinted, makespan_of_starts
from rplanes.stopping import Stopped, interruptible, stop_requested, watching

__all__ = [
    "FORMULATION_NAMES",
    "Progress",
    "SolveOptions",
    "SolveResult",
    "Status",
    "chosen",
    "ground_estimate",
    "quick_steps",
    "solve_goals",
]


def quick_steps(
    model: Model, graph: TaskGraph, bounds: Bounds, start: StartState, serial: bool
) -> list[Step]:
    """Return the quick plan: the serial greedy one, or in parallel mode the shorter
    of it and the two-arm list-scheduled one."""
    steps = greedy_plan(model, graph, bounds, start)
    if serial:
        return steps
    parallel = list_plan(model, graph, bounds, start)
    return min((parallel, steps), key=lambda s: max((x.end for x in s), default=0))


# Seconds spent on a task too big to ground whole, when no time limit is set.
UNGROUNDED_SECONDS = 60.0
# Of a big grounding's time a fifth goes to list scheduling first; this many
# seconds are the whole when no time limit is set.
LIST_SECONDS = 10.0


def _too_big(
    model: Model,
    goals: Sequence[Goal],
    facts: list[Symbol],
    graph: TaskGraph,
    bounds: Bounds,
    start: StartState,
    quick: Plan,
    options: SolveOptions,
    began: float,
    stop: threading.Event | None,
    report: Progress,
    why: str,
) -> SolveResult:
    """Return the best plan found in the time left for a task too big to ground whole.

    The time goes to list scheduling (two-arm plans only); when asked for
    (`lns` seconds per neighbourhood), a fifth of it does, and the rest to
    large-neighbourhood search in bands around the best plan (rplanes.search.banded).
    """
    total = UNGROUNDED_SECONDS if options.time_limit is None else options.time_limit
    steps, passes = quick.steps, 0
    # Only when asked: since the list scheduler searches its placement orders, it
    # alone beats a fifth of its time plus bands at 50-200 units (docs/lns.md).
    banding = bool(options.lns)
    if not options.serial:  # list-scheduled plans are two-arm plans
        share = total / 5 if banding else 0.9 * total - (time.perf_counter() - began)
        steps, passes = _improve(model, graph, bounds, start, quick, share, began, stop, report)
    how = f"the best of {passes + 1} list-scheduled plans"
    found = Banded(steps)
    if banding:
        listed = Plan(model.name, list(goals), steps)
        deadline = began + 0.95 * total
        found = banded_search(
            graph, facts, bounds, start, listed, options, deadline, stop, report, began
        )
        how += (
            f", shortened by a large-neighbourhood search in {found.bands} bands of "
            f"{found.radius} ticks either side of it,"
        )
    # never proven optimal, not even at the lower bound: the lower levels are not proven
    best = Plan(model.name, list(goals), found.steps)
    return SolveResult(
        Status.FEASIBLE,
        best,
        bounds.lower,
        quick.makespan,
        ground_seconds=found.ground_seconds,
        solve_seconds=found.solve_seconds,
        reason=f"{why}: {how} is returned; "
        "raise the limit (--ground-limit) to search the whole schedule",
    )


def _improve(
    model: Model,
    graph: TaskGraph,
    bounds: Bounds,
    start: StartState,
    quick: Plan,
    seconds: float,
    began: float,
    stop: threading.Event | None,
    report: Progress,
) -> tuple[list[Step], int]:
    """Run list-scheduling passes from the quick plan for `seconds`, reporting each better one."""
    return improve_list_plan(
        model,
        graph,
        bounds,
        start,
        quick.steps,
        max(0.0, seconds),
        stop=lambda: stop is not None and stop.is_set(),
        progress=lambda m: report(f"makespan {m} at {time.perf_counter() - began:.2f} s"),
    )


AUTO = "auto"
# Seconds per neighbourhood of the large-neighbourhood search on big groundings.
LNS_SECONDS = 1.0
# Ticks between the quick plan and the lower bound from which a small task is
# searched from the top down: the incremental chain refutes every horizon from
# the bound up, each dearer than the last; after a neighbourhood search, only
# the one below its plan is left to refute (docs/benchmarks.md).
TOP_DOWN_GAP = 10


def chosen(options: SolveOptions, big: bool, gap: int = 0) -> SolveOptions:
    """Return `options` with the `auto` formulation made concrete (see the module
    docstring); `gap` is the quick plan's makespan less the lower bound."""
    seconds = options.lns
    if options.formulation != AUTO:
        return replace(options, lns=seconds or 0.0)
    if not big and gap < TOP_DOWN_GAP:
        return replace(options, formulation="incremental", lns=seconds or 0.0)
    hint = "none" if options.hint == "sign" else options.hint
    # small: the whole proof is affordable, one call after the neighbourhoods
    formulation = "bisect" if big else "fixed"
    lns = LNS_SECONDS if seconds is None else seconds
    return replace(options, formulation=formulation, hint=hint, lns=lns)


def ground_estimate(graph: TaskGraph, bounds: Bounds, horizon: int) -> int:
    """Return how many `start(A,J,T)` atoms the schedule grounds up to `horizon`.

    Each job may start only inside its window [earliest, horizon - tail] and
    only on an allowed arm; the grounding (rules, memory) grows with this
    count (docs/benchmarks.md measures it).
    """
    return sum(
        len(job.ranks) * max(0, horizon - bounds.tail[j] - bounds.earliest[j] + 1)
        for j, job in graph.jobs.items()
    )


def _unimproved(quick: Plan, lower: int, first_makespan: int, stopped: bool) -> SolveResult:
    """Return the best plan found before the schedule's search (the quick plan, or the
    list scheduler's better one), with the reason the search did not improve on it."""
    quick.makespan = max((s.end for s in quick.steps), default=0)
    before = "the quick plan" if quick.makespan == first_makespan else "the list scheduler's"
    why = "before the stop" if stopped else "within the time limit"
    return SolveResult(
        Status.FEASIBLE,
        quick,
        lower,
        first_makespan,
        reason=f"the solver found no plan shorter than {before} ({quick.makespan} ticks) {why}",
        stopped=stopped,
    )


# What SolveOptions.formulation may name.
FORMULATION_NAMES = (AUTO, *FORMULATIONS)


def solve_goals(
    model: Model,
    goals: Sequence[Goal],
    options: SolveOptions | None = None,
    progress: Progress | None = None,
    stop: threading.Event | None = None,
) -> SolveResult:
    """Plan `goals` (already resolved against `model`) and return the best plan found.

    Setting `stop` from another thread ends the search as the time limit would,
    within half a second in any phase (rplanes.stopping): the result holds the best
    plan found so far, not proven optimal; NoPlanError when there is none yet.
    """
    with watching(stop):
        try:
            return _solve_goals(model, goals, options or SolveOptions(), progress, stop)
        except Stopped:
            raise NoPlanError("stopped before the first plan was found", proven=False) from None


def _solve_goals(
    model: Model,
    goals: Sequence[Goal],
    options: SolveOptions,
    progress: Progress | None,
    stop: threading.Event | None,
) -> SolveResult:
    """Do what `solve_goals` says; Stopped before the quick plan exists."""
    report: Progress = progress or (lambda _message: None)
    began = time.perf_counter()
    start = options.start or default_start(model)
    facts = build_facts(model, goals, start)
    first_choice = options.first_choice
    graph: TaskGraph = interruptible(lambda: build_task_graph(facts, first_choice), stop)
    bounds = compute_bounds(graph, start, options.serial)
    quick = Plan(model.name, list(goals), quick_steps(model, graph, bounds, start, options.serial))
    report(f"quick plan: makespan {quick.makespan}, lower bound {bounds.lower}")
    if not graph.jobs:
        quick.optimal = True
        return SolveResult(Status.OPTIMAL, quick, 0, 0)
    size = ground_estimate(graph, bounds, quick.makespan)
    if options.ground_limit is not None and size > options.ground_limit:
        report(f"about {size} start atoms to ground, over the limit {options.ground_limit}")
        return _too_big(
            model,
            goals,
            facts,
            graph,
            bounds,
            start,
            quick,
            options,
            began,
            stop,
            report,
            f"the schedule encoding would ground about {size} start "
            f"atoms, over the limit of {options.ground_limit} (memory)",
        )
    first_makespan = quick.makespan
    big = options.ground_limit is not None and size > options.ground_limit // 3
    options = chosen(options, big, quick.makespan - bounds.lower)
    if not options.serial and big:
        # A big grounding rarely improves on the quick plan within the limit (docs/
        # benchmarks.md): spend a fifth of the time on list scheduling first.
        share = (LIST_SECONDS if options.time_limit is None else options.time_limit) / 5
        steps, _ = _improve(model, graph, bounds, start, quick, share, began, stop, report)
        quick = Plan(model.name, list(goals), steps)
    if stop_requested():
        return _unimproved(quick, bounds.lower, first_makespan, stopped=True)
    deadline = None if options.time_limit is None else began + options.time_limit
    known = facts + bound_facts(bounds)
    if options.formulation != "incremental":  # grounds every tick up to the quick plan's end
        known.append(ceiling(quick.makespan))
    ctl = control(options, known)
    run = Run(ctl, deadline, began, report, functools.partial(makespan_of_starts, graph), stop)
    if hinted(options):  # only the bisecting search reads the hints
        run.hints = plan_starts(quick, graph)
        run.hint_level = options.hint == "level"
    if options.lns:
        run.quick_starts = plan_starts(quick, graph)
        run.lns_call = options.lns
        # A small grounding refutes a whole horizon affordably: after one sweep
        # of windows the search hands over to that proof.
        run.lns_rounds = None if big else 1
    try:
        run.ground([("base", [])])
    except Stopped:
        return _unimproved(quick, bounds.lower, first_makespan, stopped=True)
    search = f"formulation {options.formulation}, hint {options.hint}"
    search += f", neighbourhoods {options.lns:g} s" if options.lns else ""
    report(f"{search}, about {size} start atoms")
    try:
        makespan, exhausted, lower = FORMULATIONS[options.formulation](
            run, bounds.lower, quick.makespan
        )
    except Stopped:  # while grounding a horizon: keep the best answer so far
        lower, exhausted = bounds.lower, False
        makespan = quick.makespan if run.best_atoms is None else run.measure(run.best_atoms)
    stats = ctl.statistics.get("problem", {}).get("lp", {})
    result = SolveResult(
        status=Status.OPTIMAL if exhausted else Status.FEASIBLE,
        plan=None,
        lower_bound=lower,
        quick_makespan=first_makespan,
        ground_seconds=run.ground_seconds,
        solve_seconds=run.solve_seconds,
        atoms=int(stats.get("atoms", 0)),
        rules=int(stats.get("rules", 0)),
        costs=run.best_cost,
    )
    if run.best_atoms is None:
        # the quick plan, or on a big grounding the list scheduler's better one
        unimproved = _unimproved(quick, lower, first_makespan, stopped=run.stopped())
        result.plan, result.reason, result.stopped = (
            unimproved.plan,
            unimproved.reason,
            unimproved.stopped,
        )
        return result
    result.stopped = run.stopped() and not exhausted
    steps = decode_starts(run.best_atoms, graph, start)
    result.plan = Plan(model.name, list(goals), steps, optimal=exhausted)
    if result.plan.makespan != makespan:
        raise AssertionError(f"decoded makespan {result.plan.makespan} != {makespan}")
    return result

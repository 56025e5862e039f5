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

docs/benchmarks.md compares them. Which one runs, with or without a
large-neighbourhood search first and list scheduling before it, is decided in
one place, rplanes.search.strategy, from the size of the grounding and the gap
between the quick plan and the lower bound; this module measures those two
and runs the `Strategy` it returns (over the ground limit, the best
list-scheduled plan found in the time left, with ``lns`` also searched in
bands around it: rplanes.search.banded).

A deadline (``SolveOptions.deadline``) bounds the horizon searched, and optional
goals are planned around it: rplanes.search.deadline.

What a solve works on is built once (rplanes.search.task): the `Task` (goals,
start, facts, job graph, options), then the `Search` (the task, its clock,
bounds, best plan known and strategy), which each stage after it reads;
`_search_schedule` runs the strategy on one clingo session (`Run`), the
only thing that changes as the search goes.
"""

from __future__ import annotations

import functools
import threading
from collections.abc import Sequence
from dataclasses import replace

from clingo import Symbol

from rplanes.bounds.compute import Bounds, compute_bounds
from rplanes.bounds.destructive import narrowed, raised
from rplanes.check.gate import gate
from rplanes.check.realjobs import overfilled
from rplanes.decode.replay import decode_starts, plan_starts
from rplanes.errors import NoPlanError
from rplanes.ground.facts import build_facts
from rplanes.ground.tasks import TaskGraph, build_task_graph
from rplanes.model import Goal, Model, StartState, default_start
from rplanes.plan import Step, gap_ratio
from rplanes.quick.greedy import greedy_plan
from rplanes.quick.list_schedule import list_plan
from rplanes.quick.list_search import Budget, improve_list_plan
from rplanes.quick.list_search import Task as ListTask
from rplanes.search import portfolio
from rplanes.search.banded import Banded, banded_search
from rplanes.search.deadline import deadline_upper, refuted, solve_within
from rplanes.search.first_plan import first_plan
from rplanes.search.formulations import FORMULATIONS
from rplanes.search.options import Progress, SolveOptions, SolveResult, Status
from rplanes.search.session import (
    Run,
    Shortening,
    bound_facts,
    ceiling,
    control,
    makespan_of_starts,
)
from rplanes.search.strategy import AUTO, INCREMENTAL, LIST, Strategy, plan_strategy
from rplanes.search.task import Clock, Search, Task
from rplanes.stopping import Stopped, interruptible, stop_requested, watching

__all__ = [
    "FORMULATION_NAMES",
    "Progress",
    "SolveOptions",
    "SolveResult",
    "Status",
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
    if mid_work(start):
        # a mid-work start: the serial plan (which ends with a tool in every working
        # hand, and sets down first what is carried), once what is under way has ended
        return [
            replace(s, start=s.start + start.settle_ticks(), end=s.end + start.settle_ticks())
            for s in steps
        ]
    if serial:
        return steps
    try:
        parallel = list_plan(model, graph, bounds, start)
    except NoPlanError:
        if not graph.hand_over:
            raise
        return steps  # a part only a hand-over moves: the list scheduler never hands over
    return min((parallel, steps), key=lambda s: max((x.end for x in s), default=0))


def _keeping_storage(
    model: Model,
    facts: list[Symbol],
    graph: TaskGraph,
    bounds: Bounds,
    start: StartState,
    options: SolveOptions,
    stop: threading.Event | None,
) -> list[Step]:
    """Return the quick plan, or where it cannot keep a storage capacity (R13) the first
    plan the rules find (rplanes.search.first_plan; Stopped as soon as `stop` is set)."""
    try:
        steps = quick_steps(model, graph, bounds, start, options.serial)
        if not model.storage or not any(True for _ in overfilled(model, start, steps)):
            return steps
    except NoPlanError:
        if not model.storage:
            raise
    return interruptible(
        lambda: first_plan(
            model,
            facts,
            graph,
            bounds,
            start,
            serial=options.serial,
            first_choice=options.first_choice,
            seconds=options.time_limit,
        ),
        stop,
    )


def mid_work(start: StartState) -> bool:
    """Say whether `start` is one the list scheduler does not model (a part carried, a
    primitive under way, a lost arm, an empty hand): its plans are not used from it."""
    empty_handed = any(t is None for a, t in start.arm_tool.items() if a not in start.lost)
    return bool(start.carrying or start.under_way or start.lost or empty_handed)


def _too_big(search: Search, why: str) -> SolveResult:
    """Return the best plan found in the time left for a task too big to ground whole.

    The time goes to list scheduling (two-arm plans only) for the strategy's
    `list_seconds`, then, with `bands`, to large-neighbourhood search in bands
    around the best plan until its `search_until` (rplanes.search.banded).
    """
    strategy, start = search.strategy, search.task.start
    steps, passes = search.plan.steps, 0
    if strategy.list_seconds > 0 and not mid_work(start):
        steps, passes = _improve(search)
    how = f"the best of {passes + 1} list-scheduled plans"
    if mid_work(start):  # the list scheduler does not model a mid-work start
        how = "the serial quick plan"
    found = Banded(steps)
    if strategy.bands:
        found = banded_search(search, search.task.plan(steps))
        how += (
            f", shortened by a large-neighbourhood search in {found.bands} bands of "
            f"{found.radius} ticks either side of it,"
        )
    # never proven optimal, not even at the lower bound: the lower levels are not proven
    return SolveResult(
        Status.FEASIBLE,
        search.task.plan(found.steps),
        search.bounds.lower,
        search.quick_makespan,
        ground_seconds=found.ground_seconds,
        solve_seconds=found.solve_seconds,
        reason=f"{why}: {how} is returned; "
        "raise the limit (--ground-limit) to search the whole schedule",
        strategy=strategy,
    )


def _improve(search: Search) -> tuple[list[Step], int]:
    """Run list-scheduling passes from the search's plan for the strategy's share of the
    time left, reporting each better one."""
    if any(s.kind == "hand-over" for s in search.plan.steps):
        return search.plan.steps, 0  # the list scheduler never hands over
    clock, lower = search.clock, search.bounds.lower
    seconds = search.strategy.list_share(clock.elapsed())
    task = search.task
    return improve_list_plan(
        ListTask(task.model, task.graph, search.bounds, task.start),
        search.plan.steps,
        Budget(max(0.0, seconds), stop=clock.stopped),
        progress=lambda m: clock.report(
            f"makespan {m} at {clock.elapsed():.2f} s "
            f"(makespan / lower bound = {gap_ratio(m, lower):.2f})"
        ),
    )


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


def _unimproved(search: Search, lower: int, stopped: bool, run: Run | None = None) -> SolveResult:
    """Return the best plan found before the schedule's search (the quick plan, or the
    list scheduler's better one), with the reason the search did not improve on it and
    the seconds `run` spent trying."""
    plan = search.plan
    before = "the quick plan" if plan.makespan == search.quick_makespan else "the list scheduler's"
    why = "before the stop" if stopped else "within the time limit"
    return SolveResult(
        Status.FEASIBLE,
        plan,
        lower,
        search.quick_makespan,
        ground_seconds=0.0 if run is None else run.ground_seconds,
        solve_seconds=0.0 if run is None else run.solve_seconds,
        statistics={} if run is None else run.statistics,
        reason=f"the solver found no plan shorter than {before} ({plan.makespan} ticks) {why}",
        strategy=search.strategy,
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
    plan found so far, not proven optimal; NoPlanError when there is none yet. With a
    deadline or optional goals, rplanes.search.deadline runs the solves. The
    plan carries the lower bound proven (`Plan.lower_bound`).
    """
    options = options or SolveOptions()
    with watching(stop):
        try:
            if options.deadline is None and not options.optional:
                result = _solve(model, goals, options, progress, stop).certify()
            else:
                result = solve_within(_solve, model, goals, options, progress, stop).certify()
        except Stopped:
            raise NoPlanError("stopped before the first plan was found", proven=False) from None
    # no plan leaves unchecked (rplanes.check.gate)
    opts = {"serial": options.serial, "first_choice": options.first_choice}
    gate(model, result.plan, start=options.start, **opts)
    return result


def _proof_alone(strategy: Strategy) -> bool:
    """Say whether `strategy` is the incremental search from the bound up, and nothing
    before it: what `auto` runs where the quick plan is close to the bound."""
    return strategy.formulation == INCREMENTAL and not strategy.lns_seconds


def _solve(
    model: Model,
    goals: Sequence[Goal],
    options: SolveOptions,
    progress: Progress | None,
    stop: threading.Event | None,
) -> SolveResult:
    """Plan `goals` with no horizon past `options.deadline` searched (`optional` unread);
    raise DeadlineError when the search proves that no plan ends by it."""
    clock = Clock.now(progress, stop)
    task = _task(model, goals, options, stop)
    graph = task.graph
    # the destructive bound runs within min(0.5 s, 5 % of the limit): within a stop's latency
    bounds = raised(
        graph, compute_bounds(graph, task.start, options.serial), options.serial, options.time_limit
    )
    steps = _keeping_storage(model, list(task.facts), graph, bounds, task.start, options, stop)
    quick = task.plan(steps, optimal=not graph.jobs)
    clock.report(
        f"quick plan: makespan {quick.makespan}, lower bound {bounds.lower} "
        f"(makespan / lower bound = {gap_ratio(quick.makespan, bounds.lower):.2f})"
    )
    if not graph.jobs:
        return SolveResult(Status.OPTIMAL, quick, 0, 0)
    # a deadline below the quick plan's end is the highest horizon searched
    upper = quick.makespan
    if options.deadline is not None:
        upper = deadline_upper(bounds.lower, quick.makespan, options.deadline)
    size = ground_estimate(graph, bounds, upper)
    strategy = plan_strategy(size, upper - bounds.lower, options)
    if portfolio.applies(options) and _proof_alone(strategy):
        # the quick plan is within a few ticks of the bound: the incremental search alone
        # proves the optimum soon, and on one thread it returns the same plan every run
        # (a second worker racing it would only change which optimal plan comes back)
        task = replace(task, options=replace(options, threads=1))
    search = Search(task, clock, bounds, quick, quick.makespan, strategy)
    if portfolio.applies(task.options):  # both sides at once, one thread each
        return portfolio.solve_portfolio(
            portfolio.Task(
                model,
                list(goals),
                list(task.facts),
                graph,
                bounds,
                task.start,
                quick,
                options,
                strategy,
                size,
                clock.began,
                listing=not mid_work(task.start),
            ),
            clock.report,
            stop,
        )
    if strategy.formulation != LIST:
        return _search_schedule(search, size, upper)
    clock.report(
        f"strategy: {strategy.describe()}, about {size} start atoms (over the limit "
        f"{options.ground_limit})"
    )
    why = (
        f"the schedule encoding would ground about {size} start "
        f"atoms, over the limit of {options.ground_limit} (memory)"
    )
    return _too_big(search, why)


def _task(
    model: Model, goals: Sequence[Goal], options: SolveOptions, stop: threading.Event | None
) -> Task:
    """Return the goals' task: their facts from the start state, ground into a job graph."""
    start = options.start or default_start(model)
    facts = build_facts(model, goals, start)
    first_choice = options.first_choice
    graph: TaskGraph = interruptible(lambda: build_task_graph(facts, first_choice), stop)
    return Task(model, tuple(goals), options, start, tuple(facts), graph)


def _search_schedule(search: Search, size: int, upper: int) -> SolveResult:
    """Search the schedule encoding up to `upper` by the search's strategy, after the list
    scheduling it asks, from the best plan known; return the best plan found."""
    if search.strategy.list_seconds > 0 and not mid_work(search.task.start):
        steps, _ = _improve(search)
        search = replace(search, plan=search.task.plan(steps))
    if stop_requested():
        return _unimproved(search, search.bounds.lower, stopped=True)
    plan, options = search.plan, search.task.options
    upper = min(upper, plan.makespan)
    if plan.makespan > upper:  # no plan is known within the horizon: none to start from
        search = replace(search, strategy=search.strategy.without_a_plan())
    strategy = search.strategy
    search.clock.report(f"strategy: {strategy.describe()}, about {size} start atoms")
    if options.narrow and strategy.top_down:
        # Grounded up to the quick plan's end, the search seeks only plans that end
        # by it: the windows narrowed under it hold them all (rplanes.bounds.destructive).
        halt = None if search.clock.stop is None else search.clock.stop.is_set
        graph = search.task.graph
        bounds = narrowed(graph, search.bounds, plan.makespan, options.serial, halt)
        search = replace(search, bounds=bounds)
    run = _session(search, upper)
    try:
        run.ground([("base", [])])
    except Stopped:
        return _unimproved(search, search.bounds.lower, stopped=True)
    lower = search.bounds.lower
    try:
        makespan, exhausted, lower = FORMULATIONS[strategy.formulation](run, lower, upper)
    except Stopped:  # while grounding a horizon: keep the best answer so far
        exhausted = False
        makespan = plan.makespan if run.best_atoms is None else run.measure(run.best_atoms)
    if lower > upper:  # proven: no plan within upper, so upper is a deadline below the quick plan
        if options.deadline is None:
            raise NoPlanError(f"no schedule within the quick plan's {upper} ticks", proven=False)
        raise refuted(options.deadline, plan.makespan)
    if run.best_atoms is None:
        # the quick plan, or on a big grounding the list scheduler's better one
        return _unimproved(search, lower, stopped=run.stopped(), run=run)
    return _found(search, run, makespan, exhausted, lower)


def _session(search: Search, upper: int) -> Run:
    """Return the clingo session of the search's strategy, its encodings and facts loaded
    (not yet grounded), grounding every tick up to `upper` at once when top-down."""
    task, bounds, strategy = search.task, search.bounds, search.strategy
    known = [*task.facts, *bound_facts(bounds)]
    if strategy.top_down:  # grounds every tick up to `upper` at once
        known.append(ceiling(upper))
    shortening = None
    if strategy.lns_seconds > 0:
        starts = plan_starts(search.plan, task.graph)
        shortening = Shortening(starts, strategy.lns_seconds, strategy.lns_rounds)
    return Run(
        control(task.options, strategy, known),
        search.clock,
        search.clock.at(strategy.search_until),
        functools.partial(makespan_of_starts, task.graph),
        shortening=shortening,
        upper=search.plan.makespan,
        lower=bounds.lower,
    )


def _found(search: Search, run: Run, makespan: int, exhausted: bool, lower: int) -> SolveResult:
    """Return the session's best answer as the result: optimal if `exhausted`."""
    task = search.task
    assert run.best_atoms is not None
    steps = decode_starts(run.best_atoms, task.graph, task.start)
    plan = task.plan(steps, optimal=exhausted)
    if plan.makespan != makespan:
        raise AssertionError(f"decoded makespan {plan.makespan} != {makespan}")
    stats = run.ctl.statistics.get("problem", {}).get("lp", {})
    return SolveResult(
        status=Status.OPTIMAL if exhausted else Status.FEASIBLE,
        plan=plan,
        lower_bound=lower,
        quick_makespan=search.quick_makespan,
        ground_seconds=run.ground_seconds,
        solve_seconds=run.solve_seconds,
        atoms=int(stats.get("atoms", 0)),
        rules=int(stats.get("rules", 0)),
        costs=run.best_cost,
        strategy=search.strategy,
        stopped=run.stopped() and not exhausted,
        statistics=run.statistics,
    )

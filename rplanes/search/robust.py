"""Plans that fail well: among the optimal plans, the one least exposed to a lost arm.

A part an arm picks up is set down by that arm alone (R7), and a shared tool
in a lost arm's hand never comes back to the rack: losing an arm while it
carries a part, or holds a tool that a half-done part needs, leaves no safe
end. Those are the arm's exposed ticks (asp/robust.lp). `solve_robust` finds the least
makespan first (`solve_goals`), then solves once more on one grounding of every
tick up to it plus `slack`, minimising the exposed ticks above the makespan and
the lower levels (docs/replan.md, Plans that fail well). With no slack the
makespan stays the optimum and the exposure ranks right below it.
"""

from __future__ import annotations

import functools
import threading
import time
from collections.abc import Sequence
from dataclasses import dataclass

import clingo
from clingo import Number, Symbol

from rplanes.bounds.compute import compute_bounds
from rplanes.check.gate import gate
from rplanes.decode.replay import decode_starts, plan_starts
from rplanes.ground.encodings import ROBUST_FILES, encoding_paths
from rplanes.ground.facts import build_facts
from rplanes.ground.tasks import build_task_graph
from rplanes.model import Goal, Model, default_start
from rplanes.plan import Plan
from rplanes.search.options import Progress, SolveOptions, SolveResult, Status
from rplanes.search.session import Run, bound_facts, ceiling, control, makespan_of_starts, query
from rplanes.search.solve import ground_estimate, solve_goals
from rplanes.search.strategy import FIXED, Strategy
from rplanes.search.task import Clock
from rplanes.stopping import Stopped


@dataclass
class RobustResult:
    """The robust plan's solve, with its exposed ticks and those of the plain optimum."""

    result: SolveResult
    exposed: int | None  # exposed ticks of the plan returned (None: not counted)
    plain_exposed: int | None  # exposed ticks of the plain optimum it started from
    note: str = ""  # why the plain optimum is returned as it is, if it is

    def words(self) -> str:
        """Say what the robust search did, for the progress on stderr."""
        if self.note:
            return f"robust: the plain optimum is kept: {self.note}"
        return f"robust: {self.exposed} exposed ticks (the plain optimum: {self.plain_exposed})"


def _pinned_cost(ctl: clingo.Control, starts: Sequence[Symbol]) -> int | None:
    """Return the exposed ticks of the plan whose starts are exactly `starts`: every
    other start atom assumed false, the one answer's cost at the exposure's level."""
    pinned = set(starts)
    assumptions = [(atom, True) for atom in pinned]
    assumptions += [
        (a.symbol, False)
        for a in ctl.symbolic_atoms.by_signature("start", 3)
        if a.symbol not in pinned
    ]
    costs: list[int] = []
    with ctl.solve(assumptions=assumptions, yield_=True) as handle:
        for model in handle:
            costs = list(model.cost)
    return costs[0] if costs else None


def solve_robust(
    model: Model,
    goals: Sequence[Goal],
    options: SolveOptions | None = None,
    slack: int = 0,
    progress: Progress | None = None,
    stop: threading.Event | None = None,
) -> RobustResult:
    """Plan `goals` with the least makespan (up to `slack` ticks more), then the fewest
    exposed ticks; the time limit, if any, covers both solves."""
    options = options or SolveOptions()
    if options.deadline is not None or options.optional:
        raise ValueError("a robust solve takes no deadline and no optional goals")
    report: Progress = progress or (lambda _message: None)
    began = time.perf_counter()
    plain = solve_goals(model, goals, options, progress, stop)
    start = options.start or default_start(model)
    facts = build_facts(model, goals, start)
    graph = build_task_graph(facts, options.first_choice)
    if not graph.jobs:
        return RobustResult(plain, 0, 0)
    if not plain.plan.optimal:
        return RobustResult(plain, None, None, "the least makespan is not proven")
    horizon = plain.plan.makespan + slack
    bounds = compute_bounds(graph, start, options.serial)
    size = ground_estimate(graph, bounds, horizon)
    if options.ground_limit is not None and size > options.ground_limit:
        why = f"the schedule up to tick {horizon} would ground about {size} start atoms"
        return RobustResult(plain, None, None, why)
    deadline = None if options.time_limit is None else began + options.time_limit
    ctl = control(options, Strategy(FIXED), facts + bound_facts(bounds) + [ceiling(horizon)])
    for path in encoding_paths(ROBUST_FILES):
        ctl.load(path)
    measure = functools.partial(makespan_of_starts, graph)
    run = Run(ctl, Clock(began, report, stop), deadline, measure)
    try:
        run.ground([("base", []), *(("step", [Number(t)]) for t in range(horizon + 1))])
        run.ground([("horizon", [Number(horizon)])])
    except Stopped:
        return RobustResult(plain, None, None, "stopped before the robust search")
    ctl.assign_external(query(horizon), True)
    run.horizon = horizon
    before = _pinned_cost(ctl, plan_starts(plain.plan, graph))
    _, exhausted = run.solve()
    if run.best_atoms is None:
        return RobustResult(plain, before, before, "no robust plan found within the time limit")
    steps = decode_starts(run.best_atoms, graph, start)
    # proven: the least makespan (the slack unused), then each level below it
    optimal = exhausted and max((s.end for s in steps), default=0) == plain.plan.makespan
    plan = Plan(model.name, list(goals), steps, optimal=optimal)
    after = run.best_cost[0]
    # no plan leaves unchecked (rplanes.check.gate)
    gate(
        model,
        plan,
        serial=options.serial,
        first_choice=options.first_choice,
        start=options.start,
    )
    result = SolveResult(
        status=Status.OPTIMAL if plan.optimal else Status.FEASIBLE,
        plan=plan,
        lower_bound=plain.lower_bound,
        quick_makespan=plain.quick_makespan,
        ground_seconds=plain.ground_seconds + run.ground_seconds,
        solve_seconds=plain.solve_seconds + run.solve_seconds,
        costs=run.best_cost[2:],  # levels 2 and 3, below the exposure and the makespan
        strategy=plain.strategy,
        stopped=run.stopped() and not exhausted,
    )
    return RobustResult(result.certify(), after, before)

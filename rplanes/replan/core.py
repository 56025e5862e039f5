"""Replan: continue a plan from tick T, after the faults met there (docs/replan.md).

The timeline returned is a plan file's plan: the steps kept before T as they
were, then the continuation, solved optimally from the state at T by the same
solver as `plan()` and shifted to start at T.
"""

from __future__ import annotations

import threading
from dataclasses import replace

from rplanes.errors import NoPlanError
from rplanes.model import Faults, Goal, Model
from rplanes.plan import Plan
from rplanes.replan.state import Cut, cut_plan
from rplanes.replan.triage import triage
from rplanes.search.options import Progress, SolveOptions, SolveResult
from rplanes.search.solve import solve_goals


def _faults_words(faults: Faults) -> str:
    said = [f"{arm} lost" for arm in faults.lost_arms]
    said += [f"{unit} stuck" for unit in faults.stuck]
    return ", ".join(said) if said else "no fault"


def continue_cut(
    model: Model,
    goals: list[Goal],
    cut: Cut,
    faults: Faults,
    options: SolveOptions,
    progress: Progress | None = None,
    stop: threading.Event | None = None,
) -> SolveResult:
    """Plan the rest of `goals` from `cut`'s state and return the whole timeline."""
    where = f"from tick {cut.at} ({_faults_words(faults)})"
    try:
        sorted_out = triage(model, goals, cut.state, options.first_choice)
        result = solve_goals(
            model, sorted_out.kept, replace(options, start=cut.state), progress, stop
        )
    except NoPlanError as exc:
        raise NoPlanError(f"{exc.reason} {where}", exc.proven) from exc
    assert result.plan is not None
    shifted = [replace(s, start=s.start + cut.at, end=s.end + cut.at) for s in result.plan.steps]
    result.plan = Plan(
        model.name,
        list(sorted_out.kept),
        [*cut.prefix, *shifted],
        optimal=result.plan.optimal,
        replanned_at=cut.at,
        faults=faults,
        dropped=list(sorted_out.dropped),
    )
    ends = max((s.end for s in cut.prefix), default=0)
    result.lower_bound = max(ends, result.lower_bound + cut.at)
    result.quick_makespan = max(ends, result.quick_makespan + cut.at)
    return result


def replan(
    model: Model,
    plan: Plan,
    at: int,
    faults: Faults | None = None,
    options: SolveOptions | None = None,
    progress: Progress | None = None,
    stop: threading.Event | None = None,
) -> SolveResult:
    """Continue `plan` from tick `at` after `faults`; the result's plan is the whole timeline.

    `options.start` is where `plan` began (by default the start of docs/reference.md,
    The start state).
    Raises NoPlanError, naming the fault, when no safe end exists.
    """
    options = options or SolveOptions()
    faults = faults or Faults()
    if at < 0:
        raise ValueError(f"the replan tick {at} is before the plan's start")
    cut = cut_plan(model, plan, at, faults, options.start)
    return continue_cut(model, list(plan.goals), cut, faults, options, progress, stop)

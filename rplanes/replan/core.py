"""Replan: continue a plan from tick T, after the faults met there (docs/replan.md).

The timeline returned is a plan file's plan: the steps kept before T as they
were, then the continuation, solved optimally from the state at T by the same
solver as `plan()` and shifted to start at T.
"""

from __future__ import annotations

import threading
from collections.abc import Sequence
from dataclasses import replace

from rplanes.check.gate import gate
from rplanes.check.jobs import derive_jobs
from rplanes.errors import DeadlineError, ModelError, NoPlanError, Problem
from rplanes.load.loader import resolve_goals
from rplanes.model import Faults, Goal, Model, StartState, default_start
from rplanes.plan import Plan, Step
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
    optional = list(options.optional)
    if options.deadline is not None and options.deadline < cut.at:
        raise ValueError(f"the deadline {options.deadline} is before the replan tick {cut.at}")
    ends = max((s.end for s in cut.prefix), default=0)
    if options.deadline is not None and ends > options.deadline:
        last = max(cut.prefix, key=lambda s: s.end)
        raise DeadlineError(
            f"no timeline ends by tick {options.deadline}: {last.text} of {last.arm}, under "
            f"way at tick {cut.at}, ends at tick {ends} {where}",
            proven=True,
            deadline=options.deadline,
            lower=ends,
            best=None,
        )
    try:
        sorted_out = triage(model, [*goals, *optional], cut.state, options.first_choice)
        kept = [g for g in sorted_out.kept if g in goals]
        asked = replace(
            options,
            start=cut.state,
            # the deadline counts timeline ticks; the continuation's start at the tick
            deadline=None if options.deadline is None else options.deadline - cut.at,
            optional=tuple(g for g in sorted_out.kept if g not in kept),
        )
        result = solve_goals(model, kept, asked, progress, stop)
    except DeadlineError as exc:
        best = None if exc.best is None else exc.best + cut.at
        shortest = f"the shortest ends at tick {exc.lower + cut.at}"
        if best != exc.lower + cut.at:
            shortest += f" or later (the best one known at tick {best})"
        raise DeadlineError(
            f"no timeline ends by tick {options.deadline}: {shortest} {where}",
            exc.proven,
            exc.deadline + cut.at,
            exc.lower + cut.at,
            best,
        ) from exc
    except NoPlanError as exc:
        raise NoPlanError(f"{exc.reason} {where}", exc.proven) from exc
    assert result.plan is not None
    shifted = [replace(s, start=s.start + cut.at, end=s.end + cut.at) for s in result.plan.steps]
    result.plan = Plan(
        model.name,
        list(result.plan.goals),
        [*cut.prefix, *shifted],
        optimal=result.plan.optimal,
        stopped=result.plan.stopped,
        replanned_at=cut.at,
        faults=faults,
        dropped=[*sorted_out.dropped, *result.plan.dropped],
    )
    # the whole timeline, from where the plan began (rplanes.check.gate)
    gate(
        model,
        result.plan,
        serial=options.serial,
        first_choice=options.first_choice,
        start=options.start,
    )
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

    `options.deadline` counts the timeline's ticks and `options.optional` are goals
    done only if they fit by it (docs/deadlines.md); `options.start` is where `plan`
    began (by default the start of docs/reference.md, The start state).
    Raises NoPlanError, naming the fault, when no safe end exists.
    """
    options = options or SolveOptions()
    faults = faults or Faults()
    cut = cut_plan(model, plan, at, faults, options.start)
    if options.optional:
        # an optional goal on a target of the plan is refused as `solve` refuses it
        asked = [*plan.goals, *options.optional]
        resolved = resolve_goals(model, asked, "the plan's goals, then the optional goals")
        options = replace(options, optional=tuple(resolved[len(plan.goals) :]))
        begin = options.start or default_start(model)
        _check_optional(model, list(plan.goals), options.optional, begin, cut)
    return continue_cut(model, list(plan.goals), cut, faults, options, progress, stop)


def _check_optional(
    model: Model, goals: list[Goal], optional: Sequence[Goal], begin: StartState, cut: Cut
) -> None:
    """Raise ModelError for an optional goal that changes the work already done before
    the tick: a unit that the steps before it took off by another list (the plan's
    dismantle list, where the goal's script would have done other actions) cannot be
    given a new goal, since no single list per part would then hold what was done."""
    problems: list[Problem] = []
    done = _acts_done(cut.prefix)
    for i, goal in enumerate(optional):
        lists = derive_jobs(model, [*goals, goal], begin).lists
        for part, actions in sorted(done.items()):
            wanted = [job.action for job in lists.get(part, ())]
            if actions != wanted[: len(actions)]:
                problems.append(
                    Problem(
                        "optional goals",
                        f"optional[{i}]",
                        f"{part} was already worked on before tick {cut.at} "
                        f"({', '.join(actions)}), which the goal {goal.script} "
                        f"{goal.target} does not begin with",
                        "add only goals on units the steps before the tick have not touched",
                    )
                )
    if problems:
        raise ModelError(problems)


def _acts_done(prefix: Sequence[Step]) -> dict[str, list[str]]:
    """Return, per part, the abstract actions the steps before the tick did, in order."""
    done: dict[str, list[str]] = {}
    for step in sorted(prefix, key=lambda s: (s.start, s.arm)):
        if step.kind == "act" and step.unit and step.action:
            done.setdefault(step.unit, []).append(step.action)
    return done

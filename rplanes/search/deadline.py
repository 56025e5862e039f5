"""Deadlines and optional goals: `SolveOptions.deadline` and `SolveOptions.optional`.

A deadline D bounds the search of one solve (rplanes.search.solve): a lower
bound above D refuses at once (proven); a quick plan that ends by D is a plan,
and the makespan is minimised below it as usual; otherwise the schedule is
grounded up to tick D only, and a search that exhausts it proves that no plan
ends by D. The plan returned is the optimum (least makespan, then the lower
levels) among the plans that end by D. When none does, a second solve without
the deadline, in the time left, says what the shortest plan takes.

Optional goals rank above the makespan, first one first; rplanes.search.optional
chooses them, asking one bounded solve per set of goals whether it fits by D.
A loop of solves, not an ASP objective level, because a goal changes the jobs
themselves (its dismantle set, what is put back and what stays out), which the
task encodings derive while grounding, before the schedule is searched; an
objective over optional goals would need every job, precedence and end-state
rule made conditional on the goals chosen (docs/deadlines.md). With no deadline
every goal fits, so every optional goal is done.
"""

from __future__ import annotations

import threading
import time
from collections.abc import Callable, Sequence
from dataclasses import replace

from rplanes.errors import DeadlineError, NoPlanError
from rplanes.load.validate import dismantle_set
from rplanes.model import Goal, Model
from rplanes.search.optional import choose
from rplanes.search.options import Progress, SolveOptions, SolveResult, Status

# One solve that honours `options.deadline` and ignores `options.optional`.
Bounded = Callable[
    [Model, Sequence[Goal], SolveOptions, Progress | None, threading.Event | None], SolveResult
]
# That solve on the model, with the caller's progress and stop: (goals, options) -> result.
_Solve = Callable[[Sequence[Goal], SolveOptions], SolveResult]


class Refuted(DeadlineError):
    """The search proved that no plan ends by the deadline; the shortest is still unknown."""


def deadline_upper(lower: int, quick: int, deadline: int) -> int:
    """Return the highest horizon to search: the quick plan's end or the deadline below it.

    A lower bound above the deadline refuses at once, with no search.
    """
    if lower > deadline:
        raise DeadlineError(
            f"no plan ends by tick {deadline}: every plan takes at least {lower} ticks "
            f"(the lower bound; the quick plan takes {quick})",
            proven=True,
            deadline=deadline,
            lower=lower,
            best=quick,
        )
    return min(quick, deadline)


def refuted(deadline: int, quick: int) -> Refuted:
    """Return the error of a search that proved no plan ends by `deadline`."""
    return Refuted(
        f"no plan ends by tick {deadline}",
        proven=True,
        deadline=deadline,
        lower=deadline + 1,
        best=quick,
    )


def solve_within(
    bounded: Bounded,
    model: Model,
    goals: Sequence[Goal],
    options: SolveOptions,
    progress: Progress | None = None,
    stop: threading.Event | None = None,
) -> SolveResult:
    """Plan `goals` and the best set of `options.optional` that fits by `options.deadline`.

    Raises DeadlineError when no plan of `goals` (with any optional goals) ends
    by the deadline, saying what the shortest plan of `goals` takes as far as
    the time allows.
    """
    report: Progress = progress or (lambda _message: None)

    def solve(asked: Sequence[Goal], with_options: SolveOptions) -> SolveResult:
        return bounded(model, asked, with_options, progress, stop)

    if options.deadline is None:  # every goal fits: the optional goals are goals
        result = solve([*goals, *options.optional], options)
        result.done = list(options.optional)
        return result
    clock = _Clock(options.time_limit, stop)

    def fits(asked: tuple[Goal, ...]) -> SolveResult | NoPlanError:
        if asked[len(goals) :] and clock.out():
            why = "the solve was stopped" if clock.stopped() else "the time limit ran out"
            return NoPlanError(f"{why} before it was tried", proven=False)
        try:
            return _fit(solve, asked, options, clock)
        except NoPlanError as error:
            return error

    below = {g.target: set(dismantle_set(model, g.target)) for g in [*goals, *options.optional]}
    restored = _restored(model, options)

    def relieves(goal: Goal, others: Sequence[Goal]) -> bool:
        # a goal on a unit that another goal only dismantles, or that the start leaves
        # out of place (its restore work), may spare work (rplanes.search.optional)
        return goal.target in restored or any(goal.target in below[o.target] for o in others)

    try:
        choice = choose(goals, options.optional, fits, relieves, options.deadline, report)
    except Refuted as error:
        raise _shortest(solve, goals, options, error, clock, report) from error
    result = choice.result
    result.done, result.dropped = list(choice.goals[len(goals) :]), choice.dropped
    result.plan.dropped = list(choice.dropped)
    return result


def _restored(model: Model, options: SolveOptions) -> set[str]:
    """Return the units whose putting back a mid-work start asks for: those out of place
    (not attached, or unplugged) and those that come off on the way to them."""
    if options.start is None:
        return set()
    start = options.start
    out = {
        name
        for name, unit in model.units.items()
        if start.status.get(name) != "attached"
        or any((name, k) not in start.plugged for k in unit.connects)
    }
    return out | {u for name in out for u in dismantle_set(model, name)}


class _Clock:
    """The time left of the whole solve, shared by its calls."""

    def __init__(self, limit: float | None, stop: threading.Event | None) -> None:
        self.limit = limit
        self.stop = stop
        self.began = time.perf_counter()

    def left(self) -> float | None:
        if self.limit is None:
            return None
        return max(0.0, self.limit - (time.perf_counter() - self.began))

    def stopped(self) -> bool:
        return self.stop is not None and self.stop.is_set()

    def out(self) -> bool:
        left = self.left()
        return (left is not None and left <= 0.0) or self.stopped()


def _fit(solve: _Solve, goals: Sequence[Goal], options: SolveOptions, clock: _Clock) -> SolveResult:
    """Return the optimal plan of `goals` that ends by the deadline, or raise DeadlineError."""
    assert options.deadline is not None
    asked = replace(options, optional=(), time_limit=clock.left())
    result = solve(goals, asked)
    if result.plan.makespan <= options.deadline:
        return result
    # the time ran out, or the task was too big to search, before a plan ending by D
    best = result.plan.makespan
    known = f"; the best plan found takes {best} ticks"
    raise DeadlineError(
        f"no plan ending by tick {options.deadline} found in the time given (not proven "
        f"impossible): every plan takes at least "
        f"{result.lower_bound} ticks (lower bound){known}",
        proven=False,
        deadline=options.deadline,
        lower=result.lower_bound,
        best=best,
    )


def _shortest(
    solve: _Solve,
    goals: Sequence[Goal],
    options: SolveOptions,
    error: Refuted,
    clock: _Clock,
    report: Progress,
) -> DeadlineError:
    """Return `error` completed with what the shortest plan of `goals` takes, searched
    without the deadline in the time left."""
    lower, best, proven = error.lower, error.best, False
    if not clock.out():
        report(f"no plan ends by tick {error.deadline} (proven); searching for the shortest plan")
        asked = replace(options, deadline=None, optional=(), time_limit=clock.left())
        try:
            result = solve(goals, asked)
        except NoPlanError as other:  # no plan at all: that is the reason, then
            return DeadlineError(
                f"{error.reason}: {other.reason}", other.proven, error.deadline, lower, None
            )
        best = result.plan.makespan
        lower = max(lower, result.lower_bound)
        proven = result.status is Status.OPTIMAL
    if proven:
        takes = f"the shortest plan takes {best} ticks (proven)"
        lower = best if best is not None else lower
    else:
        takes = f"every plan takes at least {lower} ticks (lower bound)"
        takes += (
            "" if best is None else f"; the best plan found takes {best} ticks, not proven optimal"
        )
    return DeadlineError(f"{error.reason}: {takes}", True, error.deadline, lower, best)

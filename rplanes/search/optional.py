"""Choose the optional goals to do: the best set, in priority order, whose plan fits.

Optional goals rank above the makespan, lexicographically in the order given:
the first outranks all later ones together. The search decides them one by one,
first to last, asking `fits` (one bounded solve) whether a set of goals has a
plan that ends by the deadline.

More goals usually mean more work, but not always: a goal that stows a unit
that another goal only dismantles spares that unit's reassembly (on the laser
station, `stow radar-rt-cable` takes 30 ticks and, with `stow screw1` and
`stow screw2` as well, 22). Such a goal *relieves* the set. Without one among
the goals still to decide, adding a goal never shortens a plan, so a set that
does not fit cannot be rescued by later goals, and a greedy pass is exact: keep
each goal whose addition still fits. With one, the search branches on the next
goal (with it first, then without) until no relieving goal is left to decide,
so that it finds the best set even when the goals alone do not fit but some
optional goals with them do.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass, field

from rplanes.errors import DeadlineError, NoPlanError
from rplanes.model import Goal
from rplanes.plan import Dropped
from rplanes.search.options import Progress, SolveResult

# The optimal plan of the goals that ends by the deadline, or why there is none.
Fits = Callable[[tuple[Goal, ...]], SolveResult | NoPlanError]
# Whether adding the goal to the others could spare work (see the module docstring).
Relieves = Callable[[Goal, Sequence[Goal]], bool]


@dataclass
class Choice:
    """The goals chosen, their plan, and the optional goals dropped with why."""

    goals: tuple[Goal, ...]  # the goals, then the optional goals done, in priority order
    result: SolveResult
    dropped: list[Dropped] = field(default_factory=list)


def goal_text(goal: Goal) -> str:
    """Return a goal as written on the command line, e.g. `swap door1 new-door`."""
    return " ".join(w for w in (goal.script, goal.target, goal.replacement) if w)


class _Search:
    """One choice: the fits asked so far (each set once) and how many were unproven."""

    def __init__(
        self, fits: Fits, relieves: Relieves, deadline: int, given: int, report: Progress
    ) -> None:
        self.fits, self.relieves, self.deadline = fits, relieves, deadline
        self.given = given  # how many of the goals are not optional
        self.report = report
        self.tried: dict[tuple[Goal, ...], SolveResult | NoPlanError] = {}
        self.unproven = 0  # failures not proven (out of time)

    def fit(self, goals: tuple[Goal, ...]) -> SolveResult | NoPlanError:
        if goals not in self.tried:
            optional = goals[self.given :]
            if optional:
                words = ", ".join(goal_text(g) for g in optional)
                self.report(f"optional goals {words}: do they fit by tick {self.deadline}?")
            found = self.fits(goals)
            self.unproven += isinstance(found, NoPlanError) and not found.proven
            self.tried[goals] = found
        return self.tried[goals]

    def node(self, chosen: tuple[Goal, ...], rest: tuple[Goal, ...]) -> Choice | None:
        """Return the best choice of `chosen` and some of `rest`, or None if none fits."""
        undecided = [*chosen, *rest]
        if not any(self.relieves(goal, undecided) for goal in rest):
            return self.greedy(chosen, rest)
        first, later = rest[0], rest[1:]
        unproven = self.unproven
        found = self.node((*chosen, first), later)
        if found is not None:
            return found
        why = self.why(self.unproven == unproven, chosen)
        self.report(f"optional goal `{goal_text(first)}` dropped: {why}")
        found = self.node(chosen, later)
        if found is not None:
            found.dropped.insert(0, Dropped(first, why))
        return found

    def greedy(self, chosen: tuple[Goal, ...], rest: tuple[Goal, ...]) -> Choice | None:
        """Return `chosen` with each goal of `rest` whose addition fits, or None."""
        result = self.fit(chosen)
        if isinstance(result, NoPlanError):
            return None
        choice = Choice(chosen, result)
        for goal in rest:
            tried = self.fit((*choice.goals, goal))
            if isinstance(tried, NoPlanError):
                why = self.why(tried.proven, choice.goals)
                if not isinstance(tried, DeadlineError):
                    why = tried.reason
                choice.dropped.append(Dropped(goal, why))
                self.report(f"optional goal `{goal_text(goal)}` dropped: {why}")
            else:
                choice.goals, choice.result = (*choice.goals, goal), tried
                self.report(f"optional goal `{goal_text(goal)}` fits")
        return choice

    def why(self, proven: bool, chosen: tuple[Goal, ...]) -> str:
        """Say why an optional goal does not fit with the goals `chosen` before it."""
        before = ", ".join(goal_text(g) for g in chosen[self.given :])
        with_them = f" together with the optional goals done before it ({before})" if before else ""
        if proven:
            return f"does not fit by tick {self.deadline}{with_them}"
        return (
            f"no plan with it ending by tick {self.deadline}{with_them} found in the time "
            "given (not proven impossible)"
        )


def choose(
    goals: Sequence[Goal],
    optional: Sequence[Goal],
    fits: Fits,
    relieves: Relieves,
    deadline: int,
    report: Progress,
) -> Choice:
    """Return the lexicographically best set of `optional` goals that fit with `goals`.

    Raises why `goals` fit by no plan ending by the deadline when no set fits:
    the NoPlanError `fits` gave for `goals` alone.
    """
    search = _Search(fits, relieves, deadline, len(goals), report)
    found = search.node(tuple(goals), tuple(optional))
    if found is None:
        failure = search.fit(tuple(goals))
        assert isinstance(failure, NoPlanError)  # or the goals alone would be a choice
        raise failure
    return found

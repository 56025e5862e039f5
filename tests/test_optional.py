"""rplanes.search.optional.choose on feasibility tables: the best set, in priority order.

`fits` answers from a table of goal sets (by target) instead of solving, so each
case states exactly which sets fit; `relieves` says which goals spare another
goal work. A property test compares the choice with the best of all sets on
random worlds; one test solves for real: optional goals that make the goals fit.
"""

from __future__ import annotations

import itertools
from collections.abc import Sequence
from pathlib import Path

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from rplanes import DeadlineError, Goal, SolveOptions, check_plan, load_model, plan
from rplanes.errors import NoPlanError
from rplanes.plan import Dropped, Plan
from rplanes.search.optional import Choice, choose
from rplanes.search.options import SolveResult, Status

M, A, B, C = (Goal("stow", name) for name in ("m", "a", "b", "c"))
NO = "does not fit by tick 9"


def table_choice(
    fitting: set[str], optional: Sequence[Goal], relievers: str = ""
) -> tuple[Choice, list[str]]:
    """Choose with the sets in `fitting` (targets in order, as "m a c") fitting, and the
    goals named in `relievers` relieving any other; return the choice and the sets asked."""
    asked: list[str] = []

    def fits(goals: tuple[Goal, ...]) -> SolveResult | NoPlanError:
        key = " ".join(g.target for g in goals)
        asked.append(key)
        if key not in fitting:
            return DeadlineError("no plan ends by tick 9", True, 9, 10, None)
        return SolveResult(Status.OPTIMAL, Plan("x", list(goals), []), 0, 0)

    def relieves(goal: Goal, others: Sequence[Goal]) -> bool:
        return goal.target in relievers and any(o != goal for o in others)

    return choose([M], optional, fits, relieves, 9, lambda _m: None), asked


def test_greedy_keeps_each_goal_that_still_fits() -> None:
    choice, asked = table_choice({"m", "m a", "m a c"}, [A, B, C])
    assert choice.goals == (M, A, C)
    assert choice.dropped == [
        Dropped(B, f"{NO} together with the optional goals done before it (stow a)")
    ]
    assert asked == ["m", "m a", "m a b", "m a c"]


def test_the_first_goal_outranks_the_later_ones_together() -> None:
    # b and c fit together, a fits alone: a alone is the better set
    choice, _ = table_choice({"m", "m a", "m b", "m b c", "m c"}, [A, B, C])
    assert choice.goals == (M, A)
    assert [d.goal for d in choice.dropped] == [B, C]


def test_a_relieving_goal_can_make_a_set_fit_that_did_not() -> None:
    # a does not fit with m alone, but b (which spares work) makes both fit
    choice, asked = table_choice({"m", "m b", "m a b"}, [A, B], relievers="b")
    assert choice.goals == (M, A, B) and choice.dropped == []
    assert asked == ["m a b"]


def test_optional_goals_can_make_the_goals_fit() -> None:
    choice, _ = table_choice({"m a b", "m b"}, [A, B], relievers="ab")
    assert choice.goals == (M, A, B)
    choice, _ = table_choice({"m b"}, [A, B], relievers="ab")
    assert choice.goals == (M, B)
    assert choice.dropped == [Dropped(A, NO)]


def test_when_no_set_fits_the_goals_own_failure_is_raised() -> None:
    with pytest.raises(DeadlineError, match="no plan ends by tick 9"):
        table_choice(set(), [A, B], relievers="ab")


def test_stowing_the_blockers_too_makes_a_deadline_the_goal_alone_misses() -> None:
    # stow radar-rt-cable takes 30 ticks; with stow screw1 and stow screw2, 22:
    # the screws then stay out instead of being put back
    model = load_model(Path(__file__).resolve().parent.parent / "facts" / "laser-station.yaml")
    screws = (Goal("stow", "screw1"), Goal("stow", "screw2"))
    options = SolveOptions(deadline=25, optional=screws, time_limit=60)
    result = plan(model, [Goal("stow", "radar-rt-cable")], options)
    assert result.done == list(screws) and result.dropped == []
    assert result.plan.makespan == 22
    assert check_plan(model, result.plan) == []


@given(
    st.lists(st.tuples(st.integers(0, 6), st.booleans()), min_size=1, max_size=5),
    st.integers(0, 12),
    st.integers(0, 20),
)
@settings(max_examples=300, deadline=None)
def test_the_choice_is_the_lexicographic_best_of_all_sets(
    goals: list[tuple[int, bool]], base: int, deadline: int
) -> None:
    # a goal adds its work to the goals' base, or, when it relieves, takes it away:
    # the makespan of a set, which fits when it is at most the deadline
    optional = [Goal("stow", f"g{i}") for i in range(len(goals))]
    work = {
        g.target: (-w if relieving else w)
        for g, (w, relieving) in zip(optional, goals, strict=True)
    }
    relievers = {g.target for g, (_, relieving) in zip(optional, goals, strict=True) if relieving}

    def makespan(chosen: Sequence[Goal]) -> int:
        return base + sum(work[g.target] for g in chosen)

    def fits(chosen: tuple[Goal, ...]) -> SolveResult | NoPlanError:
        if makespan(chosen[1:]) > deadline:
            return DeadlineError("late", True, deadline, deadline + 1, None)
        return SolveResult(Status.OPTIMAL, Plan("x", list(chosen), []), 0, 0)

    def relieves(goal: Goal, others: Sequence[Goal]) -> bool:
        return goal.target in relievers

    fitting = [
        s
        for n in range(len(optional) + 1)
        for s in itertools.combinations(optional, n)
        if makespan(s) <= deadline
    ]
    if not fitting:
        with pytest.raises(DeadlineError):
            choose([M], optional, fits, relieves, deadline, lambda _m: None)
        return
    # the best set: the first optional goal outranks all later ones together
    best = max(fitting, key=lambda s: [g in s for g in optional])
    choice = choose([M], optional, fits, relieves, deadline, lambda _m: None)
    assert choice.goals == (M, *best)
    assert [d.goal for d in choice.dropped] == [g for g in optional if g not in best]

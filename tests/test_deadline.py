"""Deadlines and optional goals (SolveOptions.deadline, .optional), every plan checked.

- a deadline one tick below the optimum is refused, naming the optimum; at the
  optimum the plan is found, in every formulation, also when the quick plan
  ends after the deadline (the deadline then bounds the grounding);
- a lower bound above the deadline refuses at once; a search out of time says
  what it knows, not proven;
- optional goals: one that fits and one that does not, and a pair of which
  only one fits, decided by the order given.
"""

from __future__ import annotations

import json
import threading
from collections.abc import Sequence
from pathlib import Path

import pytest

from rplanes import (
    DeadlineError,
    Goal,
    Model,
    SolveOptions,
    SolveResult,
    Status,
    check_plan,
    load_model,
    plan,
)
from rplanes.errors import PlanFileError
from rplanes.plan import Dropped, Plan, plan_from_json
from rplanes.search.deadline import refuted, solve_within

FACTS = Path(__file__).resolve().parent.parent / "facts"
LASER = load_model(FACTS / "laser-station.yaml")
SATELLITE = load_model(FACTS / "simple-satellite.yaml")
SEED = Goal("stow", "radar-rt-cable")  # optimum 30, quick plan 32
DATA_CABLE = Goal("stow", "data-cable")  # simple-satellite: optimum 31, quick plan 32
LIMIT = 60.0

# simple-satellite, with `stow door-a` (7 ticks) to do: with `stow power-cable` it
# takes 11 ticks, with `stow screw-b1` 10, with both 14, with `stow door-b` 18.
DOOR_A = Goal("stow", "door-a")
POWER = Goal("stow", "power-cable")
SCREW = Goal("stow", "screw-b1")
DOOR_B = Goal("stow", "door-b")


def solved(
    model: Model, goals: Sequence[Goal], deadline: int | None, **more: object
) -> SolveResult:
    """Solve with a deadline; assert the plan is valid, ends by it and does its goals."""
    options = SolveOptions(deadline=deadline, time_limit=LIMIT, **more)  # type: ignore[arg-type]
    result = plan(model, goals, options)
    assert check_plan(model, result.plan) == []
    if deadline is not None:
        assert result.plan.makespan <= deadline
    return result


def test_one_tick_below_the_optimum_names_the_optimum() -> None:
    with pytest.raises(DeadlineError) as caught:
        plan(LASER, [SEED], SolveOptions(deadline=29, time_limit=LIMIT))
    error = caught.value
    assert error.proven
    assert (error.deadline, error.lower, error.best) == (29, 30, 30)
    assert error.reason == "no plan ends by tick 29: the shortest plan takes 30 ticks (proven)"


def test_at_the_optimum_the_optimal_plan_is_found() -> None:
    result = solved(LASER, [SEED], 30)
    assert result.status is Status.OPTIMAL
    assert result.plan.optimal and result.plan.makespan == 30


def test_a_deadline_past_the_optimum_still_minimises_the_makespan() -> None:
    result = solved(LASER, [SEED], 40)
    assert result.status is Status.OPTIMAL
    assert result.plan.makespan == 30


@pytest.mark.parametrize("formulation", ["incremental", "fixed", "bisect"])
def test_every_formulation_searches_up_to_a_deadline_below_the_quick_plan(
    formulation: str,
) -> None:
    # the quick plan (32 ticks) ends after both deadlines: no plan is known to start from
    result = solved(SATELLITE, [DATA_CABLE], 31, formulation=formulation)
    assert result.status is Status.OPTIMAL
    assert result.quick_makespan == 32
    assert result.plan.makespan == 31
    with pytest.raises(DeadlineError, match=r"^no plan ends by tick 30: .* 31 ticks \(proven\)$"):
        plan(SATELLITE, [DATA_CABLE], SolveOptions(deadline=30, formulation=formulation))


def test_a_lower_bound_past_the_deadline_refuses_at_once() -> None:
    messages: list[str] = []
    with pytest.raises(DeadlineError) as caught:
        plan(LASER, [SEED], SolveOptions(deadline=10), progress=messages.append)
    error = caught.value
    assert error.proven and error.lower > 10 and error.best == 32
    assert f"every plan takes at least {error.lower} ticks (the lower bound" in error.reason
    ratio = f"makespan / lower bound = {32 / error.lower:.2f}"
    line = f"quick plan: makespan 32, lower bound {error.lower} ({ratio})"
    assert messages == [line]  # no search


def test_a_search_out_of_time_says_what_it_knows_unproven() -> None:
    # stow radar-antenna: optimum 67, which no second of search comes near
    with pytest.raises(DeadlineError) as caught:
        plan(LASER, [Goal("stow", "radar-antenna")], SolveOptions(deadline=66, time_limit=1))
    error = caught.value
    assert not error.proven
    assert error.best is not None and error.best > 66 and error.lower <= 66
    assert error.reason.startswith("no plan ending by tick 66 found in the time given (not proven")


def test_an_optional_goal_that_fits_is_done_and_one_that_does_not_is_dropped() -> None:
    result = solved(SATELLITE, [DOOR_A], 12, optional=(DOOR_B, SCREW))
    assert result.done == [SCREW]
    assert result.dropped == [Dropped(DOOR_B, "does not fit by tick 12")]
    assert result.plan.goals == [DOOR_A, SCREW]
    assert result.plan.dropped == result.dropped
    assert result.status is Status.OPTIMAL and result.plan.makespan == 10


@pytest.mark.parametrize(("first", "second", "makespan"), [(POWER, SCREW, 11), (SCREW, POWER, 10)])
def test_the_first_optional_goal_outranks_the_later_ones(
    first: Goal, second: Goal, makespan: int
) -> None:
    # each fits by tick 12 alone, not both: the one given first is done
    result = solved(SATELLITE, [DOOR_A], 12, optional=(first, second))
    assert result.done == [first]
    why = "does not fit by tick 12 together with the optional goals done before it"
    why += f" (stow {first.target})"
    assert result.dropped == [Dropped(second, why)]
    assert result.plan.goals == [DOOR_A, first]
    assert result.plan.makespan == makespan


def test_optional_goals_that_all_fit_are_all_done() -> None:
    result = solved(SATELLITE, [DOOR_A], 14, optional=(POWER, SCREW))
    assert result.done == [POWER, SCREW] and result.dropped == []
    assert result.plan.makespan == 14


def test_with_no_deadline_every_optional_goal_is_done_and_resolved() -> None:
    # a swap given no spare gets one, as a goal's would
    result = solved(SATELLITE, [DOOR_A], None, optional=(POWER, Goal("swap", "latch-a1")))
    swap = Goal("swap", "latch-a1", "new-latch")
    assert result.done == [POWER, swap] and result.dropped == []
    assert result.plan.goals == [DOOR_A, POWER, swap]


def test_a_deadline_the_goals_miss_fails_even_with_optional_goals() -> None:
    with pytest.raises(DeadlineError, match=r"^no plan ends by tick 6: .*7 ticks \(proven\)$"):
        plan(SATELLITE, [DOOR_A], SolveOptions(deadline=6, optional=(SCREW,)))


def test_the_plan_file_lists_the_dropped_goals_and_reads_them_back() -> None:
    result = solved(SATELLITE, [DOOR_A], 12, optional=(DOOR_B, SCREW))
    data = json.loads(result.plan.dumps())
    assert data["dropped"] == [
        {
            "script": "stow",
            "target": "door-b",
            "replacement": None,
            "reason": "does not fit by tick 12",
        }
    ]
    assert plan_from_json(data).dropped == result.plan.dropped
    # a plan that drops nothing has no such field
    plain = solved(SATELLITE, [DOOR_A], None).plan
    assert plain is not None and "dropped" not in json.loads(plain.dumps())


@pytest.mark.parametrize(
    ("dropped", "message"),
    [
        ("stow x", "'dropped' must be a list of goals with reasons"),
        (["stow x"], r"dropped\[0\]: a dropped goal is an object"),
        ([{"script": "stow", "reason": "r"}], r"dropped\[0\]: missing key 'target'"),
        ([{"script": "stow", "target": "x"}], r"dropped\[0\]: missing key 'reason'"),
    ],
)
def test_a_malformed_dropped_list_is_refused(dropped: object, message: str) -> None:
    data = {"object": "x", "goals": [], "makespan": 0, "steps": [], "dropped": dropped}
    with pytest.raises(PlanFileError, match=message):
        plan_from_json(data)


def test_a_shortest_plan_not_proven_in_time_is_given_with_its_bounds() -> None:
    # a stand-in for the bounded solve: the deadline is refuted, then the solve
    # without it finds a plan of 31 ticks but no proof (lower bound 27)
    asked: list[int | None] = []

    def bounded(
        model: Model,
        goals: Sequence[Goal],
        options: SolveOptions,
        progress: object = None,
        stop: object = None,
    ) -> SolveResult:
        asked.append(options.deadline)
        if options.deadline is not None:
            raise refuted(options.deadline, 32)
        return SolveResult(Status.FEASIBLE, Plan(model.name, list(goals), [], makespan=31), 27, 32)

    with pytest.raises(DeadlineError) as caught:
        solve_within(bounded, SATELLITE, [DOOR_A], SolveOptions(deadline=29))
    error = caught.value
    assert asked == [29, None]
    assert error.proven and (error.lower, error.best) == (30, 31)
    assert error.reason == (
        "no plan ends by tick 29: every plan takes at least 30 ticks (lower bound); "
        "the best plan found takes 31 ticks, not proven optimal"
    )


def test_optional_goals_not_tried_after_a_stop_are_dropped_saying_so() -> None:
    # a stand-in for the bounded solve: every set fits; the stop comes first
    def bounded(
        model: Model,
        goals: Sequence[Goal],
        options: SolveOptions,
        progress: object = None,
        stop: object = None,
    ) -> SolveResult:
        return SolveResult(Status.FEASIBLE, Plan(model.name, list(goals), [], makespan=7), 6, 7)

    stop = threading.Event()
    stop.set()
    options = SolveOptions(deadline=12, optional=(SCREW,))
    result = solve_within(bounded, SATELLITE, [DOOR_A], options, stop=stop)
    assert result.done == []
    assert result.dropped == [Dropped(SCREW, "the solve was stopped before it was tried")]

"""Replanning (docs/replan.md): the state at a tick, faults, the timeline, and the checker.

Every timeline goes through the independent checker. The seed's task is
`stow radar-rt-cable` on the laser station, proven optimum 30.
"""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

import pytest

from rplanes import Goal, check_plan, load_model, plan, replan, state_at
from rplanes.errors import NoPlanError
from rplanes.model import LEAVES_STATUS, Faults, Model, default_start
from rplanes.plan import Plan, plan_from_json
from rplanes.replan.triage import triage
from rplanes.search.options import SolveOptions

ROOT = Path(__file__).resolve().parent.parent
LASER = load_model(ROOT / "facts" / "laser-station.yaml")
SATELLITE = load_model(ROOT / "facts" / "simple-satellite.yaml")
SEED = [Goal("stow", "radar-rt-cable")]


@pytest.fixture(scope="module")
def seed_plan() -> Plan:
    result = plan(LASER, SEED)
    assert result.plan is not None and result.plan.optimal and result.plan.makespan == 30
    return result.plan


def timeline(model: Model, base: Plan, at: int, faults: Faults | None = None) -> Plan:
    """Return the replanned timeline, after asserting that the checker finds it valid."""
    result = replan(model, base, at, faults)
    assert result.plan is not None
    assert check_plan(model, result.plan) == []
    # the plan file says the same, and reads back as the same timeline
    again = plan_from_json(result.plan.to_json())
    assert again.to_json() == result.plan.to_json()
    return result.plan


def end_status(model: Model, steps: Plan) -> dict[str, str]:
    """Return each unit's status after the timeline, from its acts alone."""
    status = {name: "attached" for name in model.units}
    for step in sorted(steps.steps, key=lambda s: s.end):
        if step.kind == "act" and step.unit in status:
            status[step.unit] = LEAVES_STATUS[step.action or ""]
    return status


# no fault


@pytest.mark.parametrize("at", [9, 23])
def test_a_replan_with_no_fault_keeps_the_optimum(seed_plan: Plan, at: int) -> None:
    out = timeline(LASER, seed_plan, at)
    assert (out.makespan, out.optimal, out.replanned_at, out.dropped) == (30, True, at, [])
    assert [s for s in out.steps if s.start < at] == [s for s in seed_plan.steps if s.start < at]


@pytest.mark.slow
def test_a_replan_with_no_fault_at_every_tick_keeps_the_optimum(seed_plan: Plan) -> None:
    for at in range(seed_plan.makespan + 1):
        out = timeline(LASER, seed_plan, at)
        assert (out.makespan, out.optimal) == (30, True), at


def test_a_replan_at_tick_0_is_the_solve(seed_plan: Plan) -> None:
    out = timeline(LASER, seed_plan, 0)
    assert out.steps == seed_plan.steps
    assert (out.makespan, out.optimal, out.goals) == (30, True, SEED)


def test_a_replan_past_the_end_keeps_the_plan(seed_plan: Plan) -> None:
    out = timeline(LASER, seed_plan, 40)
    assert out.steps == seed_plan.steps


def test_primitives_under_way_at_the_tick_are_waited_for() -> None:
    # the satellite's bolts take 2 ticks, so some cut falls inside one
    base = plan(SATELLITE, [Goal("swap", "power-distribution-unit", "new-box")]).plan
    assert base is not None and base.optimal
    inside = [s.start + 1 for s in base.steps if s.end - s.start > 1]
    assert inside
    for at in inside[:1]:
        state = state_at(SATELLITE, base, at)
        assert state.under_way
        out = timeline(SATELLITE, base, at)
        assert (out.makespan, out.optimal) == (base.makespan, True)


# a lost arm


def test_with_an_arm_lost_at_a_free_tick_the_other_arm_finishes(seed_plan: Plan) -> None:
    # the left arm first works at tick 8
    out = timeline(LASER, seed_plan, 5, Faults(lost_arms=("left-arm",)))
    assert out.goals == SEED and out.dropped == []
    assert not [s for s in out.steps if s.arm == "left-arm" and s.start >= 5]
    assert out.makespan > 30 and out.optimal
    assert out.faults == Faults(lost_arms=("left-arm",))


def test_a_lost_arm_carrying_a_part_has_no_safe_end(seed_plan: Plan) -> None:
    state = state_at(LASER, seed_plan, 12)
    assert state.carrying == {"left-arm": "blanket"}
    with pytest.raises(NoPlanError) as caught:
        replan(LASER, seed_plan, 12, Faults(lost_arms=("left-arm",)))
    assert "left-arm" in caught.value.reason and "blanket" in caught.value.reason
    assert "no safe end" in caught.value.reason


def test_a_lost_arms_step_under_way_never_completes(seed_plan: Plan) -> None:
    # 1 tick steps: at 8.5 nothing runs, so cut a step of 2 ticks on the satellite
    base = plan(SATELLITE, [Goal("stow", "battery-box")]).plan
    assert base is not None
    long = next(s for s in base.steps if s.end - s.start > 1)
    at = long.start + 1
    lost = Faults(lost_arms=(long.arm,))
    state = state_at(SATELLITE, base, at, lost)
    assert not state.under_way or all(w.arm != long.arm for w in state.under_way)
    try:
        out = replan(SATELLITE, base, at, lost).plan
    except NoPlanError as exc:
        assert long.arm in exc.reason
        return
    assert out is not None and long not in out.steps
    assert check_plan(SATELLITE, out) == []


# a stuck unit


def test_a_stuck_blocker_drops_the_goal_and_puts_everything_back(seed_plan: Plan) -> None:
    out = timeline(LASER, seed_plan, 5, Faults(stuck=("door1",)))
    assert out.goals == [] and [d.goal for d in out.dropped] == SEED
    assert "door1" in out.dropped[0].reason and "stuck" in out.dropped[0].reason
    assert set(end_status(LASER, out).values()) == {"attached"}
    assert not [s for s in out.steps if s.unit == "door1"]


def test_a_stuck_unit_only_one_goal_needs_drops_that_goal_alone() -> None:
    goals = [Goal("stow", "radar-rt-cable"), Goal("adjust-in", "screw1")]
    base = plan(LASER, goals).plan
    assert base is not None
    out = timeline(LASER, base, 0, Faults(stuck=("door1",)))
    assert out.goals == [Goal("adjust-in", "screw1")]
    assert [d.goal for d in out.dropped] == [goals[0]]
    assert [s.action for s in out.steps if s.unit == "screw1"] == ["adjust-in"]


def test_a_stuck_unit_out_of_place_has_no_safe_end(seed_plan: Plan) -> None:
    with pytest.raises(NoPlanError) as caught:
        replan(LASER, seed_plan, 20, Faults(stuck=("screw1",)))
    assert "screw1" in caught.value.reason and "no safe end" in caught.value.reason


def test_a_fault_naming_nothing_is_bad_input(seed_plan: Plan) -> None:
    from rplanes.errors import ModelError

    with pytest.raises(ModelError, match="lft-arm"):
        replan(LASER, seed_plan, 3, Faults(lost_arms=("lft-arm",)))


# the checker judges a timeline on its own


def test_the_checker_refuses_a_lost_arm_that_works_after_the_tick(seed_plan: Plan) -> None:
    out = replan(LASER, seed_plan, 5, Faults(lost_arms=("left-arm",))).plan
    assert out is not None
    forged = replace(out, faults=Faults(lost_arms=("right-arm",)))
    rules = {v.rule for v in check_plan(LASER, forged)}
    assert "fault" in rules


def test_the_checker_refuses_a_restore_left_undone(seed_plan: Plan) -> None:
    out = replan(LASER, seed_plan, 5, Faults(stuck=("door1",))).plan
    assert out is not None
    last_act = max((s for s in out.steps if s.kind == "act"), key=lambda s: s.start)
    cut = replace(out, steps=[s for s in out.steps if s != last_act], makespan=-1)
    cut.makespan = max(s.end for s in cut.steps)
    found = check_plan(LASER, cut)
    assert any(v.rule == "R10" and "never done" in v.message for v in found)


def test_the_checker_refuses_a_dropped_goal_that_is_not_declared(seed_plan: Plan) -> None:
    out = replan(LASER, seed_plan, 5, Faults(stuck=("door1",))).plan
    assert out is not None
    hidden = replace(out, dropped=[])
    assert any(v.rule == "R10" for v in check_plan(LASER, hidden))


def test_the_checker_refuses_an_act_on_a_stuck_unit_after_the_tick(seed_plan: Plan) -> None:
    # the seed plan itself, declared replanned at 5 with screw1 stuck: screw1 is unscrewed at 8
    forged = replace(seed_plan, replanned_at=5, faults=Faults(stuck=("screw1",)))
    assert any(v.rule == "fault" and "screw1" in v.message for v in check_plan(LASER, forged))


def test_a_no_fault_timeline_is_the_seed_plan_for_the_checker(seed_plan: Plan) -> None:
    forged = replace(seed_plan, replanned_at=12)
    assert check_plan(LASER, forged) == []


def test_solving_from_a_state_continues_the_plan(seed_plan: Plan) -> None:
    state = state_at(LASER, seed_plan, 12)
    result = plan(LASER, SEED, SolveOptions(start=state))
    assert result.plan is not None and result.plan.makespan == 18
    assert check_plan(LASER, result.plan, start=state) == []
    assert check_plan(LASER, result.plan) != []


def test_a_parked_lost_arm_does_not_block_its_place(seed_plan: Plan) -> None:
    # at 14 the right arm waits at the tool rack with its bare tool; the left arm must
    # then change tools there itself (docs/replan.md: a lost arm blocks no place)
    lost = Faults(lost_arms=("right-arm",))
    assert state_at(LASER, seed_plan, 14, lost).arm_place["right-arm"] == "toolbox"
    out = timeline(LASER, seed_plan, 14, lost)
    assert [s for s in out.steps if s.arm == "left-arm" and s.start >= 14 and s.place == "toolbox"]


def test_a_dropped_swap_whose_spare_is_out_has_no_safe_end() -> None:
    start = default_start(LASER)
    state = replace(
        start,
        status={**start.status, "new-cable": "loose"},
        stored_at={k: v for k, v in start.stored_at.items() if k != "new-cable"},
        after={"new-cable": "unstow"},
        stuck=frozenset({"radar-rt-cable"}),
    )
    with pytest.raises(NoPlanError, match="new-cable"):
        triage(LASER, [Goal("swap", "radar-rt-cable", "new-cable")], state)


# deadlines and optional goals (docs/deadlines.md), counted in the timeline's ticks


def test_a_deadline_one_tick_below_the_optimum_names_the_optimum(seed_plan: Plan) -> None:
    from rplanes.errors import DeadlineError

    with pytest.raises(DeadlineError) as caught:
        replan(LASER, seed_plan, 10, None, SolveOptions(deadline=29))
    assert "tick 30" in caught.value.reason and caught.value.lower == 30
    out = replan(LASER, seed_plan, 10, None, SolveOptions(deadline=30)).plan
    assert out is not None and out.makespan == 30 and check_plan(LASER, out) == []


def test_a_stuck_unit_only_an_optional_goal_needs_drops_it_and_does_the_rest() -> None:
    base = plan(LASER, [Goal("adjust-in", "screw1")]).plan
    assert base is not None
    options = SolveOptions(deadline=40, optional=(Goal("stow", "radar-rt-cable"),))
    out = replan(LASER, base, 0, Faults(stuck=("door1",)), options).plan
    assert out is not None and check_plan(LASER, out) == []
    assert out.goals == [Goal("adjust-in", "screw1")]
    assert [d.goal for d in out.dropped] == [Goal("stow", "radar-rt-cable")]
    assert "door1" in out.dropped[0].reason

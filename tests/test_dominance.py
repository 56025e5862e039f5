"""The dominance encodings refuse only plans that a plan at least as good beats."""

from __future__ import annotations

from dataclasses import replace

from asp_util import FIX_STARTS, Schedule, check_starts, fixed_facts, solve_one
from schedules import (
    NULL_1,
    PANEL,
    RACK,
    RIGHT,
    SCREWDRIVER,
    STOW_SCREW,
    Build,
    make_plan,
    stow_screw,
)

from rplanes.check.checker import check_plan
from rplanes.decode.replay import plan_starts
from rplanes.ground.encodings import DOMINANCE_FILES, SCHEDULE_FILES, TASK_FILES
from rplanes.plan import Plan


def _gapped(plan: Plan, after: int) -> Plan:
    """Return `plan` with every step starting at or after `after` one tick later."""
    steps = [
        replace(s, start=s.start + 1, end=s.end + 1) if s.start >= after else s for s in plan.steps
    ]
    return make_plan(PANEL, STOW_SCREW, steps)


def _accepted(plan: Plan, dominance: bool, serial: bool = False) -> bool:
    schedule = Schedule.of(PANEL, STOW_SCREW)
    starts = plan_starts(plan, schedule.graph)
    files = list(TASK_FILES + SCHEDULE_FILES) + (list(DOMINANCE_FILES) if dominance else [])
    answer = solve_one(
        files,
        [*schedule.facts, *fixed_facts(starts)],
        step_program=FIX_STARTS,
        consts={"serial": int(serial), "first_choice": 0},
        horizon=plan.makespan,
    )
    return answer is not None


def test_a_tick_with_both_arms_idle_is_valid_but_dominated() -> None:
    tight = stow_screw()
    gapped = _gapped(tight, after=5)  # nothing runs or moves in tick 5
    assert gapped.makespan == tight.makespan + 1
    assert check_plan(PANEL, gapped) == []
    assert _accepted(gapped, dominance=False)
    assert not _accepted(gapped, dominance=True)
    assert _accepted(tight, dominance=True)


def test_serial_mode_refuses_the_same_gap() -> None:
    tight = stow_screw()
    gapped = _gapped(tight, after=5)
    assert check_plan(PANEL, gapped, serial=True) == []
    assert _accepted(gapped, dominance=False, serial=True)
    assert not _accepted(gapped, dominance=True, serial=True)
    assert _accepted(tight, dominance=True, serial=True)


def test_a_gap_before_a_move_is_refused_too() -> None:
    # shifting the move to screw1 (tick 3) and all after it leaves tick 3 empty
    tight = stow_screw()
    assert not _accepted(_gapped(tight, after=3), dominance=True)
    assert _accepted(tight, dominance=True)


def test_nothing_runs_past_the_horizon() -> None:
    # tool changes after the last job are valid, but only within the horizon
    tight = stow_screw()
    b = Build(PANEL)
    end = tight.makespan
    changes = [
        b.move(RIGHT, end, RACK),
        b.release(RIGHT, end + 1, SCREWDRIVER),
        b.acquire(RIGHT, end + 2, NULL_1),
    ]
    late = make_plan(PANEL, STOW_SCREW, [*tight.steps, *changes])
    assert check_plan(PANEL, late) == []
    schedule = Schedule.of(PANEL, STOW_SCREW)
    starts = plan_starts(late, schedule.graph)
    assert check_starts(schedule, starts, horizon=late.makespan - 1) is None
    assert check_starts(schedule, starts, horizon=late.makespan) is not None

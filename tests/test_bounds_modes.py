"""The lower bound in serial mode: regressions found by the property tests."""

from __future__ import annotations

from pathlib import Path

from rplanes import Goal, SolveOptions, Status, check_plan, load_model, plan

DATA = Path(__file__).resolve().parent / "data"


def test_a_wait_between_same_place_jobs_is_free_in_serial_mode() -> None:
    # u0 and u1 (screwdriver, right arm only) both block u2 (bare, left arm only):
    # in serial mode the right arm may wait at one place while the left one works.
    model = load_model(DATA / "serial-wait.yaml")
    serial = plan(model, [Goal("stow", "u2")], SolveOptions(serial=True, time_limit=60))
    assert serial.status is Status.OPTIMAL
    assert serial.plan.makespan == 14
    assert serial.lower_bound <= serial.plan.makespan <= serial.quick_makespan
    assert check_plan(model, serial.plan, serial=True) == []
    parallel = plan(model, [Goal("stow", "u2")], SolveOptions(time_limit=60))
    assert parallel.plan.makespan <= serial.plan.makespan

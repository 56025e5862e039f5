"""Property tests of replanning: cut points and faults on the bundled models.

Hypothesis draws a bundled model, one of a few goals on it, a tick from 0 to
the plan's makespan and a fault (none, a lost arm, or a stuck unit the plan
works on). Either the replanned timeline passes the independent checker from
the original start, with no lost-arm step from the tick on and no act on the
stuck unit from the tick on, or replanning ends with NoPlanError whose reason
names the fault. What replanning claims proven is held against an exhaustive
search of the schedule encoding within twice the plan's makespan, with no
triage and no quick plan (tests/exhaustive.py): a proven "no safe end" has no
plan of no goal (the restore work alone) from the state at the tick, and a
continuation proven optimal has none a tick shorter. With no fault the
timeline keeps a proven optimum. The default run is derandomized and
small; `--slow` adds a randomized run with more examples.
"""

from __future__ import annotations

import functools
from pathlib import Path

import pytest
from exhaustive import no_plan_within
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from rplanes import Goal, Plan, check_plan, load_model, plan, replan
from rplanes.errors import NoPlanError
from rplanes.model import Faults, Model
from rplanes.replan.state import cut_plan
from rplanes.search.options import SolveOptions

FACTS = Path(__file__).resolve().parent.parent / "facts"
GOALS = {
    "laser-station": [Goal("stow", "radar-rt-cable"), Goal("swap", "door1", "new-door")],
    "simple-satellite": [
        Goal("stow", "power-cable"),
        Goal("swap", "power-distribution-unit", "new-box"),
    ],
}
LIMIT = 60.0


@functools.cache
def _model(name: str) -> Model:
    return load_model(FACTS / f"{name}.yaml")


@functools.cache
def _plan(name: str, index: int) -> Plan:
    result = plan(_model(name), [GOALS[name][index]], SolveOptions(time_limit=LIMIT))
    assert result.plan is not None
    return result.plan


@st.composite
def cuts(draw: st.DrawFn) -> tuple[str, int, int, Faults]:
    name = draw(st.sampled_from(sorted(GOALS)))
    index = draw(st.integers(0, len(GOALS[name]) - 1))
    base = _plan(name, index)
    at = draw(st.integers(0, base.makespan))
    touched = sorted({s.unit for s in base.steps if s.unit in _model(name).units})
    kind = draw(st.sampled_from(["none", "lost", "stuck"]))
    if kind == "lost":
        return name, index, at, Faults(lost_arms=(draw(st.sampled_from(_model(name).robot.arms)),))
    if kind == "stuck":
        return name, index, at, Faults(stuck=(draw(st.sampled_from(touched)),))
    return name, index, at, Faults()


def _check(drawn: tuple[str, int, int, Faults]) -> None:
    name, index, at, faults = drawn
    model, base = _model(name), _plan(name, index)
    try:
        result = replan(model, base, at, faults, SolveOptions(time_limit=LIMIT))
    except NoPlanError as exc:
        assert faults, f"no fault, yet no plan: {exc.reason}"
        assert any(n in exc.reason for n in (*faults.lost_arms, *faults.stuck))
        if exc.proven:
            assert exc.reason.startswith("no safe end: "), exc.reason
            state = cut_plan(model, base, at, faults).state
            verdict = no_plan_within(model, [], state, 2 * base.makespan)
            # a spare out of storage has no list that stows it back: the encodings, which
            # put back units only, cannot say so; every other claim they must confirm
            assert verdict is True or "spare" in exc.reason, exc.reason
        return
    out = result.plan
    assert out is not None
    assert check_plan(model, out) == []
    assert not [s for s in out.steps if s.arm in faults.lost_arms and s.start >= at]
    assert not [s for s in out.steps if s.kind == "act" and s.unit in faults.stuck and s.end > at]
    for dropped in out.dropped:
        assert any(n in dropped.reason for n in (*faults.lost_arms, *faults.stuck))
    if not faults and base.optimal and out.optimal:
        assert out.makespan == base.makespan
    later = [s.end - at for s in out.steps if s.start >= at]
    if out.optimal and later:  # no continuation a tick shorter, searched whole
        state = cut_plan(model, base, at, faults).state
        assert no_plan_within(model, out.goals, state, max(later) - 1) is not False


@settings(
    max_examples=6,
    deadline=None,
    derandomize=True,
    suppress_health_check=[HealthCheck.too_slow],
)
@given(cuts())
def test_a_replan_is_valid_or_names_the_fault(drawn: tuple[str, int, int, Faults]) -> None:
    _check(drawn)


@pytest.mark.slow
@settings(max_examples=100, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(cuts())
def test_a_replan_is_valid_or_names_the_fault_more_examples(
    drawn: tuple[str, int, int, Faults],
) -> None:
    _check(drawn)

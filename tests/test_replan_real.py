"""Replanning with hand-overs and travel: the state holds a part carried or a hand-over
under way, and every replanned timeline passes the checker."""

from __future__ import annotations

from pathlib import Path

import pytest

from rplanes import Goal, check_plan, load_model, model_from_text, plan, replan, state_at
from rplanes.check.checker import format_violations
from rplanes.errors import ModelError
from rplanes.load.state import state_from_text, state_text
from rplanes.model import Model, UnderWay, default_start
from rplanes.search.options import SolveOptions

DATA = Path(__file__).parent / "data" / "real"
TEXT = (DATA / "handing.yaml").read_text()
HANDING = load_model(DATA / "handing.yaml")
SLOW = model_from_text(
    TEXT.replace("  hand-over: true", "  hand-over: true\ndurations: {hand-over: 2}"), "slow.yaml"
)
STOW_BOX = [Goal("stow", "box")]


@pytest.mark.parametrize("model", [HANDING, SLOW], ids=["one tick", "two ticks"])
def test_every_replan_of_a_plan_with_a_hand_over_is_valid(model: Model) -> None:
    base = plan(model, STOW_BOX).plan
    assert base is not None and any(s.kind == "hand-over" for s in base.steps)
    for at in range(base.makespan + 1):
        result = replan(model, base, at)
        assert result.plan is not None
        found = check_plan(model, result.plan)
        assert found == [], f"at {at}: {format_violations(found)}"


def test_the_state_in_a_hand_over_keeps_both_arms_busy() -> None:
    base = plan(SLOW, STOW_BOX).plan
    assert base is not None
    over = next(s for s in base.steps if s.kind == "hand-over")
    state = state_at(SLOW, base, over.start + 1)
    assert state.carrying == {"right-arm": "box"}  # its effect: the taking arm carries
    assert sorted(state.under_way, key=lambda w: w.arm) == [
        UnderWay("left-arm", 1, "hand-over", place="bin", part="box"),
        UnderWay("right-arm", 1, "hand-over", place="bin", part="box"),
    ]


def test_a_part_carried_at_the_tick_is_handed_over_after_it() -> None:
    base = plan(HANDING, STOW_BOX).plan
    assert base is not None
    over = next(s for s in base.steps if s.kind == "hand-over")
    state = state_at(HANDING, base, over.start)
    assert state.carrying == {"left-arm": "box"}
    # from that state the left arm cannot set the box down: only a hand-over can
    result = plan(HANDING, STOW_BOX, SolveOptions(start=state))
    assert result.plan is not None
    assert [s.kind for s in result.plan.steps] == ["hand-over", "act"]
    assert check_plan(HANDING, result.plan, start=state) == []
    assert state != default_start(HANDING)


def test_a_state_file_with_a_hand_over_under_way_reads_back_and_plans() -> None:
    base = plan(SLOW, STOW_BOX).plan
    assert base is not None
    over = next(s for s in base.steps if s.kind == "hand-over")
    state = state_at(SLOW, base, over.start + 1)
    again = state_from_text(state_text(SLOW, state, over.start + 1), SLOW)
    assert again.carrying == state.carrying and set(again.under_way) == set(state.under_way)
    result = plan(SLOW, STOW_BOX, SolveOptions(start=again))
    assert result.plan is not None
    assert check_plan(SLOW, result.plan, start=again) == []
    assert [s.arm for s in result.plan.steps if s.kind == "act"] == ["right-arm"]


def test_a_state_file_says_who_carries_a_part_being_handed_over() -> None:
    base = plan(SLOW, STOW_BOX).plan
    assert base is not None
    over = next(s for s in base.steps if s.kind == "hand-over")
    text = state_text(SLOW, state_at(SLOW, base, over.start + 1), over.start + 1)
    text = text.replace(", carries: box", "")
    with pytest.raises(ModelError) as caught:
        state_from_text(text, SLOW, "state.yaml")
    assert any("no arm carries it" in p.message for p in caught.value.problems)

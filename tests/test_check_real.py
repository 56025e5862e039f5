"""The checker on real jobs: a move's length by site (R11), tool copies and a tool
per action (R2), hand-overs (R12), each on a hand-made plan that breaks one rule,
beside the valid plan it was made from."""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

from rplanes.check.checker import Violation, check_plan
from rplanes.load.loader import load_model, model_from_text
from rplanes.model import Goal, Model
from rplanes.plan import Plan, Step

DATA = Path(__file__).parent / "data" / "real"
HANDING = load_model(DATA / "handing.yaml")
STOW_BOX = [Goal("stow", "box")]

L, R = "left-arm", "right-arm"


def hand_plan(*extra: Step, to: str = R, at: str = "bin") -> Plan:
    """The optimal plan of handing.yaml: the left arm pulls, hands over, the right arm drops."""
    steps = [
        Step(0, 1, L, "move", "box", "(MOVE LEFT-ARM TO BOX)"),
        Step(1, 2, L, "act", "box", "(PULL BOX)", unit="box", action="remove", verb="pull"),
        Step(2, 3, L, "move", "bin", "(MOVE LEFT-ARM TO BIN)"),
        Step(2, 3, R, "move", "bin", "(MOVE RIGHT-ARM TO BIN)"),
        Step(3, 4, L, "hand-over", at, "(HAND-OVER BOX)", unit="box", to=to),
        Step(4, 5, R, "act", "bin", "(DROP BOX IN BIN)", unit="box", action="stow", verb="drop"),
        *extra,
    ]
    return Plan("handing", list(STOW_BOX), steps)


def _bare(message: str) -> str:
    """Return a violation's message without the step text it starts with."""
    return message.split(") ", 1)[1] if message.startswith("(") else message


def rules(model: Model, plan: Plan, **options: bool) -> list[tuple[str, str]]:
    return [(v.rule, _bare(v.message)) for v in check_plan(model, plan, **options)]


def only(found: list[Violation] | list[tuple[str, str]]) -> set[str]:
    return {v[0] if isinstance(v, tuple) else v.rule for v in found}


def test_a_hand_over_passes_the_part_to_the_taking_arm() -> None:
    assert check_plan(HANDING, hand_plan()) == []


def test_no_hand_over_when_the_robot_does_not_hand_over() -> None:
    model = replace(HANDING, robot=replace(HANDING.robot, hand_over=False))
    found = rules(model, hand_plan())
    assert ("R12", "hands over, but the robot does not (robot.hand-over is false)") in found


def test_no_hand_over_in_first_choice_mode() -> None:
    assert "first-choice" in only(rules(HANDING, hand_plan(), first_choice=True))


def test_both_arms_are_at_the_hand_over() -> None:
    plan = hand_plan()
    plan.steps[:] = [s for s in plan.steps if not (s.arm == R and s.kind == "move")]
    found = rules(HANDING, plan)
    assert ("R12", "hands over at bin, but right-arm is at home") in found


def test_the_giving_arm_does_not_put_down() -> None:
    plan = hand_plan()
    plan.steps[:] = [
        replace(s, arm=L) if s.kind == "act" and s.action == "stow" else s for s in plan.steps
    ]
    found = rules(HANDING, plan)
    assert ("R7", "puts down box, which right-arm carries") in found


def test_the_taking_arm_holds_the_tool_of_the_put() -> None:
    model = model_from_text(
        (DATA / "handing.yaml")
        .read_text()
        .replace("[drop, bin, right-gripper]", "[drop, bin, wrench]"),
        "handing.yaml",
    )
    found = rules(model, hand_plan())
    assert any(r == "R12" and "not the wrench" in m for r, m in found), found


def test_the_taking_arm_may_act_on_the_part() -> None:
    text = (DATA / "handing.yaml").read_text()
    text = text.replace("arms: [right-arm, left-arm]\n    actions", "arms: [left-arm]\n    actions")
    text = text.replace("[drop, bin, right-gripper]", "[drop, bin]")
    text = text.replace("[lift, freespace, right-gripper]", "[lift, freespace]")
    model = model_from_text(text, "handing.yaml")
    found = rules(model, hand_plan())
    assert ("R12", "hands box to right-arm, not one of left-arm") in found


def test_a_hand_over_of_a_part_no_arm_carries() -> None:
    plan = hand_plan(Step(6, 7, R, "hand-over", "bin", "(HAND-OVER BOX)", unit="box", to=L))
    assert ("R12", "hands over box, which no arm carries then") in rules(HANDING, plan)


def test_the_taking_arm_is_busy_for_the_hand_over() -> None:
    plan = hand_plan()
    plan.steps.append(Step(3, 4, R, "move", "box", "(MOVE RIGHT-ARM TO BOX)"))
    assert "R1" in only(rules(HANDING, plan))


def test_a_hand_over_to_itself_is_unreadable() -> None:
    found = rules(HANDING, hand_plan(to=L))
    assert ("plan", "hands over to 'left-arm', which is no other arm of the robot") in found


# R11 and R2 on the battery model

BATTERY = load_model("facts/hubble-sm4-battery.yaml")
SWAP = [Goal("swap", "battery-module", "new-battery-module")]
E1, E2 = "ev1", "ev2"
PGT = "pistol-grip-tool"


def pgt_plan(second: int, first: int = 1, trip: int = 3) -> Plan:
    """Both spacewalkers take a pistol-grip tool, the second at tick `second`; each moves
    from the airlock to the bay (3 ticks, the travel between the two sites). The first
    one's move to the rack lasts `first`, its trip to the bay `trip`."""
    f, t = first, first + 2 + trip
    steps = [
        Step(0, f, E1, "move", "airlock-toolbox", "(MOVE)"),
        Step(f, f + 1, E1, "release", "airlock-toolbox", "(REPLACE EV1-GLOVE)", tool="ev1-glove"),
        Step(f + 1, f + 2, E1, "acquire", "airlock-toolbox", "(ACQUIRE PGT)", tool=PGT),
        Step(f + 2, t, E1, "move", "bay2-latch-1", "(MOVE)"),
        Step(
            t,
            t + 1,
            E1,
            "act",
            "bay2-latch-1",
            "(DRIVE-LATCH)",
            unit="bay2-latch-1",
            action="detach",
            verb="drive-latch",
        ),
        Step(second - 3, second - 2, E2, "move", "airlock-toolbox", "(MOVE)"),
        Step(second - 2, second - 1, E2, "release", "airlock-toolbox", "(R)", tool="ev2-glove"),
        Step(second - 1, second, E2, "acquire", "airlock-toolbox", "(A)", tool=PGT),
        Step(second, second + 3, E2, "move", "bay2-latch-2", "(MOVE)"),
        Step(
            second + 3,
            second + 4,
            E2,
            "act",
            "bay2-latch-2",
            "(DRIVE-LATCH)",
            unit="bay2-latch-2",
            action="detach",
            verb="drive-latch",
        ),
    ]
    return Plan("hubble-sm4-battery", [Goal("adjust-in", "bay2-latch-1")], steps)


def tool_and_move_rules(model: Model, plan: Plan) -> list[tuple[str, str]]:
    return [(r, m) for r, m in rules(model, plan) if r in ("R2", "R11")]


def test_two_copies_are_held_by_two_arms_at_once() -> None:
    assert tool_and_move_rules(BATTERY, pgt_plan(4)) == []


def test_one_copy_is_held_by_one_arm_at_a_time() -> None:
    model = replace(BATTERY, robot=replace(BATTERY.robot, copies={}))
    found = tool_and_move_rules(model, pgt_plan(4))
    assert found == [("R2", "acquires pistol-grip-tool, which is not in the rack")]


def test_a_move_between_sites_lasts_their_travel() -> None:
    found = tool_and_move_rules(BATTERY, pgt_plan(6, trip=1))
    assert ("R11", "lasts 1 tick, but a move from airlock-toolbox to bay2-latch-1 lasts 3") in found


def test_a_move_within_a_site_lasts_one_move() -> None:
    found = tool_and_move_rules(BATTERY, pgt_plan(6, first=2))  # home is in the airlock
    assert ("R11", "lasts 2 ticks, but a move from home to airlock-toolbox lasts 1") in found


def test_an_act_names_the_tool_its_action_needs() -> None:
    text = Path("facts/hubble-sm4-battery.yaml").read_text()
    assert "remove: [unbolt-module, freespace, pistol-grip-tool]" in text
    step = Step(
        0,
        2,
        E1,
        "act",
        "battery-module",
        "(UNBOLT)",
        unit="battery-module",
        action="remove",
        verb="unbolt-module",
        tool="ev1-glove",
    )
    found = rules(BATTERY, Plan("hubble-sm4-battery", list(SWAP), [step]))
    assert ("R2", "names tool 'ev1-glove', but remove needs pistol-grip-tool") in found
    assert ("R2", "needs pistol-grip-tool but the arm holds ev1-glove") in found


def test_unplug_keeps_the_parts_tool() -> None:
    step = Step(
        0,
        1,
        E1,
        "unplug",
        "bay2-harness",
        "(DEMATE)",
        unit="battery-module",
        verb="demate-connectors",
    )
    found = rules(BATTERY, Plan("hubble-sm4-battery", list(SWAP), [step]))
    assert not any(r == "R2" for r, _ in found), found

"""Solves with what real jobs add, every plan through the checker, every bound at most
the optimum; a model without the new keys gives the facts it gave before."""

from __future__ import annotations

import json
from dataclasses import replace
from pathlib import Path

import pytest

from rplanes import Goal, Model, SolveOptions, Status, check_plan, load_model, model_from_text, plan
from rplanes.bounds.compute import compute_bounds
from rplanes.bounds.destructive import destructive_bound
from rplanes.check.checker import format_violations
from rplanes.errors import ModelError, NoPlanError
from rplanes.explain.conflicts import conflicts
from rplanes.ground.facts import build_facts, facts_text
from rplanes.ground.tasks import build_task_graph
from rplanes.model import default_start
from rplanes.pddl import pddl_task
from rplanes.plan import Plan, Step, plan_from_json

ROOT = Path(__file__).resolve().parent.parent
DATA = Path(__file__).parent / "data" / "real"
LASER_TEXT = (ROOT / "facts" / "laser-station.yaml").read_text()
BATTERY_TEXT = (ROOT / "facts" / "hubble-sm4-battery.yaml").read_text()
BATTERY = model_from_text(BATTERY_TEXT, "hubble-sm4-battery.yaml")
SWAP_BATTERY = Goal("swap", "battery-module", "new-battery-module")


def test_the_laser_station_facts_are_what_they_were() -> None:
    model = load_model(ROOT / "facts" / "laser-station.yaml")
    text = facts_text(build_facts(model, [Goal("stow", "radar-rt-cable")]))
    assert text == (DATA / "laser-station-stow-radar-rt-cable.lp").read_text()


def laser_with(extra: str) -> Model:
    return model_from_text(LASER_TEXT + extra, "laser-station.yaml")


# The laser station with each feature, and small models that need them; the optimum of
# each is what the solver proves (a change of the encodings that moves one is a bug
# in the encodings or in the checker, which agree on every plan).
CASES: dict[str, tuple[Model, Goal]] = {
    "sites and travel": (
        laser_with(
            "sites:\n  door: [screw1, screw2, door1]\n  store: [tool-box, toolbox]\n"
            "travel:\n  - [door, store, 3]\ndurations: {travel: 2}\n"
        ),
        Goal("swap", "screw1"),
    ),
    "default travel": (
        laser_with("\nsites: {door: [screw1, screw2, door1]}\ndurations: {travel: 2}\n"),
        Goal("swap", "screw1"),
    ),
    "tool copies": (
        model_from_text(
            LASER_TEXT.replace("tools: [screwdriver]", "tools: [{screwdriver: 2}]"), "l"
        ),
        Goal("stow", "blanket"),
    ),
    "hand-over": (load_model(DATA / "handing.yaml"), Goal("stow", "box")),
}


@pytest.mark.parametrize("name", list(CASES))
def test_each_feature_solves_to_a_checked_optimum_above_every_bound(name: str) -> None:
    model, goal = CASES[name]
    result = plan(model, [goal], SolveOptions(time_limit=60))
    assert result.status is Status.OPTIMAL and result.plan is not None
    assert check_plan(model, result.plan) == [], format_violations(check_plan(model, result.plan))
    start = default_start(model)
    graph = build_task_graph(build_facts(model, [goal], start))
    bounds = compute_bounds(graph, start)
    assert bounds.lower <= result.plan.makespan
    assert destructive_bound(graph, bounds).lower <= result.plan.makespan


def test_copies_let_both_arms_hold_the_screwdriver() -> None:
    one = plan(load_model(ROOT / "facts" / "laser-station.yaml"), [Goal("stow", "blanket")])
    model, goal = CASES["tool copies"]
    two = plan(model, [goal])
    assert one.plan is not None and two.plan is not None
    assert two.plan.makespan <= one.plan.makespan


def test_travel_makes_the_plan_longer_by_the_trips() -> None:
    plain = plan(load_model(ROOT / "facts" / "laser-station.yaml"), [Goal("swap", "screw1")])
    model, goal = CASES["sites and travel"]
    far = plan(model, [goal])
    assert plain.plan is not None and far.plan is not None
    assert far.plan.makespan > plain.plan.makespan
    moves = [s for s in far.plan.steps if s.kind == "move"]
    assert any(s.end - s.start == 3 for s in moves)


def test_a_part_only_a_hand_over_can_move_is_handed_over() -> None:
    model, goal = CASES["hand-over"]
    result = plan(model, [goal])
    assert result.plan is not None and result.status is Status.OPTIMAL
    passes = [s for s in result.plan.steps if s.kind == "hand-over"]
    assert [(s.arm, s.to, s.unit) for s in passes] == [("left-arm", "right-arm", "box")]
    assert passes[0].text == "(HAND-OVER BOX FROM LEFT-ARM TO RIGHT-ARM)"
    data = json.loads(result.plan.dumps())
    step = next(s for s in data["steps"] if s["kind"] == "hand-over")
    assert list(step) == ["start", "end", "arm", "to", "kind", "unit", "place", "text"]
    again = plan_from_json(data)
    assert again.steps == result.plan.steps
    assert check_plan(model, again) == []


def test_without_hand_over_the_part_cannot_be_moved() -> None:
    text = (DATA / "handing.yaml").read_text().replace("hand-over: true", "hand-over: false")
    with pytest.raises(NoPlanError):
        plan(model_from_text(text, "handing.yaml"), [Goal("stow", "box")])


@pytest.fixture(scope="module")
def battery_plan() -> Plan:
    """The battery change solved once for the tests below (about 35 s on a busy machine)."""
    result = plan(BATTERY, [SWAP_BATTERY], SolveOptions(time_limit=60))
    assert result.plan is not None
    assert check_plan(BATTERY, result.plan) == [], format_violations(
        check_plan(BATTERY, result.plan)
    )
    assert result.status is Status.OPTIMAL
    return result.plan


def test_the_battery_change_solves_to_its_checked_optimum(battery_plan: Plan) -> None:
    assert battery_plan.makespan == 48  # the README and docs/real-jobs.md say so
    tools = {
        s.action: s.tool
        for s in battery_plan.steps
        if s.kind == "act" and s.unit in ("battery-module", "new-battery-module")
    }
    assert tools["remove"] == tools["replace"] == "pistol-grip-tool"  # each action's own tool
    assert tools["stow"] is tools["unstow"] is None  # the part's own: slid by hand
    travels = [s for s in battery_plan.steps if s.kind == "move" and s.end - s.start > 1]
    assert travels  # trips between the airlock, the bay and the carrier
    start = default_start(BATTERY)
    graph = build_task_graph(build_facts(BATTERY, [SWAP_BATTERY], start))
    assert compute_bounds(graph, start).lower <= battery_plan.makespan


def test_the_battery_plan_keeps_the_order_of_2009(battery_plan: Plan) -> None:
    def act(unit: str, action: str) -> Step:
        (found,) = [s for s in battery_plan.steps if s.unit == unit and s.action == action]
        return found

    unstow = act("new-battery-module", "unstow")
    stow = act("battery-module", "stow")
    bolts_out = act("slic-launch-bolts", "detach")
    bolts_in = act("slic-launch-bolts", "attach")
    assert unstow.place == stow.place == "slic-slot"  # the slot the new one left (R13)
    assert unstow.end <= stow.start  # the new module out before the old one goes in
    assert bolts_out.end <= unstow.start  # the launch bolts off before the unstow (R14)
    assert unstow.end <= bolts_in.start  # and driven again after it (put back)


def test_the_pddl_export_refuses_what_it_does_not_express() -> None:
    with pytest.raises(ModelError) as caught:
        pddl_task(BATTERY, [SWAP_BATTERY])
    assert [p.key for p in caught.value.problems] == [
        "storage",
        "robot.hand-over",
        "robot.tools",
        "travel",
    ]
    assert "cannot say storage capacities" in caught.value.problems[0].message
    assert all(p.fix for p in caught.value.problems)
    assert all("does not express" in p.message for p in caught.value.problems[1:])


def test_the_pddl_export_expresses_a_tool_per_action() -> None:
    text = LASER_TEXT.replace("remove: [unscrew, toolbox]", "remove: [unscrew, toolbox, bare]", 1)
    model = model_from_text(text, "laser-station.yaml")
    task = pddl_task(model, [Goal("swap", "screw1")])
    jobs = {(j.part, j.action): j for j in task.graph.jobs.values()}
    assert jobs[("screw1", "remove")].tools == {
        "right-arm": "null-tool-1",
        "left-arm": "null-tool-2",
    }
    assert jobs[("screw1", "stow")].tools["right-arm"] == "screwdriver"  # the part's own


def test_explain_names_the_hand_over_the_robot_does_not_do() -> None:
    text = (DATA / "handing.yaml").read_text().replace("hand-over: true", "hand-over: false")
    model = model_from_text(text, "handing.yaml")
    found = conflicts(model, [Goal("stow", "box")])
    assert [c.text.split(" (")[0] for c in found] == [
        "goal 1: stow box",
        "an arm that takes a part must set it down itself: the robot hands nothing over",
        "remove on box needs tool left-gripper",
        "stow on box needs tool right-gripper",
    ]
    assert found[1].key == "robot.hand-over"


def test_a_hand_over_is_one_primitive_in_serial_mode_and_none_in_first_choice() -> None:
    model, goal = CASES["hand-over"]
    serial = plan(model, [goal], SolveOptions(serial=True))
    assert serial.plan is not None and serial.status is Status.OPTIMAL
    assert any(s.kind == "hand-over" for s in serial.plan.steps)
    assert check_plan(model, serial.plan, serial=True) == []
    with pytest.raises(NoPlanError) as caught:
        plan(model, [goal], SolveOptions(first_choice=True))
    assert caught.value.proven


def test_the_checker_rejects_the_battery_plan_out_of_that_order(battery_plan: Plan) -> None:
    steps = battery_plan.steps
    unstow = next(s for s in steps if s.unit == "new-battery-module" and s.action == "unstow")
    early = [  # the old module slid in while the new one is still in the slot
        replace(s, start=unstow.start - 1, end=unstow.start) if s.action == "stow" else s
        for s in steps
    ]
    found = check_plan(BATTERY, replace(battery_plan, steps=early))
    assert "R13" in {v.rule for v in found}
    text = BATTERY_TEXT.replace(", comes-before: [new-battery-module]} # A8", "} # A8")
    assert text != BATTERY_TEXT
    loose = model_from_text(text, "hubble-sm4-battery.yaml")  # the bolts do not hold it
    found = check_plan(loose, battery_plan)  # so they are in the swap only by holding it
    assert [(v.rule, v.message.split(") ")[1]) for v in found] == [
        ("R10", "is no job of the goals"),
        ("R10", "is no job of the goals"),
    ]
    bolts_late = [
        replace(s, start=unstow.end + 30, end=unstow.end + 33)
        if s.unit == "slic-launch-bolts" and s.action == "detach"
        else s
        for s in steps
    ]
    found = check_plan(BATTERY, replace(battery_plan, steps=bolts_late))
    assert "R14" in {v.rule for v in found}

"""Tests of the independent plan checker on the hand-made schedules of tests/schedules.py."""

from __future__ import annotations

from dataclasses import replace

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from schedules import (
    ADJUST_BOTH_BOXES,
    BAY,
    LEFT,
    PANEL,
    RACK,
    RIGHT,
    RULE_CASES,
    SCREWDRIVER,
    STOW_SCREW,
    SWAP_BOX,
    Build,
    RuleCase,
    adjust_both_boxes,
    edited,
    make_plan,
    stow_cable,
    stow_screw,
    swap_box,
    swap_cable,
)

from rplanes.check.checker import Violation, check_plan, format_violations
from rplanes.check.jobs import derive_jobs
from rplanes.model import Goal, Model, StartState, default_start
from rplanes.plan import Plan, Step


def _check(case: RuleCase, plan: Plan) -> list[Violation]:
    return check_plan(case.model, plan, serial=case.serial, first_choice=case.first_choice)


def _rules(found: list[Violation]) -> set[str]:
    return {v.rule for v in found}


def _lists(
    model: Model, goals: tuple[Goal, ...], start: StartState | None = None
) -> dict[str, list[str]]:
    jobs = derive_jobs(model, goals, start or default_start(model))
    return {part: [job.action for job in jobs] for part, jobs in jobs.lists.items()}


@pytest.mark.parametrize("case", RULE_CASES, ids=lambda c: f"{c.rule}-{c.name}")
def test_good_plan_of_each_rule_case_is_valid(case: RuleCase) -> None:
    assert _check(case, case.good) == []


@pytest.mark.parametrize("case", RULE_CASES, ids=lambda c: f"{c.rule}-{c.name}")
def test_bad_plan_of_each_rule_case_breaks_that_rule_only(case: RuleCase) -> None:
    found = _check(case, case.bad)
    assert found
    assert _rules(found) == {case.rule}


@pytest.mark.parametrize("case", RULE_CASES, ids=lambda c: f"{c.rule}-{c.name}")
def test_rule_case_plans_fit_their_case(case: RuleCase) -> None:
    for plan in (case.good, case.bad):
        assert plan.object == case.model.name
        assert tuple(plan.goals) == case.goals
        assert 1 <= len(plan.steps) <= 25


@pytest.mark.parametrize("case", RULE_CASES, ids=lambda c: f"{c.rule}-{c.name}")
def test_no_step_of_a_good_plan_can_be_left_out(case: RuleCase) -> None:
    for step in case.good.steps:
        assert _check(case, edited(case.good, [step])), step


def test_every_rule_and_mode_has_a_case() -> None:
    rules = {f"R{i}" for i in range(1, 11)} | {"serial", "first-choice"}
    assert {case.rule for case in RULE_CASES} == rules


def test_good_plans_break_only_their_mode() -> None:
    serial = next(c for c in RULE_CASES if c.rule == "serial")
    assert check_plan(serial.model, serial.bad) == []
    choice = next(c for c in RULE_CASES if c.rule == "first-choice")
    assert check_plan(choice.model, choice.bad) == []


def test_violation_prints_rule_tick_arm_and_message() -> None:
    found = Violation("R5", 12, RIGHT, "(UNSCREW SCREW1) touches door1 while screw1 is attached")
    assert (
        str(found)
        == "R5 tick 12 right-arm: (UNSCREW SCREW1) touches door1 while screw1 is attached"
    )
    assert str(Violation("R10", None, None, "attach door1 is never done")) == (
        "R10: attach door1 is never done"
    )


def test_access_violation_names_the_attached_guard() -> None:
    case = next(c for c in RULE_CASES if c.name == "door-before-screw")
    assert [str(v) for v in _check(case, case.bad)] == [
        "R5 tick 4 left-arm: (OPEN DOOR1) touches door1 while screw1 is attached"
    ]


def test_missing_job_is_reported_without_a_tick() -> None:
    case = next(c for c in RULE_CASES if c.name == "door-left-open")
    assert _check(case, case.bad) == [Violation("R10", None, None, "attach door1 is never done")]


def test_violations_are_sorted_by_tick_and_formatted_one_a_line() -> None:
    found = check_plan(PANEL, swap_box(9), serial=True)
    ticks = [v.tick for v in found]
    assert ticks == sorted(t for t in ticks if t is not None)
    assert format_violations(found).splitlines() == [str(v) for v in found]
    assert format_violations([]) == ""


# Malformed plans: violations under "plan" for a step that cannot be replayed, under the
# rule whose part of the model a step misstates otherwise; never an exception.


def _replace_step(plan: Plan, index: int, **fields: object) -> Plan:
    steps = list(plan.steps)
    steps[index] = replace(steps[index], **fields)  # type: ignore[arg-type]
    return Plan(object=plan.object, goals=list(plan.goals), steps=steps)


def test_unknown_arm_is_a_plan_violation() -> None:
    plan = _replace_step(stow_screw(), 6, arm="third-arm")
    found = check_plan(PANEL, plan)
    assert (
        Violation(
            "plan", 6, "third-arm", "(SLIDE-IN SCREW1 IN TOOL-BOX) names an unknown arm 'third-arm'"
        )
        in found
    )
    assert _rules(found) == {"plan", "R10"}  # the step is left out, so its job is not done


def test_unknown_unit_is_a_plan_violation() -> None:
    plan = _replace_step(stow_screw(), 6, unit="screw9")
    found = check_plan(PANEL, plan)
    assert any(v.rule == "plan" and "unknown unit 'screw9'" in v.message for v in found)


def test_unknown_tool_is_an_r2_violation() -> None:
    plan = _replace_step(stow_screw(), 2, tool="hammer")
    found = check_plan(PANEL, plan)
    assert any(v.rule == "R2" and "unknown tool 'hammer'" in v.message for v in found)
    assert any(v.rule == "R2" and "hammer, which is not in the rack" in v.message for v in found)


@pytest.mark.parametrize(
    ("fields", "says"),
    [
        ({"kind": "wave"}, "unknown kind 'wave'"),
        ({"end": 4}, "runs from 4 to 4"),
        ({"action": "rotate"}, "unknown action 'rotate'"),
        ({"unit": "door1"}, "does remove, which door1 has no entry for"),
    ],
)
def test_unreadable_step_is_a_plan_violation(fields: dict[str, object], says: str) -> None:
    plan = _replace_step(stow_screw(), 4, **fields)
    found = check_plan(PANEL, plan)
    assert any(v.rule == "plan" and v.tick == 4 and says in v.message for v in found)


def test_wrong_duration_is_an_r1_violation() -> None:
    plan = _replace_step(stow_screw(), 6, end=8)
    assert check_plan(PANEL, plan) == [
        Violation("R1", 6, RIGHT, "(SLIDE-IN SCREW1 IN TOOL-BOX) lasts 2 ticks, not the model's 1")
    ]


def test_durations_come_from_the_verb_first() -> None:
    slow = replace(PANEL, durations={"act": 3, "unscrew": 2})
    b = Build(slow)
    assert b.act(RIGHT, 0, "screw1", "remove").end == 2
    assert b.act(RIGHT, 0, "screw1", "stow").end == 3
    assert check_plan(slow, stow_screw(slow)) == []
    assert [str(v) for v in check_plan(slow, stow_screw())] == [
        "R1 tick 4 right-arm: (UNSCREW SCREW1) lasts 1 tick, not the model's 2",
        "R1 tick 6 right-arm: (SLIDE-IN SCREW1 IN TOOL-BOX) lasts 1 tick, not the model's 3",
    ]


def test_wrong_makespan_field_is_a_plan_violation() -> None:
    plan = stow_screw()
    plan.makespan = 99
    assert check_plan(PANEL, plan) == [
        Violation("plan", None, None, "the makespan field says 99, not 7")
    ]


def test_wrong_verb_is_an_r6_violation() -> None:
    plan = _replace_step(stow_screw(), 4, verb="twist")
    assert check_plan(PANEL, plan) == [
        Violation("R6", 4, RIGHT, "(UNSCREW SCREW1) has verb 'twist', but screw1's is 'unscrew'")
    ]


def test_unknown_move_place_is_an_r3_violation() -> None:
    plan = _replace_step(stow_screw(), 0, place="mars")
    found = check_plan(PANEL, plan)
    assert any(v.rule == "R3" and "unknown place 'mars'" in v.message for v in found)
    assert any(v.rule == "R3" for v in found)


def test_plan_for_another_object_is_a_plan_violation() -> None:
    plan = stow_screw()
    plan.object = "laser-station"
    assert check_plan(PANEL, plan) == [
        Violation("plan", None, None, "the plan is for 'laser-station', not 'panel'")
    ]


@pytest.mark.parametrize(
    ("goal", "says"),
    [
        (Goal("polish", "box1"), "unknown script 'polish'"),
        (Goal("stow", "box9"), "the target 'box9' is not a unit"),
        (Goal("swap", "box1", "box2"), "the replacement 'box2' is not a spare"),
        (Goal("swap", "screw1", "new-box"), "new-box is a box, not a screw"),
        (Goal("stow", "door1"), "door1 has no 'remove' in its action table"),
    ],
)
def test_unreadable_goal_is_a_plan_violation(goal: Goal, says: str) -> None:
    plan = Plan(object="panel", goals=[goal], steps=[])
    found = check_plan(PANEL, plan)
    assert _rules(found) == {"plan"}
    assert says in found[0].message


_NAMES = st.sampled_from(["right-arm", "left-arm", "third-arm", "screw1", "box1", "new-box", "x"])
_STEPS = st.builds(
    Step,
    start=st.integers(-1, 8),
    end=st.integers(-1, 10),
    arm=_NAMES,
    kind=st.sampled_from(["move", "release", "acquire", "act", "unplug", "plug", "jump"]),
    place=st.sampled_from(["home", RACK, "tool-box", "screw1", "box1", "sensor", "nowhere"]),
    text=st.just(""),
    tool=st.none() | st.sampled_from([SCREWDRIVER, "null-tool-1", "null-tool-2", "hammer"]),
    unit=st.none() | _NAMES,
    action=st.none() | st.sampled_from(["detach", "stow", "unstow", "attach", "replace", "fly"]),
    verb=st.none() | st.sampled_from(["unscrew", "open", "x"]),
)


@settings(max_examples=300, deadline=None)
@given(steps=st.lists(_STEPS, max_size=12), model=st.sampled_from([PANEL, BAY]))
def test_any_plan_gives_violations_not_exceptions(steps: list[Step], model: Model) -> None:
    goals = [Goal("swap", "box1", "new-box"), Goal("stow", "cable1")]
    found = check_plan(model, Plan(object=model.name, goals=goals, steps=steps))
    assert all(isinstance(v, Violation) for v in found)


# Jobs: several goals, swaps with connections, a start in the middle of the work.


def test_shared_blockers_are_dismantled_once_for_two_goals() -> None:
    assert _lists(PANEL, ADJUST_BOTH_BOXES) == {
        "box1": ["adjust-in"],
        "box2": ["adjust-in"],
        "door1": ["detach", "attach"],
        "screw1": ["detach", "stow", "unstow", "attach"],
    }
    assert check_plan(PANEL, adjust_both_boxes()) == []


def test_dismantling_a_shared_blocker_twice_is_rejected() -> None:
    b = Build(PANEL)
    good = adjust_both_boxes()
    late = [s for s in good.steps if s.start >= 8 and s.arm == LEFT]
    late.append(b.act(RIGHT, 12, "screw1", "attach"))
    twice = [
        b.move(LEFT, 8, "door1"),
        b.act(LEFT, 9, "door1", "attach"),
        b.act(LEFT, 10, "door1", "detach"),
        b.move(LEFT, 11, "box2"),
        b.act(LEFT, 12, "box2", "adjust-in"),
        b.move(LEFT, 13, "door1"),
        b.act(LEFT, 14, "door1", "attach"),
        b.act(RIGHT, 15, "screw1", "attach"),
    ]
    found = check_plan(PANEL, edited(good, late, twice))
    assert found == [
        Violation("R10", 10, LEFT, "(OPEN DOOR1) is done more than once"),
        Violation("R10", 14, LEFT, "(CLOSE DOOR1 TO SHUT) is done more than once"),
    ]


def test_a_target_taken_out_by_a_goal_is_not_dismantled_for_another() -> None:
    goals = (Goal("stow", "screw1"), Goal("adjust-in", "box1"))
    assert _lists(PANEL, goals) == {
        "screw1": ["remove", "stow"],
        "door1": ["detach", "attach"],
        "box1": ["adjust-in"],
    }


def test_a_model_script_replaces_the_seed_script_of_its_name() -> None:
    from rplanes.model import ScriptStep

    model = replace(PANEL, scripts={"stow": (ScriptStep("detach", "target"),)})
    assert _lists(model, STOW_SCREW) == {"screw1": ["detach"]}


def test_a_door_opened_by_one_arm_may_be_closed_by_the_other() -> None:
    b = Build(PANEL)
    goals = (Goal("adjust-in", "box1"),)
    no_screw = replace(PANEL, units={k: v for k, v in PANEL.units.items() if k != "screw1"})
    plan = make_plan(
        no_screw,
        goals,
        [
            b.move(RIGHT, 0, "door1"),
            b.act(RIGHT, 1, "door1", "detach"),
            b.move(LEFT, 0, "box1"),
            b.act(LEFT, 2, "box1", "adjust-in"),
            b.move(LEFT, 3, "door1"),
            b.act(LEFT, 4, "door1", "attach"),
        ],
    )
    assert check_plan(no_screw, plan) == []


def test_unplugs_come_in_any_order() -> None:
    b = Build(BAY)
    good = stow_cable()
    first = [s for s in good.steps if s.arm == LEFT and s.start < 5]
    other_way = [
        b.move(LEFT, 0, "radio"),
        b.unplug(LEFT, 2, "cable1", "radio"),
        b.move(LEFT, 3, "sensor"),
        b.unplug(LEFT, 4, "cable1", "sensor"),
    ]
    assert check_plan(BAY, edited(good, first, other_way)) == []


def test_swap_plugs_the_replacement_into_the_targets_connections() -> None:
    jobs = derive_jobs(BAY, (Goal("swap", "cable1", "new-cable"),), default_start(BAY))
    assert jobs.unplugs == {
        "cover1": frozenset(),
        "cable1": frozenset({"sensor", "radio"}),
        "new-cable": frozenset(),
    }
    assert jobs.plugs["new-cable"] == frozenset({"sensor", "radio"})
    assert jobs.plugs["cable1"] == frozenset()
    assert jobs.guards["new-cable"] == frozenset({"cover1", "cable1"})
    assert check_plan(BAY, swap_cable()) == []


def test_swap_plugging_the_old_cable_back_is_rejected() -> None:
    b = Build(BAY)
    good = swap_cable()
    mine = b.plug(LEFT, 16, "new-cable", "radio")
    old = b.plug(LEFT, 16, "cable1", "radio")
    found = check_plan(BAY, edited(good, [mine], [old]))
    assert Violation("R10", 16, LEFT, "(PLUG-IN CABLE1) is no job of the goals") in found
    assert Violation("R10", None, None, "plug new-cable at radio is never done") in found
    assert (
        Violation("R8", 16, LEFT, "(PLUG-IN CABLE1) needs cable1 attached, but it is stowed")
        in found
    )


def test_swap_plug_with_the_targets_verb_is_an_r6_violation() -> None:
    good = swap_cable()
    index = next(i for i, s in enumerate(good.steps) if s.kind == "plug")
    found = check_plan(BAY, _replace_step(good, index, verb="plug-in"))
    assert [(v.rule, v.tick) for v in found] == [("R6", 14)]


def test_replacement_is_put_at_its_targets_place() -> None:
    good = swap_cable()
    index = next(i for i, s in enumerate(good.steps) if s.action == "replace")
    found = check_plan(BAY, _replace_step(good, index, place="new-cable"))
    assert (
        Violation(
            "R3",
            12,
            LEFT,
            "(ROUTE NEW-CABLE TO SATELLITE) names place new-cable, but happens at cable1",
        )
        in found
    )
    assert _rules(found) == {"R3"}


def _door_open_start() -> StartState:
    """Return the world after screw1 is stowed and door1 opened, on the way to swap box1."""
    begin = default_start(PANEL)
    return replace(
        begin,
        arm_place={RIGHT: "tool-box", LEFT: "door1"},
        arm_tool={RIGHT: SCREWDRIVER, LEFT: "null-tool-2"},
        status={**begin.status, "screw1": "stowed", "door1": "loose"},
        stored_at={**begin.stored_at, "screw1": "tool-box"},
    )


def _rest_of_swap() -> Plan:
    b = Build(PANEL)
    steps = [
        b.move(LEFT, 0, "box1"),
        b.act(LEFT, 1, "box1", "remove"),
        b.move(LEFT, 2, "tool-box"),
        b.act(LEFT, 3, "box1", "stow"),
        b.move(LEFT, 4, "rack"),
        b.act(LEFT, 5, "new-box", "unstow"),
        b.move(LEFT, 6, "box1"),
        b.act(LEFT, 7, "new-box", "replace", place="box1"),
        b.move(LEFT, 8, "door1"),
        b.act(LEFT, 9, "door1", "attach"),
        b.act(RIGHT, 2, "screw1", "unstow"),
        b.move(RIGHT, 3, "screw1"),
        b.act(RIGHT, 10, "screw1", "attach"),
    ]
    return make_plan(PANEL, SWAP_BOX, steps)


def test_a_mid_plan_start_asks_only_for_the_work_left() -> None:
    assert _lists(PANEL, SWAP_BOX, _door_open_start()) == {
        "box1": ["remove", "stow"],
        "new-box": ["unstow", "replace"],
        "door1": ["attach"],
        "screw1": ["unstow", "attach"],
    }
    assert check_plan(PANEL, _rest_of_swap(), start=_door_open_start()) == []


def test_the_rest_of_a_plan_is_wrong_from_the_default_start() -> None:
    found = check_plan(PANEL, _rest_of_swap())
    assert Violation("R10", None, None, "detach door1 is never done") in found
    assert Violation("R5", 1, LEFT, "(PULL-OUT BOX1) touches box1 while door1 is attached") in found


def test_a_replacement_put_in_before_the_start_is_still_plugged() -> None:
    begin = default_start(BAY)
    start = replace(
        begin,
        status={**begin.status, "cable1": "stowed", "new-cable": "attached", "cover1": "stowed"},
        stored_at={"cable1": "tool-box", "cover1": "tool-box"},
        plugged=frozenset(),
    )
    goals = (Goal("swap", "cable1", "new-cable"),)
    assert _lists(BAY, goals, start) == {
        "cable1": [],
        "new-cable": [],
        "cover1": ["unstow", "attach"],
    }
    jobs = derive_jobs(BAY, goals, start)
    assert jobs.plugs["new-cable"] == frozenset({"sensor", "radio"})
    assert jobs.unplugs["cable1"] == frozenset()


def test_an_unplug_of_a_part_without_an_unplug_verb_names_what_is_missing() -> None:
    # Regression: this read "door1's is None".
    plan = _replace_step(stow_screw(), 4, kind="unplug", unit="door1", verb="yank", action=None)
    found = [str(v) for v in check_plan(PANEL, plan)]
    assert not any("None" in line for line in found)
    assert any(
        line.startswith("R6 tick 4") and "door1, which has no unplug verb" in line for line in found
    )


def test_a_step_that_misstates_the_model_names_its_rule_number() -> None:
    # Regression: the step-field checks came under "plan" with no rule number.
    for fields in ({"verb": "twist"}, {"end": 9}, {"tool": "hammer"}):
        index = 2 if "tool" in fields else 4
        found = check_plan(PANEL, _replace_step(stow_screw(), index, **fields))
        assert found and all(v.rule.startswith("R") for v in found), found

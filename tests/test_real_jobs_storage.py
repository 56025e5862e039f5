"""Real jobs: storage capacity (R13) and spares held down (R14), docs/reference.md, Real jobs.

A battery module change: the new module waits in a one-place slot held by
launch bolts; the old one goes into the slot the new one has just left. The
loader's errors, the facts, restraints.lp and storage.lp alone, and the
checker on hand-made plans that keep or break each rule.
"""

from __future__ import annotations

import pytest
from asp_util import Schedule, check_starts, expect_atoms, expect_unsat, solve_all
from task_facts import ACCESS, SCRIPTS, plain, spare, unit

from rplanes import Goal, Model, ModelError, SolveOptions, Status, check_plan, plan
from rplanes.check.checker import format_violations
from rplanes.decode.replay import plan_starts
from rplanes.errors import NoPlanError
from rplanes.explain.conflicts import conflicts
from rplanes.ground.facts import build_facts, facts_text
from rplanes.load.loader import model_from_text
from rplanes.pddl import pddl_task
from rplanes.plan import Plan, Step
from rplanes.quick.whole import quick_plan
from rplanes.render.text import model_listing
from rplanes.replan.core import replan
from rplanes.replan.state import state_at

BAY = """
object: bay
robot:
  arms: [a1, a2]
  bare: {a1: g1, a2: g2}
  tools: [driver]
  tool-rack: caddy
families:
  bolts:
    tool: driver
    arms: [a1, a2]
    actions: {detach: [unbolt, out], attach: [bolt, in]}
    dismantle: [detach]
    reassemble: [attach]
  battery:
    tool: bare
    arms: [a1, a2]
    actions:
      remove: [pull, free]
      stow: [slide-in, slot]
      unstow: [slide-out, free]
      replace: [seat, seated]
    dismantle: [remove, stow]
    reassemble: [unstow, replace]
units:
  old-battery: {family: battery}
  launch-bolts: {family: bolts, comes-before: [new-battery]}
spares:
  new-battery: {family: battery, location: slot}
storage: {slot: 1}
"""

GOAL = Goal("swap", "old-battery", "new-battery")


@pytest.fixture(scope="module")
def bay() -> Model:
    return model_from_text(BAY, "bay.yaml")


# The loader


def test_restraints_and_capacities_are_read(bay: Model) -> None:
    assert bay.units["launch-bolts"].holds_down == ("new-battery",)
    assert bay.units["launch-bolts"].comes_before == ()
    assert bay.storage == {"slot": 1}
    assert bay.holders("new-battery") == {"launch-bolts"}


def test_a_spare_s_comes_after_says_the_same_as_a_unit_s_comes_before() -> None:
    text = BAY.replace(
        "  launch-bolts: {family: bolts, comes-before: [new-battery]}",
        "  launch-bolts: {family: bolts}\n  cover: {family: bolts, comes-before: [launch-bolts]}",
    ).replace(
        "  new-battery: {family: battery, location: slot}",
        "  new-battery: {family: battery, location: slot, comes-after: [launch-bolts]}",
    )
    model = model_from_text(text)
    assert model.units["launch-bolts"].holds_down == ("new-battery",)
    # what comes before a restraint guards the unstow too (R14 as R5)
    assert model.holders("new-battery") == {"launch-bolts", "cover"}


def _problems(text: str) -> list[str]:
    with pytest.raises(ModelError) as info:
        model_from_text(text, "t.yaml")
    return [str(p) for p in info.value.problems]


@pytest.mark.parametrize(
    ("old", "new", "says"),
    [
        ("storage: {slot: 1}", "storage: {slot: 0}", "t.yaml:30:11: storage.slot: a capacity is"),
        ("storage: {slot: 1}", "storage: {slot: -1}", "storage.slot: a capacity is a whole number"),
        (
            "storage: {slot: 1}",
            "storage: {slott: 1}",
            "t.yaml:30:11: storage.slott: no part is stowed at slott and no spare is kept there"
            " (did you mean slot?)",
        ),
        (
            "  new-battery: {family: battery, location: slot}",
            "  new-battery: {family: battery, location: slot}\n"
            "  spare-battery: {family: battery, location: slot}",
            "storage.slot: slot holds 1, but 2 spares are kept there at the start",
        ),
        (
            "  new-battery: {family: battery, location: slot}",
            "  new-battery: {family: battery, location: slot, comes-after: [new-battery]}",
            "spares.new-battery.comes-after[0]: spare new-battery cannot hold itself down",
        ),
        (
            "  new-battery: {family: battery, location: slot}",
            "  new-battery: {family: battery, location: slot, comes-before: [old-battery]}",
            "spares.new-battery.comes-before: unknown key comes-before",
        ),
        (
            "  launch-bolts: {family: bolts, comes-before: [new-battery]}",
            "  launch-bolts: {family: bolts, comes-before: [new-battery],"
            " comes-after: [new-battery]}",
            "units.launch-bolts.comes-after[0]: unit launch-bolts both holds spare new-battery"
            " down and is held by it",
        ),
        (
            "  old-battery: {family: battery}",
            "  old-battery: {family: battery, comes-after: [new-battery]}",
            "units.old-battery.comes-after[0]: spare new-battery cannot come before unit"
            " old-battery: a spare holds nothing down",
        ),
    ],
)
def test_bad_storage_and_restraints_are_reported_where_written(
    old: str, new: str, says: str
) -> None:
    text = BAY.replace(old, new)
    assert text != BAY
    found = _problems(text)
    assert any(says in p for p in found), found
    assert len(found) == 1, found


def test_the_facts_say_the_restraint_and_the_capacity(bay: Model) -> None:
    text = facts_text(build_facts(bay, [GOAL]))
    assert 'holds_down("launch-bolts","new-battery").' in text
    assert 'capacity("slot",1).' in text
    assert 'comes_before("launch-bolts"' not in text


# restraints.lp alone

RESTRAINTS = (*ACCESS, "restraints.lp")
HELD = (
    SCRIPTS
    + unit("a", dismantle=("remove", "stow"), reassemble=("unstow", "replace"))
    + unit("b")
    + spare("s")
    + plain("a", "b", "s")
    + 'holds_down(b,s). goal(1,"swap"). target(1,a). replacement(1,s).\n'
)


def test_a_restraint_is_dismantled_for_the_spare_it_holds_and_guards_its_unstow() -> None:
    expect_atoms(
        HELD, "needed", "restrains", files=RESTRAINTS, equal=["needed(1,b)", "restrains(b,s)"]
    )
    found = solve_all(RESTRAINTS, HELD)[0].of("prec")
    # b's detach before the unstow, its attach after it; nothing orders b and s's replace
    assert {"prec(act(b,1),act(s,1))", "prec(act(s,1),act(b,4))"} <= set(found)
    assert not [p for p in found if "act(s,2)" in p and "act(b," in p]


def test_a_restraint_that_stays_off_is_not_put_back_after_the_unstow() -> None:
    facts = HELD + "stays_off(b).\n"
    found = solve_all(RESTRAINTS, facts)[0]
    assert [a for a in found.of("seq") if a.startswith("seq(b,")] == [
        "seq(b,1,2,detach)",
        "seq(b,2,2,stow)",
    ]
    assert [p for p in found.of("prec") if "act(s," in p] == [
        "prec(act(a,1),act(s,2))",
        "prec(act(b,1),act(s,1))",
        "prec(act(s,1),act(s,2))",
    ]


def test_a_restraint_that_cannot_come_off_leaves_the_spare_in_place() -> None:
    facts = HELD.replace("unit(b). init_status(b,attached).", "unit(b). init_status(b,attached).")
    facts = facts.replace("dismantle_step(b,1,detach).\ndismantle_step(b,2,stow).\n", "")
    expect_unsat(facts, files=RESTRAINTS)


# The checker, on hand-made plans of the bay


def _step(start: int, arm: str, kind: str, place: str, **fields: str) -> Step:
    return Step(start, start + 1, arm, kind, place, f"({kind})", **fields)


def _tools(start: int, arm: str, old: str, new: str) -> list[Step]:
    return [
        _step(start, arm, "release", "caddy", tool=old),
        _step(start + 1, arm, "acquire", "caddy", tool=new),
    ]


def _act(start: int, arm: str, place: str, unit: str, action: str, verb: str) -> Step:
    return _step(start, arm, "act", place, unit=unit, action=action, verb=verb)


def _plan(steps: list[Step]) -> Plan:
    ordered = sorted(steps, key=lambda s: (s.start, s.arm))
    return Plan("bay", [GOAL], ordered, max(s.end for s in ordered))


def _good() -> list[Step]:
    """a2 unbolts, a1 takes the new module out and holds it, a2 bolts the restraint back,
    changes tools, pulls the old module and slides it into the emptied slot, a1 seats the new."""
    return [
        _step(0, "a2", "move", "caddy"),
        *_tools(1, "a2", "g2", "driver"),
        _step(3, "a2", "move", "launch-bolts"),
        _act(4, "a2", "launch-bolts", "launch-bolts", "detach", "unbolt"),
        _step(0, "a1", "move", "slot"),
        _act(5, "a1", "slot", "new-battery", "unstow", "slide-out"),
        _step(6, "a1", "move", "old-battery"),
        _act(6, "a2", "launch-bolts", "launch-bolts", "attach", "bolt"),
        _step(7, "a2", "move", "caddy"),
        *_tools(8, "a2", "driver", "g2"),
        _step(10, "a2", "move", "old-battery"),
        _act(11, "a2", "old-battery", "old-battery", "remove", "pull"),
        _step(12, "a2", "move", "slot"),
        _act(13, "a2", "slot", "old-battery", "stow", "slide-in"),
        _act(12, "a1", "old-battery", "new-battery", "replace", "seat"),
    ]


def test_the_hand_made_bay_plan_is_valid(bay: Model) -> None:
    assert format_violations(check_plan(bay, _plan(_good()))) == ""


def test_an_unstow_while_the_restraint_is_attached_is_an_r14_violation(bay: Model) -> None:
    steps = [s for s in _good() if not (s.unit == "new-battery" and s.action == "unstow")]
    steps.append(_act(4, "a1", "slot", "new-battery", "unstow", "slide-out"))
    found = format_violations(check_plan(bay, _plan(steps)))
    assert "R14 tick 4 a1: (act) unstows new-battery while launch-bolts holds it down" in found
    assert found.count("\n") == 0, found


def _late() -> list[Step]:
    """a2 pulls the old module and slides it in while the new one is still in the slot."""
    return [
        _step(0, "a2", "move", "caddy"),
        *_tools(1, "a2", "g2", "driver"),
        _step(3, "a2", "move", "launch-bolts"),
        _act(4, "a2", "launch-bolts", "launch-bolts", "detach", "unbolt"),
        _step(5, "a2", "move", "caddy"),
        *_tools(6, "a2", "driver", "g2"),
        _step(8, "a2", "move", "old-battery"),
        _act(9, "a2", "old-battery", "old-battery", "remove", "pull"),
        _step(10, "a2", "move", "slot"),
        _act(11, "a2", "slot", "old-battery", "stow", "slide-in"),
        _step(12, "a2", "move", "caddy"),
        *_tools(13, "a2", "g2", "driver"),
        _step(15, "a2", "move", "launch-bolts"),
        _act(16, "a2", "launch-bolts", "launch-bolts", "attach", "bolt"),
        _step(0, "a1", "move", "slot"),
        _act(12, "a1", "slot", "new-battery", "unstow", "slide-out"),
        _step(13, "a1", "move", "old-battery"),
        _act(14, "a1", "old-battery", "new-battery", "replace", "seat"),
    ]


def test_a_stow_into_the_full_slot_is_an_r13_violation(bay: Model) -> None:
    found = format_violations(check_plan(bay, _plan(_late())))
    assert found == (
        "R13 tick 11 a2: (act) puts old-battery into slot, which holds 1, while new-battery"
        " are there"
    )
    roomy = model_from_text(BAY.replace("storage: {slot: 1}", "storage: {slot: 2}"))
    assert check_plan(roomy, _plan(_late())) == []


# storage.lp and restraints.lp in the whole schedule, on the same plans


@pytest.mark.parametrize(("steps", "valid"), [(_good, True), (_late, False)], ids=["good", "late"])
def test_the_encodings_agree_with_the_checker(bay: Model, steps: object, valid: bool) -> None:
    schedule = Schedule.of(bay, [GOAL])
    made = _plan(steps())  # type: ignore[operator]
    starts = plan_starts(made, schedule.graph)
    answer = check_starts(schedule, starts, made.makespan)
    assert (answer is not None) == valid
    if not valid:  # storage.lp alone rejects it
        assert check_starts(schedule, starts, made.makespan, drop=["storage.lp"]) is not None


# Solves: every plan checked, the bound never above the proven optimum

ROOMY, TIGHT = 10, 12  # the optima with room for two and for one

BIN = """
object: bin
robot: {arms: [a1, a2], bare: {a1: g1, a2: g2}, tool-rack: caddy}
families:
  cover:
    tool: bare
    arms: [a1, a2]
    actions:
      detach: [unclip, free]
      stow: [drop, bin]
      unstow: [lift, free]
      attach: [clip, on]
  box:
    tool: bare
    arms: [a1, a2]
    actions:
      adjust-in: [tune, tuned]
      detach: [unbolt, free]
      stow: [shelve, shelf]
      unstow: [unshelve, free]
      attach: [bolt, in]
units:
  left-cover: {family: cover, comes-before: [box]}
  right-cover: {family: cover, comes-before: [box]}
  box: {family: box}
storage: {bin: 1}
"""


@pytest.mark.parametrize("serial", [False, True])
def test_the_bay_swap_holds_the_new_module_while_the_old_goes_in(bay: Model, serial: bool) -> None:
    result = plan(bay, [GOAL], SolveOptions(serial=serial, time_limit=60))
    assert result.plan is not None and result.status is Status.OPTIMAL
    assert check_plan(bay, result.plan, serial=serial) == []
    assert result.quick_makespan >= result.plan.makespan >= result.lower_bound
    assert result.plan.makespan == (17 if serial else 14)
    acts = {(s.unit, s.action): s for s in result.plan.steps if s.kind == "act"}
    assert acts[("old-battery", "stow")].start >= acts[("new-battery", "unstow")].end
    assert acts[("new-battery", "unstow")].start >= acts[("launch-bolts", "detach")].end
    assert acts[("launch-bolts", "attach")].start >= acts[("new-battery", "unstow")].end


def test_two_covers_share_a_one_place_bin_one_after_the_other() -> None:
    tight = model_from_text(BIN)
    roomy = model_from_text(BIN.replace("storage: {bin: 1}", "storage: {bin: 2}"))
    goal = [Goal("adjust-in", "box")]
    results = {}
    for name, model in (("tight", tight), ("roomy", roomy)):
        result = plan(model, goal, SolveOptions(time_limit=60))
        assert result.plan is not None and result.status is Status.OPTIMAL
        assert check_plan(model, result.plan) == [], format_violations(
            check_plan(model, result.plan)
        )
        assert result.lower_bound <= result.plan.makespan
        results[name] = result.plan.makespan
    # one cover is held out of the bin until the other has left it
    assert (results["roomy"], results["tight"]) == (ROOMY, TIGHT)
    roomy_plan = plan(roomy, goal, SolveOptions(time_limit=60)).plan
    assert "R13" in format_violations(check_plan(tight, roomy_plan))


def test_the_pddl_export_refuses_a_storage_capacity_by_name(bay: Model) -> None:
    with pytest.raises(ModelError) as info:
        pddl_task(bay, [GOAL])
    assert "storage: the PDDL export cannot say storage capacities (R13)" in str(info.value)


# Explanations, in model words


def test_explain_names_the_full_slot() -> None:
    one_arm = BIN.replace(
        "robot: {arms: [a1, a2], bare: {a1: g1, a2: g2}, tool-rack: caddy}",
        "robot: {arms: [a1], bare: {a1: g1}, tool-rack: caddy}",
    )
    one_arm = one_arm.replace("arms: [a1, a2]", "arms: [a1]")
    model = model_from_text(one_arm)
    found = [c.text for c in conflicts(model, [Goal("adjust-in", "box")], time_limit=60)]
    assert found == [
        "goal 1: adjust-in box",
        "left-cover comes before box (units.left-cover.comes-before)",
        "right-cover comes before box (units.right-cover.comes-before)",
        "bin holds at most 1 part at once (storage.bin)",
    ]


def test_explain_names_the_restraint_one_arm_cannot_get_past() -> None:
    one_arm = BAY.replace(
        "  arms: [a1, a2]\n  bare: {a1: g1, a2: g2}", "  arms: [a1]\n  bare: {a1: g1}"
    )
    one_arm = one_arm.replace("arms: [a1, a2]", "arms: [a1]")
    model = model_from_text(one_arm)
    found = [c.text for c in conflicts(model, [GOAL], time_limit=60)]
    assert "slot holds at most 1 part at once (storage.slot)" in found
    assert "goal 1: swap old-battery new-battery" in found
    relaxed = model_from_text(one_arm.replace("storage: {slot: 1}\n", ""))
    assert conflicts(relaxed, [GOAL], time_limit=60) == []


# Replanning and states: parts in a slot, a restraint off


def test_a_state_in_mid_swap_has_the_restraint_off_and_solves_on(bay: Model) -> None:
    whole = plan(bay, [GOAL], SolveOptions(time_limit=60)).plan
    unstow = next(s for s in whole.steps if s.action == "unstow")
    state = state_at(bay, whole, unstow.end)
    assert state.status["launch-bolts"] == "loose" and state.status["new-battery"] == "loose"
    rest = plan(bay, [GOAL], SolveOptions(time_limit=60, start=state)).plan
    assert check_plan(bay, rest, start=state) == [], format_violations(
        check_plan(bay, rest, start=state)
    )
    stow = next(s for s in whole.steps if s.unit == "old-battery" and s.action == "stow")
    later = state_at(bay, whole, stow.end)
    assert later.status["old-battery"] == "stowed" and later.stored_at["old-battery"] == "slot"


@pytest.mark.parametrize("at", [3, 6, 9, 12])
def test_a_replan_of_the_bay_swap_is_checked(bay: Model, at: int) -> None:
    whole = plan(bay, [GOAL], SolveOptions(time_limit=60)).plan
    result = replan(bay, whole, at, options=SolveOptions(time_limit=60))
    assert result.plan is not None
    assert check_plan(bay, result.plan) == [], format_violations(check_plan(bay, result.plan))


def test_show_lists_the_restraint_and_the_capacity(bay: Model) -> None:
    listing = model_listing(bay)
    assert "- (holds down new-battery)" in listing
    assert "storage: slot holds 1" in listing


def test_quick_plans_keep_the_capacity_or_are_not_made() -> None:
    roomy_enough = model_from_text(BIN.replace("storage: {bin: 1}", "storage: {bin: 2}"))
    tight = model_from_text(BIN)
    goal = [Goal("adjust-in", "box")]
    for serial in (False, True):
        quick = quick_plan(roomy_enough, goal, serial=serial)
        assert check_plan(roomy_enough, quick, serial=serial) == []
        # one cover must be held while the other is in the bin: no quick plan does that
        with pytest.raises(NoPlanError):
            quick_plan(tight, goal, serial=serial)

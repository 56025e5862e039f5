"""Real jobs: parts that stay off, a part's own durations, inspect (docs/reference.md, Real jobs).

Each key through the loader (its errors, exit 2), the facts, the encodings on
tiny facts (exact atoms or unsatisfiability), the checker (hand-made plans that
break the amended rules) and the solver on small models, every plan checked and
its lower bound never above the proven optimum.
"""

from __future__ import annotations

import subprocess
import sys
from dataclasses import replace
from pathlib import Path

import pytest
from asp_util import expect_atoms, expect_unsat, task_atoms
from task_facts import SCRIPTS, SITES, plain, unit

from rplanes import Goal, Model, ModelError, SolveOptions, Status, check_plan, plan
from rplanes.check.checker import format_violations
from rplanes.errors import NoPlanError
from rplanes.explain.conflicts import conflicts
from rplanes.ground.facts import build_facts, facts_text
from rplanes.load.loader import load_model, model_from_text
from rplanes.model import Faults
from rplanes.pddl import pddl_task
from rplanes.pddl.export import domain_text
from rplanes.plan import Plan, Step
from rplanes.quick.whole import quick_plan
from rplanes.render.graph import structure_svg
from rplanes.replan.core import replan
from rplanes.ui.menus import model_menus

ROOT = Path(__file__).resolve().parents[1]
LISTS_PUT = (*SITES, "inspect.lp")

# A small object: a handrail that goes into a bag and stays off, a panel held by
# a bolt group that is backed out and left out, a box behind the panel that is
# swapped and tested once it is in, plugged into a bus.
SMALL = """
object: small-repair
robot:
  arms: [a1, a2]
  bare: {a1: g1, a2: g2}
  tools: [driver]
  tool-rack: caddy
families:
  rail:
    tool: bare
    arms: [a1, a2]
    put-back: false
    actions: {detach: [unbolt, free], stow: [bag, bag]}
  bolts:
    tool: driver
    arms: [a1, a2]
    put-back: false
    actions: {detach: [back-out, out]}
    dismantle: [detach]
    durations: {back-out: 3}
  panel:
    tool: bare
    arms: [a1, a2]
    actions:
      detach: [open, open]
      attach: [close, closed]
    dismantle: [detach]
    reassemble: [attach]
  box:
    tool: bare
    arms: [a1, a2]
    unplug: unplug
    plug: plug
    actions:
      remove: [pull, free]
      stow: [bag, bag]
      unstow: [unpack, free]
      replace: [seat, seated]
      inspect: [test, tested]
    dismantle: [remove, stow]
    reassemble: [unstow, replace]
    durations: {test: 2}
  bus:
    tool: bare
    arms: [a1, a2]
    actions: {detach: [pull, free], attach: [seat, seated]}
    dismantle: [detach]
    reassemble: [attach]
units:
  rail: {family: rail, comes-before: [bolts]}
  bolts: {family: bolts, comes-before: [panel]}
  panel: {family: panel, comes-before: [box]}
  box: {family: box, connects: [bus]}
  bus: {family: bus}
spares:
  new-box: {family: box, location: kit}
scripts:
  swap-and-test: [remove target, stow target, unstow replacement, replace replacement,
                  inspect replacement]
"""

GOAL = Goal("swap-and-test", "box", "new-box")


@pytest.fixture(scope="module")
def small() -> Model:
    return model_from_text(SMALL, "small.yaml")


@pytest.fixture(scope="module")
def small_plan(small: Model) -> Plan:
    result = plan(small, [GOAL], SolveOptions(time_limit=60))
    assert result.plan is not None and result.status is Status.OPTIMAL
    return result.plan


# The loader


def test_laser_station_facts_are_byte_identical() -> None:
    laser = load_model(ROOT / "facts" / "laser-station.yaml")
    goals = [Goal("stow", "radar-rt-cable"), Goal("swap", "door1", "new-door")]
    expected = (ROOT / "tests" / "data" / "laser-station-facts.lp").read_text()
    assert facts_text(build_facts(laser, goals)) == expected


def test_the_keys_are_read_and_merged(small: Model) -> None:
    assert not small.units["rail"].put_back and not small.units["bolts"].put_back
    assert small.units["box"].put_back and small.spares["new-box"].put_back
    assert small.units["bolts"].durations == {"back-out": 3}
    assert small.duration("act", "back-out", "bolts") == 3
    assert small.duration("act", "test", "new-box") == 2
    assert small.duration("act", "test") == 1
    # the rail has no reassemble entries in its table: it is never put back
    assert "attach" not in small.units["rail"].actions


def test_a_unit_overrides_its_family_durations_key_by_key() -> None:
    text = SMALL.replace(
        "  bolts: {family: bolts, comes-before: [panel]}",
        "  bolts: {family: bolts, comes-before: [panel], durations: {act: 5}}",
    )
    model = model_from_text(text)
    assert model.units["bolts"].durations == {"back-out": 3, "act": 5}
    assert model.duration("act", "back-out", "bolts") == 3  # the verb wins over the kind


def _problems(text: str) -> list[str]:
    with pytest.raises(ModelError) as info:
        model_from_text(text, "t.yaml")
    return [str(p) for p in info.value.problems]


@pytest.mark.parametrize(
    ("old", "new", "says"),
    [
        (
            "  new-box: {family: box, location: kit}",
            "  new-box: {family: box, location: kit, put-back: false}",
            "t.yaml:56:41: spares.new-box.put-back: spare new-box is never dismantled",
        ),
        (
            "    put-back: false\n    actions: {detach: [unbolt",
            "    put-back: never\n    actions: {detach: [unbolt",
            "t.yaml:12:5: families.rail.put-back: expected true or false, found `never`",
        ),
        (
            "    durations: {back-out: 3}",
            "    durations: {back-in: 3}",
            "families.bolts.durations.back-in: back-in is neither a verb of family bolts",
        ),
        (
            "    durations: {back-out: 3}",
            "    durations: {move: 3}",
            "families.bolts.durations.move: move is a primitive of the robot, not of family",
        ),
        (
            "    durations: {back-out: 3}",
            "    durations: {back-out: 0}",
            "families.bolts.durations.back-out: a duration is a positive whole number",
        ),
        (
            "    dismantle: [remove, stow]\n    reassemble: [unstow, replace]\n    durations",
            "    dismantle: [inspect, remove, stow]\n    reassemble: [unstow, replace]\n"
            "    durations",
            "families.box.dismantle[0]: dismantle needs inspect, which the action table",
        ),
    ],
)
def test_bad_real_job_keys_are_reported_where_written(old: str, new: str, says: str) -> None:
    text = SMALL.replace(old, new)
    if "inspect, remove" in new:
        text = text.replace("      inspect: [test, tested]\n", "").replace("{test: 2}", "{pull: 2}")
    assert text != SMALL
    found = _problems(text)
    assert any(says in p for p in found), found
    assert len(found) == 1, found  # and nothing else follows from it


@pytest.mark.parametrize("word", ["travel", "hand-over"])
def test_a_verb_spelled_like_a_kind_is_an_error(word: str) -> None:
    found = _problems(SMALL.replace("[unbolt, free]", f"[{word}, free]"))
    assert found == [
        f"t.yaml:13:24: families.rail.actions.detach[0]: {word} is a kind of primitive (its"
        f" durations key), so it cannot be a verb (call the verb something else, e.g."
        f" {word}-part)"
    ]


def test_put_back_true_needs_a_reassemble_list_that_fits() -> None:
    text = SMALL.replace(
        "    put-back: false\n    actions: {detach: [unbolt", "    actions: {detach: [unbolt"
    )
    found = _problems(text)
    assert any(
        "reassemble needs attach, which the action table of family rail lacks" in p for p in found
    )


def test_bad_key_exits_2_with_a_fix(tmp_path: Path) -> None:
    path = tmp_path / "bad.yaml"
    path.write_text(SMALL.replace("durations: {back-out: 3}", "durations: {back-in: 3}"))
    run = subprocess.run(
        [sys.executable, "-m", "rplanes", "show", str(path)],
        capture_output=True,
        text=True,
    )
    assert run.returncode == 2, run.stderr
    assert "durations.back-in" in run.stderr and "use one of: act, unplug, plug" in run.stderr
    assert "Traceback" not in run.stderr


def test_the_schema_accepts_the_new_keys() -> None:
    import jsonschema
    import yaml

    from rplanes.load.schema import model_schema

    validator = jsonschema.Draft202012Validator(model_schema())
    for path in (ROOT / "facts" / "hubble-sm4-stis.yaml", None):
        doc = yaml.safe_load(SMALL if path is None else path.read_text())
        assert list(validator.iter_errors(doc)) == []
    doc = yaml.safe_load(SMALL)
    doc["families"]["rail"]["durations"] = {"unbolt": 0}
    assert list(validator.iter_errors(doc)) != []


# The facts


def test_facts_name_only_what_the_model_writes(small: Model) -> None:
    text = facts_text(build_facts(small, [GOAL]))
    assert 'stays_off("rail").' in text and 'stays_off("bolts").' in text
    assert 'stays_off("box")' not in text
    assert 'part_verb_duration("bolts","back-out",3).' in text
    assert 'part_verb_duration("new-box","test",2).' in text
    assert "part_kind_duration" not in text


# The encodings, on tiny facts

# a unit `a` in front of `c`; `a` stays off
STAYS_OFF = (
    unit("a")
    + unit("c")
    + plain("a", "c")
    + 'stays_off(a). comes_before(a,c). goal(1,"adjust-in"). target(1,c).\n'
)


def test_a_unit_that_stays_off_has_no_reassemble_list() -> None:
    expect_atoms(
        SCRIPTS + STAYS_OFF,
        "seq",
        files=LISTS_PUT,
        equal=["seq(a,1,2,detach)", "seq(a,2,2,stow)", "seq(c,1,1,adjust_in)"],
    )
    expect_atoms(
        SCRIPTS + STAYS_OFF,
        "final",
        files=LISTS_PUT,
        equal=["final(a,stowed)", "final(c,attached)"],
    )


def test_without_stays_off_it_goes_back() -> None:
    facts = SCRIPTS + STAYS_OFF.replace("stays_off(a). ", "")
    found = task_atoms(facts, "seq", files=LISTS_PUT)
    assert found is not None and "seq(a,4,3,attach)" in found


def test_restore_leaves_a_unit_that_stays_off_as_it_is() -> None:
    facts = unit("a", status="loose") + plain("a") + "stays_off(a).\n"
    files = ("dismantle.lp", "restore.lp", "lists.lp")
    expect_atoms(facts, "out_of_place", "seq", files=files, equal=[])
    facts = unit("a", status="loose") + plain("a")
    expect_atoms(
        facts,
        "out_of_place",
        "seq",
        files=files,
        equal=["out_of_place(a)", "seq(a,2,2,stow)", "seq(a,3,3,unstow)", "seq(a,4,3,attach)"],
    )


def test_a_part_s_own_durations_win_verb_first() -> None:
    facts = (
        SCRIPTS
        + unit("c")
        + plain("c")
        + 'goal(1,"adjust-in"). target(1,c). may_act(c,r,1). arm(r,1). part_bare(c).'
        + ' bare_tool(r,g). tool_rack(k). verb_duration("tighten",7).\n'
    )
    dur = ("resources.lp", "durations.lp")
    files = (*SITES, *dur)
    expect_atoms(
        facts, "dur", files=files, equal=["dur(act(c,1),7)", "dur(acq(g),1)", "dur(rel(g),1)"]
    )
    expect_atoms(
        facts + "part_kind_duration(c,act,4).\n",
        "dur",
        files=files,
        equal=["dur(act(c,1),4)", "dur(acq(g),1)", "dur(rel(g),1)"],
    )
    expect_atoms(
        facts + 'part_kind_duration(c,act,4). part_verb_duration(c,"tighten",2).\n',
        "dur",
        files=files,
        equal=["dur(act(c,1),2)", "dur(acq(g),1)", "dur(rel(g),1)"],
    )


INSPECT = (
    'script_step("test",1,inspect,target). goal(1,"test"). target(1,c).\n'
    + unit("c")
    + plain("c")
    + 'table(c,inspect,"test",tested). connects(c,k). init_plugged(c,k). unit(k).'
    + ' init_status(k,attached). unplug_verb(c,"u"). plug_verb(c,"p").\n'
)


def test_an_inspect_of_an_untouched_part_needs_no_plug_or_unplug() -> None:
    expect_atoms(INSPECT, "step", "prec", files=LISTS_PUT, equal=["step(act(c,1))"])


def test_an_inspect_after_a_fix_follows_the_plugs_one_before_a_take_precedes_the_unplugs() -> None:
    facts = (
        'script_step("t",1,inspect,target). script_step("t",2,detach,target).'
        ' script_step("t",3,attach,target). script_step("t",4,inspect,target).'
        ' goal(1,"t"). target(1,c).\n'
        + unit("c")
        + plain("c")
        + 'table(c,inspect,"test",tested). connects(c,k). init_plugged(c,k).'
        ' unplug_verb(c,"u"). plug_verb(c,"p").\n'
    )
    expect_atoms(
        facts,
        "prec",
        files=LISTS_PUT,
        equal=[
            "prec(act(c,1),act(c,2))",
            "prec(act(c,2),act(c,3))",
            "prec(act(c,3),act(c,4))",
            "prec(act(c,1),unplug(c,k))",  # inspect.lp: the first inspect before the unplug
            "prec(unplug(c,k),act(c,2))",
            "prec(act(c,3),plug(c,k))",
            "prec(plug(c,k),act(c,4))",  # inspect.lp: the second inspect after the plug
        ],
    )


def test_an_inspect_before_a_take_of_a_part_unplugged_at_the_start_is_impossible() -> None:
    facts = (
        'script_step("t",1,inspect,target). script_step("t",2,remove,target).'
        ' script_step("t",3,stow,target). goal(1,"t"). target(1,c).\n'
        + unit("c")
        + plain("c")
        + 'table(c,inspect,"test",tested). connects(c,k).'
        ' unplug_verb(c,"u"). plug_verb(c,"p").\n'
    )
    expect_unsat(facts, files=LISTS_PUT)


# The checker, on hand-made changes of a valid plan


def _broken(small: Model, p: Plan) -> str:
    return format_violations(check_plan(small, p, start=None))


def test_the_small_plan_is_valid_and_leaves_the_rail_and_bolts_off(
    small: Model, small_plan: Plan
) -> None:
    assert check_plan(small, small_plan) == []
    acts = [(s.unit, s.action) for s in small_plan.steps if s.kind == "act"]
    assert ("rail", "stow") in acts and ("bolts", "detach") in acts
    assert not any(u in ("rail", "bolts") and a in ("attach", "unstow") for u, a in acts)
    assert ("panel", "attach") in acts  # put-back true: the panel goes back
    test = next(s for s in small_plan.steps if s.action == "inspect")
    plug = next(s for s in small_plan.steps if s.kind == "plug")
    assert test.unit == "new-box" and plug.end <= test.start and test.end - test.start == 2
    bolts = next(s for s in small_plan.steps if s.unit == "bolts")
    assert bolts.end - bolts.start == 3


def test_putting_back_a_unit_that_stays_off_is_no_job(small: Model, small_plan: Plan) -> None:
    last = small_plan.makespan
    extra = [
        Step(
            last,
            last + 1,
            "a1",
            "act",
            "bag",
            "(UNPACK RAIL)",
            unit="rail",
            action="unstow",
            verb="unbolt",
        ),
    ]
    model = replace(
        small,
        units={
            **small.units,
            "rail": replace(
                small.units["rail"],
                actions={
                    **small.units["rail"].actions,
                    "unstow": small.units["rail"].actions["stow"],
                },
            ),
        },
    )
    broken = replace(small_plan, steps=[*small_plan.steps, *extra], makespan=last + 1)
    found = format_violations(check_plan(model, broken))
    assert "R10" in found and "is no job of the goals" in found


def test_a_part_s_own_duration_is_the_length_of_its_steps(small: Model, small_plan: Plan) -> None:
    steps = list(small_plan.steps)
    i = next(i for i, s in enumerate(steps) if s.unit == "bolts")
    steps[i] = replace(steps[i], end=steps[i].start + 1)
    found = _broken(small, replace(small_plan, steps=steps))
    assert "lasts 1 tick, not the model's 3" in found


def test_an_inspect_before_its_plug_is_an_r8_violation(small: Model, small_plan: Plan) -> None:
    steps = list(small_plan.steps)
    test = next(i for i, s in enumerate(steps) if s.action == "inspect")
    plug = next(i for i, s in enumerate(steps) if s.kind == "plug")
    # swap their times: the test now runs before the new box is plugged in
    a, b = steps[plug], steps[test]
    steps[plug] = replace(a, start=b.end - (a.end - a.start), end=b.end)
    steps[test] = replace(b, start=a.start, end=a.start + (b.end - b.start))
    found = _broken(small, replace(small_plan, steps=sorted(steps, key=lambda s: (s.start, s.arm))))
    assert "inspects new-box while it is unplugged at bus" in found


# Solves: plans checked, the bound never above the proven optimum


@pytest.mark.parametrize("serial", [False, True])
def test_small_solves_optimally_with_a_valid_bound(small: Model, serial: bool) -> None:
    result = plan(small, [GOAL], SolveOptions(serial=serial, time_limit=60))
    assert result.plan is not None and result.status is Status.OPTIMAL
    assert check_plan(small, result.plan, serial=serial) == []
    assert result.quick_makespan >= result.plan.makespan >= result.lower_bound


# The bundled model of the STIS repair


def test_the_stis_repair_plan_shows_the_order_of_2009() -> None:
    model = load_model(ROOT / "facts" / "hubble-sm4-stis.yaml")
    goals = [Goal("swap", "lvps-2", "new-lvps-2"), Goal("swap-and-test", "old-cover", "new-cover")]
    result = plan(model, goals, SolveOptions(time_limit=8))
    assert result.plan is not None
    assert check_plan(model, result.plan) == [], format_violations(check_plan(model, result.plan))
    assert result.plan.lower_bound is not None
    assert result.plan.lower_bound <= result.plan.makespan <= result.quick_makespan
    acts = [s for s in result.plan.steps if s.kind == "act"]

    def end(unit: str, action: str) -> int:
        return next(s.end for s in acts if s.unit == unit and s.action == action)

    def begin(unit: str, action: str) -> int:
        return next(s.start for s in acts if s.unit == unit and s.action == action)

    fasteners = [f"fasteners-{i}" for i in range(1, 8)]
    # the plate goes on once the handrail and the clamp are off (each then goes into the bag)
    off = max(end("handrail", "detach"), end("clamp", "detach"))
    assert begin("capture-plate", "detach") >= off
    assert begin("handrail", "stow") >= end("handrail", "detach")
    assert all(begin(f, "detach") >= end("capture-plate", "detach") for f in fasteners)
    last_fastener = max(end(f, "detach") for f in fasteners)
    assert all(begin(w, "detach") >= last_fastener for w in ("wires-1", "wires-2"))
    assert begin("old-cover", "remove") >= max(end(w, "detach") for w in ("wires-1", "wires-2"))
    assert begin("lvps-2", "remove") >= end("old-cover", "remove")
    assert begin("new-lvps-2", "replace") >= end("lvps-2", "remove")
    assert begin("new-cover", "replace") >= end("new-lvps-2", "replace")
    assert begin("new-cover", "inspect") >= end("new-cover", "replace")  # tested once closed
    # nothing that stayed off in 2009 goes back
    stayed_off = [
        "handrail",
        "clamp",
        "capture-plate",
        *fasteners,
        "wires-1",
        "wires-2",
        "old-cover",
    ]
    assert not [
        s for s in acts if s.unit in stayed_off and s.action in ("unstow", "attach", "replace")
    ]


def test_the_structure_graph_marks_the_units_that_stay_off(small: Model) -> None:
    svg = structure_svg(small, ["box"])
    assert svg.count("stays-off") == 2  # the rail and the bolts, nothing else
    assert 'class="unit dismantle stays-off"' in svg
    assert "stays off once dismantled (put-back: false)" in svg
    assert "stays-off" not in structure_svg(load_model(ROOT / "facts" / "laser-station.yaml"))


def test_the_pddl_export_carries_a_part_s_own_durations(small: Model) -> None:
    task = pddl_task(small, [GOAL], time_scale=1)
    assert ":duration (= ?duration 3)" in domain_text(task)  # the bolts' back-out
    bolts = [j for j in task.graph.jobs.values() if j.part == "bolts"]
    assert [j.duration for j in bolts] == [3]
    assert not [j for j in task.graph.jobs.values() if j.part == "rail" and j.action == "unstow"]


def test_a_stuck_cover_drops_the_goals_and_leaves_what_stays_off_as_it_is() -> None:
    model = load_model(ROOT / "facts" / "hubble-sm4-stis.yaml")
    goals = [Goal("swap", "lvps-2", "new-lvps-2"), Goal("swap-and-test", "old-cover", "new-cover")]
    whole = plan(model, goals, SolveOptions(time_limit=8)).plan
    cut = next(s.end for s in whole.steps if s.unit == "wires-2")  # the last wires are cut
    result = replan(model, whole, cut, Faults(stuck=("old-cover",)), SolveOptions(time_limit=20))
    assert result.plan is not None and len(result.plan.dropped) == 2
    assert check_plan(model, result.plan) == [], format_violations(check_plan(model, result.plan))
    # nothing is put back: the handrail, clamp, plate, fasteners and wires stay off
    assert not [s for s in result.plan.steps if s.start >= cut and s.kind != "move"]


@pytest.mark.parametrize("serial", [False, True])
def test_the_quick_plans_of_real_jobs_are_valid(small: Model, serial: bool) -> None:
    stis = load_model(ROOT / "facts" / "hubble-sm4-stis.yaml")
    goals = [Goal("swap", "lvps-2", "new-lvps-2"), Goal("swap-and-test", "old-cover", "new-cover")]
    for model, these in ((small, [GOAL]), (stis, goals)):
        quick = quick_plan(model, these, serial=serial)
        assert check_plan(model, quick, serial=serial) == []


def test_the_web_page_s_menus_say_what_stays_off_and_what_is_held() -> None:
    stis = load_model(ROOT / "facts" / "hubble-sm4-stis.yaml")
    menus = model_menus(stis)
    units = {u["name"]: u for u in menus["units"]}
    assert units["handrail"]["stays_off"] and not units["lvps-2"]["stays_off"]
    assert menus["storage"] == {} and "(stays off)" in menus["listing"]
    offered = {s["script"]: s for s in units["old-cover"]["scripts"]}
    assert offered["swap-and-test"]["ok"] and offered["swap-and-test"]["spares"] == ["new-cover"]


def test_explain_names_a_part_that_stays_off_in_a_full_bag() -> None:
    # the rail stays in the one-place bag for good, so the old box can never go in
    model = model_from_text(SMALL + "storage: {bag: 1}\n")
    found = [c.text for c in conflicts(model, [GOAL], time_limit=60)]
    assert "bag holds at most 1 part at once (storage.bag)" in found
    assert "rail stays off once dismantled (put-back: false) (units.rail.put-back)" in found
    with pytest.raises(NoPlanError) as info:
        plan(model, [GOAL], SolveOptions(time_limit=60))
    assert info.value.proven


def test_a_restore_puts_back_what_goes_back_and_leaves_what_stays_off(
    small: Model, small_plan: Plan
) -> None:
    opened = next(s.end for s in small_plan.steps if s.unit == "panel" and s.action == "detach")
    result = replan(small, small_plan, opened, Faults(stuck=("box",)), SolveOptions(time_limit=30))
    assert result.plan is not None and len(result.plan.dropped) == 1
    assert check_plan(small, result.plan) == [], format_violations(check_plan(small, result.plan))
    after = [(s.unit, s.action) for s in result.plan.steps if s.start >= opened and s.kind == "act"]
    assert after == [("panel", "attach")]  # the rail stays bagged, the bolts stay out


def test_a_script_that_inspects_a_part_without_the_entry_is_refused() -> None:
    model = model_from_text(
        SMALL.replace("      inspect: [test, tested]\n", "").replace("{test: 2}", "{pull: 2}")
    )
    with pytest.raises(ModelError) as info:
        plan(model, [GOAL])
    assert "script swap-and-test needs inspect on new-box, which its action table lacks" in str(
        info.value
    )


def test_put_back_may_be_quoted() -> None:
    quoted = model_from_text(SMALL.replace("put-back: false", "put-back: 'false'", 1))
    assert not quoted.units["rail"].put_back

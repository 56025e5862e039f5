"""The task encodings (dismantle, lists, sites, access, resources), each on tiny facts.

Each test grounds one file, or the shortest stack of files it reads from, on
hand-written facts and compares the atoms it defines with a literal sorted
list. Hand-written names are constants (`a`, `rack`); verbs and script names
are strings, as `rplanes.ground.facts` writes them.
"""

from __future__ import annotations

from pathlib import Path

from asp_util import expect_atoms, expect_unsat, solve_one, task_atoms

from rplanes.ground.encodings import TASK_FILES
from rplanes.ground.facts import build_facts
from rplanes.load.loader import load_model
from rplanes.model import Goal

DISMANTLE = ("dismantle.lp",)
LISTS = (*DISMANTLE, "lists.lp")
SITES = (*LISTS, "sites.lp")
ACCESS = (*SITES, "access.lp")
RESOURCES = ("resources.lp",)

SCRIPTS = """
script_step("stow",1,remove,target). script_step("stow",2,stow,target).
script_step("swap",1,remove,target). script_step("swap",2,stow,target).
script_step("swap",3,unstow,replacement). script_step("swap",4,replace,replacement).
script_step("adjust-in",1,adjust_in,target).
"""


def unit(
    name: str,
    dismantle: tuple[str, ...] = ("detach", "stow"),
    reassemble: tuple[str, ...] = ("unstow", "attach"),
    status: str = "attached",
) -> str:
    """Return the facts of a unit with its dismantle and reassemble lists and start status."""
    lines = [f"unit({name}). init_status({name},{status})."]
    lines += [f"dismantle_step({name},{i},{c})." for i, c in enumerate(dismantle, 1)]
    lines += [f"reassemble_step({name},{i},{c})." for i, c in enumerate(reassemble, 1)]
    return "\n".join(lines) + "\n"


def spare(name: str, status: str = "stowed", stored: str = "rack") -> str:
    """Return the facts of a spare, stored at `stored` when its status is stowed."""
    text = f"spare({name}). init_status({name},{status}).\n"
    return text + (f"init_stored({name},{stored}).\n" if status == "stowed" else "")


def table(name: str, **entries: tuple[str, str]) -> str:
    """Return the table/4 facts of a part: abstract action = (verb, location or state)."""
    return "".join(f'table({name},{c},"{v}",{w}).\n' for c, (v, w) in entries.items())


# dismantle.lp


def test_before_is_the_transitive_closure_of_a_chain() -> None:
    facts = "comes_before(a,b). comes_before(b,c). target(1,c)."
    expect_atoms(
        facts,
        "before",
        "needed",
        "blocker",
        files=DISMANTLE,
        equal=[
            "before(a,b)",
            "before(a,c)",
            "before(b,c)",
            "blocker(a)",
            "blocker(b)",
            "needed(1,a)",
            "needed(1,b)",
        ],
    )


def test_diamond_gives_each_unit_once_and_goals_their_own_sets() -> None:
    facts = """
    comes_before(a,b). comes_before(a,c). comes_before(b,d). comes_before(c,d).
    target(1,d). target(2,b).
    """
    expect_atoms(
        facts,
        "before",
        "needed",
        "blocker",
        files=DISMANTLE,
        equal=[
            "before(a,b)",
            "before(a,c)",
            "before(a,d)",
            "before(b,d)",
            "before(c,d)",
            "blocker(a)",
            "blocker(b)",
            "blocker(c)",
            "needed(1,a)",
            "needed(1,b)",
            "needed(1,c)",
            "needed(2,a)",
        ],
    )


def test_a_target_nothing_comes_before_has_an_empty_dismantle_set() -> None:
    facts = "comes_before(a,b). target(1,a)."
    expect_atoms(facts, "needed", "blocker", files=DISMANTLE, equal=[])


LASER = load_model(Path(__file__).resolve().parent.parent / "facts" / "laser-station.yaml")


def _expect_laser_needed(goal: Goal, equal: list[str]) -> None:
    expect_atoms(build_facts(LASER, [goal]), "needed", files=DISMANTLE, equal=equal)


def test_laser_station_stow_radar_rt_cable_dismantles_screws_door_and_blanket() -> None:
    _expect_laser_needed(
        Goal("stow", "radar-rt-cable"),
        equal=[
            'needed(1,"blanket")',
            'needed(1,"door1")',
            'needed(1,"screw1")',
            'needed(1,"screw2")',
        ],
    )


def test_laser_station_comm_antenna_dismantles_all_but_the_two_antennas() -> None:
    # By hand from facts/laser-station.yaml (comes-after read as the inverse):
    # comm-antenna <- comm-antenna-cable, comm-receiver-transmitter;
    # comm-antenna-cable <- radar-power-cable;
    # comm-receiver-transmitter <- radar-antenna-cable, radar-power-cable,
    #   radar-rt-cable, radar-receiver-transmitter, comm-antenna-cable;
    # radar-receiver-transmitter <- radar-antenna-cable, radar-power-cable,
    #   radar-rt-cable, blanket;
    # radar-power-cable <- blanket, radar-antenna-cable, radar-rt-cable;
    # radar-antenna-cable, radar-rt-cable <- blanket <- door1 <- screw1, screw2.
    # radar-antenna comes after the receiver-transmitters, before nothing.
    _expect_laser_needed(
        Goal("adjust-in", "comm-antenna"),
        equal=[
            'needed(1,"blanket")',
            'needed(1,"comm-antenna-cable")',
            'needed(1,"comm-receiver-transmitter")',
            'needed(1,"door1")',
            'needed(1,"radar-antenna-cable")',
            'needed(1,"radar-power-cable")',
            'needed(1,"radar-receiver-transmitter")',
            'needed(1,"radar-rt-cable")',
            'needed(1,"screw1")',
            'needed(1,"screw2")',
        ],
    )


def test_laser_station_units_outside_the_dismantle_set_get_no_step() -> None:
    facts = build_facts(LASER, [Goal("stow", "radar-rt-cable")])
    answer = solve_one(TASK_FILES, facts)
    assert answer is not None
    parts = sorted({x.string for _, x in answer.args("step_part")})
    # the cable's unplugs at the two receiver-transmitters are the cable's own steps
    assert parts == ["blanket", "door1", "radar-rt-cable", "screw1", "screw2"]
    untouched = set(LASER.units) - set(parts)
    assert untouched == {
        "comm-antenna",
        "comm-antenna-cable",
        "comm-receiver-transmitter",
        "radar-antenna",
        "radar-antenna-cable",
        "radar-power-cable",
        "radar-receiver-transmitter",
    }
    # nor any list: no job at all, not even one a plan could skip
    assert sorted(x.string for (x,) in answer.args("involved")) == parts


# lists.lp


def _expect_lists(facts: str, *names: str, equal: list[str]) -> None:
    expect_atoms(SCRIPTS + facts, *names, files=LISTS, equal=equal)


def _expect_lists_unsat(facts: str) -> None:
    expect_unsat(SCRIPTS + facts, files=LISTS)


def test_blocker_is_dismantled_then_reassembled_and_carried_in_each_list() -> None:
    facts = unit("a") + unit("b") + 'comes_before(a,b). goal(1,"adjust-in"). target(1,b).'
    _expect_lists(
        facts,
        "seq",
        "carry",
        "taken_out",
        "final",
        equal=[
            "carry(act(a,1),act(a,2))",
            "carry(act(a,3),act(a,4))",
            "final(a,attached)",
            "final(b,attached)",
            "seq(a,1,2,detach)",
            "seq(a,2,2,stow)",
            "seq(a,3,3,unstow)",
            "seq(a,4,3,attach)",
            "seq(b,1,1,adjust_in)",
        ],
    )


def test_stow_target_that_blocks_another_goal_does_its_script_only() -> None:
    facts = (
        unit("b")
        + unit("c")
        + 'comes_before(b,c). goal(1,"stow"). target(1,b). goal(2,"adjust-in"). target(2,c).'
    )
    _expect_lists(
        facts,
        "seq",
        "carry",
        "taken_out",
        "final",
        "blocker",
        equal=[
            "blocker(b)",
            "carry(act(b,1),act(b,2))",
            "final(b,stowed)",
            "final(c,attached)",
            "seq(b,1,1,remove)",
            "seq(b,2,1,stow)",
            "seq(c,1,1,adjust_in)",
            "taken_out(b)",
        ],
    )


def test_swap_gives_target_and_replacement_their_script_steps() -> None:
    facts = unit("b") + spare("n") + 'goal(1,"swap"). target(1,b). replacement(1,n).'
    _expect_lists(
        facts,
        "seq",
        "carry",
        "taken_out",
        "final",
        equal=[
            "carry(act(b,1),act(b,2))",
            "carry(act(n,1),act(n,2))",
            "final(b,stowed)",
            "final(n,attached)",
            "seq(b,1,1,remove)",
            "seq(b,2,1,stow)",
            "seq(n,1,1,unstow)",
            "seq(n,2,1,replace)",
            "taken_out(b)",
        ],
    )


def test_adjust_target_that_blocks_another_goal_adjusts_first_then_dismantles() -> None:
    facts = (
        unit("a")
        + unit("c")
        + 'comes_before(a,c). goal(1,"adjust-in"). target(1,a). goal(2,"adjust-in"). target(2,c).'
    )
    _expect_lists(
        facts,
        "seq",
        "carry",
        "taken_out",
        equal=[
            "carry(act(a,2),act(a,3))",
            "carry(act(a,4),act(a,5))",
            "seq(a,1,1,adjust_in)",
            "seq(a,2,2,detach)",
            "seq(a,3,2,stow)",
            "seq(a,4,3,unstow)",
            "seq(a,5,3,attach)",
            "seq(c,1,1,adjust_in)",
        ],
    )


def test_door_swings_open_in_one_list_and_shut_in_the_other_so_is_not_carried() -> None:
    facts = (
        unit("d", ("detach",), ("attach",))
        + unit("c")
        + 'comes_before(d,c). goal(1,"adjust-in"). target(1,c).'
    )
    _expect_lists(
        facts,
        "seq",
        "carry",
        equal=[
            "seq(c,1,1,adjust_in)",
            "seq(d,1,2,detach)",
            "seq(d,2,3,attach)",
        ],
    )


GOAL_BEHIND_A = """
unit(c). init_status(c,attached). comes_before(a,c). goal(1,"adjust-in"). target(1,c).
"""


def test_lists_in_the_right_statuses_are_satisfiable() -> None:
    _expect_lists(
        unit("a") + GOAL_BEHIND_A,
        "seq",
        equal=[
            "seq(a,1,2,detach)",
            "seq(a,2,2,stow)",
            "seq(a,3,3,unstow)",
            "seq(a,4,3,attach)",
            "seq(c,1,1,adjust_in)",
        ],
    )


def test_action_in_the_wrong_status_is_unsatisfiable() -> None:
    # stow needs the unit loose, but it is still attached
    _expect_lists_unsat(unit("a", ("stow", "detach")) + GOAL_BEHIND_A)


def test_dismantled_unit_left_loose_is_unsatisfiable() -> None:
    _expect_lists_unsat(unit("a", reassemble=("unstow",)) + GOAL_BEHIND_A)


def test_unit_taken_off_twice_is_unsatisfiable() -> None:
    # every status is right, but the unit comes off (and goes back) twice
    twice = unit("a", ("detach", "attach"), ("detach", "attach"))
    _expect_lists_unsat(twice + GOAL_BEHIND_A)


def test_mid_work_loose_unit_resumes_at_its_first_action_that_needs_loose() -> None:
    facts = unit("a", status="loose") + GOAL_BEHIND_A
    _expect_lists(
        facts,
        "resume",
        "seq",
        "state",
        "carry",
        equal=[
            "carry(act(a,3),act(a,4))",
            "resume(a,2)",
            "resume(c,1)",
            "seq(a,2,2,stow)",
            "seq(a,3,3,unstow)",
            "seq(a,4,3,attach)",
            "seq(c,1,1,adjust_in)",
            "state(a,1,loose)",
            "state(a,2,stowed)",
            "state(a,3,loose)",
            "state(a,4,attached)",
            "state(c,0,attached)",
            "state(c,1,attached)",
        ],
    )


def test_mid_work_spare_already_out_of_storage_resumes_at_its_replace() -> None:
    facts = (
        unit("b") + spare("n", status="loose") + 'goal(1,"swap"). target(1,b). replacement(1,n).'
    )
    # the unstow is done, so the replace is no longer carried from it
    _expect_lists(
        facts,
        "seq",
        "carry",
        "resume",
        equal=[
            "carry(act(b,1),act(b,2))",
            "resume(b,1)",
            "resume(n,2)",
            "seq(b,1,1,remove)",
            "seq(b,2,1,stow)",
            "seq(n,2,1,replace)",
        ],
    )


# sites.lp

SITE_FACTS = (
    SCRIPTS
    + unit("a")
    + table(
        "a",
        detach=("unscrew", "outset"),
        stow=("slide-in", "bin"),
        unstow=("slide-out", "freespace"),
        attach=("screw", "inset"),
    )
    + unit("b")
    + table("b", remove=("pull", "outset"), stow=("slide-in", "bin"))
    + spare("n", stored="rack")
    + table("n", unstow=("slide-out", "freespace"), replace=("push", "inset"))
    + unit("c")
    + table("c", adjust_in=("tighten", "inset"))
    + """
comes_before(a,b). comes_before(a,c).
goal(1,"swap"). target(1,b). replacement(1,n).
goal(2,"adjust-in"). target(2,c).
"""
)


def _sites(facts: str, *names: str) -> list[str] | None:
    return task_atoms(facts, *names, files=SITES)


def _expect_sites(facts: str, *names: str, equal: list[str]) -> None:
    expect_atoms(facts, *names, files=SITES, equal=equal)


def _expect_sites_unsat(facts: str) -> None:
    expect_unsat(facts, files=SITES)


def test_where_each_kind_of_action_happens() -> None:
    _expect_sites(
        SITE_FACTS,
        "where",
        equal=[
            "where(act(a,1),a)",  # detach at the unit's place
            "where(act(a,2),bin)",  # stow at its stow location
            "where(act(a,3),bin)",  # unstow where it was stowed
            "where(act(a,4),a)",  # attach at the unit's place
            "where(act(b,1),b)",  # remove at the unit's place
            "where(act(b,2),bin)",
            "where(act(c,1),c)",  # adjust at the unit's place
            "where(act(n,1),rack)",  # unstow of a spare from its storage
            "where(act(n,2),b)",  # replacement at its target's place
        ],
    )


def test_acts_have_their_table_verbs_and_one_precedence_per_pair_in_a_list() -> None:
    _expect_sites(
        SITE_FACTS,
        "step_verb",
        "prec",
        equal=[
            "prec(act(a,1),act(a,2))",
            "prec(act(a,2),act(a,3))",
            "prec(act(a,3),act(a,4))",
            "prec(act(b,1),act(b,2))",
            "prec(act(n,1),act(n,2))",
            'step_verb(act(a,1),"unscrew")',
            'step_verb(act(a,2),"slide-in")',
            'step_verb(act(a,3),"slide-out")',
            'step_verb(act(a,4),"screw")',
            'step_verb(act(b,1),"pull")',
            'step_verb(act(b,2),"slide-in")',
            'step_verb(act(c,1),"tighten")',
            'step_verb(act(n,1),"slide-out")',
            'step_verb(act(n,2),"push")',
        ],
    )


def test_touches_are_the_acts_at_a_part_place_and_off_on_its_unfix_and_fix() -> None:
    _expect_sites(
        SITE_FACTS,
        "touch",
        "off",
        "on",
        equal=[
            "off(a,act(a,1))",
            "off(b,act(b,1))",
            "on(a,act(a,4))",
            "on(n,act(n,2))",
            "touch(act(a,1),a)",
            "touch(act(a,4),a)",
            "touch(act(b,1),b)",
            "touch(act(c,1),c)",
            "touch(act(n,2),n)",  # stow and unstow touch nothing
        ],
    )


def test_step_with_no_place_is_unsatisfiable() -> None:
    # a stowed spare with no storage place: its unstow has nowhere to happen
    spare_n = 'unit(b). init_status(b,attached). goal(1,"swap"). target(1,b). replacement(1,n).\n'
    spare_n += table("b", remove=("pull", "outset"), stow=("slide-in", "bin"))
    spare_n += table("n", unstow=("slide-out", "freespace"), replace=("push", "inset"))
    _expect_sites(
        SCRIPTS + spare_n + spare("n"),
        "where",
        equal=[
            "where(act(b,1),b)",
            "where(act(b,2),bin)",
            "where(act(n,1),rack)",
            "where(act(n,2),b)",
        ],
    )
    _expect_sites_unsat(SCRIPTS + spare_n + "spare(n). init_status(n,stowed).\n")


def test_step_with_no_verb_is_unsatisfiable() -> None:
    # c's table has no entry for its script's adjust-in
    adjust_c = SCRIPTS + 'unit(c). init_status(c,attached). goal(1,"adjust-in"). target(1,c).\n'
    _expect_sites(
        adjust_c + table("c", adjust_in=("tighten", "inset")), "where", equal=["where(act(c,1),c)"]
    )
    _expect_sites_unsat(adjust_c + table("c", adjust_out=("loosen", "outset")))


def test_mid_work_stowed_unit_is_unstowed_where_the_start_state_stored_it() -> None:
    facts = (
        SCRIPTS
        + unit("a", status="stowed")
        + "init_stored(a,shelf).\n"
        + table("a", detach=("unscrew", "outset"), stow=("slide-in", "bin"))
        + table("a", unstow=("slide-out", "freespace"), attach=("screw", "inset"))
        + GOAL_BEHIND_A
        + table("c", adjust_in=("tighten", "inset"))
    )
    _expect_sites(
        facts,
        "where",
        equal=[
            "where(act(a,3),shelf)",
            "where(act(a,4),a)",
            "where(act(c,1),c)",
        ],
    )


CABLE_TABLE = {
    "detach": ("detach", "freespace"),
    "remove": ("detach", "freespace"),
    "stow": ("fold", "bin"),
    "unstow": ("unfold", "freespace"),
    "attach": ("route", "inset"),
    "replace": ("route", "inset"),
    "adjust_in": ("tug", "inset"),
}


def cable(name: str, plugged: tuple[str, ...] = ("k1", "k2"), unit_: bool = True) -> str:
    """Return the facts of a cable unit (or, with `unit_` False, its table and verbs only)."""
    text = unit(name) if unit_ else ""
    text += table(name, **CABLE_TABLE)
    if unit_:
        text += f"connects({name},k1). connects({name},k2).\n"
        text += "".join(f"init_plugged({name},{k}).\n" for k in plugged)
    verbs = {"c": ('"unplug"', '"plug-in"'), "n": ('"unclip"', '"clip-in"')}[name]
    return text + f"unplug_verb({name},{verbs[0]}). plug_verb({name},{verbs[1]}).\n"


BEHIND_C = (
    'unit(d). init_status(d,attached). comes_before(c,d). goal(1,"adjust-in"). target(1,d).\n'
    + table("d", adjust_in=("tighten", "inset"))
)
WIRES = ("step", "step_kind", "step_verb", "where", "prec")


def _wires(facts: str) -> list[str]:
    atoms = _sites(SCRIPTS + facts, *WIRES)
    assert atoms is not None
    # only the connection steps and the precedences that involve them
    return [a for a in atoms if "plug(" in a]


def test_dismantled_cable_is_unplugged_before_it_comes_off_and_plugged_after_it_is_back() -> None:
    assert _wires(cable("c") + BEHIND_C) == [
        "prec(act(c,4),plug(c,k1))",
        "prec(act(c,4),plug(c,k2))",
        "prec(unplug(c,k1),act(c,1))",
        "prec(unplug(c,k2),act(c,1))",
        "step(plug(c,k1))",
        "step(plug(c,k2))",
        "step(unplug(c,k1))",
        "step(unplug(c,k2))",
        "step_kind(plug(c,k1),plug)",
        "step_kind(plug(c,k2),plug)",
        "step_kind(unplug(c,k1),unplug)",
        "step_kind(unplug(c,k2),unplug)",
        'step_verb(plug(c,k1),"plug-in")',
        'step_verb(plug(c,k2),"plug-in")',
        'step_verb(unplug(c,k1),"unplug")',
        'step_verb(unplug(c,k2),"unplug")',
        "where(plug(c,k1),k1)",
        "where(plug(c,k2),k2)",
        "where(unplug(c,k1),k1)",
        "where(unplug(c,k2),k2)",
    ]


def test_swapped_cable_is_unplugged_and_its_replacement_plugged_in_with_its_own_verb() -> None:
    facts = cable("c") + spare("n") + cable("n", unit_=False)
    facts += 'goal(1,"swap"). target(1,c). replacement(1,n).\n'
    assert _wires(facts) == [
        "prec(act(n,2),plug(n,k1))",
        "prec(act(n,2),plug(n,k2))",
        "prec(unplug(c,k1),act(c,1))",
        "prec(unplug(c,k2),act(c,1))",
        "step(plug(n,k1))",
        "step(plug(n,k2))",
        "step(unplug(c,k1))",
        "step(unplug(c,k2))",
        "step_kind(plug(n,k1),plug)",
        "step_kind(plug(n,k2),plug)",
        "step_kind(unplug(c,k1),unplug)",
        "step_kind(unplug(c,k2),unplug)",
        'step_verb(plug(n,k1),"clip-in")',
        'step_verb(plug(n,k2),"clip-in")',
        'step_verb(unplug(c,k1),"unplug")',
        'step_verb(unplug(c,k2),"unplug")',
        "where(plug(n,k1),k1)",
        "where(plug(n,k2),k2)",
        "where(unplug(c,k1),k1)",
        "where(unplug(c,k2),k2)",
    ]


def test_mid_work_cable_is_unplugged_only_where_it_still_is_and_plugged_everywhere() -> None:
    steps = [a for a in _wires(cable("c", plugged=("k1",)) + BEHIND_C) if a.startswith("step(")]
    assert steps == ["step(plug(c,k1))", "step(plug(c,k2))", "step(unplug(c,k1))"]


def test_cable_that_stays_on_is_plugged_only_where_it_was_not() -> None:
    facts = cable("c", plugged=("k1",)) + 'goal(1,"adjust-in"). target(1,c).\n'
    steps = [a for a in _wires(facts) if a.startswith("step(")]
    assert steps == ["step(plug(c,k2))"]


def test_cable_that_stays_on_and_plugged_has_no_connection_step() -> None:
    assert _wires(cable("c") + 'goal(1,"adjust-in"). target(1,c).\n') == []


# access.lp


def _access_prec(facts: str) -> list[str] | None:
    """Return the precedences access.lp adds to those of the lists and connections."""
    with_access = task_atoms(SCRIPTS + facts, "prec", files=ACCESS)
    without = task_atoms(SCRIPTS + facts, "prec", files=SITES)
    if with_access is None:
        return None
    assert without is not None
    assert set(without) <= set(with_access)
    return [a for a in with_access if a not in without]


PLAIN = table(
    "x",
    detach=("undo", "outset"),
    remove=("undo", "outset"),
    stow=("slide-in", "bin"),
    unstow=("slide-out", "freespace"),
    attach=("do", "inset"),
    replace=("do", "inset"),
    adjust_in=("tighten", "inset"),
)


def plain(*names: str) -> str:
    """Return the table of a plain part (every abstract action) for each name."""
    return "".join(PLAIN.replace("table(x,", f"table({n},") for n in names)


CHAIN = (
    unit("a")
    + unit("b")
    + unit("c")
    + plain("a", "b", "c")
    + 'comes_before(a,b). comes_before(b,c). goal(1,"adjust-in"). target(1,c).\n'
)


def test_guards_are_everything_before_a_part() -> None:
    expect_atoms(
        SCRIPTS + CHAIN,
        "guards",
        files=ACCESS,
        equal=[
            "guards(a,b)",
            "guards(a,c)",
            "guards(b,c)",
        ],
    )


def test_touch_waits_for_each_guard_to_come_off_and_ends_before_it_goes_back() -> None:
    assert _access_prec(CHAIN) == [
        "prec(act(a,1),act(b,1))",  # b's detach after a's detach
        "prec(act(a,1),act(b,4))",  # b's attach after a's detach
        "prec(act(a,1),act(c,1))",  # the adjust after both detaches
        "prec(act(b,1),act(a,4))",  # a's attach after b's detach
        "prec(act(b,1),act(c,1))",
        "prec(act(b,4),act(a,4))",  # a's attach after b's attach
        "prec(act(c,1),act(a,4))",  # both attaches after the adjust
        "prec(act(c,1),act(b,4))",
    ]


SWAP_BEHIND_A = (
    unit("a")
    + unit("b")
    + unit("z")
    + spare("n")
    + plain("a", "b", "n")
    + 'comes_before(a,b). comes_before(b,z). goal(1,"swap"). target(1,b). replacement(1,n).\n'
)


def test_replacement_is_guarded_by_its_target_and_guards_what_the_target_did() -> None:
    expect_atoms(
        SCRIPTS + SWAP_BEHIND_A,
        "guards",
        files=ACCESS,
        equal=[
            "guards(a,b)",
            "guards(a,n)",  # what guards the target
            "guards(a,z)",
            "guards(b,n)",  # the target itself
            "guards(b,z)",
            "guards(n,z)",  # what the target guarded
        ],
    )


def test_replacement_goes_in_after_its_target_and_guards_are_off() -> None:
    assert _access_prec(SWAP_BEHIND_A) == [
        "prec(act(a,1),act(b,1))",
        "prec(act(a,1),act(n,2))",  # replace after a's detach
        "prec(act(b,1),act(a,4))",
        "prec(act(b,1),act(n,2))",  # replace after the target's remove
        "prec(act(n,2),act(a,4))",  # a goes back after the replace
    ]


def test_guard_that_never_comes_off_is_unsatisfiable() -> None:
    stays = unit("a", ("adjust_in",), ()) + plain("a", "c")
    expect_atoms(
        SCRIPTS + stays + GOAL_BEHIND_A,
        "seq",
        files=SITES,
        equal=["seq(a,1,2,adjust_in)", "seq(c,1,1,adjust_in)"],
    )
    assert _access_prec(stays + GOAL_BEHIND_A) is None


def test_guard_loose_at_the_start_blocks_nothing_until_it_goes_back() -> None:
    loose = unit("a", status="loose") + plain("a", "c")
    assert _access_prec(loose + GOAL_BEHIND_A) == ["prec(act(c,1),act(a,4))"]


# resources.lp

ROBOT = """
arm(r,1). arm(l,2). bare_tool(r,n1). bare_tool(l,n2). tool(sd). tool_rack(rack).
"""
STEPS = """
kind_duration(act,3). kind_duration(move,2). kind_duration(release,2).
verb_duration("unscrew",2).
step(s1). step_part(s1,x). step_kind(s1,act). step_verb(s1,"unscrew"). where(s1,x).
step(s2). step_part(s2,x). step_kind(s2,act). step_verb(s2,"slide-in"). where(s2,bin).
step(s3). step_part(s3,y). step_kind(s3,unplug). step_verb(s3,"unplug"). where(s3,k).
part_tool(x,sd). may_act(x,r,1). may_act(x,l,2).
part_bare(y). may_act(y,l,1). may_act(y,r,2).
"""


def _expect_resources(facts: str, *names: str, equal: list[str], first_choice: int = 0) -> None:
    consts = {"first_choice": first_choice}
    expect_atoms(ROBOT + facts, *names, files=RESOURCES, consts=consts, equal=equal)


def _expect_resources_unsat(facts: str, first_choice: int = 0) -> None:
    expect_unsat(ROBOT + facts, files=RESOURCES, consts={"first_choice": first_choice})


def test_duration_by_verb_then_by_kind_then_one_tick() -> None:
    _expect_resources(
        STEPS,
        "dur",
        "move_ticks",
        equal=[
            "dur(acq(n1),1)",  # no duration for acquire: one tick
            "dur(acq(n2),1)",
            "dur(acq(sd),1)",
            "dur(rel(n1),2)",  # by kind
            "dur(rel(n2),2)",
            "dur(rel(sd),2)",
            "dur(s1,2)",  # the verb wins over the kind, even when shorter
            "dur(s2,3)",  # by kind
            "dur(s3,1)",  # no duration for unplug: one tick
            "move_ticks(2)",
        ],
    )


def test_jobs_are_the_steps_and_a_release_and_acquire_of_each_tool() -> None:
    _expect_resources(
        STEPS,
        "job",
        "place_of",
        equal=[
            "job(acq(n1))",
            "job(acq(n2))",
            "job(acq(sd))",
            "job(rel(n1))",
            "job(rel(n2))",
            "job(rel(sd))",
            "job(s1)",
            "job(s2)",
            "job(s3)",
            "place_of(acq(n1),rack)",
            "place_of(acq(n2),rack)",
            "place_of(acq(sd),rack)",
            "place_of(rel(n1),rack)",
            "place_of(rel(n2),rack)",
            "place_of(rel(sd),rack)",
            "place_of(s1,x)",
            "place_of(s2,bin)",
            "place_of(s3,k)",
        ],
    )


def test_a_bare_part_needs_each_arm_own_bare_tool() -> None:
    _expect_resources(
        STEPS,
        "needs",
        "can_take",
        equal=[
            "can_take(l,n2)",
            "can_take(l,sd)",
            "can_take(r,n1)",
            "can_take(r,sd)",
            "needs(s1,l,sd)",
            "needs(s1,r,sd)",
            "needs(s2,l,sd)",
            "needs(s2,r,sd)",
            "needs(s3,l,n2)",
            "needs(s3,r,n1)",
        ],
    )


def test_any_listed_arm_may_act_unless_first_choice() -> None:
    _expect_resources(
        STEPS,
        "allowed",
        "rank",
        equal=[
            "allowed(l,s1)",
            "allowed(l,s2)",
            "allowed(l,s3)",
            "allowed(r,s1)",
            "allowed(r,s2)",
            "allowed(r,s3)",
            "rank(l,s1,2)",
            "rank(l,s2,2)",
            "rank(l,s3,1)",
            "rank(r,s1,1)",
            "rank(r,s2,1)",
            "rank(r,s3,2)",
        ],
    )
    _expect_resources(
        STEPS,
        "allowed",
        first_choice=1,
        equal=[
            "allowed(l,s3)",
            "allowed(r,s1)",
            "allowed(r,s2)",
        ],
    )


# a part whose tool is the right arm's bare tool, with the left arm first
BOUND_TO_RIGHT = """
step(s4). step_part(s4,z). step_kind(s4,act). step_verb(s4,"turn"). where(s4,z).
part_tool(z,n1). may_act(z,l,1). may_act(z,r,2).
"""


def test_part_needing_one_arm_bare_tool_is_that_arm_job() -> None:
    _expect_resources(BOUND_TO_RIGHT, "allowed", "rank", equal=["allowed(r,s4)", "rank(r,s4,2)"])


def test_step_no_allowed_arm_can_do_is_unsatisfiable() -> None:
    # first choice leaves only the left arm, which can never hold null-tool-1
    _expect_resources_unsat(BOUND_TO_RIGHT, first_choice=1)

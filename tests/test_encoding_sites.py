"""asp/sites.lp on tiny facts: where each step happens, its verb, and the unplugs and plugs.

The tests ground the file, or the shortest stack of files it reads from, on
hand-written facts and state with clintest (tests/asp_util.py) the atoms it
defines as a literal set, or that there is no answer set.
"""

from __future__ import annotations

from asp_util import expect_atoms, expect_unsat, task_atoms
from task_facts import GOAL_BEHIND_A, SCRIPTS, SITES, spare, table, unit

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

"""The mid-work encodings (restore.lp, faults.lp, midwork.lp; lists.lp's init_after) on tiny facts.

Each test grounds the shortest stack of files the rule reads from on
hand-written facts and compares the atoms with a literal list, or expects
unsatisfiability.
"""

from __future__ import annotations

from asp_util import solve_one, task_atoms

LISTS = ("dismantle.lp", "restore.lp", "lists.lp")
SITES = (*LISTS, "sites.lp")
TASK = (*SITES, "access.lp", "resources.lp", "faults.lp")
SCHEDULE = (*TASK, "schedule.lp", "moves.lp", "tools.lp", "carrying.lp", "crowding.lp")
SCHEDULE += ("midwork.lp", "endstate.lp")

SCRIPTS = 'script_step("stow",1,remove,target). script_step("stow",2,stow,target).\n'


def unit(name: str, status: str = "attached") -> str:
    """Return a unit with the default lists [detach, stow] and [unstow, attach]."""
    return (
        f"unit({name}). init_status({name},{status}).\n"
        f"dismantle_step({name},1,detach). dismantle_step({name},2,stow).\n"
        f"reassemble_step({name},1,unstow). reassemble_step({name},2,attach).\n"
    )


# lists.lp: where a list resumes when the last action done is known


def test_a_loose_blocker_after_unstow_resumes_at_attach() -> None:
    facts = unit("a", "loose") + 'comes_before(a,b). unit(b). target(1,b). goal(1,"x").\n'
    facts += "init_after(a,unstow).\n"
    assert task_atoms(facts, "resume", "seq", "final", files=LISTS) == [
        "final(a,attached)",
        "resume(a,4)",
        "seq(a,4,3,attach)",
    ]


def test_a_loose_blocker_with_no_last_action_resumes_at_its_first_loose_step() -> None:
    facts = unit("a", "loose") + 'comes_before(a,b). unit(b). target(1,b). goal(1,"x").\n'
    assert task_atoms(facts, "resume", files=LISTS) == ["resume(a,2)"]


def test_a_blocker_put_back_has_nothing_left_and_ends_attached() -> None:
    facts = unit("a") + 'comes_before(a,b). unit(b). target(1,b). goal(1,"x").\n'
    facts += "init_after(a,attach).\n"
    assert task_atoms(facts, "seq", "final", "has_work", files=LISTS) == ["final(a,attached)"]


# restore.lp


def test_a_unit_out_of_place_that_no_goal_needs_is_put_back() -> None:
    facts = unit("a", "stowed") + "init_stored(a,bin). init_after(a,stow).\n"
    assert task_atoms(facts, "out_of_place", "seq", files=LISTS) == [
        "out_of_place(a)",
        "seq(a,3,3,unstow)",
        "seq(a,4,3,attach)",
    ]


def test_a_target_a_goal_takes_out_is_not_put_back() -> None:
    facts = unit("a", "loose") + SCRIPTS + 'goal(1,"stow"). target(1,a). init_after(a,remove).\n'
    assert task_atoms(facts, "seq", "final", files=LISTS) == [
        "final(a,stowed)",
        "seq(a,2,1,stow)",
    ]


def test_an_attached_unit_left_unplugged_is_plugged_in_again() -> None:
    facts = unit("c") + 'connects(c,k). plug_verb(c,"plug-in").\n'
    assert task_atoms(facts, "replug", "step", "where", files=SITES) == [
        "replug(c,k)",
        "step(plug(c,k))",
        "where(plug(c,k),k)",
    ]


def test_a_plugged_unit_nobody_needs_gets_no_step() -> None:
    facts = unit("c") + 'connects(c,k). plug_verb(c,"plug-in"). init_plugged(c,k).\n'
    assert task_atoms(facts, "replug", "step", files=SITES) == []


# faults.lp (task part)


def test_an_act_on_a_stuck_unit_is_unsatisfiable() -> None:
    facts = unit("a", "loose") + "init_after(a,detach). stuck(a).\n"
    assert solve_one(TASK, facts + TOOLS + table("a")) is None


def test_a_stuck_unit_with_nothing_to_do_is_no_conflict() -> None:
    facts = unit("a") + "stuck(a).\n"
    assert task_atoms(facts + TOOLS + table("a"), "step", files=TASK) == []


# the schedule: lost arms, things carried and under way

TOOLS = (
    "arm(r,1). arm(l,2). bare_tool(r,gr). bare_tool(l,gl). tool_rack(rack).\n"
    "init_holds(r,gr). init_holds(l,gl). init_at(r,home). init_at(l,home).\n"
)


def table(name: str) -> str:
    """Return a bare-handed part both arms may act on, with every default action."""
    verbs = {"detach": "unscrew", "stow": "slide-in", "unstow": "slide-out", "attach": "screw"}
    lines = [f'table({name},{c},"{v}",bin).' for c, v in verbs.items()]
    lines += [f"may_act({name},r,1). may_act({name},l,2). part_bare({name})."]
    return "\n".join(lines) + "\n"


LOOSE_A = unit("a", "loose") + table("a") + TOOLS + "init_after(a,unstow).\n"


def schedule_starts(facts: str, horizon: int) -> list[tuple[str, ...]] | None:
    """Return the act starts of every plan within `horizon` ticks (None if there is none)."""
    from asp_util import solve_all

    answers = solve_all(SCHEDULE, facts, horizon=horizon)
    if not answers:
        return None
    # the tool changes a horizon leaves room for are free choices: only acts are compared
    return sorted({tuple(s for s in a.of("start") if "act(" in s) for a in answers})


def test_a_carried_part_is_set_down_by_the_arm_that_carries_it() -> None:
    # a sits loose after its unstow; l is at a's place, r must move there first
    near = LOOSE_A.replace("init_at(l,home).", "init_at(l,a).")
    assert ("start(l,act(a,4),0)",) in (schedule_starts(near, 2) or [])
    assert schedule_starts(near + "init_carries(r,a).\n", 2) == [("start(r,act(a,4),1)",)]


def test_a_lost_arm_does_nothing_so_the_other_arm_works() -> None:
    facts = LOOSE_A.replace("may_act(a,l,2).", "") + "lost(l). init_at(r,a).\n"
    facts = facts.replace("init_at(r,home).", "")
    assert schedule_starts(facts, 1) == [("start(r,act(a,4),0)",)]


def test_a_lost_arm_holding_nothing_is_no_end_state_conflict() -> None:
    facts = LOOSE_A.replace("init_holds(l,gl).", "") + "lost(l). init_at(r,a).\n"
    facts = facts.replace("init_at(r,home).", "").replace("may_act(a,l,2).", "")
    assert schedule_starts(facts, 1) == [("start(r,act(a,4),0)",)]


def test_an_arm_under_way_starts_nothing_before_it_ends() -> None:
    facts = LOOSE_A.replace("may_act(a,l,2).", "") + "init_at(r,a). busy_until(r,2).\n"
    facts = facts.replace("init_at(r,home).", "")
    assert schedule_starts(facts, 1) is None
    assert schedule_starts(facts, 3) == [("start(r,act(a,4),2)",)]


def test_no_arm_works_on_a_part_still_under_way() -> None:
    facts = LOOSE_A.replace("may_act(a,l,2).", "") + "init_at(r,a). part_until(a,1).\n"
    facts = facts.replace("init_at(r,home).", "")
    assert schedule_starts(facts, 2) == [("start(r,act(a,4),1)",)]


def test_no_arm_works_at_a_place_still_under_way() -> None:
    facts = LOOSE_A.replace("may_act(a,l,2).", "") + "init_at(r,a). place_until(a,1).\n"
    facts = facts.replace("init_at(r,home).", "")
    assert schedule_starts(facts, 2) == [("start(r,act(a,4),1)",)]

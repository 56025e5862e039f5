"""asp/lists.lp on tiny facts: each part's action list, in the right statuses, and what is carried.

The tests ground the file, or the shortest stack of files it reads from, on
hand-written facts and state with clintest (tests/asp_util.py) the atoms it
defines as a literal set, or that there is no answer set.
"""

from __future__ import annotations

from asp_util import expect_atoms, expect_unsat
from task_facts import GOAL_BEHIND_A, LISTS, SCRIPTS, spare, unit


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

"""asp/access.lp on tiny facts: the guards of each part and the precedences access adds.

The tests ground the file, or the shortest stack of files it reads from, on
hand-written facts and state with clintest (tests/asp_util.py) the atoms it
defines as a literal set, or that there is no answer set.
"""

from __future__ import annotations

from asp_util import expect_atoms, task_atoms
from task_facts import ACCESS, GOAL_BEHIND_A, SCRIPTS, SITES, plain, spare, unit


def _access_prec(facts: str) -> list[str] | None:
    """Return the precedences access.lp adds to those of the lists and connections."""
    with_access = task_atoms(SCRIPTS + facts, "prec", files=ACCESS)
    without = task_atoms(SCRIPTS + facts, "prec", files=SITES)
    if with_access is None:
        return None
    assert without is not None
    assert set(without) <= set(with_access)
    return [a for a in with_access if a not in without]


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

"""asp/resources.lp on tiny facts: durations, jobs, tools and the arms allowed.

The tests ground the file, or the shortest stack of files it reads from, on
hand-written facts and state with clintest (tests/asp_util.py) the atoms it
defines as a literal set, or that there is no answer set.
"""

from __future__ import annotations

from asp_util import expect_atoms, expect_unsat
from task_facts import RESOURCES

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

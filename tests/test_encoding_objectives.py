"""objectives.lp in isolation: levels 2 and 3 on hand-made steps (docs/levels.md).

The costs must be those of counting every start atom (the formulation before
objectives.lp grouped its tuples): checked on fixed schedules with exact
costs, and on every answer set of small free programs, answer by answer,
against that formulation written out here.
"""

from __future__ import annotations

from asp_util import solve_all
from test_encoding_schedule import STEPS_PQ, WORLD, X1, Y1_P, Z2_Q, run

from rplanes.ground.encodings import SCHEDULE_FILES

FILES = ("resources.lp", *SCHEDULE_FILES)

# Levels 2 and 3 as first written: one literal per start atom and per move.
COUNT_EVERY_START = """
#minimize{ 1@2,A,S,t : start(A,S,t), rank(A,S,R), R > 1 }.
#minimize{ 1@1,A,J,t : start(A,J,t) }.
#minimize{ 1@1,A,t,move : move_before(A,t) }.
"""

LEFT = "init_at(l,home). init_holds(l,n2).\n"


def test_fixed_schedules_cost_second_choices_then_primitives() -> None:
    first = run(STEPS_PQ, "l,y1,1; l,y2,3", 4)
    second = run(STEPS_PQ, "l,y1,1; r,y2,3", 4)
    assert first is not None and second is not None
    assert first.cost == (0, 4)  # two steps and two moves
    assert second.cost == (1, 4)  # y2 by r, its second choice
    assert first.of("steps") == ["steps(2)"]


def test_tool_changes_count_at_level_three_not_at_level_two() -> None:
    # r moves to the rack, puts n1 back, takes sd, moves to x and acts: 5 primitives
    answer = run(X1, "r,rel(n1),1; r,acq(sd),2; r,x1,4", 5)
    assert answer is not None
    assert answer.cost == (0, 5)
    # the same by l, x's second choice: one step at level 2, the same primitives
    answer = run(X1, "l,rel(n2),1; l,acq(sd),2; l,x1,4", 5)
    assert answer is not None
    assert answer.cost == (1, 5)


def _costs(facts: str, horizon: int, grouped: bool) -> dict[tuple[str, ...], tuple[int, ...]]:
    files = FILES if grouped else tuple(f for f in FILES if f != "objectives.lp")
    program = "" if grouped else COUNT_EVERY_START
    answers = solve_all(files, WORLD + LEFT + facts, step_program=program, horizon=horizon)
    return {tuple(a.of("start")): a.cost for a in answers}


def test_every_answer_costs_what_counting_every_start_costs() -> None:
    for facts, horizon in ((STEPS_PQ, 4), (Y1_P + Z2_Q, 3), (Y1_P + X1, 5)):
        grouped = _costs(facts, horizon, grouped=True)
        every = _costs(facts, horizon, grouped=False)
        assert grouped, facts  # some answers, so the comparison says something
        assert grouped == every

"""The schedule encodings on a hand-made task graph, with every start fixed.

Each test writes a few steps (what sites.lp would derive) for a two-arm robot,
fixes the tick at which each arm starts each job, and asks whether the
encodings accept exactly that schedule. Every rejection is shown next to the
smallest change that is accepted, so that no test passes because the program
is unsatisfiable for some other reason.

The robot: arms `r` (first) and `l`, bare tools `n1` and `n2`, one shared tool
`sd` kept at `rack`; both arms start at `home` (the left arm elsewhere where
a test says so) holding their bare tools.
Parts `y` and `z` are bare, the left arm first; part `x` needs `sd`, the right
arm first.
"""

from __future__ import annotations

from asp_util import FIX_STARTS, Answer, solve_one

from rplanes.ground.encodings import HORIZON_FILES, SCHEDULE_FILES

FILES = ("resources.lp", *SCHEDULE_FILES)

WORLD = """
arm(r,1). arm(l,2). bare_tool(r,n1). bare_tool(l,n2). tool(sd). tool_rack(rack).
init_at(r,home). init_holds(r,n1).
part_bare(y). may_act(y,l,1). may_act(y,r,2).
part_bare(z). may_act(z,l,1). may_act(z,r,2).
part_tool(x,sd). may_act(x,r,1). may_act(x,l,2).
"""


def step(name: str, part: str, place: str, verb: str = "do") -> str:
    """Return the facts of an act `name` on `part` at `place`."""
    return (
        f"step({name}). step_part({name},{part}). step_kind({name},act). "
        f'step_verb({name},"{verb}"). where({name},{place}).\n'
    )


Y1_P, Y2_Q = step("y1", "y", "p"), step("y2", "y", "q")
Z1_P, Z2_Q = step("z1", "z", "p"), step("z2", "z", "q")
X1 = step("x1", "x", "x")
SLOW = 'verb_duration("slow",2).\n'  # a verb that lasts two ticks
SLOW_Y1_P = step("y1", "y", "p", verb="slow")
SLOW_MOVES = "kind_duration(move,2).\n"


def run(
    facts: str,
    starts: str,
    horizon: int,
    serial: int = 0,
    horizon_files: bool = False,
    left_at: str = "home",
    left_holds: str | None = "n2",
    drop: tuple[str, ...] = (),
) -> Answer | None:
    """Return the answer set in which exactly `starts` ("arm,job,tick; ...") happen, or None.

    `left_at` is where the left arm starts, `left_holds` the tool it holds
    (None: an empty hand, between a release and an acquire); `drop` names
    encoding files to leave out.
    """
    fixed = "".join(f"fixed({s.strip()}).\n" for s in starts.split(";") if s.strip())
    fixed += f"init_at(l,{left_at}).\n"
    fixed += f"init_holds(l,{left_holds}).\n" if left_holds else ""
    loaded: tuple[str, ...] = (*FILES, *HORIZON_FILES) if horizon_files else FILES
    files = tuple(f for f in loaded if f not in drop)
    return solve_one(
        files,
        WORLD + facts + fixed,
        step_program=FIX_STARTS,
        consts={"serial": serial},
        horizon=horizon,
    )


def accepts(facts: str, starts: str, horizon: int, serial: int = 0) -> bool:
    """Return whether the encodings accept exactly these starts."""
    return run(facts, starts, horizon, serial) is not None


# schedule.lp


def test_fixed_schedule_is_one_answer_with_its_runs_and_implicit_moves() -> None:
    answer = run(Y1_P + Y2_Q + "prec(y1,y2).", "l,y1,1; l,y2,3", 4)
    assert answer is not None
    assert answer.of("start", "run", "move_before", "done") == [
        "done(y1,2)",
        "done(y1,3)",
        "done(y1,4)",
        "done(y2,4)",
        "move_before(l,1)",
        "move_before(l,3)",
        "run(l,y1,1)",
        "run(l,y2,3)",
        "start(l,y1,1)",
        "start(l,y2,3)",
    ]


def test_step_starts_only_once_its_predecessor_has_ended() -> None:
    facts = Y1_P + Y2_Q + "prec(y1,y2)."
    assert not accepts(facts, "l,y1,1; r,y2,1", 3)
    assert accepts(facts, "l,y1,1; r,y2,2", 3)
    assert accepts(Y1_P + Z2_Q, "l,y1,1; r,z2,1", 3)  # no precedence, no wait


def test_arm_runs_one_job_at_a_time() -> None:
    # both at place p, so no move is needed: only R1 forbids the overlap
    assert not accepts(Y1_P + Z1_P, "l,y1,1; l,z1,1", 3)
    assert accepts(Y1_P + Z1_P, "l,y1,1; l,z1,2", 3)
    assert not accepts(SLOW + SLOW_Y1_P + Z1_P, "l,y1,1; l,z1,2", 4)
    assert accepts(SLOW + SLOW_Y1_P + Z1_P, "l,y1,1; l,z1,3", 4)


def test_step_starts_once() -> None:
    assert not accepts(Y1_P, "l,y1,1; l,y1,2", 3)
    assert not accepts(Y1_P, "l,y1,1; r,y1,1", 3)
    assert accepts(Y1_P, "l,y1,1", 3)


def test_step_starts_no_earlier_than_its_earliest_tick() -> None:
    assert not accepts(Y1_P + "earliest(y1,3).", "l,y1,1", 4)
    assert accepts(Y1_P + "earliest(y1,3).", "l,y1,3", 4)


def test_no_start_is_grounded_too_late_to_end_by_the_ceiling() -> None:
    # with a tail of 3, y1 at tick 4 still ends by the horizon 7 asked ...
    facts = Y1_P + "tail(y1,3)."
    assert accepts(facts, "l,y1,4", 7)
    # ... but not by a ceiling of 6: that start atom is never grounded
    assert not accepts(facts + "ceiling(6).", "l,y1,4", 7)
    assert accepts(facts + "ceiling(6).", "l,y1,3", 7)
    # a step with no tail is not cut
    assert accepts(Y1_P + "ceiling(6).", "l,y1,5", 7)


# moves.lp


def test_arm_needs_a_move_before_working_away_from_its_start_place() -> None:
    assert not accepts(Y1_P, "l,y1,0", 1)
    assert run(Y1_P, "l,y1,0", 1, left_at="p") is not None
    assert not accepts(SLOW_MOVES + Y1_P, "l,y1,1", 2)
    assert accepts(SLOW_MOVES + Y1_P, "l,y1,2", 3)


def test_arm_moves_only_while_idle() -> None:
    facts = SLOW + SLOW_Y1_P + Y2_Q
    assert not accepts(facts, "l,y1,1; l,y2,3", 4)  # the move would be in tick 2
    assert accepts(facts, "l,y1,1; l,y2,4", 5)


def test_no_move_between_jobs_at_one_place() -> None:
    answer = run(Y1_P + Z1_P, "l,y1,1; l,z1,2", 3)
    assert answer is not None
    assert answer.of("move_before") == ["move_before(l,1)"]


# tools.lp

TOOL_CHANGE = "r,rel(n1),1; r,acq(sd),2; r,x1,4"


def test_step_needs_its_tool_in_hand() -> None:
    assert not accepts(X1, "r,x1,1", 2)
    answer = run(X1, TOOL_CHANGE, 5)
    assert answer is not None
    assert [a for a in answer.of("holds") if "(r," in a] == [
        "holds(r,n1,0)",
        "holds(r,n1,1)",
        "holds(r,none,2)",
        "holds(r,sd,3)",
        "holds(r,sd,4)",
        "holds(r,sd,5)",
    ]


def test_arm_acquires_only_with_an_empty_hand() -> None:
    assert not accepts(X1, "r,acq(sd),1; r,x1,3", 4)
    assert accepts(X1, "r,rel(n1),1; r,acq(sd),2; r,x1,4", 5)


def test_arm_ends_holding_a_tool() -> None:
    assert not accepts("", "r,rel(n1),1", 2)
    assert accepts("", "r,rel(n1),1; r,acq(n1),2", 3)


def test_arm_never_takes_the_other_arm_bare_tool() -> None:
    assert not accepts("", "l,rel(n2),1; l,acq(n1),2", 3)
    assert accepts("", "l,rel(n2),1; l,acq(n2),2", 3)


def test_shared_tool_is_with_one_arm_at_a_time() -> None:
    # the left arm lets go of n2 at 3; the right arm works with sd at x from 4
    # to 5 and puts it back at the rack from 6 to 7
    right = TOOL_CHANGE + "; r,rel(sd),6; r,acq(n1),8"
    assert not accepts(X1, right + "; l,rel(n2),3; l,acq(sd),4", 9)
    # the tool is back when the release ends, at 7
    assert accepts(X1, right + "; l,rel(n2),3; l,acq(sd),7", 9)


def test_tool_is_out_of_the_rack_from_the_start_of_its_acquire() -> None:
    # r puts sd back in tick 6 (it is in the rack at 7); l may not start taking
    # it in tick 6. Without crowding.lp, so that only the tool rule can object.
    right = TOOL_CHANGE + "; r,rel(sd),6; r,acq(n1),8"
    left = "; l,rel(n2),3; l,acq(sd),"
    crowding = ("crowding.lp",)
    assert run(X1, right + left + "6", 9, drop=crowding) is None
    assert run(X1, right + left + "7", 9, drop=crowding) is not None


def test_arm_that_starts_with_an_empty_hand_must_take_a_tool_first() -> None:
    assert run("", "l,acq(n2),1", 2, left_at="rack", left_holds=None) is not None
    assert run("", "", 2, left_at="rack", left_holds=None) is None
    assert run(Y1_P, "l,y1,1; l,acq(n2),3", 4, left_at="rack", left_holds=None) is None
    assert run(Y1_P, "l,acq(n2),0; l,y1,2", 3, left_at="rack", left_holds=None) is not None


# carrying.lp

CARRY = Y1_P + Y2_Q + "prec(y1,y2). carry(y1,y2).\n"
STEPS_PQ = Y1_P + Y2_Q + "prec(y1,y2).\n"


def test_carrying_arm_may_move_and_wait() -> None:
    assert accepts(CARRY, "l,y1,1; l,y2,3", 4)
    assert accepts(CARRY, "l,y1,1; l,y2,5", 6)


def test_carrying_arm_does_nothing_else_until_the_put() -> None:
    facts = step("z1", "z", "s")
    assert not accepts(CARRY + facts, "l,y1,1; l,z1,3; l,y2,5", 6)
    assert accepts(STEPS_PQ + facts, "l,y1,1; l,z1,3; l,y2,5", 6)


def test_carrying_arm_changes_no_tools() -> None:
    starts = "l,y1,1; l,rel(n2),3; l,acq(n2),4; l,y2,6"
    assert not accepts(CARRY, starts, 7)
    assert accepts(STEPS_PQ, starts, 7)


def test_put_is_done_by_the_arm_that_took() -> None:
    assert not accepts(CARRY, "l,y1,1; r,y2,3", 4)
    assert accepts(STEPS_PQ, "l,y1,1; r,y2,3", 4)


# crowding.lp


def test_two_arms_never_work_at_one_place_at_once() -> None:
    assert not accepts(Y1_P + Z1_P, "l,y1,1; r,z1,1", 2)
    assert accepts(Y1_P + Z1_P, "l,y1,1; r,z1,2", 3)  # it moves there while l works


def test_two_arms_never_work_on_one_part_at_once() -> None:
    facts = Y1_P + step("y3", "y", "q")  # no order between them, as for two unplugs
    assert not accepts(facts, "l,y1,1; r,y3,1", 2)
    assert accepts(facts, "l,y1,1; r,y3,2", 3)


# serial.lp


def test_serial_mode_runs_one_job_at_a_time_in_the_robot() -> None:
    assert accepts(Y1_P + Z2_Q, "l,y1,1; r,z2,1", 2)
    assert not accepts(Y1_P + Z2_Q, "l,y1,1; r,z2,1", 2, serial=1)
    assert accepts(Y1_P + Z2_Q, "l,y1,1; r,z2,3", 4, serial=1)


def test_serial_mode_runs_no_two_jobs_at_once_even_without_moves() -> None:
    # l is at p already; only r moves, in tick 0, before both jobs run in tick 1
    assert run(Y1_P + Z2_Q, "l,y1,1; r,z2,1", 2, left_at="p") is not None
    assert run(Y1_P + Z2_Q, "l,y1,1; r,z2,1", 2, serial=1, left_at="p") is None
    assert run(Y1_P + Z2_Q, "l,y1,2; r,z2,1", 3, serial=1, left_at="p") is not None


def test_serial_mode_lets_no_arm_move_while_the_other_works() -> None:
    # the right arm's move to q would run during the left arm's job at tick 1
    assert accepts(Y1_P + Z2_Q, "l,y1,1; r,z2,2", 3)
    assert not accepts(Y1_P + Z2_Q, "l,y1,1; r,z2,2", 3, serial=1)


def test_serial_mode_lets_no_two_moves_overlap() -> None:
    facts = SLOW_MOVES + Y1_P + Z2_Q
    # l moves in ticks 0-1, r in ticks 1-2 (and l works at 2 while r moves)
    assert accepts(facts, "l,y1,2; r,z2,3", 4)
    assert not accepts(facts, "l,y1,2; r,z2,3", 4, serial=1)
    assert accepts(facts, "l,y1,2; r,z2,5", 6, serial=1)


# endstate.lp


def test_every_step_is_done_by_the_horizon() -> None:
    assert not accepts(Y1_P, "", 2)
    assert not accepts(Y1_P, "l,y1,2", 2)  # it ends at 3
    assert accepts(Y1_P, "l,y1,1", 2)


def test_step_with_a_tail_starts_early_enough() -> None:
    # two ticks of work from its start on: it must have begun by h - 2
    assert not accepts(Y1_P + "tail(y1,2).", "l,y1,2", 3)
    assert accepts(Y1_P + "tail(y1,2).", "l,y1,1", 3)


# objectives.lp and makespan.lp


def test_costs_count_second_choices_then_primitives_moves_included() -> None:
    first = run(STEPS_PQ, "l,y1,1; l,y2,3", 4)
    second = run(STEPS_PQ, "l,y1,1; r,y2,3", 4)
    assert first is not None and second is not None
    assert first.cost == (0, 4)  # two jobs and two moves
    assert second.cost == (1, 4)  # y2 by r, its second choice


def test_makespan_counts_the_ticks_before_the_last_job_ends() -> None:
    answer = run(STEPS_PQ, "l,y1,1; l,y2,3", 6, horizon_files=True)
    assert answer is not None
    assert answer.cost == (4, 0, 4)
    assert answer.of("late") == ["late(0)", "late(1)", "late(2)", "late(3)"]


def test_makespan_horizon_cuts_a_step_whose_tail_passes_it() -> None:
    facts = Y1_P + "tail(y1,3)."
    assert run(facts, "l,y1,2", 6, horizon_files=True) is not None
    assert run(facts, "l,y1,4", 6, horizon_files=True) is None

"""The whole encoding stack on the hand-made plans of tests/schedules.py, as fixed starts.

Each plan is turned into the `start(A,J,T)` atoms that would decode to it
(moves are implicit in the encoding, so they are dropped), and TASK_FILES +
SCHEDULE_FILES are grounded as `rplanes.search.solve` grounds them, up to the plan's
makespan, with a test-only part that allows exactly those starts. A good plan
must be an answer; a bad one must not, and where a single encoding file is
the reason, dropping that file (or the mode) must make it an answer again, so
that it is rejected for the rule it breaks and not by accident.

The checker's own verdicts on these plans are in tests/test_check.py.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import pytest
from asp_util import (
    Schedule,
    check_starts,
    solve_one,
    starts_of,
    texts,
)
from clingo import Function, Number, String, Symbol
from schedules import (
    BAY,
    LEFT,
    PANEL,
    RACK,
    RIGHT,
    RULE_CASES,
    SCREWDRIVER,
    STOW_CABLE,
    STOW_SCREW,
    Build,
    RuleCase,
    edited,
    make_plan,
    stow_screw,
)

from rplanes.bounds.compute import compute_bounds
from rplanes.check.checker import check_plan
from rplanes.decode.replay import DecodeError, UnmatchedStep, decode_starts, plan_starts
from rplanes.ground.encodings import TASK_FILES
from rplanes.load.loader import load_model
from rplanes.model import Goal, Model, ScriptStep, StartState, default_start
from rplanes.plan import Plan
from rplanes.quick.greedy import greedy_plan


def _schedule(case: RuleCase) -> Schedule:
    return Schedule.of(case.model, case.goals, case.first_choice)


def _check(
    case: RuleCase,
    plan: Plan,
    drop: tuple[str, ...] = (),
    serial: bool | None = None,
    first_choice: bool | None = None,
) -> bool:
    """Return whether the encodings accept exactly the starts of `plan`, in the case's modes."""
    schedule = _schedule(case)
    answer = check_starts(
        schedule,
        plan_starts(plan, schedule.graph),
        plan.makespan,
        serial=case.serial if serial is None else serial,
        first_choice=case.first_choice if first_choice is None else first_choice,
        drop=drop,
    )
    return answer is not None


def _ids(case: RuleCase) -> str:
    return f"{case.rule}-{case.name}"


# Good plans


@pytest.mark.parametrize("case", RULE_CASES, ids=_ids)
def test_good_plan_as_fixed_starts_starts_every_job_once(case: RuleCase) -> None:
    schedule = _schedule(case)
    starts = plan_starts(case.good, schedule.graph)
    jobs = [s.arguments[1] for s in starts if s.arguments[1].name not in ("rel", "acq")]
    assert sorted(jobs) == sorted(schedule.graph.jobs)
    tool_changes = [s for s in case.good.steps if s.kind in ("release", "acquire")]
    assert len(starts) == len(jobs) + len(tool_changes)


@pytest.mark.parametrize("case", RULE_CASES, ids=_ids)
def test_good_plan_as_fixed_starts_is_an_answer(case: RuleCase) -> None:
    schedule = _schedule(case)
    starts = plan_starts(case.good, schedule.graph)
    answer = check_starts(
        schedule,
        starts,
        case.good.makespan,
        serial=case.serial,
        first_choice=case.first_choice,
    )
    assert answer is not None
    assert starts_of(answer) == texts(starts)


def _second_choices(model: Model, plan: Plan) -> int:
    """Return how many acts, unplugs and plugs of `plan` an arm other than the first choice does."""
    return sum(1 for s in plan.steps if s.unit is not None and model.part(s.unit).arms[0] != s.arm)


@pytest.mark.parametrize("case", RULE_CASES, ids=_ids)
def test_good_plan_costs_its_makespan_second_choices_and_primitives(case: RuleCase) -> None:
    # Ground as the fixed formulation does: bound facts, horizon part, makespan objective.
    schedule = _schedule(case)
    bounds = compute_bounds(schedule.graph, schedule.start, case.serial)
    windows = [Function("earliest", [j, Number(e)]) for j, e in bounds.earliest.items()]
    windows += [Function("tail", [j, Number(t)]) for j, t in bounds.tail.items()]
    answer = check_starts(
        schedule,
        plan_starts(case.good, schedule.graph),
        case.good.makespan,
        serial=case.serial,
        first_choice=case.first_choice,
        extra_facts=windows,
        horizon_files=True,
    )
    assert answer is not None, "the bounds cut a valid plan"
    assert bounds.lower <= case.good.makespan
    steps = len(case.good.steps)  # moves included: the plan makes only the moves it needs
    if case.first_choice:  # no second choice is allowed, so that level has no literal
        assert answer.cost == (case.good.makespan, steps)
    else:
        assert answer.cost == (case.good.makespan, _second_choices(case.model, case.good), steps)


# Bad plans


@dataclass(frozen=True)
class Rejected:
    """How the encodings reject a bad plan: accepted again without `drop` (and with modes off)."""

    drop: tuple[str, ...] = ()
    modes_off: bool = False
    why: str = ""


# Every bad plan that can be written as starts, and what rejects it. An empty
# `drop` means the reason lies in a file every schedule needs (the job lists,
# the arms allowed); tests below show the very atom that rejects it.
REJECTED: dict[str, Rejected] = {
    "arm-overlap": Rejected(("moves.lp",), why="the move to tool-box would run in the unscrew"),
    "wrong-tool": Rejected(("tools.lp",), why="the unscrew needs the screwdriver in hand"),
    "foreign-bare-tool": Rejected(why="acq(null-tool-1) is never a choice for the left arm"),
    "act-away-from-arm": Rejected(("moves.lp",), why="no idle tick for the move to tool-box"),
    "crowded-tool-box": Rejected(("crowding.lp",), why="both arms work at tool-box in tick 9"),
    "door-before-screw": Rejected(("access.lp",), why="door1's detach waits for screw1's"),
    "script-out-of-order": Rejected(why="sites.lp orders a part's actions: adjust, then detach"),
    "same-part-overlap": Rejected(("crowding.lp",), why="both arms work on cable1 in tick 5"),
    "put-by-other-arm": Rejected(("carrying.lp",), why="the left arm holds cable1 until its put"),
    "tool-change-while-carrying": Rejected(("carrying.lp",), why="the right arm holds screw1"),
    "unplug-after-remove": Rejected(why="sites.lp puts every unplug before the remove"),
    "arm-not-allowed": Rejected(why="allowed/2 has no left-arm step on cover1"),
    # door1 is never closed (endstate.lp), and screw1's attach waits for door1's (access.lp)
    "door-left-open": Rejected(("endstate.lp", "access.lp"), why="attach door1 is never done"),
    "parallel-arms": Rejected(("serial.lp",), modes_off=True, why="both arms work at once"),
    "second-arm": Rejected(modes_off=True, why="first choice allows only the left arm on cable1"),
}
# The bad plans no set of starts can state (see the tests below).
UNSTATABLE = {"move-between-tools", "needless-touch"}


def test_every_rule_case_is_either_rejected_or_unstatable() -> None:
    assert {c.name for c in RULE_CASES} == set(REJECTED) | UNSTATABLE
    assert not set(REJECTED) & UNSTATABLE


def test_every_rule_and_mode_has_a_bad_plan_the_encodings_reject() -> None:
    rules = {f"R{i}" for i in range(1, 11)} | {"serial", "first-choice"}
    assert {c.rule for c in RULE_CASES if c.name in REJECTED} == rules


REJECTED_CASES = [c for c in RULE_CASES if c.name in REJECTED]


@pytest.mark.parametrize("case", REJECTED_CASES, ids=_ids)
def test_bad_plan_as_fixed_starts_is_rejected(case: RuleCase) -> None:
    schedule = _schedule(case)
    bad = plan_starts(case.bad, schedule.graph)
    assert texts(bad) != texts(plan_starts(case.good, schedule.graph))
    assert not _check(case, case.bad)


@pytest.mark.parametrize(
    "case",
    [c for c in REJECTED_CASES if REJECTED[c.name].drop or REJECTED[c.name].modes_off],
    ids=_ids,
)
def test_bad_plan_is_rejected_by_its_rule_file_alone(case: RuleCase) -> None:
    how = REJECTED[case.name]
    off = False if how.modes_off else None
    assert _check(case, case.bad, how.drop, serial=off, first_choice=off), how.why


def _case(name: str) -> RuleCase:
    return next(c for c in RULE_CASES if c.name == name)


def test_foreign_bare_tool_is_rejected_as_no_arm_may_take_it() -> None:
    case = _case("foreign-bare-tool")
    b = Build(PANEL)
    own = edited(case.bad, [b.acquire(LEFT, 4, "null-tool-1")], [b.acquire(LEFT, 4, "null-tool-2")])
    assert _check(case, own)  # the same, taking back its own bare tool
    can_take = solve_one(TASK_FILES, _schedule(case).facts)
    assert can_take is not None
    assert [a for a in can_take.of("can_take") if '"left-arm"' in a] == [
        'can_take("left-arm","null-tool-2")',
        'can_take("left-arm","screwdriver")',
    ]


def _act(part: str, n: int) -> Symbol:
    return Function("act", [String(part), Number(n)])


def test_script_out_of_order_breaks_the_order_of_screw1_list() -> None:
    graph = _schedule(_case("script-out-of-order")).graph
    assert graph.jobs[_act("screw1", 1)].action == "adjust-in"
    assert graph.jobs[_act("screw1", 2)].action == "detach"
    assert (_act("screw1", 1), _act("screw1", 2)) in graph.prec


def test_unplug_after_remove_breaks_the_unplug_before_remove_precedence() -> None:
    graph = _schedule(_case("unplug-after-remove")).graph
    unplug = Function("unplug", [String("cable1"), String("radio")])
    assert graph.jobs[_act("cable1", 1)].action == "remove"
    assert (unplug, _act("cable1", 1)) in graph.prec


def test_arm_not_allowed_has_no_left_arm_on_cover1() -> None:
    graph = _schedule(_case("arm-not-allowed")).graph
    cover = [job for job in graph.jobs.values() if job.part == "cover1"]
    assert len(cover) == 4
    assert all(set(job.ranks) == {RIGHT} for job in cover)


def test_second_arm_is_allowed_only_outside_first_choice() -> None:
    case = _case("second-arm")
    unplug = Function("unplug", [String("cable1"), String("radio")])
    assert _schedule(case).graph.jobs[unplug].ranks == {LEFT: 1}
    assert Schedule.of(case.model, case.goals).graph.jobs[unplug].ranks == {LEFT: 1, RIGHT: 2}


# Bad plans no set of starts can state


def _without_moves(plan: Plan) -> list[tuple[object, ...]]:
    return sorted(
        (s.start, s.end, s.arm, s.kind, s.place, s.tool, s.unit, s.action, s.verb)
        for s in plan.steps
        if s.kind != "move"
    )


def test_move_between_tools_is_a_move_the_encoding_cannot_state() -> None:
    # The bad plan's fault is only in its moves: it leaves the rack between the
    # release and the acquire. Moves are implicit: an arm moves only just before
    # a job at another place, and the acquire is at the rack where the release
    # was, so these starts decode to an arm that waits at the rack instead.
    case = _case("move-between-tools")
    schedule = _schedule(case)
    starts = plan_starts(case.bad, schedule.graph)
    answer = check_starts(schedule, starts, case.bad.makespan)
    assert answer is not None
    decoded = Plan(
        case.bad.object,
        list(case.goals),
        decode_starts(
            [Function(s.name, s.arguments) for s in answer.symbols if s.name == "start"],
            schedule.graph,
            schedule.start,
        ),
    )
    assert check_plan(case.model, decoded) == []
    assert _without_moves(decoded) == _without_moves(case.bad)
    assert [s.place for s in decoded.steps if s.kind == "move"] == [RACK, "screw1", "tool-box"]


def test_needless_touch_is_a_step_on_a_part_with_no_job() -> None:
    # door1 is in no dismantle set of `stow screw1`, so it has no job: the
    # schedule's choice rule has no start atom for it, and the decoder can
    # never print it.
    case = _case("needless-touch")
    schedule = _schedule(case)
    with pytest.raises(UnmatchedStep) as raised:
        plan_starts(case.bad, schedule.graph)
    assert raised.value.step.unit == "door1"
    assert {job.part for job in schedule.graph.jobs.values()} == {"screw1"}
    task = solve_one(TASK_FILES, schedule.facts)
    assert task is not None
    assert not [a for a in task.of("step_part", "involved") if '"door1"' in a]


# Own bad schedules


def test_work_between_a_release_and_its_acquire_is_rejected() -> None:
    # R2: between a release and the next acquire the arm holds nothing, so it
    # can do no job (here: it removes screw1 with an empty hand).
    b = Build(PANEL)
    bad = make_plan(
        PANEL,
        STOW_SCREW,
        [
            b.move(RIGHT, 0, RACK),
            b.release(RIGHT, 1, "null-tool-1"),
            b.move(RIGHT, 2, "screw1"),
            b.act(RIGHT, 3, "screw1", "remove"),
            b.move(RIGHT, 4, RACK),
            b.acquire(RIGHT, 5, SCREWDRIVER),
            b.move(RIGHT, 6, "tool-box"),
            b.act(RIGHT, 7, "screw1", "stow"),
        ],
    )
    case = RuleCase("work-with-empty-hand", "R2", PANEL, STOW_SCREW, stow_screw(), bad)
    assert check_plan(PANEL, bad)
    assert not _check(case, bad)


# A part that does one action twice

WIGGLE = replace(
    PANEL,
    scripts={
        **PANEL.scripts,
        "wiggle": (
            ScriptStep("adjust-in", "target"),
            ScriptStep("adjust-out", "target"),
            ScriptStep("adjust-in", "target"),
        ),
    },
)
WIGGLE_SCREW = (Goal("wiggle", "screw1"),)


def _wiggle(*actions: str) -> Plan:
    b = Build(WIGGLE)
    steps = [
        b.move(RIGHT, 0, RACK),
        b.release(RIGHT, 1, "null-tool-1"),
        b.acquire(RIGHT, 2, SCREWDRIVER),
        b.move(RIGHT, 3, "screw1"),
    ]
    steps += [b.act(RIGHT, 4 + i, "screw1", action) for i, action in enumerate(actions)]
    return make_plan(WIGGLE, WIGGLE_SCREW, steps)


def test_same_action_twice_is_matched_to_its_jobs_in_time_order() -> None:
    schedule = Schedule.of(WIGGLE, WIGGLE_SCREW)
    good = _wiggle("adjust-in", "adjust-out", "adjust-in")
    bad = _wiggle("adjust-in", "adjust-in", "adjust-out")
    assert check_plan(WIGGLE, good) == []
    assert check_plan(WIGGLE, bad)
    assert [str(s) for s in plan_starts(bad, schedule.graph) if "screw1" in str(s)] == [
        'start("right-arm",act("screw1",1),4)',
        'start("right-arm",act("screw1",3),5)',  # the second adjust-in
        'start("right-arm",act("screw1",2),6)',
    ]
    assert check_starts(schedule, plan_starts(good, schedule.graph), good.makespan)
    assert not check_starts(schedule, plan_starts(bad, schedule.graph), bad.makespan)


# A start in mid-work


def _cover_stowed_start() -> StartState:
    start = default_start(BAY)
    return replace(
        start,
        status={**start.status, "cover1": "stowed"},
        stored_at={**start.stored_at, "cover1": "tool-box"},
    )


def _stow_cable_cover_out(attach_cover_at: int) -> Plan:
    """Return the stow of cable1 when cover1 is already in the tool-box at the start."""
    b = Build(BAY)
    left = [
        b.move(LEFT, 0, "sensor"),
        b.unplug(LEFT, 1, "cable1", "sensor"),
        b.move(LEFT, 2, "radio"),
        b.unplug(LEFT, 3, "cable1", "radio"),
        b.move(LEFT, 4, "cable1"),
        b.act(LEFT, 5, "cable1", "remove"),
        b.move(LEFT, 6, "tool-box"),
        b.act(LEFT, 7, "cable1", "stow"),
    ]
    right = [
        b.move(RIGHT, 0, "tool-box"),
        b.act(RIGHT, 1, "cover1", "unstow"),
        b.move(RIGHT, 2, "cover1"),
        b.act(RIGHT, attach_cover_at, "cover1", "attach"),
    ]
    return make_plan(BAY, STOW_CABLE, left + right)


def test_mid_work_plan_resumes_with_cover1_put_back_after_the_cable_is_out() -> None:
    start = _cover_stowed_start()
    schedule = Schedule.of(BAY, STOW_CABLE, start=start)
    cover = sorted(str(j) for j, job in schedule.graph.jobs.items() if job.part == "cover1")
    assert cover == ['act("cover1",3)', 'act("cover1",4)']  # unstow and attach only
    good, bad = _stow_cable_cover_out(6), _stow_cable_cover_out(5)
    assert check_plan(BAY, good, start=start) == []
    assert check_plan(BAY, bad, start=start)  # cover1 goes back while cable1 comes out
    assert check_starts(schedule, plan_starts(good, schedule.graph), good.makespan)
    assert not check_starts(schedule, plan_starts(bad, schedule.graph), bad.makespan)


# The encodings against the checker


def _nudged(starts: list[Symbol], arms: tuple[str, ...]) -> list[list[Symbol]]:
    """Return every variant of `starts` with one start a tick earlier or later, on the
    other arm, or left out."""
    out: list[list[Symbol]] = []
    for i, start in enumerate(starts):
        arm, job, tick = start.arguments
        other = next(a for a in arms if a != arm.string)
        moved = [Function("start", [arm, job, Number(tick.number + d)]) for d in (-1, 1)]
        moved.append(Function("start", [String(other), job, tick]))
        out += [[*starts[:i], m, *starts[i + 1 :]] for m in moved if m.arguments[2].number >= 0]
        out.append(starts[:i] + starts[i + 1 :])
    return out


@pytest.mark.parametrize("case", RULE_CASES, ids=_ids)
def test_encodings_and_checker_agree_on_every_nudge_of_a_good_plan(case: RuleCase) -> None:
    # The checker shares nothing with the encodings: each variant of the good
    # starts is decoded (moves put back in) and checked; the encodings must
    # accept it exactly when the checker does (a variant that does not even
    # decode holds the wrong tool, and must be rejected).
    schedule = _schedule(case)
    disagree, verdicts = [], set()
    for variant in _nudged(plan_starts(case.good, schedule.graph), case.model.robot.arms):
        horizon = max(s.arguments[2].number for s in variant) + 3
        accepted = check_starts(
            schedule, variant, horizon, serial=case.serial, first_choice=case.first_choice
        )
        try:
            steps = decode_starts(variant, schedule.graph, schedule.start)
        except DecodeError:
            valid = False
        else:
            plan = Plan(case.model.name, list(case.goals), steps)
            valid = not check_plan(
                case.model, plan, serial=case.serial, first_choice=case.first_choice
            )
        if (accepted is not None) != valid:
            disagree.append(texts(variant))
        verdicts.add(valid)
    assert disagree == []
    assert verdicts == {True, False}  # some nudges keep the plan valid, others break it


# The solver's own quick plan

LASER = load_model("facts/laser-station.yaml")


@pytest.mark.parametrize(
    "goal",
    [Goal("stow", "radar-rt-cable"), Goal("swap", "radar-rt-cable", "new-cable")],
    ids=lambda g: f"{g.script}-{g.target}",
)
@pytest.mark.parametrize("serial", [False, True], ids=["parallel", "serial"])
def test_quick_plan_on_the_laser_station_is_an_answer(goal: Goal, serial: bool) -> None:
    schedule = Schedule.of(LASER, [goal], first_choice=True)
    bounds = compute_bounds(schedule.graph, schedule.start, serial)
    quick = Plan(LASER.name, [goal], greedy_plan(LASER, schedule.graph, bounds, schedule.start))
    assert check_plan(LASER, quick, serial=True, first_choice=True) == []
    starts = plan_starts(quick, schedule.graph)
    answer = check_starts(schedule, starts, quick.makespan, serial=serial, first_choice=True)
    assert answer is not None
    assert starts_of(answer) == texts(starts)
    # and without its last job it is not
    assert check_starts(schedule, starts[:-1], quick.makespan, serial=serial) is None

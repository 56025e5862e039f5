"""`rplanes solve --robust`: among the optimal plans, the fewest ticks exposed to a lost arm.

asp/robust.lp alone on tiny facts, the exposure counted three ways (the
encoding's cost, `exposed_ticks` on start atoms, the plan's carries as the
Gantt chart draws them), and the robust plans through the checker and the
fault campaign.
"""

from __future__ import annotations

import contextlib
import io
import json
import re
from pathlib import Path

import pytest
from asp_util import solve_one

from rplanes import check_plan, load_model
from rplanes.campaign.cases import LOST_ARM, campaign_cases
from rplanes.campaign.run import NO_SAFE_END, run_case
from rplanes.cli.main import main
from rplanes.load.loader import resolve_goals
from rplanes.model import Goal, Model
from rplanes.plan import Plan, plan_from_json
from rplanes.search.robust import solve_robust
from rplanes.search.solve import SolveOptions, solve_goals

ROOT = Path(__file__).resolve().parent.parent
LASER = ROOT / "facts" / "laser-station.yaml"


@pytest.fixture(scope="module")
def laser() -> Model:
    return load_model(LASER)


def goals(model: Model, *goal: str) -> list[Goal]:
    return resolve_goals(model, [Goal(*goal)])


# one branch and bound from the quick plan: the same optimal plans however loaded the
# machine (the default's timed neighbourhood search may find another of the optima)
FIXED = SolveOptions(formulation="fixed", lns=0.0)


def run_main(argv: list[str]) -> tuple[int, str, str]:
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        code = main(argv)
    return code, out.getvalue(), err.getvalue()


# ---------------------------------------------------------------- the encoding alone


def test_exposed_from_the_end_of_the_take_to_the_end_of_the_put() -> None:
    # arm a carries the part of put p from tick 1 to 2 (carrying.lp's atoms given as
    # facts), then runs the put over ticks 2 and 3; arm b runs a job that sets nothing down
    facts = """
        carry(take,p). carry(take2,p2).
        carrying(a,p,1). carrying(a,p,2).
        run(a,p,2). run(a,p,3). run(b,other,1).
    """
    answer = solve_one(["robust.lp"], facts, horizon=4)
    assert answer is not None
    assert answer.of("exposed") == ["exposed(a,1)", "exposed(a,2)", "exposed(a,3)"]
    assert answer.cost == (3,)  # one per (arm, tick), once even where both rules hold


def test_nothing_carried_nothing_exposed() -> None:
    answer = solve_one(["robust.lp"], "run(a,j,0). run(b,k,1).", horizon=2)
    assert answer is not None and answer.of("exposed") == [] and sum(answer.cost) == 0


def test_a_shared_tool_in_hand_while_a_part_is_half_done_is_exposed() -> None:
    # arm a holds the shared tool k over ticks 0-3; part x's first step s0 is done at
    # tick 1, its second step s1 (which arm b may do with k) starts at tick 3: a lost
    # at 1, 2 or 3 (s1 not started before) keeps k from b with x half done; at 0
    # nothing of x is done yet
    facts = """
        tool(k). holds(a,k,0..3). holds(b,none,0..3).
        step_part(s0,x). step_part(s1,x). needs(s1,b,k). allowed(b,s1). allowed(a,s1).
        done(s0,1..3). begun(s0,0..3). begun(s1,3).
    """
    answer = solve_one(["robust.lp"], facts, horizon=3)
    assert answer is not None
    assert answer.of("exposed") == ["exposed(a,1)", "exposed(a,2)", "exposed(a,3)"]
    # s1 started at tick 2: from tick 3 on nothing of x waits for k
    started = solve_one(["robust.lp"], facts.replace("begun(s1,3)", "begun(s1,2..3)"), horizon=3)
    assert started is not None
    assert started.of("exposed") == ["exposed(a,1)", "exposed(a,2)"]
    # a bare tool (no tool/1 fact) comes back with nothing: never exposed
    bare = solve_one(["robust.lp"], facts.replace("tool(k).", ""), horizon=3)
    assert bare is not None and bare.of("exposed") == []


# ---------------------------------------------------------------- the robust plans


@pytest.mark.parametrize(
    ("goal", "fewer"),
    [
        (("swap", "blanket"), True),
        (("stow", "radar-rt-cable"), True),
        (("adjust-in", "screw1"), False),
    ],
)
def test_robust_keeps_the_makespan_with_fewer_exposed_ticks(
    laser: Model, goal: tuple[str, str], fewer: bool
) -> None:
    asked = goals(laser, *goal)
    plain = solve_goals(laser, asked, FIXED).plan
    robust = solve_robust(laser, asked, FIXED)
    plan = robust.result.plan
    assert robust.note == ""
    assert plan.makespan == plain.makespan and plan.optimal
    assert check_plan(laser, plan) == []
    assert robust.exposed is not None and robust.plain_exposed is not None
    assert (robust.exposed < robust.plain_exposed) == fewer
    assert robust.exposed <= robust.plain_exposed


def test_slack_trades_makespan_for_exposure_and_every_plan_is_checked(laser: Model) -> None:
    asked = goals(laser, "swap", "door1")
    tight = solve_robust(laser, asked, FIXED)
    loose = solve_robust(laser, asked, FIXED, slack=3)
    plan = loose.result.plan
    assert check_plan(laser, plan) == []
    assert tight.result.plan.makespan <= plan.makespan <= tight.result.plan.makespan + 3
    assert loose.exposed <= tight.exposed
    assert plan.lower_bound == 20  # the plain optimum's proof still holds


def test_solve_robust_counts_the_plain_optimum_pinned(laser: Model) -> None:
    door = solve_robust(laser, goals(laser, "swap", "door1"), FIXED)
    assert door.plain_exposed == door.exposed == 19  # no room at the optimum: both 19


# ---------------------------------------------------------------- measured by the campaign


def lost_arm_dead_ends(model: Model, plan: Plan) -> int:
    text = LASER.read_text(encoding="utf-8")
    cases = [c for c in campaign_cases(model, text, str(LASER), plan) if c.kind == LOST_ARM]
    return sum(run_case(c)["status"] == NO_SAFE_END for c in cases)


def test_the_robust_plan_leaves_fewer_dead_ends_when_an_arm_is_lost(laser: Model) -> None:
    asked = goals(laser, "swap", "blanket")
    plain = solve_goals(laser, asked, FIXED).plan
    robust = solve_robust(laser, asked, FIXED)
    before, after = lost_arm_dead_ends(laser, plain), lost_arm_dead_ends(laser, robust.result.plan)
    assert after < before
    # every exposed tick is a dead end when its arm is lost (one more here: a spare
    # out of storage, which the measure does not count)
    assert robust.plain_exposed is not None and robust.exposed is not None
    assert robust.plain_exposed <= before and robust.exposed <= after


# ---------------------------------------------------------------- the command


def test_solve_robust_prints_a_plan_the_checker_accepts(tmp_path: Path, laser: Model) -> None:
    code, out, err = run_main(["solve", str(LASER), "swap", "door1", "--robust", "--json"])
    assert code == 0, err
    said = re.search(r"robust: (\d+) exposed ticks \(the plain optimum: (\d+)\)", err)
    assert said is not None and int(said[1]) <= int(said[2])
    plan = plan_from_json(json.loads(out))
    assert plan.makespan == 20 and check_plan(laser, plan) == []
    path = tmp_path / "p.json"
    path.write_text(out, encoding="utf-8")
    code, _, err = run_main(["check", str(LASER), str(path)])
    assert code == 0, err


def test_robust_options_that_do_not_fit_exit_2() -> None:
    code, _, err = run_main(["solve", str(LASER), "swap", "door1", "--slack", "2"])
    assert code == 2 and "with --robust" in err
    code, _, err = run_main(["solve", str(LASER), "swap", "door1", "--robust", "--slack", "-1"])
    assert code == 2
    argv = ["solve", str(LASER), "swap", "door1", "--robust", "--deadline", "30"]
    code, _, err = run_main(argv)
    assert code == 2 and "no --deadline" in err

"""Replanning you can trust: each answer that was once wrong, now refused or right.

Most cases replan the seed's task (`stow radar-rt-cable` on the laser station,
makespan 30) at a tick with a fault; every timeline returned goes through the
independent checker from the original start.
"""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from dataclasses import replace
from pathlib import Path

import pytest
from test_cli import LASER as LASER_PATH
from test_cli import ROOT, run_main

from rplanes import Goal, check_plan, load_model, plan, replan
from rplanes.check.gate import InvalidPlanError
from rplanes.errors import DeadlineError, ModelError, NoPlanError, PlanFileError
from rplanes.generate.satellite import generate_model
from rplanes.model import Faults, Model
from rplanes.plan import Plan
from rplanes.search.options import SolveOptions

LASER = load_model(LASER_PATH)
SEED = [Goal("stow", "radar-rt-cable")]


@pytest.fixture(scope="module")
def seed_plan() -> Plan:
    result = plan(LASER, SEED)
    assert result.plan is not None and result.plan.makespan == 30
    return result.plan


@pytest.fixture(scope="module")
def plan_file(tmp_path_factory: pytest.TempPathFactory, seed_plan: Plan) -> Path:
    path = tmp_path_factory.mktemp("defects") / "plan.json"
    path.write_text(seed_plan.dumps(), encoding="utf-8")
    return path


def checked(model: Model, timeline: Plan | None) -> Plan:
    assert timeline is not None
    assert check_plan(model, timeline) == []
    return timeline


# 1. an optional goal whose target the steps before the tick already took off


def test_an_optional_goal_on_a_unit_already_worked_on_is_refused(seed_plan: Plan) -> None:
    # screw1 was unscrewed and stowed before tick 15 by the dismantle list; its own stow
    # script would have removed it: the steps before the tick serve no list of that goal
    with pytest.raises(ModelError, match=r"screw1.*before tick 15"):
        replan(LASER, seed_plan, 15, None, SolveOptions(optional=(Goal("stow", "screw1"),)))


def test_an_optional_goal_on_a_unit_not_yet_touched_is_planned(seed_plan: Plan) -> None:
    result = replan(LASER, seed_plan, 5, None, SolveOptions(optional=(Goal("stow", "screw1"),)))
    timeline = checked(LASER, result.plan)
    assert Goal("stow", "screw1") in timeline.goals


def test_the_cli_refuses_an_optional_goal_on_a_unit_already_worked_on(plan_file: Path) -> None:
    code, _, err = run_main(
        ["replan", LASER_PATH, str(plan_file), "--at", "15", "--optional", "stow screw1"]
    )
    assert code == 2 and "screw1" in err


# 2. the mid-work quick plan keeps carrying (R7); a dead end is proven, in model words


def test_a_carrying_arm_that_must_first_do_other_work_is_a_proven_dead_end(
    seed_plan: Plan,
) -> None:
    # at 23 the right arm carries screw2; door1 must be closed before screw2 goes in,
    # and the left arm, which was to close it, is lost
    with pytest.raises(NoPlanError) as caught:
        replan(LASER, seed_plan, 23, Faults(lost_arms=("left-arm",)))
    assert caught.value.proven
    assert "no safe end" in caught.value.reason and "screw2" in caught.value.reason


def test_a_quick_plan_returned_when_time_runs_out_is_valid(seed_plan: Plan) -> None:
    # at 23 and 24 the right arm carries screw2, which goes in after door1 is closed:
    # the quick plan (over the ground limit, what is returned) closes it with the left arm
    opts = SolveOptions(time_limit=0.01, ground_limit=1)
    for at in (12, 23, 24):
        result = replan(LASER, seed_plan, at, Faults(), opts)
        checked(LASER, result.plan)


# 3. a deadline that rplanes' own plan meets is met


def test_a_deadline_the_restore_work_allows_with_an_optional_goal_is_met(
    seed_plan: Plan,
) -> None:
    stuck = Faults(stuck=("radar-rt-cable",))
    free = replan(LASER, seed_plan, 15, stuck, SolveOptions(optional=(Goal("stow", "blanket"),)))
    ends = checked(LASER, free.plan).makespan
    bounded = SolveOptions(optional=(Goal("stow", "blanket"),), deadline=ends)
    result = replan(LASER, seed_plan, 15, stuck, bounded)
    assert checked(LASER, result.plan).makespan <= ends


# 5. a deadline before the end of a step under way


def test_a_deadline_before_a_step_under_way_ends_is_refused() -> None:
    slow = replace(LASER, durations={**LASER.durations, "screw": 3})
    base = plan(slow, SEED).plan
    assert base is not None
    last = max(base.steps, key=lambda s: s.end)
    assert last.end - last.start == 3
    at = last.start + 1
    with pytest.raises(DeadlineError) as caught:
        replan(slow, base, at, None, SolveOptions(deadline=at))
    assert caught.value.proven and str(last.end) in caught.value.reason


# 6. a replanned timeline is not replanned again


def test_a_replanned_timeline_is_refused(seed_plan: Plan, tmp_path: Path) -> None:
    once = replan(LASER, seed_plan, 5, Faults(lost_arms=("left-arm",))).plan
    assert once is not None
    with pytest.raises(PlanFileError, match="replanned"):
        replan(LASER, once, 10, Faults(stuck=("door1",)))
    path = tmp_path / "once.json"
    path.write_text(once.dumps(), encoding="utf-8")
    for command in ("replan", "state"):
        code, _, err = run_main([command, LASER_PATH, str(path), "--at", "10"])
        assert code == 2 and "replanned" in err, command


# 8. an optional goal on a target the plan already serves


def test_an_optional_goal_on_a_target_of_the_plan_is_refused(plan_file: Path) -> None:
    code, _, err = run_main(
        ["replan", LASER_PATH, str(plan_file), "--at", "3", "--optional", "stow radar-rt-cable"]
    )
    assert code == 2 and "radar-rt-cable" in err


# 9. ticks, reasons and messages


@pytest.mark.parametrize("command", ["replan", "state"])
def test_a_negative_tick_is_a_usage_error(plan_file: Path, command: str) -> None:
    code, out, err = run_main([command, LASER_PATH, str(plan_file), "--at", "-1"])
    assert code == 2 and out == "" and "--at" in err and "Traceback" not in err


def test_no_safe_end_names_the_job_not_the_generic_reason(seed_plan: Plan) -> None:
    # the right arm lost holding the screwdriver at 22: screw2 and screw1 cannot go back
    with pytest.raises(NoPlanError) as caught:
        replan(LASER, seed_plan, 21, Faults(lost_arms=("right-arm",)))
    assert caught.value.proven
    assert caught.value.reason.startswith("no safe end: ")
    assert "no plan can do" not in caught.value.reason


def test_a_state_file_too_big_is_called_a_state_file(tmp_path: Path) -> None:
    path = tmp_path / "state.yaml"
    path.write_bytes(b"\x00\x01binary")
    code, _, err = run_main(["solve", LASER_PATH, "stow", "radar-rt-cable", "--start", str(path)])
    assert code == 2 and "state file" in err and "model file" not in err


def test_the_lns_range_message_allows_zero() -> None:
    code, _, err = run_main(["solve", LASER_PATH, "stow", "radar-rt-cable", "--lns", "-1"])
    assert code == 2 and "positive" not in err and "0" in err


# 4. Ctrl-C and SIGTERM on replan: the best timeline so far, as with solve


@pytest.fixture(scope="module")
def long_replan(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, Path]:
    """A 25-unit generated model and a plan of it, whose replan searches for long."""
    here = tmp_path_factory.mktemp("signals")
    generated = generate_model(25, 1)
    model_path = here / "sat25.yaml"
    model_path.write_text(generated.text, encoding="utf-8")
    model = load_model(model_path)
    base = plan(model, [Goal("stow", generated.target)], SolveOptions(time_limit=3)).plan
    assert base is not None
    plan_path = here / "plan.json"
    plan_path.write_text(base.dumps(), encoding="utf-8")
    return model_path, plan_path


@pytest.mark.parametrize("signum", [signal.SIGINT, signal.SIGTERM])
def test_a_signal_on_replan_keeps_the_best_timeline(
    long_replan: tuple[Path, Path], signum: int
) -> None:
    model_path, plan_path = long_replan
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    command = [sys.executable, "-m", "rplanes", "replan", str(model_path), str(plan_path)]
    command += ["--at", "10", "--time-limit", "100", "--json"]
    with subprocess.Popen(
        command, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=env, cwd=ROOT
    ) as child:
        assert child.stderr is not None
        lines = []
        for line in child.stderr:
            lines.append(line)
            if line.startswith("strategy:"):
                break
        time.sleep(1.0)
        child.send_signal(signum)
        out, err = child.communicate(timeout=30)
    assert child.returncode in (0, 1), "".join(lines) + err
    assert "FATAL" not in err and "Traceback" not in err
    if child.returncode == 0:
        assert "stopped by a signal" in err
        timeline = json.loads(out)
        model = load_model(model_path)
        from rplanes.plan import plan_from_json

        assert check_plan(model, plan_from_json(timeline)) == []


# every answer passes the checker before it leaves (rplanes.check.gate)


def test_a_plan_the_checker_rejects_is_never_returned(monkeypatch: pytest.MonkeyPatch) -> None:
    import rplanes.search.solve as solve_module

    real = solve_module._solve

    def broken(*args: object, **kwargs: object) -> object:
        result = real(*args, **kwargs)  # type: ignore[arg-type]
        acts = [s for s in result.plan.steps if s.kind == "act"]
        result.plan.steps = [s for s in result.plan.steps if s is not acts[0]]  # a job undone
        return result

    monkeypatch.setattr(solve_module, "_solve", broken)
    with pytest.raises(InvalidPlanError) as caught:
        plan(LASER, SEED)
    rule = caught.value.rule
    assert rule.startswith("R")
    code, out, err = run_main(["solve", LASER_PATH, "stow", "radar-rt-cable", "--json"])
    assert (code, out) == (3, "")
    assert "internal error" in err and f"rule {rule}" in err

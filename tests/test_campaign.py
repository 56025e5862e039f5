"""`rplanes campaign`: every single fault at every tick of a plan, replanned and checked.

The campaigns here are of small goals (swap door1 every third tick, adjust-in
screw1): each replan is proven within a fraction of a second, so the lines are
the same however fast the machine, locally and on Dask.
"""

from __future__ import annotations

import contextlib
import io
import json
import os
import signal
import subprocess
import sys
import time
import xml.etree.ElementTree as ET
from dataclasses import replace
from pathlib import Path

import pytest
from svg_util import by_id

from rplanes import load_model
from rplanes.campaign import run as campaign_run
from rplanes.campaign.cases import (
    LOST_ARM,
    STUCK,
    Case,
    campaign_cases,
    campaign_ticks,
    stuck_units,
)
from rplanes.campaign.run import (
    KEPT,
    NO_SAFE_END,
    OUTCOMES,
    RESTORED,
    UNKNOWN,
    run_campaign,
    run_case,
)
from rplanes.campaign.summary import Tally, legend
from rplanes.cli.main import main
from rplanes.load.loader import resolve_goals
from rplanes.model import Goal, Model
from rplanes.plan import Plan
from rplanes.render.gantt import gantt_svg
from rplanes.search.solve import SolveOptions, solve_goals

ROOT = Path(__file__).resolve().parent.parent
LASER = ROOT / "facts" / "laser-station.yaml"


def run_main(argv: list[str]) -> tuple[int, str, str]:
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        code = main(argv)
    return code, out.getvalue(), err.getvalue()


@pytest.fixture(scope="module")
def laser() -> Model:
    return load_model(LASER)


# one branch and bound from the quick plan: the same optimal plan however loaded the
# machine (the default's timed neighbourhood search may find another of the optima)
FIXED = SolveOptions(formulation="fixed", lns=0.0)


def solved(model: Model, *goal: str) -> Plan:
    return solve_goals(model, resolve_goals(model, [Goal(*goal)]), FIXED).plan


@pytest.fixture(scope="module")
def door_plan(laser: Model) -> Plan:
    return solved(laser, "swap", "door1")


def write_plan(plan: Plan, path: Path) -> Path:
    path.write_text(plan.dumps(), encoding="utf-8")
    return path


def lines(path: Path) -> list[str]:
    return path.read_text(encoding="utf-8").splitlines()


def cases_of(model: Model, plan: Plan, every: int = 1) -> list[Case]:
    return campaign_cases(model, LASER.read_text(encoding="utf-8"), str(LASER), plan, every)


# ---------------------------------------------------------------- the cases


def test_faults_are_each_arm_and_each_unit_acted_on_from_the_tick(
    laser: Model, door_plan: Plan
) -> None:
    assert door_plan.makespan == 20
    assert campaign_ticks(door_plan, 3) == [0, 3, 6, 9, 12, 15, 18]
    cases = cases_of(laser, door_plan, 3)
    at_12 = [(c.kind, c.subject) for c in cases if c.tick == 12]
    # from tick 12 the plan acts on screw1, screw2 (screwed back) and new-door, a spare:
    # a spare is no unit, so it is never stuck
    assert at_12 == [
        (LOST_ARM, "right-arm"),
        (LOST_ARM, "left-arm"),
        (STUCK, "screw1"),
        (STUCK, "screw2"),
    ]
    # in the last tick only the screw driven home last is acted on (either screw may be
    # last in an optimal plan: they are alike)
    last = [s.unit for s in door_plan.steps if s.kind == "act" and s.end > 19]
    assert last in (["screw1"], ["screw2"])
    assert stuck_units(laser, door_plan, 19) == last
    assert len({c.id for c in cases}) == len(cases)  # one id per case


def test_a_case_id_is_its_content_not_its_path(laser: Model, door_plan: Plan) -> None:
    text = LASER.read_text(encoding="utf-8")
    here = campaign_cases(laser, text, "a.yaml", door_plan, 3)
    there = campaign_cases(laser, text, "elsewhere/b.yaml", door_plan, 3)
    assert [c.id for c in here] == [c.id for c in there]
    edited = campaign_cases(laser, text + "\n# a comment\n", "a.yaml", door_plan, 3)
    assert not {c.id for c in here} & {c.id for c in edited}


# ---------------------------------------------------------------- one case


def case(cases: list[Case], tick: int, subject: str) -> Case:
    return next(c for c in cases if c.tick == tick and c.subject == subject)


def test_outcomes_kept_restored_and_no_safe_end_in_model_words(
    laser: Model, door_plan: Plan
) -> None:
    cases = cases_of(laser, door_plan)
    kept = run_case(case(cases, 0, "left-arm"))
    assert kept["status"] == KEPT and kept["proven"] and kept["valid"] is True
    assert kept["kept"] == ["swap door1 new-door"] and kept["dropped"] == []
    assert kept["delay"] == kept["makespan"] - 20 > 0  # one arm does it all: later
    restored = run_case(case(cases, 0, "door1"))
    assert restored["status"] == RESTORED and restored["valid"] is True and restored["proven"]
    assert restored["dropped"][0]["goal"] == "swap door1 new-door"
    assert "door1, which is stuck" in restored["dropped"][0]["reason"]
    # at tick 5 the right arm carries screw1 to the tool box (R7: only it may set it down)
    lost = run_case(case(cases, 5, "right-arm"))
    assert lost["status"] == NO_SAFE_END and lost["proven"] is True and lost["valid"] is None
    assert "right-arm is lost carrying screw1" in lost["reason"]


def test_a_timeline_the_checker_rejects_is_recorded_invalid(
    laser: Model, door_plan: Plan, monkeypatch: pytest.MonkeyPatch
) -> None:
    real = campaign_run.replan

    def broken(*args: object, **kwargs: object) -> object:
        result = real(*args, **kwargs)  # type: ignore[arg-type]
        last = result.plan.steps[-1]
        result.plan.steps[-1] = replace(
            last, arm="right-arm" if last.arm != "right-arm" else "left-arm"
        )
        return result

    monkeypatch.setattr(campaign_run, "replan", broken)
    record = run_case(case(cases_of(laser, door_plan), 0, "left-arm"))
    assert record["valid"] is False and "breaks rules" in record["error"]


# ---------------------------------------------------------------- the campaign


def test_local_and_dask_campaigns_give_the_same_lines(
    tmp_path: Path, laser: Model, door_plan: Plan
) -> None:
    distributed = pytest.importorskip("dask.distributed")
    plan = write_plan(door_plan, tmp_path / "door.json")
    local, remote = tmp_path / "local.jsonl", tmp_path / "dask.jsonl"
    argv = ["campaign", str(LASER), str(plan), "--every", "3", "--quiet"]
    code, summary, err = run_main([*argv, "--out", str(local), "--workers", "2"])
    assert code == 0, err
    with distributed.LocalCluster(
        n_workers=1, threads_per_worker=2, processes=False, dashboard_address=None
    ) as cluster:
        code, again, err = run_main(
            [*argv, "--out", str(remote), "--scheduler", cluster.scheduler_address]
        )
    assert code == 0, err
    assert sorted(lines(local)) == sorted(lines(remote))  # the same lines, in any order
    assert summary == again
    records = [json.loads(line) for line in lines(local)]
    assert len(records) == len(cases_of(laser, door_plan, 3))
    assert {r["status"] for r in records} <= set(OUTCOMES)
    # small goals: every timeline proven optimal, every refusal proven
    assert all(r["proven"] for r in records)
    assert UNKNOWN not in {r["status"] for r in records}
    # every timeline was checked, and passed
    assert all(r["valid"] is True for r in records if r["status"] in (KEPT, RESTORED))
    assert {KEPT, RESTORED, NO_SAFE_END} <= {r["status"] for r in records}


def test_a_rerun_replans_nothing_again(tmp_path: Path, laser: Model) -> None:
    plan = write_plan(solved(laser, "adjust-in", "screw1"), tmp_path / "screw.json")
    out = tmp_path / "r.jsonl"
    argv = ["campaign", str(LASER), str(plan), "--out", str(out), "--workers", "1"]
    code, first, err = run_main(argv)
    assert code == 0, err
    count = len(lines(out))
    assert count == 15 and "(0 already done, 15 run)" in err  # 5 ticks, 2 arms, screw1
    code, second, err = run_main(argv)
    assert code == 0 and "(15 already done, 0 run)" in err
    assert len(lines(out)) == count and first == second


def test_summary_per_kind_and_tick_and_strips_under_the_gantt(
    laser: Model, door_plan: Plan, tmp_path: Path
) -> None:
    cases = [c for c in cases_of(laser, door_plan, 5)]
    ran = run_campaign(cases, str(tmp_path / "r.jsonl"), workers=1, progress=False)
    tally = Tally.of(ran.records.values(), (LOST_ARM, STUCK), campaign_ticks(door_plan, 5))
    text = tally.lines()
    assert text[0] == "arm lost:"
    at_5 = next(line for line in text if line.startswith("  tick 5: left-arm"))
    assert "right-arm: no safe end: right-arm is lost carrying screw1" in at_5
    assert "unit stuck:" in text
    strips = tally.strips(laser.robot.arms)
    assert [s.label for s in strips] == ["right-arm lost", "left-arm lost", "unit stuck (worst)"]
    assert [c.start for c in strips[0].cells] == [0, 5, 10, 15]
    root = ET.fromstring(gantt_svg(door_plan, laser.robot.arms, strips))
    ids = by_id(root)
    assert {"strip-0", "strip-1", "strip-2", "box-0", "makespan"} <= set(ids)
    cell = ids["cell-0-1"]
    assert cell.get("data-start") == "5" and "carrying screw1" in (cell.get("data-text") or "")
    assert len(legend()) == 5


def test_gantt_with_strips_written_by_the_command(tmp_path: Path, laser: Model) -> None:
    plan = write_plan(solved(laser, "adjust-in", "screw1"), tmp_path / "screw.json")
    picture = tmp_path / "c.svg"
    code, out, err = run_main(
        ["campaign", str(LASER), str(plan), "--workers", "1", "--gantt", str(picture), "--quiet"]
    )
    assert code == 0, err
    assert out.startswith("campaign of adjust-in screw1 on laser-station (makespan 5), every tick")
    assert (tmp_path / "screw.campaign.jsonl").exists()  # the default results file
    ids = by_id(ET.fromstring(picture.read_text(encoding="utf-8")))
    assert {"strip-0", "strip-1", "strip-2", "cell-2-0"} <= set(ids)


# ---------------------------------------------------------------- bad input


def test_bad_input_exits_2_with_a_reason(tmp_path: Path, laser: Model, door_plan: Plan) -> None:
    plan = write_plan(door_plan, tmp_path / "p.json")
    code, _, err = run_main(["campaign", str(LASER), str(plan), "--faults", "lost-arm,lost-leg"])
    assert code == 2 and "unknown fault kind 'lost-leg'" in err
    code, _, err = run_main(["campaign", str(LASER), "-"])
    assert code == 2 and "needs --out" in err
    code, _, err = run_main(["campaign", str(LASER), str(plan), "--every", "0"])
    assert code == 2
    timeline = replace(door_plan, replanned_at=3)
    code, _, err = run_main(
        ["campaign", str(LASER), str(write_plan(timeline, tmp_path / "t.json"))]
    )
    assert code == 2 and "replanned timeline" in err and "Traceback" not in err
    steps = [*door_plan.steps[:-1], replace(door_plan.steps[-1], start=0, end=1)]
    bad = Plan(door_plan.object, door_plan.goals, steps)
    code, _, err = run_main(["campaign", str(LASER), str(write_plan(bad, tmp_path / "b.json"))])
    assert code == 2 and "no valid plan" in err


# ---------------------------------------------------------------- interrupting


def test_sigterm_stops_the_campaign_between_lines_and_a_rerun_goes_on(
    tmp_path: Path, door_plan: Plan
) -> None:
    plan = write_plan(door_plan, tmp_path / "door.json")
    out = tmp_path / "c.jsonl"
    argv = [sys.executable, "-m", "rplanes", "campaign", str(LASER), str(plan)]
    argv += ["--out", str(out), "--workers", "1", "--quiet"]
    proc = subprocess.Popen(
        argv, start_new_session=True, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True
    )
    try:
        deadline = time.monotonic() + 60
        while not (out.exists() and out.read_text(encoding="utf-8").count("\n") >= 2):
            assert time.monotonic() < deadline and proc.poll() is None
            time.sleep(0.05)
        os.killpg(proc.pid, signal.SIGTERM)
        _, err = proc.communicate(timeout=20)
    finally:
        if proc.poll() is None:
            os.killpg(proc.pid, signal.SIGKILL)
            proc.wait()
    assert proc.returncode == 130 and "interrupted" in err
    text = out.read_text(encoding="utf-8")
    assert text.endswith("\n")  # whole lines only
    done = len(text.splitlines())
    assert 2 <= done < 88
    code, _, err = run_main(
        [
            "campaign",
            str(LASER),
            str(plan),
            "--out",
            str(out),
            "--workers",
            "2",
            "--faults",
            "stuck",
        ]
    )
    assert code == 0, err
    code, _, err = run_main(
        ["campaign", str(LASER), str(plan), "--out", str(out), "--workers", "2"]
    )
    assert code == 0 and f"88 faults ({len(lines(out)) - 0}" not in err
    assert len({json.loads(line)["id"] for line in lines(out)}) == 88

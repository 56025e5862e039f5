"""PDDL export and read-back (rplanes.pddl), round-tripped through a real planner.

The planner is LPG-td, the static binary of the PyPI package up-lpg, which the
test extra installs; it reads the files exactly as `rplanes pddl` wrote them.
Every plan it finds is read back and judged by the independent checker. The
round-trip tests fail, never skip, where the binary is missing on Linux
x86-64 (CI's machine); elsewhere up-lpg ships no binary and they skip.
"""

from __future__ import annotations

import json
import platform
import re
import subprocess
import sys
from collections.abc import Callable
from pathlib import Path

import pytest
from hypothesis import given
from hypothesis import strategies as st

from rplanes import Goal, check_plan, load_model, model_from_text
from rplanes.cli.main import main
from rplanes.model import Model
from rplanes.pddl import (
    PddlError,
    decode,
    domain_text,
    encode,
    pddl_task,
    problem_text,
    read_timed_plan,
    write_pddl,
)
from rplanes.pddl.export import PddlTask
from rplanes.pddl.lpg import lpg_binary, run_lpg

ROOT = Path(__file__).resolve().parent.parent
LASER = str(ROOT / "facts" / "laser-station.yaml")
SATELLITE = str(ROOT / "facts" / "simple-satellite.yaml")
IDENT = re.compile(r"^[a-z][a-z0-9_-]*$")

ON_CI_PLATFORM = sys.platform == "linux" and platform.machine() in ("x86_64", "AMD64")


@pytest.fixture(scope="module")
def lpg() -> Path:
    """Return LPG's binary: fail where CI runs and it is missing, skip where up-lpg has none."""
    binary = lpg_binary()
    if binary is None:
        if ON_CI_PLATFORM:
            pytest.fail("up-lpg is not installed: pip install -e '.[test]'")
        pytest.skip(f"up-lpg ships no LPG binary for {sys.platform}/{platform.machine()}")
    return binary


# ---------------------------------------------------------------- names


@given(st.text(), st.sampled_from(["pl", "pt", "arm", "tl"]))
def test_any_name_encodes_to_a_pddl_identifier_and_back(name: str, prefix: str) -> None:
    ident = encode(prefix, name)
    assert IDENT.match(ident)
    assert decode(prefix, ident) == name
    assert decode(prefix, ident.upper()) == name  # planners may print upper case


@given(st.text(), st.text())
def test_two_names_never_share_an_identifier(a: str, b: str) -> None:
    if a != b:
        assert encode("pl", a) != encode("pl", b)
    assert encode("pl", a) != encode("pt", b)


def test_encoding_keeps_plain_names_readable() -> None:
    assert encode("pl", "radar-rt-cable") == "pl-radar-rt-cable"
    assert encode("pt", "Door 1;(x)") == "pt-_44_oor_20_1_3b__28_x_29_"
    with pytest.raises(PddlError):
        decode("pl", "pt-door1")
    with pytest.raises(PddlError):
        decode("pl", "pl-a_zz_")


# ---------------------------------------------------------------- export

STRANGE = """\
object: "Odd Station (v2); at"
robot:
  arms: ["Right Arm", "and"]
  bare: {"Right Arm": "grip_R", "and": "1"}
  tools: ["Schraubenzieher ä"]
  tool-rack: "rack)"
families:
  screw:
    tool: "Schraubenzieher ä"
    arms: ["Right Arm", "and"]
    actions:
      detach: [unscrew, outset]
      stow: ["slide in", "bin;1"]
      unstow: [slide-out, freespace]
      attach: [screw, inset]
  door:
    tool: bare
    arms: ["and", "Right Arm"]
    actions:
      detach: ["OPEN", station]
      attach: [close, station]
      adjust-in: [close, closed]
    dismantle: [detach]
    reassemble: [attach]
units:
  "Screw (1)": {family: screw, comes-before: ["no"]}
  "no": {family: door}
"""


def strange_model() -> Model:
    return model_from_text(STRANGE, "strange.yaml")


def test_the_export_has_only_valid_identifiers_whatever_the_names() -> None:
    task = pddl_task(strange_model(), [Goal("adjust-in", "no")])
    for text in (domain_text(task), problem_text(task)):
        code = "\n".join(line.split(";", 1)[0] for line in text.splitlines())
        assert code.isascii()
        assert code.count("(") == code.count(")")
        for token in re.findall(r"[^\s()]+", code):
            assert (
                token.startswith((":", "?"))
                or token in ("-", "=")
                or token.isdigit()
                or (IDENT.match(token))
            ), token


def test_the_export_states_the_jobs_and_the_model_durations() -> None:
    model = load_model(LASER)
    task = pddl_task(model, [Goal("stow", "radar-rt-cable")], time_scale=10)
    domain, problem = domain_text(task), problem_text(task)
    assert domain.count("(:durative-action ") == 3 + len(task.jobs) == 3 + 18
    assert "(:requirements :strips :typing :durative-actions)" in domain
    assert "(= ?duration 10)" in domain
    assert all(f"(done {task.job_object(i)})" in problem for i in range(len(task.jobs)))
    assert "(holds arm-right-arm tl-null-tool-1)" in problem
    assert "(in-rack tl-screwdriver)" in problem
    assert "robot-free" not in domain
    assert "(robot-free rb)" in problem_text(
        pddl_task(model, [Goal("stow", "blanket")], serial=True)
    )


def test_first_choice_leaves_each_job_its_first_arm_only() -> None:
    model = load_model(LASER)
    both = problem_text(pddl_task(model, [Goal("stow", "blanket")]))
    first = problem_text(pddl_task(model, [Goal("stow", "blanket")], first_choice=True))
    task = pddl_task(model, [Goal("stow", "blanket")], first_choice=True)
    assert first.count("(may-do ") == len(task.jobs) < both.count("(may-do ")
    assert "(:metric minimize (total-time))" in first


def test_model_durations_scale_into_the_pddl() -> None:
    model = model_from_text(STRANGE + "durations: {move: 3, unscrew: 2}\n")
    task = pddl_task(model, [Goal("adjust-in", "no")])
    actions = domain_text(task).split("(:durative-action ")[1:]
    ticks = {a.split()[0]: a.split("(= ?duration ")[1].split(")")[0] for a in actions}
    assert ticks["move"] == "300"
    assert ticks["release"] == ticks["acquire"] == "100"
    unscrew = [name for name in ticks if "-unscrew-" in name]
    assert unscrew and all(ticks[n] == "200" for n in unscrew)


# ---------------------------------------------------------------- read-back


def test_reading_accepts_planner_dialects_and_skips_chatter() -> None:
    task = pddl_task(load_model(LASER), [Goal("adjust-in", "screw1")])
    text = (
        "; Version LPG-td-1.4\nPlan found:\n\n"
        "0.0002:   (MOVE ARM-RIGHT-ARM PL-HOME PL-TOOLBOX) [100.0000])\n"
        "100.100: (release arm-right-arm tl-null-tool-1) [100.000] ; a comment\n"
        "200.2: (acquire arm-right-arm tl-screwdriver) [100]\n"
        "300.3:(move arm-right-arm pl-toolbox pl-screw1)[100.0]\n"
        f"400.4: ({task.action_name(0)} arm-right-arm tl-screwdriver) [100.0]\n"
    )
    plan = read_timed_plan(task, text)
    assert [(s.start, s.end, s.kind) for s in plan.steps] == [
        (0, 1, "move"),
        (1, 2, "release"),
        (2, 3, "acquire"),
        (3, 4, "move"),
        (4, 5, "act"),
    ]
    assert [s.text for s in plan.steps][-1] == "(SCREW SCREW1 TO INSET)"
    assert check_plan(task.model, plan) == []


@pytest.mark.parametrize(
    "line, message",
    [
        ("0.0: (fly arm-right-arm) [100]", "no action of this task"),
        ("0.0: (move arm-right-arm pl-home) [100]", "takes 3 arguments"),
        ("0.0: (move arm-lost pl-home pl-toolbox) [100]", "names no arm"),
        ("0.0: (move arm-right-arm pl-home pl-nowhere) [100]", "names no place"),
        ("0.0: (release arm-right-arm tl-null-tool-1 [100]", "not `TIME:"),
        ("0.0: () [100]", "no name"),
    ],
)
def test_a_plan_line_that_names_nothing_of_the_task_is_an_error(line: str, message: str) -> None:
    task = pddl_task(load_model(LASER), [Goal("adjust-in", "screw1")])
    with pytest.raises(PddlError, match=re.escape(message)):
        read_timed_plan(task, line)


def _good_text(task: PddlTask) -> str:
    return (
        "0.0: (move arm-right-arm pl-home pl-toolbox) [100]\n"
        "100.1: (release arm-right-arm tl-null-tool-1) [100]\n"
        "200.2: (acquire arm-right-arm tl-screwdriver) [100]\n"
        "300.3: (move arm-right-arm pl-toolbox pl-screw1) [100]\n"
        f"400.4: ({task.action_name(0)} arm-right-arm tl-screwdriver) [100]\n"
    )


@pytest.mark.parametrize(
    "edit, rule",
    [
        (lambda t: "".join(t.splitlines(True)[:2] + t.splitlines(True)[3:]), "R2"),  # no acquire
        (lambda t: t.replace("300.3: (move", "250.3: (move"), "R1"),  # overlaps the acquire
        (lambda t: t.replace("pl-toolbox pl-screw1", "pl-toolbox pl-home"), "R3"),
        (lambda t: t.rsplit("\n", 2)[0] + "\n", "R10"),  # the job is never done
        (
            lambda t: t.replace("[100]\n", "[200]\n", 1),
            "R1",
        ),  # a move of two ticks: not the model's duration
    ],
)
def test_a_broken_planner_plan_reads_back_as_broken(edit: Callable[[str], str], rule: str) -> None:
    task = pddl_task(load_model(LASER), [Goal("adjust-in", "screw1")])
    assert check_plan(task.model, read_timed_plan(task, _good_text(task))) == []
    text = edit(_good_text(task))
    found = check_plan(task.model, read_timed_plan(task, text))
    assert rule in {v.rule for v in found}, found


# ---------------------------------------------------------------- round trips through LPG

ROUND_TRIPS = [
    (LASER, [Goal("adjust-in", "screw1")], False),
    (LASER, [Goal("adjust-in", "door1")], False),
    (SATELLITE, [Goal("swap", "latch-a1")], False),
    (SATELLITE, [Goal("stow", "door-a")], False),
    (SATELLITE, [Goal("swap", "latch-a1")], True),
    (LASER, [Goal("stow", "radar-rt-cable")], False),
]


@pytest.mark.parametrize("path, goals, serial", ROUND_TRIPS)
def test_lpg_plans_for_the_export_pass_the_checker(
    lpg: Path, tmp_path: Path, path: str, goals: list[Goal], serial: bool
) -> None:
    task = pddl_task(load_model(path), goals, serial=serial)
    domain, problem = write_pddl(task, tmp_path)
    plans = run_lpg(domain, problem, timeout=60)
    assert plans, "LPG found no plan"
    plan = read_timed_plan(task, plans[-1])
    assert plan.steps
    assert check_plan(task.model, plan, serial=serial) == []


def test_lpg_solves_a_model_of_strange_names(lpg: Path, tmp_path: Path) -> None:
    model = strange_model()
    task = pddl_task(model, [Goal("adjust-in", "no")])
    plans = run_lpg(*write_pddl(task, tmp_path), timeout=60)
    assert plans
    plan = read_timed_plan(task, plans[-1])
    assert check_plan(model, plan) == []
    assert {s.arm for s in plan.steps} <= {"Right Arm", "and"}
    assert any(s.unit == "Screw (1)" for s in plan.steps)


def test_the_cli_round_trip_through_lpg(lpg: Path, tmp_path: Path) -> None:
    goal = "swap latch-a1"
    out = tmp_path / "pddl"
    assert main(["pddl", SATELLITE, goal, "--out", str(out)]) == 0
    plans = run_lpg(out / "domain.pddl", out / "problem.pddl", timeout=60)
    assert plans
    planfile = tmp_path / "lpg.plan"
    planfile.write_text(plans[-1], encoding="utf-8")
    plan_json = tmp_path / "plan.json"
    assert main(["pddl-plan", SATELLITE, goal, str(planfile), "--out", str(plan_json)]) == 0
    assert json.loads(plan_json.read_text(encoding="utf-8"))["goals"][0]["replacement"]
    assert main(["check", SATELLITE, str(plan_json)]) == 0


def test_the_cli_reports_a_bad_plan_file_as_bad_input(tmp_path: Path) -> None:
    planfile = tmp_path / "bad.plan"
    planfile.write_text("0.0: (teleport arm-right-arm) [1]\n", encoding="utf-8")
    cmd = [sys.executable, "-m", "rplanes", "pddl-plan", LASER, "adjust-in screw1", str(planfile)]
    done = subprocess.run(cmd, capture_output=True, text=True, check=False)
    assert done.returncode == 2
    assert "no action of this task" in done.stderr
    assert "Traceback" not in done.stderr

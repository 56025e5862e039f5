"""Tests of the `rplanes` command: in-process through `main`, and a few real processes."""

from __future__ import annotations

import contextlib
import io
import json
import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from rplanes.cli.main import main
from rplanes.model import Goal
from rplanes.plan import Plan, Step
from rplanes.render.text import makespan_line, plan_table

ROOT = Path(__file__).resolve().parent.parent
LASER = str(ROOT / "facts" / "laser-station.yaml")
SATELLITE = str(ROOT / "facts" / "simple-satellite.yaml")
SYNTAX = str(ROOT / "tests" / "data" / "bad" / "syntax.yaml")
STOW_CABLE = ["solve", LASER, "stow", "radar-rt-cable"]

# A knob only the left arm can turn (its tool is the left arm's bare tool) but
# whose first arm is the right: with --first-choice no arm may act on it.
KNOB = """\
object: one-knob
robot:
  arms: [right-arm, left-arm]
  bare: {right-arm: null-tool-1, left-arm: null-tool-2}
  tool-rack: toolbox
families:
  knob:
    tool: null-tool-2
    arms: [right-arm, left-arm]
    actions:
      detach: [unclip, freespace]
      remove: [unclip, freespace]
      stow: [drop, bin]
      unstow: [pick, freespace]
      attach: [clip, panel]
      replace: [clip, panel]
      adjust-in: [turn-in, inboard]
units:
  knob1: {family: knob}
"""


def run_main(argv: list[str], stdin: str = "") -> tuple[int, str, str]:
    """Run `main(argv)` in-process; return (exit code, stdout, stderr)."""
    out, err = io.StringIO(), io.StringIO()
    old_stdin = sys.stdin
    sys.stdin = io.StringIO(stdin)
    try:
        with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
            code = main(argv)
    finally:
        sys.stdin = old_stdin
    return code, out.getvalue(), err.getvalue()


def run_process(args: list[str], stdin: str = "") -> subprocess.CompletedProcess[str]:
    """Run `python -m rplanes ARGS` in a fresh process, importing this source tree."""
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    return subprocess.run(
        [sys.executable, "-m", "rplanes", *args],
        input=stdin,
        capture_output=True,
        text=True,
        env=env,
        cwd=ROOT,
        timeout=120,
        check=False,
    )


@pytest.fixture(scope="module")
def plan_text() -> str:
    """Return the plan file `rplanes solve --json` prints for stow radar-rt-cable."""
    code, out, _ = run_main([*STOW_CABLE, "--json", "--quiet"])
    assert code == 0
    return out


@pytest.fixture
def knob_model(tmp_path: Path) -> str:
    path = tmp_path / "knob.yaml"
    path.write_text(KNOB, encoding="utf-8")
    return str(path)


# ---------------------------------------------------------------- solve


def test_solve_json_is_the_optimal_plan_file(plan_text: str) -> None:
    data = json.loads(plan_text)
    assert data["object"] == "laser-station"
    assert data["goals"] == [{"script": "stow", "target": "radar-rt-cable", "replacement": None}]
    assert data["makespan"] == 30
    assert data["optimal"] is True
    assert max(step["end"] for step in data["steps"]) == 30


def test_check_accepts_the_solved_plan(plan_text: str, tmp_path: Path) -> None:
    path = tmp_path / "plan.json"
    path.write_text(plan_text, encoding="utf-8")
    steps = len(json.loads(plan_text)["steps"])
    code, out, err = run_main(["check", LASER, str(path)])
    assert (code, err) == (0, "")
    assert out == (
        f"valid: {steps} steps, makespan 30\n"
        "lower bound 30: not disproved by the quick plan (makespan 32); "
        "only a solve proves a bound\n"
    )


def test_solve_text_has_one_column_per_arm_and_the_makespan_line() -> None:
    code, out, err = run_main(STOW_CABLE)
    assert code == 0
    lines = out.splitlines()
    assert re.fullmatch(r"tick \| right-arm +\| left-arm", lines[0])
    assert re.fullmatch(r"-+\+-+\+-+", lines[1])
    assert lines[-1] == "makespan 30, proven optimal (makespan / lower bound = 1.00)"
    rows = lines[2:-1]
    assert all(re.match(r" *\d+ \| ", row) for row in rows)
    assert any("(UNSCREW SCREW1)" in row for row in rows)
    assert "makespan 30 at" in err  # progress goes to stderr


def test_quiet_prints_nothing_on_stderr() -> None:
    code, out, err = run_main(["solve", LASER, "adjust-in", "screw1", "--quiet"])
    assert (code, err) == (0, "")
    assert out.splitlines()[-1] == "makespan 5, proven optimal (makespan / lower bound = 1.00)"


def test_json_stdout_holds_only_the_plan_and_progress_goes_to_stderr() -> None:
    code, out, err = run_main(["solve", LASER, "adjust-in", "screw1", "--json"])
    assert code == 0
    assert json.loads(out)["makespan"] == 5
    assert "makespan 5, proven optimal" in err


def test_goals_by_option_equal_goals_by_position() -> None:
    by_position = run_main(["solve", LASER, "swap", "door1", "--replacement", "new-door", "--json"])
    by_option = run_main(["solve", LASER, "--goal", "swap door1 new-door", "--json"])
    assert by_position[0] == by_option[0] == 0
    first, second = json.loads(by_position[1]), json.loads(by_option[1])
    assert first["goals"] == second["goals"]
    assert first["goals"][0]["replacement"] == "new-door"
    assert first["makespan"] == second["makespan"]


def test_a_swap_without_replacement_gets_a_spare_of_the_family() -> None:
    code, out, _ = run_main(["solve", LASER, "swap", "door1", "--json", "--quiet"])
    assert code == 0
    assert json.loads(out)["goals"][0]["replacement"] == "new-door"


def test_several_goals_make_one_plan() -> None:
    argv = ["solve", LASER, "--goal", "adjust-in screw1", "--goal", "adjust-out screw2"]
    code, out, _ = run_main([*argv, "--json", "--quiet"])
    assert code == 0
    assert [g["target"] for g in json.loads(out)["goals"]] == ["screw1", "screw2"]


def test_fixed_formulation_finds_the_same_makespan() -> None:
    code, out, _ = run_main([*STOW_CABLE, "--formulation", "fixed", "--quiet"])
    assert code == 0
    assert out.splitlines()[-1] == "makespan 30, proven optimal (makespan / lower bound = 1.00)"


def test_neighbourhood_search_is_asked_for_and_said() -> None:
    code, out, err = run_main([*STOW_CABLE, "--formulation", "bisect", "--lns", "0.5"])
    assert code == 0
    assert "strategy: bisect after LNS 0.5 s windows (1 round), about " in err
    assert out.splitlines()[-1] == "makespan 30, proven optimal (makespan / lower bound = 1.00)"
    code, _, err = run_main([*STOW_CABLE, "--formulation", "bisect", "--lns", "0"])
    assert code == 0 and "strategy: bisect, about " in err


def test_serial_first_choice_plan_passes_the_checker_in_those_modes(tmp_path: Path) -> None:
    modes = ["--serial", "--first-choice"]
    code, out, _ = run_main([*STOW_CABLE, *modes, "--json", "--quiet"])
    assert code == 0
    path = tmp_path / "serial.json"
    path.write_text(out, encoding="utf-8")
    assert run_main(["check", LASER, str(path), *modes])[0] == 0


def test_a_time_limited_run_prints_a_plan_and_exits_0(tmp_path: Path) -> None:
    code, out, _ = run_main([*STOW_CABLE, "--time-limit", "0.001", "--quiet"])
    assert code == 0
    assert re.fullmatch(
        r"makespan \d+, not proven optimal \(lower bound \d+.*\)", out.splitlines()[-1]
    )
    code, out, _ = run_main([*STOW_CABLE, "--time-limit", "0.001", "--quiet", "--json"])
    path = tmp_path / "limited.json"
    path.write_text(out, encoding="utf-8")
    assert json.loads(out)["optimal"] is False
    assert run_main(["check", LASER, str(path)])[0] == 0


def test_no_plan_exits_1_and_says_it_is_proven(knob_model: str) -> None:
    assert run_main(["solve", knob_model, "adjust-in", "knob1", "--quiet"])[0] == 0
    code, out, err = run_main(["solve", knob_model, "adjust-in", "knob1", "--first-choice"])
    assert (code, out) == (1, "")
    assert "no plan: proven impossible" in err


# ---------------------------------------------------------------- bad input


@pytest.mark.parametrize(
    ("argv", "expected"),
    [
        (["solve", LASER, "stow", "nosuch"], r"goals\[0\]\.target: nosuch is not a unit"),
        (["solve", LASER, "sawp", "screw1"], r"goals\[0\]\.script: unknown script sawp"),
        (
            ["solve", LASER, "stow", "screw1", "--goal", "swap door1 new-cable"],
            r"goals\[1\]\.replacement: new-cable is of family cable",
        ),
        (["solve", SYNTAX, "stow", "x"], r"syntax\.yaml:5:7: YAML syntax error"),
        (["solve", "nope.yaml", "stow", "x"], r"nope\.yaml: cannot read the model file"),
        (["solve", LASER, "--goal", "stow"], r"bad goal 'stow'"),
        (["solve", LASER, "--goal", "a b c d"], r"bad goal 'a b c d'"),
        (["solve", LASER, "--goal", "stow 'door 1"], r"bad goal .*: no closing quotation"),
        (["explain", LASER, "stow", "door1", "--goal", "stow"], r"bad goal 'stow': .*found 1"),
        (["pddl", LASER, "stow", "--out", "x"], r"bad goal 'stow': .*2 or 3 words"),
        (["solve", LASER, "stow", "screw1", "--time-limit", "abc"], r"not a number of seconds"),
        (["solve", LASER, "stow", "screw1", "--time-limit", "-1"], r"positive number"),
        (["solve", LASER, "stow", "screw1", "--lns", "-2"], r"from 0 \(off\) to"),
        (["solve", LASER, "stow", "screw1", "--threads", "0"], r"from 1 to 64"),
        (["solve", LASER, "stow", "screw1", "--formulation", "x"], r"invalid choice"),
        (["solve", LASER, "stow"], r"needs a TARGET"),
        (["solve", LASER], r"give a goal"),
        (["solve", LASER, "--replacement", "x", "--goal", "swap door1"], r"--replacement goes"),
        (["check", LASER, "nope.json"], r"nope\.json: cannot read"),
        (["show", LASER, "--target", "nosuch"], r"nosuch is not a unit"),
        (["show", LASER, "--target", "new-cable"], r"new-cable is a spare"),
        (["facts", LASER, "stow"], r"bad goal 'stow'"),
        (["facts", LASER, "stow ''"], r"bad goal .*an empty word"),
        (["facts", LASER, "stow nosuch"], r"goals\[0\]\.target"),
        (["facts"], r"give a MODEL"),
        (["facts", LASER, "--encodings"], r"--encodings takes no MODEL"),
        ([], r"usage: rplanes"),
    ],
)
def test_bad_input_exits_2_with_a_message(argv: list[str], expected: str) -> None:
    code, out, err = run_main(argv)
    assert (code, out) == (2, "")
    assert re.search(expected, err), err


def test_every_problem_of_a_model_is_printed_with_its_key(tmp_path: Path) -> None:
    path = tmp_path / "two.yaml"
    text = KNOB.replace("family: knob}", "family: knbo}").replace("tool-rack: toolbox", "")
    path.write_text(text, encoding="utf-8")
    code, _, err = run_main(["solve", str(path), "adjust-in", "knob1"])
    assert code == 2
    lines = err.splitlines()
    assert any("robot.tool-rack" in line for line in lines)
    assert any("units.knob1.family" in line and "did you mean knob" in line for line in lines)


def test_goal_problems_say_which_goal_is_which() -> None:
    code, _, err = run_main(["solve", LASER, "stow", "nosuch"])
    assert code == 2
    assert "(goals[0] is `stow nosuch`)" in err


def test_a_malformed_plan_file_exits_2(tmp_path: Path) -> None:
    path = tmp_path / "bad.json"
    path.write_text('{"object": "laser-station"}', encoding="utf-8")
    code, _, err = run_main(["check", LASER, str(path)])
    assert code == 2
    assert "missing key 'goals'" in err
    code, _, err = run_main(["check", LASER, "-"], stdin="{")
    assert code == 2
    assert "<stdin>:" in err


# ---------------------------------------------------------------- check


def test_check_reports_a_moved_step_with_its_rule(plan_text: str, tmp_path: Path) -> None:
    data = json.loads(plan_text)
    door = next(s for s in data["steps"] if s["text"] == "(OPEN DOOR1)")
    door["start"], door["end"] = 0, 1  # before the screws are out, and before the move
    path = tmp_path / "tampered.json"
    path.write_text(json.dumps(data), encoding="utf-8")
    code, out, _ = run_main(["check", LASER, str(path)])
    assert code == 1
    lines = out.splitlines()
    assert any(re.match(r"R\d+ tick 0 \S+-arm: ", line) for line in lines)
    assert re.fullmatch(r"invalid: \d+ violations?", lines[-1])


def test_check_reads_a_plan_on_stdin(plan_text: str) -> None:
    code, out, _ = run_main(["check", LASER, "-"], stdin=plan_text)
    assert code == 0
    assert out.startswith("valid: ")


def test_check_in_serial_mode_rejects_a_parallel_plan(plan_text: str) -> None:
    code, out, _ = run_main(["check", LASER, "-", "--serial"], stdin=plan_text)
    assert code == 1
    assert re.search(r"^serial tick \d+", out, re.MULTILINE)


# ---------------------------------------------------------------- facts and show


def test_facts_prints_the_model_and_goal_facts() -> None:
    code, out, _ = run_main(["facts", LASER, "stow radar-rt-cable"])
    assert code == 0
    assert 'comes_before("screw1","door1").' in out.splitlines()
    assert 'target(1,"radar-rt-cable").' in out
    assert out.startswith("% ")


def test_facts_fill_in_a_swap_replacement() -> None:
    code, out, _ = run_main(["facts", LASER, "swap door1"])
    assert code == 0
    assert 'replacement(1,"new-door").' in out


def test_facts_encodings_lists_existing_lp_files() -> None:
    code, out, _ = run_main(["facts", "--encodings"])
    assert code == 0
    paths = out.split()
    assert paths and all(p.endswith(".lp") and Path(p).is_file() for p in paths)
    assert any(p.endswith("schedule.lp") for p in paths)


def test_show_lists_units_spares_and_scripts() -> None:
    code, out, _ = run_main(["show", LASER])
    assert code == 0
    assert re.search(r"^  screw1 +screw +screwdriver +right-arm, left-arm +- +door1$", out, re.M)
    assert re.search(r"^  new-cable +cable +bare +left-arm, right-arm +toolbox$", out, re.M)
    assert re.search(r"^  stow: +remove target, stow target$", out, re.M)


def test_show_target_gives_dismantle_set_and_allowed_scripts() -> None:
    code, out, _ = run_main(["show", LASER, "--target", "radar-rt-cable"])
    assert code == 0
    assert "dismantle set (4): screw1, screw2, door1, blanket" in out
    assert "    stow: yes" in out
    assert "    swap: yes (replacement new-cable)" in out
    assert "    adjust-in: no" in out


def test_show_reads_the_second_model() -> None:
    assert run_main(["show", SATELLITE])[0] == 0


@pytest.mark.parametrize("command", [[], ["solve"], ["check"], ["facts"], ["show"]])
def test_help_everywhere(command: list[str]) -> None:
    code, out, _ = run_main([*command, "--help"])
    assert code == 0
    assert out.startswith("usage: rplanes")


# ---------------------------------------------------------------- render


def _step(start: int, end: int, arm: str, text: str) -> Step:
    return Step(start, end, arm, "move", "home", text)


def test_plan_table_puts_each_step_at_its_start_tick() -> None:
    plan = Plan(
        "o",
        [Goal("stow", "u")],
        [
            _step(0, 3, "right-arm", "(LONG)"),
            _step(1, 2, "left-arm", "(B)"),
            _step(12, 13, "left-arm", "(C)"),
        ],
    )
    assert plan_table(plan, ["right-arm", "left-arm"]) == (
        "tick | right-arm | left-arm\n"
        "-----+-----------+---------\n"
        "   0 | (LONG)    |\n"
        "   1 |           | (B)\n"
        "  12 |           | (C)"
    )


def test_makespan_line_says_what_is_proven() -> None:
    plan = Plan("o", [], [_step(0, 7, "right-arm", "(A)")])
    assert makespan_line(plan, 3) == (
        "makespan 7, not proven optimal (lower bound 3; makespan / lower bound = 2.33)"
    )
    assert makespan_line(plan, 7).startswith("makespan 7, not proven optimal (lower bound 7:")
    plan.optimal = True
    assert makespan_line(plan, 7) == "makespan 7, proven optimal (makespan / lower bound = 1.00)"


# ---------------------------------------------------------------- real processes


def test_process_solve_json_then_check_on_stdin() -> None:
    solved = run_process([*STOW_CABLE, "--json"])
    assert solved.returncode == 0, solved.stderr
    assert "makespan 30 at" in solved.stderr
    checked = run_process(["check", LASER, "-"], stdin=solved.stdout)
    assert checked.returncode == 0, checked.stdout
    assert checked.stdout.startswith("valid: 44 steps, makespan 30\nlower bound 30: ")


@pytest.mark.parametrize(
    ("argv", "expected"),
    [
        (["solve", SYNTAX, "stow", "x"], "syntax.yaml:5:7"),
        (["solve", "nope.yaml", "stow", "x"], "nope.yaml"),
        (["solve", LASER, "stow", "nosuch"], "goals[0].target"),
        (["check", LASER, "-"], "<stdin>:1:1"),
    ],
)
def test_process_bad_input_exits_2_without_a_traceback(argv: list[str], expected: str) -> None:
    done = run_process(argv, stdin="")
    assert done.returncode == 2
    assert expected in done.stderr
    assert "Traceback" not in done.stderr


def test_process_no_plan_exits_1(knob_model: str) -> None:
    done = run_process(["solve", knob_model, "adjust-in", "knob1", "--first-choice"])
    assert done.returncode == 1
    assert "Traceback" not in done.stderr


def test_process_stops_quietly_when_stdout_is_closed() -> None:
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    command = [sys.executable, "-m", "rplanes", *STOW_CABLE, "--quiet"]
    with subprocess.Popen(
        command, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=env
    ) as child:
        assert child.stdout is not None and child.stderr is not None
        child.stdout.close()  # long before the plan is printed
        err = child.stderr.read()
        assert child.wait(timeout=120) == 141
    assert "Traceback" not in err
    assert "Broken pipe" not in err


def test_console_script_runs() -> None:
    script = shutil.which("rplanes", path=str(Path(sys.executable).parent))
    if script is None:
        pytest.skip("the rplanes console script is not installed in this environment")
    done = subprocess.run(
        [script, "show", LASER], capture_output=True, text=True, timeout=60, check=False
    )
    assert done.returncode == 0, done.stderr
    assert "units (12):" in done.stdout

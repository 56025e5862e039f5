"""The one goal syntax, `SCRIPT TARGET [SPARE]` with shell quoting, in the CLI and batch file."""

from __future__ import annotations

import contextlib
import io
import json
from pathlib import Path
from typing import Any

import pytest
import yaml

from rplanes.batch.tasks import TasksFileError, load_tasks
from rplanes.cli.main import main
from rplanes.load.goals import GoalSyntaxError, parse_goal
from rplanes.model import Goal

LASER = Path(__file__).resolve().parent.parent / "facts" / "laser-station.yaml"


@pytest.mark.parametrize(
    ("text", "goal"),
    [
        ("stow door1", Goal("stow", "door1")),
        ("  swap   door1 new-door ", Goal("swap", "door1", "new-door")),
        ("adjust-in 'x :- y.'", Goal("adjust-in", "x :- y.")),
        ('stow "Q\'s part"', Goal("stow", "Q's part")),
        ("swap 'door 1' 'new door'", Goal("swap", "door 1", "new door")),
        ("stow x#1", Goal("stow", "x#1")),  # no comments: `#` is part of a name
    ],
)
def test_a_goal_string_gives_its_goal(text: str, goal: Goal) -> None:
    assert parse_goal(text) == goal


@pytest.mark.parametrize(
    ("text", "reason"),
    [
        ("stow", "a goal is one string of 2 or 3 words, found 1: 'stow'"),
        ("a b c d", "a goal is one string of 2 or 3 words, found 4: 'a' 'b' 'c' 'd'"),
        ("", "a goal is one string of 2 or 3 words, found none"),
        ("stow 'door 1", "no closing quotation; quote a name that holds spaces or quotes"),
        ("stow ''", "a goal names an empty word ''; write a name"),
    ],
)
def test_a_bad_goal_string_says_what_is_wrong(text: str, reason: str) -> None:
    with pytest.raises(GoalSyntaxError) as caught:
        parse_goal(text)
    assert caught.value.text == text
    assert caught.value.reason.startswith(reason)
    assert str(caught.value) == f"bad goal {text!r}: {caught.value.reason}"


def _renamed(data: Any, old: str, new: str) -> Any:
    """Return YAML data with every name `old` (key or value) renamed `new`."""
    if isinstance(data, dict):
        return {_renamed(k, old, new): _renamed(v, old, new) for k, v in data.items()}
    if isinstance(data, list):
        return [_renamed(x, old, new) for x in data]
    return new if data == old else data


def _batch(tmp_path: Path, goal: str) -> Path:
    """Write the laser station with door1 called `door 1`, and a tasks file with `goal`."""
    model = _renamed(yaml.safe_load(LASER.read_text(encoding="utf-8")), "door1", "door 1")
    (tmp_path / "m.yaml").write_text(yaml.safe_dump(model, sort_keys=False), encoding="utf-8")
    path = tmp_path / "tasks.yaml"
    path.write_text(yaml.safe_dump({"tasks": [{"model": "m.yaml", "goals": [goal]}]}), "utf-8")
    return path


def test_the_batch_file_takes_quoted_names(tmp_path: Path) -> None:
    (task,) = load_tasks(_batch(tmp_path, "swap 'door 1'")).tasks
    assert task.error is None
    assert task.goals == (Goal("swap", "door 1", "new-door"),)


def test_the_batch_file_names_an_unclosed_quote(tmp_path: Path) -> None:
    path = _batch(tmp_path, "swap 'door 1")
    with pytest.raises(TasksFileError) as caught:
        load_tasks(path)
    (problem,) = caught.value.problems
    assert problem.key == "tasks[0].goals[0]"
    assert problem.message.startswith("no closing quotation")
    assert problem.fix.startswith('write "SCRIPT TARGET [SPARE]"')


def _model(tmp_path: Path) -> str:
    """Write the laser station with door1 called `door 1`; return its path."""
    model = _renamed(yaml.safe_load(LASER.read_text(encoding="utf-8")), "door1", "door 1")
    path = tmp_path / "m.yaml"
    path.write_text(yaml.safe_dump(model, sort_keys=False), encoding="utf-8")
    return str(path)


def _run(argv: list[str]) -> tuple[int, str, str]:
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        code = main(argv)
    return code, out.getvalue(), err.getvalue()


def test_solve_takes_a_quoted_name_in_a_goal(tmp_path: Path) -> None:
    code, out, _ = _run(["solve", _model(tmp_path), "--goal", "swap 'door 1'", "--json", "--quiet"])
    assert code == 0
    plan = json.loads(out)
    assert plan["goals"] == [{"script": "swap", "target": "door 1", "replacement": "new-door"}]
    assert (plan["makespan"], plan["optimal"]) == (20, True)  # as swap door1 on the laser station


def test_facts_takes_a_quoted_name_in_a_goal(tmp_path: Path) -> None:
    code, out, _ = _run(["facts", _model(tmp_path), "stow 'door 1'"])
    assert code == 0
    assert 'target(1,"door 1").' in out.splitlines()

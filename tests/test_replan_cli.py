"""`rplanes replan`, `rplanes state`, `--start STATE.yaml` and state files (docs/replan.md)."""

from __future__ import annotations

import json
from pathlib import Path

import jsonschema
import pytest
import yaml
from test_cli import LASER, run_main

from rplanes.load.loader import load_model
from rplanes.load.schema import state_schema
from rplanes.load.state import state_data, state_from_text
from rplanes.model import StartState, default_start


@pytest.fixture(scope="module")
def plan_file(tmp_path_factory: pytest.TempPathFactory) -> Path:
    code, out, _ = run_main(["solve", LASER, "stow", "radar-rt-cable", "--json", "--quiet"])
    assert code == 0
    path = tmp_path_factory.mktemp("replan") / "plan.json"
    path.write_text(out, encoding="utf-8")
    return path


def test_replan_writes_a_timeline_the_checker_accepts(plan_file: Path, tmp_path: Path) -> None:
    code, out, _ = run_main(
        ["replan", LASER, str(plan_file), "--at", "5", "--stuck", "door1", "--json", "--quiet"]
    )
    assert code == 0
    data = json.loads(out)
    assert (data["replanned_at"], data["faults"]) == (5, {"lost_arms": [], "stuck": ["door1"]})
    assert data["goals"] == [] and data["dropped"][0]["target"] == "radar-rt-cable"
    assert "door1" in data["dropped"][0]["reason"]
    path = tmp_path / "out.json"
    path.write_text(out, encoding="utf-8")
    code, out, _ = run_main(["check", LASER, str(path)])
    assert (code, out.startswith("valid")) == (0, True)


def test_replan_with_no_safe_end_exits_1_naming_the_fault(plan_file: Path) -> None:
    code, _, err = run_main(
        ["replan", LASER, str(plan_file), "--at", "12", "--lost-arm", "left-arm", "--quiet"]
    )
    assert code == 1
    assert "no safe end" in err and "left-arm" in err


def test_replan_naming_an_unknown_arm_exits_2(plan_file: Path) -> None:
    code, _, err = run_main(["replan", LASER, str(plan_file), "--at", "3", "--lost-arm", "arm3"])
    assert code == 2 and "arm3" in err


def test_a_state_written_reads_back_and_solves_on(plan_file: Path, tmp_path: Path) -> None:
    code, out, _ = run_main(["state", LASER, str(plan_file), "--at", "12"])
    assert code == 0
    data = yaml.safe_load(out)
    jsonschema.validate(data, state_schema())
    assert data["arms"]["left-arm"]["carries"] == "blanket"
    state = tmp_path / "state.yaml"
    state.write_text(out, encoding="utf-8")
    code, out, _ = run_main(
        ["solve", LASER, "stow", "radar-rt-cable", "--start", str(state), "--json", "--quiet"]
    )
    assert code == 0
    continuation = tmp_path / "rest.json"
    continuation.write_text(out, encoding="utf-8")
    assert run_main(["check", LASER, str(continuation), "--start", str(state)])[0] == 0
    assert run_main(["check", LASER, str(continuation)])[0] == 1


def test_the_state_schema_is_printed() -> None:
    code, out, _ = run_main(["schema", "--state"])
    assert code == 0 and json.loads(out) == state_schema()


def test_a_default_state_round_trips() -> None:
    model = load_model(LASER)
    start = default_start(model)
    text = yaml.safe_dump(state_data(model, start))
    assert state_from_text(text, model) == StartState(**{**start.__dict__})


BAD_STATES = {
    "unknown unit": ("parts:\n  screw9: {status: loose}\n", "parts.screw9", 2),
    "stowed, no place": ("parts:\n  door1: {status: stowed}\n", "parts.door1.status", 2),
    "carried, no gripper": (
        "arms:\n  right-arm: {holds: null, carries: screw1}\nparts:\n  screw1: {status: loose}\n",
        "arms.right-arm.carries",
        2,
    ),
    "one tool, two arms": (
        "arms:\n  right-arm: {holds: screwdriver}\n  left-arm: {holds: screwdriver}\n",
        "arms.left-arm.holds",
        3,
    ),
    "bad after": ("parts:\n  screw1: {status: attached, after: stow}\n", "parts.screw1.after", 2),
    "unknown key": ("arm:\n  right-arm: {}\n", "arm", 1),
    "stuck nothing": ("stuck: [screw9]\n", "stuck", 1),
}


@pytest.mark.parametrize("case", sorted(BAD_STATES))
def test_a_bad_state_file_exits_2_with_its_key_path(case: str, tmp_path: Path) -> None:
    text, key, line = BAD_STATES[case]
    path = tmp_path / "state.yaml"
    path.write_text(text, encoding="utf-8")
    code, _, err = run_main(["solve", LASER, "stow", "radar-rt-cable", "--start", str(path)])
    assert code == 2
    assert f"{path}:{line}:" in err and f" {key}:" in err
    assert "(" in err  # every problem says how to fix it


def test_a_state_file_that_is_no_yaml_exits_2(tmp_path: Path) -> None:
    path = tmp_path / "state.yaml"
    path.write_text("arms: [\n", encoding="utf-8")
    code, _, err = run_main(["solve", LASER, "stow", "radar-rt-cable", "--start", str(path)])
    assert code == 2 and "YAML" in err


def test_the_gantt_chart_of_a_timeline_greys_the_executed_prefix(
    plan_file: Path, tmp_path: Path
) -> None:
    out = tmp_path / "timeline.svg"
    argv = ["replan", LASER, str(plan_file), "--at", "5", "--stuck", "door1", "--quiet"]
    code, _, _ = run_main([*argv, "--gantt", str(out)])
    assert code == 0
    svg = out.read_text(encoding="utf-8")
    assert 'class="replanned"' in svg and 'data-tick="5"' in svg
    assert svg.count(' executed"') == 5  # the five steps started before tick 5
    assert "dropped: goal stow radar-rt-cable" in svg

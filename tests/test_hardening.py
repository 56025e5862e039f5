"""Hostile files, far ticks and odd requests: each gets a located error, never a traceback.

One regression test per defect found by probing with hostile input, through the library and the
web server (the command line's are in tests/test_cli_hardening.py).
"""

from __future__ import annotations

import http.client
import json
import time
from collections.abc import Iterator
from pathlib import Path

import pytest
from ui_util import serving

from rplanes.batch.tasks import TasksFileError, load_tasks
from rplanes.errors import ModelError, PictureLimitError, PlanFileError
from rplanes.inputs import MAX_DEPTH, InputError, compose_yaml, decode, load_json, read_text
from rplanes.load.loader import load_model, model_from_text
from rplanes.plan import Plan, Step, load_plan
from rplanes.render.gantt import MAX_BOXES, gantt_svg
from rplanes.render.text import plan_table
from rplanes.ui import UiServer, make_server

ROOT = Path(__file__).resolve().parent.parent
LASER = ROOT / "facts" / "laser-station.yaml"
DEEP_YAML = "object: x\nunits: " + "[" * 1000 + "]" * 1000 + "\n"
DEEP_JSON = "[" * 100_000 + "]" * 100_000
BINARY = bytes(range(256)) * 4


# ---------------------------------------------------------------- the guard itself


def test_a_binary_file_is_not_a_text_file(tmp_path: Path) -> None:
    path = tmp_path / "m.yaml"
    path.write_bytes(BINARY)
    with pytest.raises(InputError) as caught:
        read_text(path, "model file")
    assert "this is not a text file" in caught.value.problem.message


def test_text_that_is_not_utf8_is_placed_at_its_byte(tmp_path: Path) -> None:
    path = tmp_path / "m.yaml"
    path.write_bytes(b"object: x\nunits: caf\xe9\n")
    with pytest.raises(InputError) as caught:
        read_text(path, "model file")
    problem = caught.value.problem
    assert (problem.line, problem.column) == (2, 11) and "UTF-8" in problem.fix


def test_a_folder_and_a_missing_file_are_named(tmp_path: Path) -> None:
    with pytest.raises(InputError, match="is a directory"):
        read_text(tmp_path, "model file")
    with pytest.raises(InputError, match="No such file"):
        read_text(tmp_path / "nope.yaml", "model file")


def test_a_file_over_the_size_limit_is_refused_before_it_is_read_whole() -> None:
    with pytest.raises(InputError, match="over"):
        decode(b"x" * 101, "big.yaml", "model file", limit=100)


def test_deep_yaml_is_refused_at_the_first_level_too_deep() -> None:
    with pytest.raises(InputError) as caught:
        compose_yaml(DEEP_YAML, "deep.yaml", "model file")
    problem = caught.value.problem
    assert (
        problem.line == 2 and problem.column == len("units: ") + MAX_DEPTH + 1
    )  # the bracket one too deep
    assert f"more than {MAX_DEPTH} deep" in problem.message
    # as deep as allowed still composes
    assert compose_yaml("[" * MAX_DEPTH + "]" * MAX_DEPTH, "ok.yaml", "model file") is not None


def test_deep_json_and_json_of_the_wrong_type_are_refused() -> None:
    with pytest.raises(InputError, match="nest more than"):
        load_json(DEEP_JSON, "deep.json", "plan file")
    with pytest.raises(InputError, match="holds one JSON object, not list"):
        load_json("[1]", "list.json", "plan file")
    # brackets inside strings do not count
    assert load_json(json.dumps({"a": "[" * 500}), "s.json", "plan file") == {"a": "[" * 500}


# ---------------------------------------------------------------- every reader goes through it


def test_a_deeply_nested_model_is_a_model_error(tmp_path: Path) -> None:
    path = tmp_path / "deep.yaml"
    path.write_text(DEEP_YAML)
    with pytest.raises(ModelError) as caught:
        load_model(path)
    assert caught.value.problems[0].line == 2
    with pytest.raises(ModelError, match="nest more than"):
        model_from_text(DEEP_YAML, "upload.yaml")


def test_a_binary_model_file_is_not_told_to_check_its_path(tmp_path: Path) -> None:
    path = tmp_path / "m.yaml"
    path.write_bytes(BINARY)
    with pytest.raises(ModelError) as caught:
        load_model(path)
    text = str(caught.value)
    assert "not a text file" in text and "check the path" not in text


@pytest.mark.parametrize("content", [BINARY, DEEP_JSON.encode(), b"[1, 2]"])
def test_a_bad_plan_file_is_a_plan_file_error(tmp_path: Path, content: bytes) -> None:
    path = tmp_path / "plan.json"
    path.write_bytes(content)
    with pytest.raises(PlanFileError, match=str(path)):
        load_plan(str(path))


def test_a_deep_tasks_file_is_a_tasks_file_error(tmp_path: Path) -> None:
    path = tmp_path / "tasks.yaml"
    path.write_text("tasks: " + "[" * 1000 + "]" * 1000)
    with pytest.raises(TasksFileError, match="nest more than"):
        load_tasks(path)


def test_a_deep_model_in_a_batch_is_that_tasks_error_only(tmp_path: Path) -> None:
    (tmp_path / "deep.yaml").write_text(DEEP_YAML)
    (tmp_path / "tasks.yaml").write_text(
        f"tasks:\n  - {{model: deep.yaml, goals: [stow door1]}}\n"
        f"  - {{model: {LASER}, goals: [stow radar-rt-cable]}}\n"
    )
    tasks = load_tasks(tmp_path / "tasks.yaml").tasks
    assert len(tasks) == 2
    assert tasks[0].error is not None and "nest more than" in tasks[0].error
    assert tasks[1].error is None


# ---------------------------------------------------------------- pictures and tables


def _one_far_step(tick: int) -> Plan:
    step = Step(tick, tick + 1, "right-arm", "move", "toolbox", "(MOVE RIGHT-ARM TO TOOLBOX)")
    return Plan("laser-station", [], [step])


@pytest.mark.parametrize("tick", [10**5, 10**9])
def test_a_step_at_a_far_tick_draws_a_bounded_axis_at_once(tick: int) -> None:
    began = time.perf_counter()
    svg = gantt_svg(_one_far_step(tick), ["right-arm", "left-arm"])
    assert time.perf_counter() - began < 20  # was over 40 s at 1e5, and 9.5 GB at 1e9
    assert svg.count('id="xtick_') <= 45 and len(svg) < 200_000


def test_a_plan_too_long_to_draw_is_refused_with_a_reason() -> None:
    steps = [
        Step(t, t + 1, "right-arm", "move", "toolbox", f"(MOVE {t})") for t in range(MAX_BOXES + 1)
    ]
    with pytest.raises(PictureLimitError, match="at most"):
        gantt_svg(Plan("x", [], steps))


def test_a_newline_in_a_name_keeps_each_row_of_the_table_one_line() -> None:
    steps = [
        Step(0, 1, "right-arm", "move", "a\nb", "(MOVE RIGHT-ARM TO A\nB)"),
        Step(1, 2, "right-arm", "move", "c", "(MOVE RIGHT-ARM TO C)"),
    ]
    lines = plan_table(Plan("x", [], steps), ["right-arm"]).splitlines()
    assert len(lines) == 4 and "A\\nB" in lines[2]


# ---------------------------------------------------------------- the web server


@pytest.fixture(scope="module")
def server(tmp_path_factory: pytest.TempPathFactory) -> Iterator[UiServer]:
    folder = tmp_path_factory.mktemp("models")
    (folder / "deep.yaml").write_text(DEEP_YAML)  # `rplanes ui deep.yaml` died at start
    with serving(make_server([folder / "deep.yaml"], port=0, bundled=False)) as srv:
        yield srv


def _send(
    server: UiServer, method: str, path: str, body: bytes | None, headers: dict[str, str]
) -> tuple[int, dict[str, object]]:
    host, port = server.server_address[:2]
    connection = http.client.HTTPConnection(str(host), int(port), timeout=20)
    try:
        connection.putrequest(method, path, skip_host="Host" in headers)
        for name, value in headers.items():
            connection.putheader(name, value)
        connection.endheaders(body)
        response = connection.getresponse()
        return response.status, json.loads(response.read() or b"{}")
    finally:
        connection.close()


def test_a_model_that_does_not_load_at_start_is_listed_with_its_problem(server: UiServer) -> None:
    status, data = _send(server, "GET", "/api/models/deep", None, {})
    assert status == 422 and "nest more than" in json.dumps(data)


def test_an_upload_nested_too_deep_is_422_with_the_place(server: UiServer) -> None:
    body = json.dumps({"name": "deep.yaml", "text": DEEP_YAML}).encode()
    headers = {"Content-Type": "application/json", "Content-Length": str(len(body))}
    status, data = _send(server, "POST", "/api/models", body, headers)
    assert status == 422
    problems = data["problems"]
    assert isinstance(problems, list) and problems[0]["line"] == 2


def test_a_body_nested_too_deep_is_400(server: UiServer) -> None:
    body = ("[" * 5000 + "]" * 5000).encode()
    headers = {"Content-Type": "application/json", "Content-Length": str(len(body))}
    status, data = _send(server, "POST", "/api/plan", body, headers)
    assert status == 400 and "nest more than" in str(data["error"])


def test_a_negative_content_length_is_a_bad_request(server: UiServer) -> None:
    headers = {"Content-Type": "application/json", "Content-Length": "-5"}
    status, data = _send(server, "POST", "/api/plan", None, headers)
    assert status == 400 and "0 or more" in str(data["error"])  # was 413


def test_the_host_name_is_case_insensitive(server: UiServer) -> None:
    port = server.server_address[1]
    for host in ("LOCALHOST", f"LocalHost:{port}"):
        assert _send(server, "GET", "/api/models", None, {"Host": host})[0] == 200  # was 403
    assert _send(server, "GET", "/api/models", None, {"Host": "EVIL.example"})[0] == 403

"""Fuzzing the readers and the web page: random YAML trees, plan files, bytes, requests.

Whatever comes in, the answer is a model, a plan, exit 2 with a message, or a 4xx with
a message: never an unexpected exception, never a 5xx, never a hang (each case has a
deadline of a few seconds). The short profile runs by default; the long one, with
many more cases, behind `--slow`.
"""

from __future__ import annotations

import json
import socket
from collections.abc import Callable, Iterator
from datetime import timedelta
from pathlib import Path
from typing import Any

import pytest
import yaml
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from test_cli import run_main
from ui_util import serving

from rplanes.batch.tasks import TasksFileError, load_tasks
from rplanes.errors import ModelError
from rplanes.load.loader import load_model, model_from_text
from rplanes.load.schema import model_schema
from rplanes.load.state import state_from_text
from rplanes.ui import UiServer, make_server

ROOT = Path(__file__).resolve().parent.parent
LASER = str(ROOT / "facts" / "laser-station.yaml")
LASER_MODEL = load_model(LASER)

# The keys of a model file: those its schema lists, the one statement of its form.
_SCHEMA = model_schema()
TOP_KEYS = tuple(_SCHEMA["properties"])
ROBOT_KEYS = tuple(_SCHEMA["properties"]["robot"]["properties"])
FAMILY_KEYS = tuple(_SCHEMA["$defs"]["family"]["properties"])
UNIT_KEYS = tuple(_SCHEMA["$defs"]["unit"]["properties"])

SHORT = settings(
    max_examples=30,
    deadline=timedelta(seconds=5),
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture],
)
LONG = settings(
    max_examples=600,
    deadline=timedelta(seconds=5),
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture],
)


def both(strategy: st.SearchStrategy[Any]) -> Callable[[Callable[..., None]], Any]:
    """Return a decorator giving a property its short run; `long_` gives its slow one."""
    return lambda check: SHORT(given(strategy)(check))


def long_(strategy: st.SearchStrategy[Any], check: Callable[..., None]) -> Any:
    return pytest.mark.slow(LONG(given(strategy)(check)))


# ---------------------------------------------------------------- strategies

NAMES = st.sampled_from(
    ["screw1", "door1", "blanket", "right-arm", "left-arm", "screwdriver", "toolbox", "x"]
)
KEYS = st.sampled_from(sorted({*TOP_KEYS, *ROBOT_KEYS, *FAMILY_KEYS, *UNIT_KEYS})) | NAMES
SCALARS = (
    st.none()
    | st.booleans()
    | st.integers(-5, 10**6)
    | st.floats(allow_nan=True)
    | NAMES
    | st.text(max_size=12)
)
TREES = st.recursive(
    SCALARS,
    lambda inner: st.lists(inner, max_size=4) | st.dictionaries(KEYS, inner, max_size=5),
    max_leaves=30,
)
MODEL_TREES = st.dictionaries(st.sampled_from(TOP_KEYS) | KEYS, TREES, max_size=7)

STEP_KEYS = st.sampled_from(
    ["start", "end", "arm", "kind", "place", "tool", "unit", "action", "verb", "text"]
)
STEP_VALUES = (
    st.integers(-3, 10**12)
    | st.sampled_from(["move", "act", "release", "acquire", "unplug", "plug", "wave"])
    | NAMES
    | st.none()
    | st.booleans()
    | st.text(max_size=8)
)
PLANS = st.fixed_dictionaries(
    {},
    optional={
        "object": st.sampled_from(["laser-station", "x"]) | st.integers(),
        "goals": st.lists(
            st.dictionaries(st.sampled_from(["script", "target", "replacement"]), STEP_VALUES),
            max_size=3,
        )
        | STEP_VALUES,
        "makespan": st.integers(-2, 10**12) | st.text(max_size=3),
        "optimal": st.booleans() | st.integers(),
        "steps": st.lists(st.dictionaries(STEP_KEYS, STEP_VALUES), max_size=6) | STEP_VALUES,
    },
)


def _no_traceback(err: str) -> None:
    assert "Traceback" not in err


# ---------------------------------------------------------------- the readers


def _yaml_tree(tree: dict[Any, Any]) -> None:
    text = yaml.safe_dump(tree, allow_unicode=True)
    try:
        model_from_text(text, "fuzz.yaml")
    except ModelError as error:
        assert error.problems and all(p.file == "fuzz.yaml" for p in error.problems)


test_random_yaml_trees_give_a_model_or_its_problems = both(MODEL_TREES)(_yaml_tree)
test_random_yaml_trees_long = long_(MODEL_TREES, _yaml_tree)


STATE_KEYS = st.sampled_from(
    [
        "object",
        "tick",
        "arms",
        "parts",
        "stuck",
        "under-way",
        "right-arm",
        "screw1",
        "holds",
        "place",
        "status",
        "after",
        "plugged",
        "carries",
        "lost",
        "arm",
        "ticks",
        "kind",
        "part",
    ]
)
STATE_TREES = st.dictionaries(
    STATE_KEYS,
    st.recursive(
        SCALARS | st.sampled_from(["stowed", "loose", "move", "stow", "screwdriver"]),
        lambda inner: st.lists(inner, max_size=3) | st.dictionaries(STATE_KEYS, inner, max_size=4),
        max_leaves=20,
    ),
    max_size=6,
)
TASK_TREES = st.dictionaries(
    st.sampled_from(["tasks", "task"]),
    st.lists(
        st.dictionaries(
            st.sampled_from(
                ["model", "goals", "each", "time-limit", "serial", "first-choice", "formulation"]
            ),
            TREES,
            max_size=5,
        )
        | TREES,
        max_size=3,
    )
    | TREES,
)


def _state_tree(tree: dict[Any, Any]) -> None:
    text = yaml.safe_dump(tree, allow_unicode=True)
    try:
        state_from_text(text, LASER_MODEL, "fuzz.yaml")
    except ModelError as error:
        assert error.problems and all(p.file == "fuzz.yaml" for p in error.problems)


test_random_state_files_give_a_state_or_its_problems = both(STATE_TREES)(_state_tree)
test_random_state_files_long = long_(STATE_TREES, _state_tree)


def _tasks_tree(tmp_path_factory: pytest.TempPathFactory, tree: dict[Any, Any]) -> None:
    path = tmp_path_factory.mktemp("tasks") / "tasks.yaml"
    path.write_text(yaml.safe_dump(tree, allow_unicode=True), encoding="utf-8")
    try:
        load_tasks(path)
    except TasksFileError as error:
        assert error.problems and all(p.file == str(path) for p in error.problems)


test_random_tasks_files_give_tasks_or_their_problems = both(TASK_TREES)(_tasks_tree)
test_random_tasks_files_long = long_(TASK_TREES, _tasks_tree)


def _plan_file(tmp_path_factory: pytest.TempPathFactory, data: dict[str, Any]) -> None:
    path = tmp_path_factory.mktemp("plan") / "plan.json"
    path.write_text(json.dumps(data))
    code, _, err = run_main(["check", LASER, str(path)])
    assert code in (0, 1, 2)
    if code == 2:
        assert str(path) in err
    _no_traceback(err)


test_random_plan_files_are_checked_or_refused = both(PLANS)(_plan_file)
test_random_plan_files_long = long_(PLANS, _plan_file)

COMMANDS = st.sampled_from(["show", "check", "render", "batch"])
BYTES = st.tuples(COMMANDS, st.binary(max_size=400) | st.text(max_size=200).map(str.encode))


def _bytes(tmp_path_factory: pytest.TempPathFactory, drawn: tuple[str, bytes]) -> None:
    command, content = drawn
    folder = tmp_path_factory.mktemp("bytes")
    path = folder / ("in.yaml" if command in ("show", "batch") else "in.json")
    path.write_bytes(content)
    argv = {
        "show": ["show", str(path)],
        "check": ["check", LASER, str(path)],
        "render": ["render", str(path), "--gantt", str(folder / "g.svg")],
        "batch": ["batch", str(path), "--list", "--quiet"],
    }[command]
    code, _, err = run_main(argv)
    assert code in (0, 1, 2), err
    if code == 2:
        assert "rplanes" in err or str(path) in err
    _no_traceback(err)


test_random_bytes_in_any_file_are_refused_with_a_message = both(BYTES)(_bytes)
test_random_bytes_long = long_(BYTES, _bytes)


# ---------------------------------------------------------------- the web page


@pytest.fixture(scope="module")
def server() -> Iterator[UiServer]:
    with serving(make_server([LASER], port=0, bundled=False)) as srv:
        yield srv


METHODS = st.sampled_from(["GET", "POST", "PUT", "DELETE", "HEAD", "OPTIONS", "PATCH"])
ENDPOINTS = ["/", "/index.html", "/static/app.js", "/static/../x", "/api/models", "/api/plan"]
ENDPOINTS += ["/api/models/laser-station", "/api/jobs/x", "/api/jobs/x/stop", "/api/nope"]
PATHS = st.sampled_from(ENDPOINTS) | st.text(
    st.characters(min_codepoint=33, max_codepoint=126), max_size=30
).map(lambda s: "/" + s)
HOSTS = st.sampled_from(["127.0.0.1", "localhost", "LOCALHOST", "[::1]", "evil.example", ""])
BODIES = (
    st.binary(max_size=300)
    | TREES.map(lambda t: json.dumps(t).encode())
    | st.fixed_dictionaries(
        {"model": st.sampled_from(["laser-station", "x"]) | SCALARS},
        optional={"goals": TREES, "time_limit": SCALARS, "text": SCALARS, "name": SCALARS},
    ).map(lambda d: json.dumps(d).encode())
)
REQUESTS = st.tuples(
    METHODS,
    PATHS,
    HOSTS,
    st.sampled_from(["application/json", "text/plain", ""]),
    st.none() | st.integers(-10, 400) | st.just("abc"),
    BODIES,
)


def _request(server: UiServer, drawn: tuple[Any, ...]) -> None:
    method, path, host, kind, length, body = drawn
    lines = [f"{method} {path} HTTP/1.1"]
    lines += [f"Host: {host}"] if host else []
    lines += [f"Content-Type: {kind}"] if kind else []
    lines += [f"Content-Length: {length if length is not None else len(body)}"]
    raw = ("\r\n".join(lines) + "\r\n\r\n").encode() + body
    address = server.server_address[:2]
    with socket.create_connection((str(address[0]), int(address[1])), timeout=10) as sock:
        sock.sendall(raw)
        sock.shutdown(socket.SHUT_WR)  # a body shorter than its length ends here
        answer = b""
        while chunk := sock.recv(65536):
            answer += chunk
    status_line = answer.split(b"\r\n", 1)[0].decode()
    assert status_line.startswith("HTTP/1."), answer[:200]
    status = int(status_line.split()[1])
    assert status < 500, answer[:500]
    if status >= 400 and method != "HEAD":  # the first answer's body: an error message
        head, _, rest = answer.partition(b"\r\n\r\n")
        fields = dict(
            line.split(": ", 1) for line in head.decode().split("\r\n")[1:] if ": " in line
        )
        if "application/json" in fields.get("Content-Type", ""):
            body = rest[: int(fields["Content-Length"])]
            assert "error" in json.loads(body)


test_random_requests_get_an_answer_below_500 = both(REQUESTS)(_request)
test_random_requests_long = long_(REQUESTS, _request)

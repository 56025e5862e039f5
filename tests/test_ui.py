"""The `rplanes ui` HTTP API, with the server on an ephemeral port of 127.0.0.1 (urllib).

Menus for a model, a plan for a goal, conflicts for bad goals, uploads (broken
and good), stopping a running solve, and bad requests answered 4xx while the
server keeps serving.
"""

from __future__ import annotations

import http.client
import json
import os
import re
import signal
import socket
import subprocess
import sys
import time
import urllib.error
import urllib.request
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import pytest
from ui_util import serving

from rplanes import InternalError, NoPlanError, Violation, check_plan, load_model
from rplanes.cli.main import main
from rplanes.plan import plan_from_json
from rplanes.ui import UiServer, make_server
from rplanes.ui import jobs as ui_jobs
from rplanes.ui.app import MAX_RUNNING

ROOT = Path(__file__).resolve().parent.parent
LASER = ROOT / "facts" / "laser-station.yaml"
# valid, but with no plan in first-choice mode (rplanes.explain.conflicts's test data)
FIRST_CHOICE = ROOT / "tests" / "data" / "explain" / "first-choice.yaml"


@pytest.fixture(scope="module")
def server(tmp_path_factory: pytest.TempPathFactory) -> Iterator[UiServer]:
    broken = tmp_path_factory.mktemp("models") / "broken.yaml"
    broken.write_text("object: broken\nrobot: {arms: [a]}\nunits: {u: {family: nope}}\n")
    with serving(make_server([broken, FIRST_CHOICE], port=0)) as srv:
        yield srv


def call(
    server: UiServer,
    method: str,
    path: str,
    body: Any = None,
    headers: dict[str, str] | None = None,
    raw: bytes | None = None,
) -> tuple[int, Any, dict[str, str]]:
    """Send one request; return the status, the parsed JSON (or the text) and the headers."""
    data = raw if raw is not None else None if body is None else json.dumps(body).encode()
    all_headers = {"Content-Type": "application/json"} if body is not None else {}
    all_headers.update(headers or {})
    request = urllib.request.Request(
        server.url.rstrip("/") + path, data, all_headers, method=method
    )
    try:
        with urllib.request.urlopen(request, timeout=30) as response:
            status, text, head = response.status, response.read().decode(), response.headers
    except urllib.error.HTTPError as error:
        status, text, head = error.code, error.read().decode(), error.headers
    kind = head.get("Content-Type", "")
    return status, json.loads(text) if "json" in kind else text, dict(head)


def wait(server: UiServer, job_id: str, timeout: float = 60) -> dict[str, Any]:
    """Poll a job until it is no longer running."""
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        status, job, _ = call(server, "GET", f"/api/jobs/{job_id}")
        assert status == 200
        if job["state"] != "running":
            return dict(job)
        time.sleep(0.1)
    raise AssertionError(f"job {job_id} still running after {timeout} s")


def plan_job(server: UiServer, goals: list[dict[str, Any]], **options: Any) -> dict[str, Any]:
    status, job, _ = call(
        server, "POST", "/api/plan", {"model": "laser-station", "goals": goals, **options}
    )
    assert status == 202, job
    return dict(job)


# ---------------------------------------------------------------- the page and the models


def test_page_and_assets_are_served(server: UiServer) -> None:
    status, page, head = call(server, "GET", "/")
    assert status == 200 and head["Content-Type"].startswith("text/html")
    assert '<select id="model">' in page and "/static/app.js" in page
    assert "script-src 'self'" in head["Content-Security-Policy"]
    for name in ("app.js", "style.css"):
        assert call(server, "GET", f"/static/{name}")[0] == 200
    assert call(server, "GET", "/static/../server.py")[0] == 404
    status, body, head = call(server, "HEAD", "/")
    assert status == 200 and body == "" and int(head["Content-Length"]) > 0


def test_models_lists_bundled_and_given(server: UiServer) -> None:
    status, data, _ = call(server, "GET", "/api/models")
    assert status == 200
    by_id = {m["id"]: m for m in data["models"]}
    assert by_id["laser-station"]["source"] == "bundled" and by_id["laser-station"]["ok"]
    assert by_id["simple-satellite"]["ok"]
    assert by_id["broken"] == {
        "id": "broken",
        "label": by_id["broken"]["label"],
        "source": "given",
        "object": None,
        "ok": False,
    }


def test_a_given_model_that_does_not_load_shows_its_problems(server: UiServer) -> None:
    status, data, _ = call(server, "GET", "/api/models/broken")
    assert status == 422
    assert data["problems"] and all("broken.yaml" in p["text"] for p in data["problems"])


def test_menus_offer_only_the_scripts_a_unit_supports(server: UiServer) -> None:
    status, data, _ = call(server, "GET", "/api/models/laser-station")
    assert status == 200
    assert data["object"] == "laser-station" and data["arms"] == ["right-arm", "left-arm"]
    units = {u["name"]: u for u in data["units"]}
    cable = {s["script"]: s for s in units["radar-rt-cable"]["scripts"]}
    assert cable["stow"]["ok"] and cable["stow"]["spares"] == []
    assert cable["swap"]["ok"] and cable["swap"]["spares"] == ["new-cable"]
    assert cable["swap"]["default_spare"] == "new-cable"
    assert (
        not cable["adjust-in"]["ok"] and "action table lacks" in cable["adjust-in"]["problems"][0]
    )
    assert units["radar-rt-cable"]["dismantle_set"] == ["screw1", "screw2", "door1", "blanket"]
    screw = {s["script"]: s for s in units["screw1"]["scripts"]}
    assert screw["swap"]["spares"] == ["new-screw"] and screw["adjust-in"]["ok"]
    assert {s["name"]: s["needs_spare"] for s in data["scripts"]}["swap"]
    assert data["structure_svg"].lstrip().startswith(("<?xml", "<svg"))
    assert "radar-rt-cable" in data["listing"]


def test_unknown_model_is_404(server: UiServer) -> None:
    status, data, _ = call(server, "GET", "/api/models/nothing")
    assert status == 404 and "no model" in data["error"]


# ---------------------------------------------------------------- planning


def test_plan_a_goal(server: UiServer) -> None:
    job = wait(server, plan_job(server, [{"script": "stow", "target": "radar-rt-cable"}])["id"])
    assert job["state"] == "done", job
    assert job["makespan"] == 30 and job["optimal"] and job["outcome"] == "optimal"
    assert job["makespan_line"] == "makespan 30, proven optimal (makespan / lower bound = 1.00)"
    assert job["lower_bound"] == 30 and job["ratio"] == 1.0
    assert not job["stopped"] and job["violations"] == []
    assert any(line.startswith("quick plan: makespan") for line in job["progress"])
    assert [a["arm"] for a in job["arms"]] == ["right-arm", "left-arm"]
    assert sum(len(a["steps"]) for a in job["arms"]) == job["steps"] == 44
    assert job["arms"][0]["steps"][0]["text"] == "(MOVE RIGHT-ARM TO TOOLBOX)"
    assert job["dismantle"] == {"radar-rt-cable": ["screw1", "screw2", "door1", "blanket"]}
    assert 'class="lane"' in job["gantt_svg"] and 'data-arm="left-arm"' in job["gantt_svg"]
    assert "radar-rt-cable" in job["structure_svg"]
    assert job["why"]["screw1"] == ["screw1", "door1", "blanket", "radar-rt-cable"]
    status, text, head = call(server, "GET", f"/api/jobs/{job['id']}/plan.json")
    assert status == 200
    assert head["Content-Disposition"] == 'attachment; filename="laser-station-plan.json"'
    plan = plan_from_json(text)
    assert plan.makespan == 30 and plan.optimal and plan.lower_bound == 30
    assert check_plan(load_model(LASER), plan) == []


def test_swap_fills_in_the_spare(server: UiServer) -> None:
    job = plan_job(server, [{"script": "swap", "target": "screw1"}], time_limit=30)
    job = wait(server, job["id"])
    assert job["state"] == "done", job
    assert job["goals"] == [{"script": "swap", "target": "screw1", "replacement": "new-screw"}]


def test_conflicts_for_bad_goals(server: UiServer) -> None:
    job = plan_job(
        server,
        [
            {"script": "stow", "target": "radar-rt-cable"},
            {"script": "swap", "target": "radar-rt-cable"},
            {"script": "adjust-in", "target": "radar-power-cable"},
        ],
    )
    assert job["state"] == "done" and job["outcome"] == "bad-input"  # no solve was started
    keys = [p["key"] for p in job["problems"]]
    assert "goals[1].target" in keys
    texts = " ".join(p["text"] for p in job["problems"])
    assert "already the target of goals[0]" in texts
    assert call(server, "GET", f"/api/jobs/{job['id']}/plan.json")[0] == 409


def test_unknown_unit_gets_a_suggestion(server: UiServer) -> None:
    job = plan_job(server, [{"script": "stow", "target": "radar-rt-cabel"}])
    assert job["outcome"] == "bad-input"
    assert "radar-rt-cable" in job["problems"][0]["text"]


def test_no_plan_shows_the_reason(server: UiServer, monkeypatch: pytest.MonkeyPatch) -> None:
    def no_plan(*_args: Any, **_kwargs: Any) -> Any:
        raise NoPlanError("no schedule within the quick plan's 44 ticks", proven=True)

    monkeypatch.setattr(ui_jobs, "solve_plan", no_plan)
    job = wait(server, plan_job(server, [{"script": "stow", "target": "radar-rt-cable"}])["id"])
    assert job["state"] == "done" and job["outcome"] == "infeasible"
    assert "quick plan's 44 ticks" in job["reason"] and not job["stopped"]
    assert job["conflicts"] == []  # explain finds a plan: it has no conflict to show


def test_no_plan_within_the_limit_is_its_own_outcome(
    server: UiServer, monkeypatch: pytest.MonkeyPatch
) -> None:
    def none_in_time(*_args: Any, **_kwargs: Any) -> Any:
        raise NoPlanError("the time limit ran out before the first plan", proven=False)

    monkeypatch.setattr(ui_jobs, "solve_plan", none_in_time)
    job = plan_job(server, [{"script": "stow", "target": "radar-rt-cable"}], time_limit=1)
    job = wait(server, job["id"])
    assert job["outcome"] == "no-plan" and "time limit" in job["reason"], job


def test_an_internal_error_rplanes_caught_is_shown_as_one(
    server: UiServer, monkeypatch: pytest.MonkeyPatch
) -> None:
    def defect(*_args: Any, **_kwargs: Any) -> Any:
        raise InternalError("internal error: lower bound 31 above the plan's makespan 30")

    monkeypatch.setattr(ui_jobs, "solve_plan", defect)
    job = wait(server, plan_job(server, [{"script": "stow", "target": "radar-rt-cable"}])["id"])
    assert job["outcome"] == "internal-error" and "lower bound 31" in job["error"], job
    assert call(server, "GET", f"/api/jobs/{job['id']}/plan.json")[1]["error"] == (
        f"job {job['id']} has no plan (internal-error)"
    )


def test_a_plan_that_breaks_a_rule_is_an_internal_error_shown_with_its_violations(
    server: UiServer, monkeypatch: pytest.MonkeyPatch
) -> None:
    def broken(*_args: Any, **_kwargs: Any) -> list[Violation]:
        return [Violation("R1", 3, "left-arm", "two primitives at once")]

    monkeypatch.setattr(ui_jobs, "check_plan", broken)
    job = wait(server, plan_job(server, [{"script": "stow", "target": "screw1"}])["id"])
    assert job["outcome"] == "internal-error" and job["makespan"] == 7, job
    assert job["violations"] and "R1" in job["violations"][0]


def test_no_plan_in_first_choice_mode_shows_the_conflict(server: UiServer) -> None:
    _, menus, _ = call(server, "GET", "/api/models/first-choice")
    (knob,) = menus["units"]
    assert [s["script"] for s in knob["scripts"] if s["ok"]] == ["adjust-in"]
    body = {
        "model": "first-choice",
        "goals": [{"script": "adjust-in", "target": "knob1"}],
        "first_choice": True,
    }
    status, job, _ = call(server, "POST", "/api/plan", body)
    assert status == 202
    job = wait(server, job["id"])
    assert job["outcome"] == "infeasible", job
    assert "no plan can do" in job["reason"]
    assert job["progress"][-1].startswith("no plan: looking for the conflicting statements")
    kinds = [c["kind"] for c in job["conflicts"]]
    assert "arm" in kinds and "goal" in kinds
    assert any(
        "in first-choice mode only the first arm of knob1" in c["text"] for c in job["conflicts"]
    )
    body["first_choice"] = False  # both arms: the left one holds the tool, so there is a plan
    _, job, _ = call(server, "POST", "/api/plan", body)
    assert wait(server, job["id"])["state"] == "done"


def test_a_bug_in_a_solve_is_shown_not_raised(
    server: UiServer, monkeypatch: pytest.MonkeyPatch
) -> None:
    def broken(*_args: Any, **_kwargs: Any) -> Any:
        raise ZeroDivisionError("oops")

    monkeypatch.setattr(ui_jobs, "solve_plan", broken)
    job = wait(server, plan_job(server, [{"script": "stow", "target": "radar-rt-cable"}])["id"])
    assert job["outcome"] == "internal-error" and "ZeroDivisionError: oops" in job["error"]
    assert call(server, "GET", "/api/models")[0] == 200


def test_stop_a_running_solve_keeps_the_best_plan(server: UiServer) -> None:
    # the deepest laser-station goal: about 30 s to prove (docs/benchmarks.md)
    job = plan_job(server, [{"script": "swap", "target": "radar-antenna"}], time_limit=120)
    assert job["state"] == "running"
    end = time.monotonic() + 30
    while time.monotonic() < end:
        _, seen, _ = call(server, "GET", f"/api/jobs/{job['id']}")
        if seen["state"] != "running" or seen["progress"]:
            break
        time.sleep(0.1)
    time.sleep(1.0)
    status, seen, _ = call(server, "POST", f"/api/jobs/{job['id']}/stop")
    assert status == 202 and seen["stop_requested"]
    stopped_at = time.monotonic()
    done = wait(server, job["id"], timeout=30)
    assert time.monotonic() - stopped_at < 10
    assert done["state"] == "done", done
    assert done["stopped"] and not done["optimal"] and done["outcome"] == "stopped"
    assert "not proven optimal" in done["makespan_line"]
    assert done["violations"] == []
    # the deepest swap's proven optimum is 70 (docs/benchmarks.md): a bound never above it
    assert 0 < done["lower_bound"] <= min(70, done["makespan"])
    assert done["ratio"] == done["makespan"] / done["lower_bound"]
    _, text, _ = call(server, "GET", f"/api/jobs/{job['id']}/plan.json")
    stopped = plan_from_json(text)
    assert stopped.lower_bound == done["lower_bound"]
    assert check_plan(load_model(LASER), stopped) == []


# ---------------------------------------------------------------- uploads


def test_upload_a_broken_model_gives_the_loaders_problems(server: UiServer) -> None:
    text = LASER.read_text().replace("comes-before: [door1]", "comes-before: [door9]", 1)
    status, data, _ = call(server, "POST", "/api/models", {"name": "mine.yaml", "text": text})
    assert status == 422 and "mine.yaml does not load" in data["error"]
    (problem,) = data["problems"]
    assert problem["text"].startswith("mine.yaml:") and "door9" in problem["text"]
    assert problem["line"] is not None and problem["key"] == "units.screw1.comes-before[0]"
    status, data, _ = call(server, "POST", "/api/models", {"name": "x.yaml", "text": "units: [1"})
    assert status == 422 and "YAML syntax error" in data["problems"][0]["text"]
    status, data, _ = call(server, "POST", "/api/models", {"name": "x.yaml", "text": ""})
    assert status == 422 and "empty" in data["problems"][0]["text"]


def test_upload_a_good_model_and_plan_on_it(server: UiServer) -> None:
    text = LASER.read_text().replace("object: laser-station", "object: my-station")
    status, data, _ = call(server, "POST", "/api/models", {"name": "../../my.yaml", "text": text})
    assert status == 201 and data["source"] == "uploaded" and data["object"] == "my-station"
    assert data["label"] == "my.yaml"
    _, listed, _ = call(server, "GET", "/api/models")
    assert data["id"] in [m["id"] for m in listed["models"]]
    body = {"model": data["id"], "goals": [{"script": "stow", "target": "screw1"}]}
    status, job, _ = call(server, "POST", "/api/plan", body)
    assert status == 202
    assert wait(server, job["id"])["state"] == "done"


# ---------------------------------------------------------------- bad requests


@pytest.mark.parametrize(
    ("method", "path", "body", "status", "words"),
    [
        ("GET", "/nothing", None, 404, "no page"),
        ("GET", "/api/nothing", None, 404, "no endpoint"),
        ("GET", "/api/jobs/job999", None, 404, "no job"),
        ("PUT", "/api/models", None, 405, "takes GET or POST"),
        ("OPTIONS", "/api/plan", None, 405, "takes POST"),
        ("DELETE", "/api/models/laser-station", None, 405, "takes GET"),
        ("GET", "/api/plan", None, 405, "takes POST"),
        ("POST", "/api/plan", [1, 2], 400, "one JSON object"),
        ("POST", "/api/plan", {"model": "laser-station"}, 400, "'goals' must be a list"),
        ("POST", "/api/plan", {"model": "laser-station", "goals": [{}]}, 400, "goals[0]"),
        (
            "POST",
            "/api/plan",
            {"model": "laser-station", "goals": [{"script": 1, "target": "x"}]},
            400,
            "must be a string",
        ),
        (
            "POST",
            "/api/plan",
            {"model": "laser-station", "goals": [{"script": "stow", "target": "x"}], "serial": 1},
            400,
            "true or false",
        ),
        (
            "POST",
            "/api/plan",
            {
                "model": "laser-station",
                "goals": [{"script": "stow", "target": "x"}],
                "time_limit": -1,
            },
            400,
            "time_limit",
        ),
        (
            "POST",
            "/api/plan",
            {"model": "nope", "goals": [{"script": "a", "target": "b"}]},
            404,
            "no model",
        ),
        (
            "POST",
            "/api/plan",
            {"model": "broken", "goals": [{"script": "a", "target": "b"}]},
            422,
            "does not load",
        ),
        ("POST", "/api/models", {"name": "a.yaml"}, 400, "'text' must be"),
    ],
)
def test_bad_requests_get_4xx_with_a_message(
    server: UiServer, method: str, path: str, body: Any, status: int, words: str
) -> None:
    got, data, _ = call(server, method, path, body)
    assert got == status and words in data["error"], data


def test_a_method_a_path_does_not_take_is_405_with_the_methods_it_does(server: UiServer) -> None:
    status, data, head = call(server, "PUT", "/api/models")
    assert status == 405 and head["Allow"] == "GET, POST, HEAD", head
    status, data, head = call(server, "POST", "/api/jobs/job999/plan.json")
    assert status == 405 and head["Allow"] == "GET, HEAD" and "takes GET, not POST" in data["error"]
    status, data, head = call(server, "GET", "/api/jobs/job999/stop")
    assert status == 405 and head["Allow"] == "POST"
    status, data, _ = call(server, "POST", "/")
    assert status == 405 and "/ takes GET" in data["error"]


def test_bad_bodies(server: UiServer) -> None:
    status, data, _ = call(
        server, "POST", "/api/plan", raw=b"{not json", headers={"Content-Type": "application/json"}
    )
    assert status == 400 and "not JSON" in data["error"]
    status, data, _ = call(
        server, "POST", "/api/plan", raw=b"\xff\xfe", headers={"Content-Type": "application/json"}
    )
    assert status == 400 and "UTF-8" in data["error"]
    status, data, _ = call(
        server,
        "POST",
        "/api/plan",
        raw=b"model=x",
        headers={"Content-Type": "application/x-www-form-urlencoded"},
    )
    assert status == 415 and "application/json" in data["error"]


def test_too_large_and_lengthless_bodies(server: UiServer) -> None:
    host, port = server.server_address[:2]
    connection = http.client.HTTPConnection(str(host), int(port), timeout=10)
    connection.putrequest("POST", "/api/models")
    connection.putheader("Content-Type", "application/json")
    connection.putheader("Content-Length", str(100 * 1024 * 1024))
    connection.endheaders()
    response = connection.getresponse()
    assert response.status == 413 and b"at most" in response.read()
    connection.close()
    connection = http.client.HTTPConnection(str(host), int(port), timeout=10)
    connection.putrequest("POST", "/api/plan")
    connection.endheaders()
    response = connection.getresponse()
    assert response.status == 411
    connection.close()


def test_other_hosts_are_refused(server: UiServer) -> None:
    status, data, _ = call(server, "GET", "/api/models", headers={"Host": "evil.example:80"})
    assert status == 403 and "only on localhost" in data["error"]
    assert call(server, "GET", "/api/models", headers={"Host": "localhost"})[0] == 200


def test_garbage_on_the_socket_does_not_stop_the_server(server: UiServer) -> None:
    host, port = server.server_address[:2]
    with socket.create_connection((str(host), int(port)), timeout=5) as sock:
        sock.sendall(b"\x00\x01garbage\r\n\r\n")
        sock.recv(1000)
    assert call(server, "GET", "/api/models")[0] == 200


def test_too_many_running_solves_is_429(server: UiServer) -> None:
    goals = [{"script": "swap", "target": "radar-antenna"}]
    started = [plan_job(server, goals, time_limit=60) for _ in range(MAX_RUNNING)]
    try:
        status, data, _ = call(
            server, "POST", "/api/plan", {"model": "laser-station", "goals": goals}
        )
        assert status == 429 and "running already" in data["error"]
    finally:
        for job in started:
            call(server, "POST", f"/api/jobs/{job['id']}/stop")
        for job in started:
            wait(server, job["id"])


# ---------------------------------------------------------------- the command


def test_cli_ui_help_and_bad_port(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["ui", "--help"]) == 0
    assert "127.0.0.1" in capsys.readouterr().out
    assert main(["ui", "--port", "99999"]) == 2
    assert "port" in capsys.readouterr().err


def test_cli_ui_port_in_use_is_a_clear_error(
    server: UiServer, capsys: pytest.CaptureFixture[str]
) -> None:
    assert main(["ui", "--port", str(server.server_address[1])]) == 2
    assert "rplanes:" in capsys.readouterr().err


def test_cli_ui_serves_until_ctrl_c() -> None:
    def default_sigint() -> None:  # a shell's background job may have inherited SIGINT ignored
        signal.signal(signal.SIGINT, signal.SIG_DFL)

    child = subprocess.Popen(
        [sys.executable, "-m", "rplanes", "ui", "--port", "0", str(FIRST_CHOICE)],
        stderr=subprocess.PIPE,
        text=True,
        cwd=ROOT,
        env={**os.environ, "PYTHONPATH": str(ROOT)},
        preexec_fn=default_sigint,
    )
    try:
        assert child.stderr is not None
        line = child.stderr.readline()
        found = re.match(r"rplanes ui: serving (http://127\.0\.0\.1:\d+/) \(Ctrl-C to stop\)", line)
        assert found, line
        with urllib.request.urlopen(found.group(1) + "api/models", timeout=10) as response:
            ids = [m["id"] for m in json.load(response)["models"]]
        assert ids == [
            "hubble-sm4-battery",
            "hubble-sm4-stis",
            "laser-station",
            "simple-satellite",
            "first-choice",
        ]
        child.send_signal(signal.SIGINT)
        assert child.wait(timeout=10) == 0
        assert child.stderr.read().strip() == "rplanes ui: stopped"
    finally:
        if child.poll() is None:
            child.kill()
            child.wait()


# ---------------------------------------------------------------- replanning


def test_replan_a_plan_from_a_tick_after_a_fault(server: UiServer) -> None:
    job = wait(server, plan_job(server, [{"script": "stow", "target": "radar-rt-cable"}])["id"])
    assert job["state"] == "done" and job["replanned_at"] is None and job["dropped"] == []
    body = {"at": 5, "stuck": "door1"}
    status, again, _ = call(server, "POST", f"/api/jobs/{job['id']}/replan", body)
    assert status == 202, again
    again = wait(server, again["id"])
    assert again["state"] == "done", again
    assert again["replanned_at"] == 5 and again["violations"] == []
    assert [d["target"] for d in again["dropped"]] == ["radar-rt-cable"]
    assert "door1" in again["dropped"][0]["reason"] and again["goals"] == []
    assert " executed" in again["gantt_svg"] and 'class="replanned"' in again["gantt_svg"]
    status, text, _ = call(server, "GET", f"/api/jobs/{again['id']}/plan.json")
    assert status == 200 and check_plan(load_model(LASER), plan_from_json(text)) == []


def test_a_replanned_timeline_is_not_replanned_again(server: UiServer) -> None:
    job = wait(server, plan_job(server, [{"script": "stow", "target": "radar-rt-cable"}])["id"])
    body = {"at": 5, "lost_arm": "left-arm"}
    status, again, _ = call(server, "POST", f"/api/jobs/{job['id']}/replan", body)
    again = wait(server, again["id"])
    assert again["state"] == "done", again
    body = {"at": 10, "stuck": "door1"}
    status, data, _ = call(server, "POST", f"/api/jobs/{again['id']}/replan", body)
    assert status == 409 and "replanned" in data["error"]


def test_replan_with_no_safe_end_shows_the_reason(server: UiServer) -> None:
    job = wait(server, plan_job(server, [{"script": "stow", "target": "radar-rt-cable"}])["id"])
    body = {"at": 12, "lost_arm": "left-arm"}
    status, again, _ = call(server, "POST", f"/api/jobs/{job['id']}/replan", body)
    assert status == 202
    again = wait(server, again["id"])
    assert again["outcome"] == "infeasible" and "no safe end" in again["reason"]
    assert "left-arm" in again["reason"]


@pytest.mark.parametrize(
    "body", [{"at": -1}, {"at": "5"}, {"at": 3, "lost_arm": "arm9"}, {"at": 3, "stuck": "x"}]
)
def test_bad_replan_requests_are_400(server: UiServer, body: dict[str, Any]) -> None:
    job = wait(server, plan_job(server, [{"script": "adjust-in", "target": "screw1"}])["id"])
    status, data, _ = call(server, "POST", f"/api/jobs/{job['id']}/replan", body)
    assert status == 400 and "replan" in data["error"]

"""The `rplanes ui` HTTP server: one static page and a JSON API, on 127.0.0.1 only.

The standard library's ThreadingHTTPServer is enough for one user's page on
their own machine and adds no dependency; each request runs in its own thread,
each solve in a job thread (`rplanes.ui.jobs`).

Endpoints (every answer but the page, its assets and the plan file is JSON; an
error is `{"error": MESSAGE}` with a 4xx status, or 500 for a bug):

- ``GET /``, ``GET /static/NAME``: the page, its script and style sheet.
- ``GET /api/models``: the models to pick from: the bundled ones (facts/), the
  ones given on the command line, the uploaded ones.
- ``GET /api/models/ID``: the menus of one model (`rplanes.ui.menus`), or its
  loader problems (status 422) when it does not load.
- ``POST /api/models`` ``{"name": FILE, "text": YAML}``: upload a model; it goes
  through `model_from_text`, so a bad one answers 422 with every problem.
- ``POST /api/plan`` ``{"model": ID, "goals": [{"script", "target",
  "replacement"?}, ...], "serial"?, "first_choice"?, "time_limit"?}``: start a
  job; answers 202 with the job (already `conflict` if the goals fail the goal
  checks).
- ``GET /api/jobs/ID``: the job: state, progress lines, and when it ends the
  plan (makespan, optimality, primitives per arm, pictures) or the conflicts.
- ``POST /api/jobs/ID/stop``: end the solve early, keeping the best plan so far.
- ``GET /api/jobs/ID/plan.json``: the plan file (docs/reference.md), to save.
- ``POST /api/jobs/ID/replan`` ``{"at": T, "lost_arm"?: ARM, "stuck"?: UNIT}``:
  start a job that replans the job's plan from tick T after the fault
  (docs/replan.md); its plan is the whole timeline, with `replanned_at` and
  `dropped`.

POST bodies must be JSON (`Content-Type: application/json`), so that another
site's page cannot post a plain form here; a request whose Host is not this
machine's loopback name is refused, against DNS rebinding.
"""

from __future__ import annotations

import json
import math
import re
import sys
import threading
import traceback
from collections.abc import Iterable
from dataclasses import dataclass, field
from http import HTTPStatus
from http.server import BaseHTTPRequestHandler, ThreadingHTTPServer
from importlib import resources
from pathlib import Path
from typing import Any

from rplanes.errors import ModelError, Problem
from rplanes.inputs import InputError, load_json
from rplanes.load.loader import load_model, model_from_text
from rplanes.model import Faults, Goal, Model
from rplanes.plan import Plan, plan_from_json
from rplanes.search.solve import SolveOptions
from rplanes.ui.jobs import RUNNING, Job, start, structure_picture
from rplanes.ui.menus import model_menus, problem_json

HOST = "127.0.0.1"
MAX_BODY = 2 * 1024 * 1024  # bytes of one request body (a model file is a few KiB)
MAX_GOALS = 50
MAX_RUNNING = 2  # solves at once: each takes a core
MAX_JOBS = 100  # jobs remembered; the oldest finished ones are forgotten first
MAX_UPLOADS = 50  # uploaded models remembered; the oldest are forgotten first
MAX_TIME_LIMIT = 24 * 3600.0
REQUEST_SECONDS = 30  # the longest pause while a client sends one request
# The page runs only its own script: no inline script, no event handler attributes
# (a second guard after the page's SVG clean-up); the pictures' inline styles may stay.
CSP = (
    "default-src 'self'; script-src 'self'; style-src 'self' 'unsafe-inline'; "
    "img-src 'self' data:; object-src 'none'; base-uri 'none'; frame-ancestors 'none'"
)
STATIC = {
    "index.html": "text/html; charset=utf-8",
    "app.js": "text/javascript; charset=utf-8",
    "style.css": "text/css; charset=utf-8",
}


class HttpError(Exception):
    """A request the server refuses: its status and the message the page shows."""

    def __init__(self, status: HTTPStatus, message: str, **extra: Any) -> None:
        super().__init__(message)
        self.status = status
        self.message = message
        self.extra = extra


def asset_dir() -> Path:
    """Return the folder of the page's files (package data of rplanes.ui)."""
    return Path(str(resources.files("rplanes.ui") / "static"))


def bundled_dir() -> Path:
    """Return the folder of the bundled models: installed, or facts/ of a source checkout.

    `pip install .` puts facts/*.yaml in rplanes/ui/models/ (package rplanes.ui.models);
    a source checkout or an editable install reads facts/ itself.
    """
    installed = Path(__file__).resolve().parent / "models"
    if any(installed.glob("*.yaml")):
        return installed
    return Path(__file__).resolve().parent.parent.parent / "facts"


def bundled_models() -> list[Path]:
    """Return the bundled model files, sorted by name."""
    return sorted(bundled_dir().glob("*.yaml"))


@dataclass
class Entry:
    """One model the page can pick: where it came from, and the model or its problems."""

    id: str
    label: str
    source: str  # "bundled", "given" or "uploaded"
    model: Model | None
    problems: list[Problem] = field(default_factory=list)
    menus: dict[str, Any] | None = None

    def summary(self) -> dict[str, Any]:
        """Return the entry as the model menu lists it."""
        return {
            "id": self.id,
            "label": self.label,
            "source": self.source,
            "object": self.model.name if self.model else None,
            "ok": self.model is not None,
        }

    def details(self) -> dict[str, Any]:
        """Return the menus of the model, or its problems."""
        out = self.summary()
        if self.model is None:
            out["problems"] = [problem_json(p) for p in self.problems]
            return out
        if self.menus is None:
            self.menus = model_menus(self.model)
            self.menus["structure_svg"] = structure_picture(self.model)
        out.update(self.menus)
        return out


class App:
    """The server's state: the models, the jobs, and the limits on them."""

    def __init__(self, paths: Iterable[str | Path] = (), bundled: bool = True) -> None:
        """Load the bundled models (unless `bundled` is false), then each of `paths`."""
        self.lock = threading.Lock()
        self.models: dict[str, Entry] = {}
        self.jobs: dict[str, Job] = {}
        self.counter = 0
        for path in bundled_models() if bundled else []:
            self._load(path, "bundled")
        for given in paths:
            self._load(Path(given), "given")

    def _id(self, stem: str) -> str:
        """Return a new id made from `stem`: safe in a URL, unique."""
        base = re.sub(r"[^A-Za-z0-9._-]+", "-", stem).strip("-.") or "model"
        found, n = base, 1
        while found in self.models or found in self.jobs:
            n += 1
            found = f"{base}-{n}"
        return found

    def _load(self, path: Path, source: str) -> Entry:
        try:
            model: Model | None = load_model(path)
            problems: list[Problem] = []
        except ModelError as error:
            model, problems = None, error.problems
        entry = Entry(self._id(path.stem), str(path), source, model, problems)
        self.models[entry.id] = entry
        return entry

    def upload(self, name: str, text: str) -> Entry:
        """Read an uploaded model through the loader; raise ModelError with its problems."""
        model = model_from_text(text, name)
        with self.lock:
            uploads = [e for e in self.models.values() if e.source == "uploaded"]
            for old in uploads[: max(0, len(uploads) - MAX_UPLOADS + 1)]:
                del self.models[old.id]
            entry = Entry(self._id(f"upload-{Path(name).stem}"), name, "uploaded", model)
            self.models[entry.id] = entry
        return entry

    def entry(self, model_id: str) -> Entry:
        """Return the model called `model_id`, or raise a 404."""
        with self.lock:
            found = self.models.get(model_id)
        if found is None:
            raise HttpError(
                HTTPStatus.NOT_FOUND, f"no model {model_id!r}; GET /api/models lists them"
            )
        return found

    def job(self, job_id: str) -> Job:
        """Return the job called `job_id`, or raise a 404."""
        with self.lock:
            found = self.jobs.get(job_id)
        if found is None:
            raise HttpError(HTTPStatus.NOT_FOUND, f"no job {job_id!r} (jobs are kept in memory)")
        return found

    def start(
        self,
        model_id: str,
        goals: list[Goal],
        options: SolveOptions,
        replan_of: tuple[Plan, int, Faults] | None = None,
    ) -> Job:
        """Start a job (a replan of a plan when `replan_of` is given), unless too many
        solves run already (then a 429)."""
        entry = self.entry(model_id)
        if entry.model is None:
            raise HttpError(
                HTTPStatus.UNPROCESSABLE_ENTITY,
                f"model {model_id} does not load; fix its problems first",
                problems=[problem_json(p) for p in entry.problems],
            )
        with self.lock:
            running = [j for j in self.jobs.values() if j.state == RUNNING]
            if len(running) >= MAX_RUNNING:
                raise HttpError(
                    HTTPStatus.TOO_MANY_REQUESTS,
                    f"{len(running)} solves are running already; wait or stop one",
                )
            finished = [j for j in self.jobs.values() if j.state != RUNNING]
            for old in finished[: max(0, len(self.jobs) - MAX_JOBS + 1)]:
                del self.jobs[old.id]
            self.counter += 1
            job = Job(f"job{self.counter}", model_id, entry.model, goals, options)
            job.replan_of = replan_of
            self.jobs[job.id] = job
        start(job)
        return job


# ---------------------------------------------------------------- reading requests


def _object(body: Any) -> dict[str, Any]:
    if not isinstance(body, dict):
        raise HttpError(HTTPStatus.BAD_REQUEST, "the request body must be one JSON object")
    return body


def _text(obj: dict[str, Any], key: str, where: str, required: bool = True) -> str | None:
    value = obj.get(key)
    if value is None or value == "":
        if required:
            raise HttpError(HTTPStatus.BAD_REQUEST, f"{where}: give '{key}' (a name)")
        return None
    if not isinstance(value, str):
        raise HttpError(HTTPStatus.BAD_REQUEST, f"{where}: '{key}' must be a string")
    return value


def _flag(obj: dict[str, Any], key: str) -> bool:
    value = obj.get(key, False)
    if not isinstance(value, bool):
        raise HttpError(HTTPStatus.BAD_REQUEST, f"'{key}' must be true or false")
    return value


def plan_request(body: Any) -> tuple[str, list[Goal], SolveOptions]:
    """Return the model id, the goals and the options of a POST /api/plan body."""
    obj = _object(body)
    model_id = _text(obj, "model", "plan")
    raw = obj.get("goals")
    if not isinstance(raw, list) or not raw:
        raise HttpError(HTTPStatus.BAD_REQUEST, "plan: 'goals' must be a list of at least one goal")
    if len(raw) > MAX_GOALS:
        raise HttpError(HTTPStatus.BAD_REQUEST, f"plan: at most {MAX_GOALS} goals at once")
    goals = []
    for i, item in enumerate(raw):
        where = f"goals[{i}]"
        goal = _object(item)
        script, target = _text(goal, "script", where), _text(goal, "target", where)
        assert script is not None and target is not None
        goals.append(Goal(script, target, _text(goal, "replacement", where, required=False)))
    limit = obj.get("time_limit")
    if limit is not None and (
        isinstance(limit, bool)
        or not isinstance(limit, (int, float))
        or not 0 < limit <= MAX_TIME_LIMIT
        or math.isnan(limit)
    ):
        raise HttpError(
            HTTPStatus.BAD_REQUEST,
            f"'time_limit' must be a number of seconds above 0 and at most {MAX_TIME_LIMIT:g}, "
            "or null for none",
        )
    options = SolveOptions(
        serial=_flag(obj, "serial"),
        first_choice=_flag(obj, "first_choice"),
        time_limit=None if limit is None else float(limit),
    )
    assert model_id is not None
    return model_id, goals, options


def replan_request(body: Any, model: Model) -> tuple[int, Faults]:
    """Return the tick and the faults of a POST /api/jobs/ID/replan body:
    ``{"at": T, "lost_arm"?: ARM, "stuck"?: UNIT}``."""
    obj = _object(body)
    at = obj.get("at")
    if isinstance(at, bool) or not isinstance(at, int) or at < 0:
        raise HttpError(HTTPStatus.BAD_REQUEST, "replan: 'at' must be a tick, 0 or more")
    lost = _text(obj, "lost_arm", "replan", required=False)
    stuck = _text(obj, "stuck", "replan", required=False)
    if lost is not None and lost not in model.robot.arms:
        raise HttpError(HTTPStatus.BAD_REQUEST, f"replan: {lost!r} is no arm of the robot")
    if stuck is not None and stuck not in model.units:
        raise HttpError(HTTPStatus.BAD_REQUEST, f"replan: {stuck!r} is no unit of the model")
    return at, Faults(() if lost is None else (lost,), () if stuck is None else (stuck,))


# ---------------------------------------------------------------- the handler


class Handler(BaseHTTPRequestHandler):
    """Answer one request from the page; never lets an exception reach the server."""

    server: UiServer
    server_version = "rplanes-ui"
    protocol_version = "HTTP/1.1"
    # Seconds a client may pause while sending: a body shorter than its Content-Length
    # would otherwise hold its thread for ever.
    timeout = REQUEST_SECONDS

    def log_message(self, format: str, *args: Any) -> None:
        if self.server.verbose:
            super().log_message(format, *args)

    def do_GET(self) -> None:
        self._answer("GET")

    def do_HEAD(self) -> None:
        self._answer("HEAD")

    def do_POST(self) -> None:
        self._answer("POST")

    def do_PUT(self) -> None:
        self._answer("PUT")

    def do_DELETE(self) -> None:
        self._answer("DELETE")

    def do_PATCH(self) -> None:
        self._answer("PATCH")

    def do_OPTIONS(self) -> None:
        self._answer("OPTIONS")

    def _answer(self, method: str) -> None:
        try:
            self._check_host()
            # HEAD is GET without the body (`_send` leaves it out)
            self._route("GET" if method == "HEAD" else method, self.path.split("?", 1)[0])
        except HttpError as error:
            self._json({"error": error.message, **error.extra}, error.status)
        except (BrokenPipeError, ConnectionResetError):  # the page went away
            self.close_connection = True
        except Exception as error:  # a bug: answer 500 with what it was, keep serving
            print(f"rplanes ui: error on {method} {self.path}:", file=sys.stderr)
            traceback.print_exc(file=sys.stderr)
            message = f"internal error: {type(error).__name__}: {error}"
            try:
                self._json({"error": message}, HTTPStatus.INTERNAL_SERVER_ERROR)
            except OSError:
                self.close_connection = True

    def _check_host(self) -> None:
        host = self.headers.get("Host")
        if host is None:
            return
        name = host.rsplit(":", 1)[0] if not host.endswith("]") else host
        # Host names are case-insensitive (RFC 9110 section 4.2.3): LOCALHOST is localhost.
        if name.lower() not in ("127.0.0.1", "localhost", "[::1]"):
            raise HttpError(
                HTTPStatus.FORBIDDEN, f"this server answers only on localhost, not {host}"
            )

    def _route(self, method: str, path: str) -> None:
        app = self.server.app
        parts = [p for p in path.split("/") if p]
        if method == "GET" and parts in ([], ["index.html"]):
            return self._static("index.html")
        if method == "GET" and len(parts) == 2 and parts[0] == "static":
            return self._static(parts[1])
        if parts[:1] != ["api"]:
            raise HttpError(HTTPStatus.NOT_FOUND, f"no page {path}")
        rest = parts[1:]
        if rest == ["models"]:
            if method == "GET":
                with app.lock:
                    entries = list(app.models.values())
                return self._json({"models": [e.summary() for e in entries]})
            self._allow(method, "POST")
            return self._upload()
        if len(rest) == 2 and rest[0] == "models":
            self._allow(method, "GET")
            entry = app.entry(rest[1])
            status = HTTPStatus.OK if entry.model is not None else HTTPStatus.UNPROCESSABLE_ENTITY
            return self._json(entry.details(), status)
        if rest == ["plan"]:
            self._allow(method, "POST")
            model_id, goals, options = plan_request(self._body())
            job = app.start(model_id, goals, options)
            return self._json(job.view(), HTTPStatus.ACCEPTED)
        if len(rest) >= 2 and rest[0] == "jobs":
            job = app.job(rest[1])
            if len(rest) == 2:
                self._allow(method, "GET")
                return self._json(job.view())
            if rest[2:] == ["stop"]:
                self._allow(method, "POST")
                job.stop.set()
                return self._json(job.view(), HTTPStatus.ACCEPTED)
            if rest[2:] == ["replan"]:
                self._allow(method, "POST")
                return self._replan(job)
            if rest[2:] == ["plan.json"]:
                self._allow(method, "GET")
                return self._plan_file(job)
        raise HttpError(HTTPStatus.NOT_FOUND, f"no endpoint {method} {path}")

    def _replan(self, job: Job) -> None:
        """Start a replan of `job`'s plan from the body's tick, after its fault."""
        if job.plan_text is None:
            raise HttpError(HTTPStatus.CONFLICT, f"job {job.id} has no plan to replan")
        at, faults = replan_request(self._body(), job.model)
        base = plan_from_json(json.loads(job.plan_text), f"job {job.id}")
        if base.replanned_at is not None:  # docs/replan.md, Limits: replan the plan it continues
            raise HttpError(
                HTTPStatus.CONFLICT,
                f"job {job.id}'s plan was itself replanned at tick {base.replanned_at}; "
                "replan the plan it continues",
            )
        options = SolveOptions(serial=job.options.serial, first_choice=job.options.first_choice)
        new = self.server.app.start(job.model_id, list(base.goals), options, (base, at, faults))
        return self._json(new.view(), HTTPStatus.ACCEPTED)

    def _allow(self, method: str, allowed: str) -> None:
        if method != allowed:
            raise HttpError(
                HTTPStatus.METHOD_NOT_ALLOWED, f"{self.path} takes {allowed}, not {method}"
            )

    def _body(self) -> Any:
        """Return the request's JSON body, or raise a 4xx saying what is wrong with it."""
        kind = self.headers.get("Content-Type", "").split(";")[0].strip().lower()
        length_text = self.headers.get("Content-Length")
        if length_text is None:
            raise HttpError(HTTPStatus.LENGTH_REQUIRED, "send a Content-Length")
        try:
            length = int(length_text)
        except ValueError:
            raise HttpError(HTTPStatus.BAD_REQUEST, "bad Content-Length") from None
        if length < 0:
            self.close_connection = True
            raise HttpError(
                HTTPStatus.BAD_REQUEST,
                f"bad Content-Length {length}: a body's length is 0 or more bytes",
            )
        if length > MAX_BODY:
            self.close_connection = True
            raise HttpError(
                HTTPStatus.REQUEST_ENTITY_TOO_LARGE,
                f"a request body holds at most {MAX_BODY} bytes",
            )
        try:
            raw = self.rfile.read(length)
        except TimeoutError:
            self.close_connection = True
            raise HttpError(
                HTTPStatus.REQUEST_TIMEOUT, f"the body did not come within {REQUEST_SECONDS} s"
            ) from None
        if len(raw) < length:
            self.close_connection = True
            raise HttpError(
                HTTPStatus.BAD_REQUEST,
                f"the body ended after {len(raw)} of its {length} bytes (Content-Length)",
            )
        if kind != "application/json":
            raise HttpError(
                HTTPStatus.UNSUPPORTED_MEDIA_TYPE, "send JSON, with Content-Type: application/json"
            )
        try:
            text = raw.decode("utf-8")
        except UnicodeDecodeError:
            raise HttpError(HTTPStatus.BAD_REQUEST, "the body is not UTF-8") from None
        try:
            return load_json(text, "the body", "request body", expect=object)
        except InputError as error:
            raise HttpError(HTTPStatus.BAD_REQUEST, error.problem.message) from None

    def _upload(self) -> None:
        obj = _object(self._body())
        name = _text(obj, "name", "upload", required=False) or "uploaded.yaml"
        text = obj.get("text")
        if not isinstance(text, str):
            raise HttpError(HTTPStatus.BAD_REQUEST, "upload: 'text' must be the model file's text")
        try:
            entry = self.server.app.upload(Path(name).name, text)
        except ModelError as error:
            raise HttpError(
                HTTPStatus.UNPROCESSABLE_ENTITY,
                f"{Path(name).name} does not load: {len(error.problems)} "
                f"problem{'s' * (len(error.problems) != 1)}",
                problems=[problem_json(p) for p in error.problems],
            ) from None
        self._json(entry.details(), HTTPStatus.CREATED)

    def _plan_file(self, job: Job) -> None:
        text = job.plan_text
        if text is None:
            raise HttpError(HTTPStatus.CONFLICT, f"job {job.id} has no plan ({job.state})")
        name = re.sub(r"[^A-Za-z0-9._-]+", "-", job.model.name) or "plan"
        self._send(
            (text + "\n").encode("utf-8"),
            "application/json; charset=utf-8",
            HTTPStatus.OK,
            {"Content-Disposition": f'attachment; filename="{name}-plan.json"'},
        )

    def _static(self, name: str) -> None:
        if name not in STATIC:
            raise HttpError(HTTPStatus.NOT_FOUND, f"no file {name}")
        data = (asset_dir() / name).read_bytes()
        headers = {"Cache-Control": "no-cache", "Content-Security-Policy": CSP}
        self._send(data, STATIC[name], HTTPStatus.OK, headers)

    def _json(self, data: Any, status: HTTPStatus = HTTPStatus.OK) -> None:
        body = json.dumps(data, ensure_ascii=False).encode("utf-8")
        self._send(body, "application/json; charset=utf-8", status, {"Cache-Control": "no-store"})

    def _send(self, body: bytes, kind: str, status: HTTPStatus, headers: dict[str, str]) -> None:
        self.send_response(status)
        self.send_header("Content-Type", kind)
        self.send_header("Content-Length", str(len(body)))
        self.send_header("X-Content-Type-Options", "nosniff")
        for key, value in headers.items():
            self.send_header(key, value)
        if self.close_connection:
            self.send_header("Connection", "close")
        self.end_headers()
        if self.command != "HEAD":
            self.wfile.write(body)


class UiServer(ThreadingHTTPServer):
    """The HTTP server with the app's state; one thread per request."""

    daemon_threads = True

    def __init__(self, app: App, port: int = 0, verbose: bool = False) -> None:
        """Listen on 127.0.0.1:`port` (0: any free port)."""
        self.app = app
        self.verbose = verbose
        super().__init__((HOST, port), Handler)

    @property
    def url(self) -> str:
        """Return the page's address."""
        return f"http://{HOST}:{self.server_address[1]}/"

    def handle_error(self, request: Any, client_address: Any) -> None:
        """Print a request's unexpected error (the handler answers 500 already) and go on."""
        if self.verbose:
            super().handle_error(request, client_address)


def make_server(
    paths: Iterable[str | Path] = (), port: int = 0, bundled: bool = True, verbose: bool = False
) -> UiServer:
    """Return a server (not yet serving) for the bundled models and the model files `paths`."""
    return UiServer(App(paths, bundled), port, verbose)


def serve(paths: Iterable[str | Path] = (), port: int = 8765, verbose: bool = False) -> None:
    """Serve the page until interrupted (Ctrl-C); every running solve is stopped on the way out."""
    server = make_server(paths, port, verbose=verbose)
    print(f"rplanes ui: serving {server.url} (Ctrl-C to stop)", file=sys.stderr, flush=True)
    try:
        server.serve_forever()
    finally:
        for job in list(server.app.jobs.values()):
            job.stop.set()
        server.server_close()

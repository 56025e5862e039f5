"""The web server's endpoints: one table from method and path to the function that answers.

Every answer but the page, its assets and the plan file is JSON; an error is
`{"error": MESSAGE}` with a 4xx status (a path that takes other methods: 405
with an `Allow` header), or 500 for a bug:

- ``GET /``, ``GET /static/NAME``: the page, its script and style sheet.
- ``GET /api/models``: the models to pick from: the bundled ones (facts/), the
  ones given on the command line, the uploaded ones.
- ``GET /api/models/ID``: the menus of one model (`rplanes.ui.menus`), or its
  loader problems (status 422) when it does not load.
- ``POST /api/models`` ``{"name": FILE, "text": YAML}``: upload a model; it goes
  through `model_from_text`, so a bad one answers 422 with every problem.
- ``POST /api/plan`` ``{"model": ID, "goals": [{"script", "target",
  "replacement"?}, ...], "serial"?, "first_choice"?, "time_limit"?}``: start a
  job; answers 202 with the job (already done, outcome `bad-input`, if the
  goals fail the goal checks).
- ``GET /api/jobs/ID``: the job: state (`running`, `done`), progress lines, and
  when it is done its outcome (docs/reference.md, Outcomes) with the plan
  (makespan, primitives per arm, pictures) or why there is none.
- ``POST /api/jobs/ID/stop``: end the solve early, keeping the best plan so far.
- ``GET /api/jobs/ID/plan.json``: the plan file (docs/reference.md), to save.
- ``POST /api/jobs/ID/replan`` ``{"at": T, "lost_arm"?: ARM, "stuck"?: UNIT}``:
  start a job that replans the job's plan from tick T after the fault
  (docs/replan.md); its plan is the whole timeline, with `replanned_at` and
  `dropped`.
"""

from __future__ import annotations

import json
import re
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from http import HTTPStatus
from importlib import resources
from pathlib import Path
from typing import Any, Protocol

from rplanes.errors import ModelError
from rplanes.plan import plan_from_json
from rplanes.search.solve import SolveOptions
from rplanes.ui.app import App
from rplanes.ui.forms import plan_request, replan_request, upload_request
from rplanes.ui.http_error import HttpError
from rplanes.ui.jobs import RUNNING, Job
from rplanes.ui.menus import problem_json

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


@dataclass(frozen=True)
class Answer:
    """What the server sends back: status, body, its media type and more headers."""

    status: HTTPStatus
    body: bytes
    kind: str
    headers: Mapping[str, str] = field(default_factory=dict)


def json_answer(data: Any, status: HTTPStatus = HTTPStatus.OK) -> Answer:
    """Return `data` as a JSON answer, never cached."""
    body = json.dumps(data, ensure_ascii=False).encode("utf-8")
    return Answer(status, body, "application/json; charset=utf-8", {"Cache-Control": "no-store"})


class Request(Protocol):
    """What an endpoint reads of its request beyond the path: the JSON body, on demand."""

    def body(self) -> Any:
        """Return the parsed JSON body, or raise HttpError saying what is wrong with it."""
        ...


# An endpoint gets the app, the request and the parts of the path its route leaves open.
Endpoint = Callable[[App, Request, tuple[str, ...]], Answer]


@dataclass(frozen=True)
class Route:
    """One endpoint: its method, its path as parts ("*" matches any one part) and its function."""

    method: str
    path: tuple[str, ...]
    answer: Endpoint

    def match(self, parts: tuple[str, ...]) -> tuple[str, ...] | None:
        """Return the parts that stand for "*" if `parts` is this route's path, else None."""
        if len(parts) != len(self.path):
            return None
        if any(want not in ("*", got) for want, got in zip(self.path, parts, strict=True)):
            return None
        return tuple(got for want, got in zip(self.path, parts, strict=True) if want == "*")


def route(app: App, method: str, path: str, request: Request) -> Answer:
    """Answer `method` on `path` (no query) by the first route that matches both."""
    parts = tuple(p for p in path.split("/") if p)
    allowed: list[str] = []
    for candidate in ROUTES:
        args = candidate.match(parts)
        if args is None:
            continue
        if candidate.method == method:
            return candidate.answer(app, request, args)
        allowed.append(candidate.method)
    if allowed:
        raise HttpError(
            HTTPStatus.METHOD_NOT_ALLOWED,
            f"{path} takes {' or '.join(allowed)}, not {method}",
            headers={"Allow": ", ".join([*allowed, "HEAD"] if "GET" in allowed else allowed)},
        )
    if parts[:1] != ("api",):
        raise HttpError(HTTPStatus.NOT_FOUND, f"no page {path}")
    raise HttpError(HTTPStatus.NOT_FOUND, f"no endpoint {method} {path}")


# ---------------------------------------------------------------- the page


def asset_dir() -> Path:
    """Return the folder of the page's files (package data of rplanes.ui)."""
    return Path(str(resources.files("rplanes.ui") / "static"))


def _static(name: str) -> Answer:
    if name not in STATIC:
        raise HttpError(HTTPStatus.NOT_FOUND, f"no file {name}")
    data = (asset_dir() / name).read_bytes()
    headers = {"Cache-Control": "no-cache", "Content-Security-Policy": CSP}
    return Answer(HTTPStatus.OK, data, STATIC[name], headers)


def _page(app: App, request: Request, args: tuple[str, ...]) -> Answer:
    return _static("index.html")


def _asset(app: App, request: Request, args: tuple[str, ...]) -> Answer:
    return _static(args[0])


# ---------------------------------------------------------------- models


def _models(app: App, request: Request, args: tuple[str, ...]) -> Answer:
    with app.lock:
        entries = list(app.models.values())
    return json_answer({"models": [e.summary() for e in entries]})


def _model(app: App, request: Request, args: tuple[str, ...]) -> Answer:
    entry = app.entry(args[0])
    status = HTTPStatus.OK if entry.model is not None else HTTPStatus.UNPROCESSABLE_ENTITY
    return json_answer(entry.details(), status)


def _upload(app: App, request: Request, args: tuple[str, ...]) -> Answer:
    name, text = upload_request(request.body())
    try:
        entry = app.upload(name, text)
    except ModelError as error:
        raise HttpError(
            HTTPStatus.UNPROCESSABLE_ENTITY,
            f"{name} does not load: {len(error.problems)} "
            f"problem{'s' * (len(error.problems) != 1)}",
            problems=[problem_json(p) for p in error.problems],
        ) from None
    return json_answer(entry.details(), HTTPStatus.CREATED)


# ---------------------------------------------------------------- jobs


def _plan(app: App, request: Request, args: tuple[str, ...]) -> Answer:
    model_id, goals, options = plan_request(request.body())
    return json_answer(app.start(model_id, goals, options).view(), HTTPStatus.ACCEPTED)


def _job(app: App, request: Request, args: tuple[str, ...]) -> Answer:
    return json_answer(app.job(args[0]).view())


def _stop(app: App, request: Request, args: tuple[str, ...]) -> Answer:
    job = app.job(args[0])
    job.stop.set()
    return json_answer(job.view(), HTTPStatus.ACCEPTED)


def _replan(app: App, request: Request, args: tuple[str, ...]) -> Answer:
    """Start a replan of the job's plan from the body's tick, after its fault."""
    job = app.job(args[0])
    if job.plan_text is None:
        raise HttpError(HTTPStatus.CONFLICT, f"job {job.id} has no plan to replan")
    at, faults = replan_request(request.body(), job.model)
    base = plan_from_json(json.loads(job.plan_text), f"job {job.id}")
    if base.replanned_at is not None:  # docs/replan.md, Limits: replan the plan it continues
        raise HttpError(
            HTTPStatus.CONFLICT,
            f"job {job.id}'s plan was itself replanned at tick {base.replanned_at}; "
            "replan the plan it continues",
        )
    options = SolveOptions(serial=job.options.serial, first_choice=job.options.first_choice)
    new = app.start(job.model_id, list(base.goals), options, (base, at, faults))
    return json_answer(new.view(), HTTPStatus.ACCEPTED)


def _plan_file(app: App, request: Request, args: tuple[str, ...]) -> Answer:
    job: Job = app.job(args[0])
    text = job.plan_text
    if text is None:
        ended = RUNNING if job.outcome is None else job.outcome.value
        raise HttpError(HTTPStatus.CONFLICT, f"job {job.id} has no plan ({ended})")
    name = re.sub(r"[^A-Za-z0-9._-]+", "-", job.model.name) or "plan"
    return Answer(
        HTTPStatus.OK,
        (text + "\n").encode("utf-8"),
        "application/json; charset=utf-8",
        {"Content-Disposition": f'attachment; filename="{name}-plan.json"'},
    )


ROUTES = (
    Route("GET", (), _page),
    Route("GET", ("index.html",), _page),
    Route("GET", ("static", "*"), _asset),
    Route("GET", ("api", "models"), _models),
    Route("POST", ("api", "models"), _upload),
    Route("GET", ("api", "models", "*"), _model),
    Route("POST", ("api", "plan"), _plan),
    Route("GET", ("api", "jobs", "*"), _job),
    Route("POST", ("api", "jobs", "*", "stop"), _stop),
    Route("POST", ("api", "jobs", "*", "replan"), _replan),
    Route("GET", ("api", "jobs", "*", "plan.json"), _plan_file),
)

"""The web server's state: the models the page can pick and the plan jobs, with their limits."""

from __future__ import annotations

import re
import threading
from collections.abc import Iterable
from dataclasses import dataclass, field
from http import HTTPStatus
from pathlib import Path
from typing import Any

from rplanes.errors import ModelError, Problem
from rplanes.load.loader import load_model, model_from_text
from rplanes.model import Faults, Goal, Model
from rplanes.plan import Plan
from rplanes.search.solve import SolveOptions
from rplanes.ui.http_error import HttpError
from rplanes.ui.jobs import RUNNING, Job, start, structure_picture
from rplanes.ui.menus import model_menus, problem_json

MAX_RUNNING = 2  # solves at once: each takes a core
MAX_JOBS = 100  # jobs remembered; the oldest finished ones are forgotten first
MAX_UPLOADS = 50  # uploaded models remembered; the oldest are forgotten first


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

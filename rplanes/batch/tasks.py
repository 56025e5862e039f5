"""The tasks file of `rplanes batch`: a list of independent planning tasks.

A tasks file is YAML with one key, `tasks`, a list of entries; each entry is one
model and either its goals (one task) or `each` (one task per unit)::

    tasks:
      - model: ../facts/laser-station.yaml        # relative to the tasks file
        goals: ["stow radar-rt-cable"]             # "SCRIPT TARGET [SPARE]" each
      - model: ../facts/laser-station.yaml
        goals: ["swap door1 new-door", "adjust-in screw1"]   # several goals, one plan
        time-limit: 20                             # this task only (else --time-limit)
      - model: ../facts/simple-satellite.yaml
        each: swap                                 # or [swap, stow]: a contingency table

`each: SCRIPT` expands to one task `SCRIPT UNIT` per unit of the model, in file
order, that passes the goal checks `rplanes solve` runs (the script's actions
exist for the unit, a swap has a spare); the units it skips are noted. An entry
may also set `serial`, `first-choice` (true or false) and `formulation`.

Problems with the file itself (YAML, keys, types: its form is `tasks.schema.json`,
checked by `rplanes.load.form`; goal strings, formulations) are reported all at
once, each with its line, column, key path and fix, as one `TasksFileError`. Problems with
a task's model or goals are not: the task gets an `error` and is recorded as
bad input by the batch, which goes on with the other tasks.

Each task has a stable id: a hash of the model file's content, the goals (with
every swap's spare filled in) and the solve options. The same task written twice
is planned once.
"""

from __future__ import annotations

import hashlib
import json
import os
from collections.abc import Sequence
from dataclasses import dataclass, field
from importlib import resources
from pathlib import Path
from typing import Any

from rplanes.errors import ModelError
from rplanes.inputs import InputError, read_text
from rplanes.load.form import Document, FormSchema, check_form, compose, form_schema
from rplanes.load.goals import GOAL_FORM, GoalSyntaxError, parse_goal
from rplanes.load.loader import model_from_text, resolve_goals
from rplanes.load.validate import Key, Report, suggest
from rplanes.model import Goal, Model
from rplanes.search.solve import FORMULATION_NAMES, SolveOptions

TASKS_SCHEMA_FILE = "tasks.schema.json"  # beside this module; `rplanes schema --tasks`


def tasks_schema_text() -> str:
    """Return the schema of tasks files as JSON text."""
    return resources.files("rplanes.batch").joinpath(TASKS_SCHEMA_FILE).read_text(encoding="utf-8")


def _schema() -> FormSchema:
    """Return the schema of tasks files, its validator built once."""
    return form_schema("rplanes.batch", TASKS_SCHEMA_FILE)


class TasksFileError(ModelError):
    """A tasks file that cannot be read: every problem, with file, line, key and fix."""


@dataclass(frozen=True)
class Task:
    """One planning task: a model (its text travels with the task), goals and options.

    `error` is set when the model or the goals cannot be used; such a task is
    recorded as bad input without being solved.
    """

    id: str
    key: str  # where it is written: "tasks[2]", or "tasks[2] swap door1" for an `each`
    model: str  # the model path as written in the tasks file
    text: str | None  # the model file's content (None if unreadable)
    goals: tuple[Goal, ...]
    options: SolveOptions
    each: str | None = None  # the script of the `each` entry this task came from
    error: str | None = None


@dataclass
class TaskList:
    """The tasks of a tasks file, in file order, and notes on how `each` entries expanded."""

    path: str
    tasks: list[Task] = field(default_factory=list)
    notes: list[str] = field(default_factory=list)


def options_json(options: SolveOptions) -> dict[str, Any]:
    """Return the options that make a task what it is, as the results file writes them."""
    return {
        "serial": options.serial,
        "first-choice": options.first_choice,
        "time-limit": None if options.time_limit is None else float(options.time_limit),
        "formulation": options.formulation,
    }


def goals_json(goals: Sequence[Goal]) -> list[dict[str, str | None]]:
    """Return goals as the plan file writes them."""
    return [{"script": g.script, "target": g.target, "replacement": g.replacement} for g in goals]


def task_id(
    text: str | None, model: str, goals: Sequence[Goal], each: str | None, options: SolveOptions
) -> str:
    """Return the stable id of a task: 16 hex digits of a SHA-256.

    It hashes the model file's content (or, for an unreadable file, its path),
    the goals, the `each` script of a task that could not be expanded, and the
    solve options; not the file's path, nor the position in the tasks file.
    """
    content = hashlib.sha256(text.encode("utf-8")).hexdigest() if text is not None else None
    payload = {
        "model": content if content is not None else f"unreadable:{model}",
        "goals": goals_json(goals),
        "each": each,
        "options": options_json(options),
    }
    blob = json.dumps(payload, sort_keys=True, ensure_ascii=False).encode("utf-8")
    return hashlib.sha256(blob).hexdigest()[:16]


# ---------------------------------------------------------------- reading the file


@dataclass
class _Entry:
    """One entry of the tasks file as written, once its keys have been read."""

    index: int
    model: str
    goals: list[Goal] | None
    each: list[str] | None
    options: SolveOptions


def _read_entries(report: Report, doc: Document, time_limit: float | None) -> list[_Entry]:
    """Return the entries of a tasks file whose form is checked, checking what it names."""
    out = []
    for i, _ in enumerate(doc.elements(("tasks",))):
        key: Key = ("tasks", i)
        if not doc.ok(key):
            continue
        goals = _goals(report, doc, (*key, "goals"))
        formulation = doc.get((*key, "formulation"))
        if formulation is not None and formulation not in FORMULATION_NAMES:
            report.add(
                (*key, "formulation"),
                f"unknown formulation {formulation}{suggest(formulation, FORMULATION_NAMES)}",
                f"use one of {', '.join(sorted(FORMULATION_NAMES))}",
            )
            continue
        if goals is None and doc.get((*key, "goals")) is not None:
            continue  # a goal that does not parse, reported
        each = doc.get((*key, "each"))
        limit = doc.get((*key, "time-limit"), typed=True)
        options = SolveOptions(
            serial=bool(doc.get((*key, "serial"), typed=True)),
            first_choice=bool(doc.get((*key, "first-choice"), typed=True)),
            time_limit=time_limit if limit is None else float(limit),
            formulation=formulation or SolveOptions.formulation,
        )
        scripts = None if each is None else [each] if isinstance(each, str) else list(each)
        out.append(_Entry(i, str(doc.get((*key, "model"))), goals, scripts, options))
    return out


def _goals(report: Report, doc: Document, key: Key) -> list[Goal] | None:
    """Return the goals at `key` (one string or a list of them), None if any does not parse."""
    written = doc.get(key)
    if written is None:
        return None
    items: list[tuple[Key, str]] = (
        [(key, written)]
        if isinstance(written, str)
        else [((*key, j), text) for j, text in enumerate(written)]
    )
    goals = []
    for where, text in items:
        try:
            goals.append(parse_goal(text))
        except GoalSyntaxError as error:
            report.add(where, error.reason, f"write {GOAL_FORM}")
    return goals if len(goals) == len(items) else None


# ---------------------------------------------------------------- building the tasks


class _Models:
    """Model files read once each: their text, and the model or why it cannot be used."""

    def __init__(self, base: Path) -> None:
        self.base = base
        self.cache: dict[str, tuple[str | None, Model | None, str | None]] = {}

    def get(self, written: str) -> tuple[str | None, Model | None, str | None]:
        """Return (text, model, error) for the model file written as `written`."""
        if written not in self.cache:
            path = self.base / os.path.expanduser(written)
            try:
                text: str | None = read_text(path, "model file")
            except InputError as exc:
                self.cache[written] = (None, None, f"{written}: {exc.problem.message}")
                return self.cache[written]
            assert text is not None
            try:
                self.cache[written] = (text, model_from_text(text, written), None)
            except ModelError as exc:
                self.cache[written] = (text, None, str(exc))
        return self.cache[written]


def _problems_text(error: ModelError) -> str:
    return "\n".join(str(p) for p in error.problems)


def _explicit(entry: _Entry, models: _Models, source: str) -> Task:
    """Return the one task of an entry with goals."""
    assert entry.goals is not None
    text, model, error = models.get(entry.model)
    goals = entry.goals
    if model is not None:
        try:
            goals = resolve_goals(model, goals, f"{source} tasks[{entry.index}]")
        except ModelError as exc:
            error = _problems_text(exc)
    return Task(
        id=task_id(text, entry.model, goals, None, entry.options),
        key=f"tasks[{entry.index}]",
        model=entry.model,
        text=text,
        goals=tuple(goals),
        options=entry.options,
        error=error,
    )


def _failed_each(
    entry: _Entry, key: str, text: str | None, scripts: str, error: str | None
) -> Task:
    """Return the one bad-input task that stands for an `each` entry that expands to none."""
    return Task(
        id=task_id(text, entry.model, (), scripts, entry.options),
        key=key,
        model=entry.model,
        text=text,
        goals=(),
        options=entry.options,
        each=scripts,
        error=error,
    )


def _expand(entry: _Entry, models: _Models, notes: list[str]) -> list[Task]:
    """Return one task per unit and script of an `each` entry (one bad-input task if none)."""
    assert entry.each is not None
    text, model, error = models.get(entry.model)
    key = f"tasks[{entry.index}]"
    scripts = " ".join(entry.each)
    if model is not None:
        unknown = [s for s in entry.each if s not in model.scripts]
        if unknown:
            error = "; ".join(
                f"{key}.each: unknown script {s}{suggest(s, model.scripts)} of {model.name} "
                f"(use one of {', '.join(model.scripts)})"
                for s in unknown
            )
    if model is None or error is not None:
        return [_failed_each(entry, key, text, scripts, error)]
    tasks: list[Task] = []
    skipped: list[str] = []
    for script in entry.each:
        for unit in model.units:
            try:
                goals = resolve_goals(model, [Goal(script, unit)])
            except ModelError as exc:
                skipped.append(f"{script} {unit} ({exc.problems[0].message})")
                continue
            tasks.append(
                Task(
                    id=task_id(text, entry.model, goals, None, entry.options),
                    key=f"{key} {script} {unit}",
                    model=entry.model,
                    text=text,
                    goals=tuple(goals),
                    options=entry.options,
                    each=script,
                )
            )
    note = f"{key}: each {scripts} on {entry.model}: {len(tasks)} task{'s' * (len(tasks) != 1)}"
    notes.append(note + (f"; skipped {'; '.join(skipped)}" if skipped else ""))
    if not tasks:
        message = f"{key}.each: no unit of {model.name} passes the goal checks for {scripts}"
        return [_failed_each(entry, key, text, scripts, message)]
    return tasks


def load_tasks(path: str | os.PathLike[str], time_limit: float | None = None) -> TaskList:
    """Read the tasks file at `path` and return its tasks, `each` entries expanded.

    `time_limit` is the per-task limit of the tasks that set no `time-limit`.
    Raises TasksFileError listing every problem of the file itself; a task whose
    model or goals cannot be used is returned with its `error` set.
    """
    name = os.fspath(path)
    try:
        text = read_text(name, "tasks file")
    except InputError as error:
        raise TasksFileError([error.problem]) from None
    report = Report(name)
    root = compose(report, text, "tasks file")
    if root is None and not report.problems:
        report.add((), "the tasks file is empty", "write `tasks:` and a list of entries")
    entries = []
    if root is not None:
        entries = _read_entries(report, check_form(report, root, _schema()), time_limit)
    if report.problems:
        report.sort()
        raise TasksFileError(report.problems)
    models = _Models(Path(name).resolve().parent)
    out = TaskList(name)
    for entry in entries:
        if entry.goals is not None:
            out.tasks.append(_explicit(entry, models, name))
        else:
            out.tasks.extend(_expand(entry, models, out.notes))
    return out

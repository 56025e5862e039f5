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

Problems with the file itself (YAML, keys, types) are reported all at once, each
with its line, column, key path and fix, as one `TasksFileError`. Problems with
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
from pathlib import Path
from typing import Any

import yaml

from rplanes.errors import ModelError, Problem
from rplanes.inputs import InputError, compose_yaml, read_text
from rplanes.load.goals import GOAL_FORM, GoalSyntaxError, parse_goal
from rplanes.load.loader import model_from_text, resolve_goals
from rplanes.load.validate import Key, Report, suggest
from rplanes.model import Goal, Model
from rplanes.search.solve import FORMULATION_NAMES, SolveOptions

ENTRY_KEYS = ("model", "goals", "each", "time-limit", "serial", "first-choice", "formulation")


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


class _Reader:
    """Read the YAML node tree of a tasks file, recording every problem in `report`."""

    def __init__(self, report: Report, time_limit: float | None) -> None:
        self.report = report
        self.time_limit = time_limit

    def mark(self, key: Key, node: yaml.Node) -> None:
        self.report.marks[key] = (node.start_mark.line + 1, node.start_mark.column + 1)

    def entries(self, root: yaml.Node) -> list[_Entry]:
        self.mark((), root)
        if not isinstance(root, yaml.MappingNode):
            self.report.add((), "a tasks file is a mapping", "write `tasks:` and a list of entries")
            return []
        tasks: yaml.Node | None = None
        for key_node, value in root.value:
            name = str(key_node.value)
            self.mark((name,), key_node)
            if name != "tasks":
                self.report.add((name,), f"unknown key {name}", "a tasks file has one key, `tasks`")
            elif tasks is not None:
                self.report.add((name,), "tasks is written twice", "keep one list of tasks")
            else:
                tasks = value
        if tasks is None:
            self.report.add((), "no `tasks` key", "write `tasks:` and a list of entries")
            return []
        if not isinstance(tasks, yaml.SequenceNode) or not tasks.value:
            self.report.add(
                ("tasks",),
                "tasks must be a non-empty list",
                'write entries such as `- {model: laser-station.yaml, goals: ["stow door1"]}`',
            )
            return []
        out = []
        for i, node in enumerate(tasks.value):
            entry = self.entry(i, node)
            if entry is not None:
                out.append(entry)
        return out

    def entry(self, i: int, node: yaml.Node) -> _Entry | None:
        key: Key = ("tasks", i)
        self.mark(key, node)
        if not isinstance(node, yaml.MappingNode):
            self.report.add(key, "an entry is a mapping", "write `{model: FILE, goals: [...]}`")
            return None
        values: dict[str, yaml.Node] = {}
        for key_node, value in node.value:
            name = str(key_node.value)
            self.mark((*key, name), key_node)
            if name not in ENTRY_KEYS:
                self.report.add(
                    (*key, name),
                    f"unknown key {name}{suggest(name, ENTRY_KEYS)}",
                    f"an entry has the keys {', '.join(ENTRY_KEYS)}",
                )
            elif name in values:
                self.report.add((*key, name), f"{name} is written twice", "keep one")
            else:
                values[name] = value
        before = len(self.report.problems)
        model = self.string(values, key, "model", "the model file, relative to the tasks file")
        if model is None and "model" not in values:
            self.report.add(key, "no model", "add `model: FILE`, a path relative to the tasks file")
        goals = self.goals(values.get("goals"), (*key, "goals"))
        each = self.each(values.get("each"), (*key, "each"))
        if ("goals" in values) == ("each" in values):
            self.report.add(
                key,
                "give either goals or each" if "goals" in values else "no goals and no each",
                'write `goals: ["SCRIPT TARGET"]` for one task, `each: SCRIPT` for one a unit',
            )
        options = self.options(values, key)
        if len(self.report.problems) > before or model is None or options is None:
            return None
        return _Entry(i, model, goals, each, options)

    def string(self, values: dict[str, yaml.Node], key: Key, name: str, what: str) -> str | None:
        node = values.get(name)
        if node is None:
            return None
        self.mark((*key, name), node)
        if not isinstance(node, yaml.ScalarNode) or not str(node.value).strip():
            self.report.add((*key, name), f"{name} must be a string", f"write {what}")
            return None
        return str(node.value)

    def goals(self, node: yaml.Node | None, key: Key) -> list[Goal] | None:
        if node is None:
            return None
        self.mark(key, node)
        items = [node] if isinstance(node, yaml.ScalarNode) else node.value
        if isinstance(node, yaml.MappingNode) or not items:
            self.report.add(key, "goals must be a list of goals", f"write goals as {GOAL_FORM}")
            return None
        goals = []
        for j, item in enumerate(items):
            where = key if isinstance(node, yaml.ScalarNode) else (*key, j)
            self.mark(where, item)
            if not isinstance(item, yaml.ScalarNode):
                self.report.add(where, "a goal is one string of 2 or 3 words", f"write {GOAL_FORM}")
                continue
            try:
                goals.append(parse_goal(str(item.value)))
            except GoalSyntaxError as error:
                self.report.add(where, error.reason, f"write {GOAL_FORM}")
        return goals

    def each(self, node: yaml.Node | None, key: Key) -> list[str] | None:
        if node is None:
            return None
        self.mark(key, node)
        items = [node] if isinstance(node, yaml.ScalarNode) else node.value
        bad = isinstance(node, yaml.MappingNode) or not items
        bad = bad or any(
            not isinstance(item, yaml.ScalarNode) or len(str(item.value).split()) != 1
            for item in items
        )
        if bad:
            self.report.add(key, "each must be a script or a list of scripts", "write `each: swap`")
            return None
        return [str(item.value) for item in items]

    def options(self, values: dict[str, yaml.Node], key: Key) -> SolveOptions | None:
        ok = True
        flags: dict[str, bool] = {}
        for name in ("serial", "first-choice"):
            node = values.get(name)
            if node is None:
                flags[name] = False
                continue
            word = str(node.value).lower() if isinstance(node, yaml.ScalarNode) else ""
            if word not in ("true", "false"):
                self.report.add(
                    (*key, name), f"{name} must be true or false", f"write `{name}: true`"
                )
                ok = False
            flags[name] = word == "true"
        time_limit = self.time_limit
        node = values.get("time-limit")
        if node is not None:
            try:
                time_limit = float(node.value) if isinstance(node, yaml.ScalarNode) else -1.0
            except ValueError:
                time_limit = -1.0
            if not 0 < time_limit < float("inf"):
                self.report.add(
                    (*key, "time-limit"),
                    "time-limit must be a positive number of seconds",
                    "write e.g. `time-limit: 10`",
                )
                ok = False
        formulation = self.string(values, key, "formulation", "a formulation name")
        if formulation is not None and formulation not in FORMULATION_NAMES:
            self.report.add(
                (*key, "formulation"),
                f"unknown formulation {formulation}{suggest(formulation, FORMULATION_NAMES)}",
                f"use one of {', '.join(sorted(FORMULATION_NAMES))}",
            )
            ok = False
        if not ok:
            return None
        return SolveOptions(
            serial=flags["serial"],
            first_choice=flags["first-choice"],
            time_limit=time_limit,
            formulation=formulation or SolveOptions.formulation,
        )


def _compose(path: str) -> yaml.Node | None:
    """Return the node tree of the tasks file at `path`; raise TasksFileError if unreadable."""
    try:
        root = compose_yaml(read_text(path, "tasks file"), path, "tasks file")
    except InputError as error:
        raise TasksFileError([error.problem]) from None
    except yaml.MarkedYAMLError as error:
        mark = error.problem_mark or error.context_mark
        line = None if mark is None else mark.line + 1
        column = None if mark is None else mark.column + 1
        problem = f"YAML syntax error: {error.problem or error.context}"
        raise TasksFileError([Problem(path, "", problem, "fix the YAML", line, column)]) from error
    except yaml.YAMLError as error:
        raise TasksFileError([Problem(path, "", f"YAML error: {error}", "fix the YAML")]) from error
    if root is None:
        raise TasksFileError(
            [Problem(path, "", "the tasks file is empty", "write `tasks:` and a list of entries")]
        )
    return root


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
    root = _compose(name)
    assert root is not None
    report = Report(name)
    entries = _Reader(report, time_limit).entries(root)
    if report.problems:
        raise TasksFileError(sorted(report.problems, key=lambda p: (p.line or 0, p.column or 0)))
    models = _Models(Path(name).resolve().parent)
    out = TaskList(name)
    for entry in entries:
        if entry.goals is not None:
            out.tasks.append(_explicit(entry, models, name))
        else:
            out.tasks.extend(_expand(entry, models, out.notes))
    return out

"""The plan: steps on a tick axis, and the plan file of docs/reference.md."""

from __future__ import annotations

import json
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

from rplanes.errors import PlanFileError
from rplanes.inputs import InputError, load_json, read_text
from rplanes.model import PRIMITIVE_KINDS, Goal

# Which optional fields each kind of step carries in the plan file, in print order.
FIELDS_BY_KIND: Mapping[str, tuple[str, ...]] = {
    "move": ("place",),
    "release": ("tool", "place"),
    "acquire": ("tool", "place"),
    "act": ("unit", "action", "verb", "place"),
    "unplug": ("unit", "verb", "place"),
    "plug": ("unit", "verb", "place"),
}


@dataclass(frozen=True)
class Step:
    """One primitive on one arm over the ticks [start, end)."""

    start: int
    end: int
    arm: str
    kind: str
    place: str
    text: str
    tool: str | None = None
    unit: str | None = None
    action: str | None = None
    verb: str | None = None

    def to_json(self) -> dict[str, Any]:
        """Return the step as a plan-file object."""
        out: dict[str, Any] = {"start": self.start, "end": self.end, "arm": self.arm}
        out["kind"] = self.kind
        for name in FIELDS_BY_KIND[self.kind]:
            out[name] = getattr(self, name)
        out["text"] = self.text
        return out


@dataclass
class Plan:
    """A whole plan: the goals it serves, its steps, and what the solver proved."""

    object: str
    goals: list[Goal]
    steps: list[Step]
    optimal: bool = False
    makespan: int = field(default=-1)

    def __post_init__(self) -> None:
        self.steps.sort(key=lambda s: (s.start, s.arm, s.end))
        if self.makespan < 0:
            self.makespan = max((s.end for s in self.steps), default=0)

    def to_json(self) -> dict[str, Any]:
        """Return the plan file object (docs/reference.md, The plan file)."""
        return {
            "object": self.object,
            "goals": [
                {"script": g.script, "target": g.target, "replacement": g.replacement}
                for g in self.goals
            ],
            "makespan": self.makespan,
            "optimal": self.optimal,
            "steps": [s.to_json() for s in self.steps],
        }

    def dumps(self) -> str:
        """Return the plan file text: one JSON object, one step a line."""
        head = self.to_json()
        steps = head.pop("steps")
        body = json.dumps(head, ensure_ascii=False)[:-1]
        lines = ",\n  ".join(json.dumps(s, ensure_ascii=False) for s in steps)
        return f'{body}, "steps": [\n  {lines}]}}' if steps else f'{body}, "steps": []}}'


def _field(obj: Mapping[str, Any], key: str, kind: type, where: str) -> Any:
    if key not in obj:
        raise PlanFileError(f"{where}: missing key '{key}'")
    value = obj[key]
    if kind is int and (isinstance(value, bool) or not isinstance(value, int)):
        raise PlanFileError(f"{where}: '{key}' must be an integer, not {value!r}")
    if kind is not int and not isinstance(value, kind):
        raise PlanFileError(f"{where}: '{key}' must be a {kind.__name__}, not {value!r}")
    return value


def _optimal(data: Mapping[str, Any], source: str) -> bool:
    value = data.get("optimal", False)
    if not isinstance(value, bool):
        raise PlanFileError(f"{source}: 'optimal' must be true or false, not {value!r}")
    return value


def plan_from_json(data: Any, source: str = "plan") -> Plan:
    """Build a Plan from a parsed plan file, with a clear error for any malformed part."""
    if not isinstance(data, dict):
        raise PlanFileError(f"{source}: a plan file holds one JSON object")
    goals: list[Goal] = []
    for i, g in enumerate(_field(data, "goals", list, source)):
        where = f"{source}: goals[{i}]"
        if not isinstance(g, dict):
            raise PlanFileError(f"{where}: a goal is an object")
        replacement = g.get("replacement")
        if replacement is not None and not isinstance(replacement, str):
            raise PlanFileError(f"{where}: 'replacement' must be a string or null")
        goals.append(
            Goal(_field(g, "script", str, where), _field(g, "target", str, where), replacement)
        )
    steps: list[Step] = []
    for i, s in enumerate(_field(data, "steps", list, source)):
        where = f"{source}: steps[{i}]"
        if not isinstance(s, dict):
            raise PlanFileError(f"{where}: a step is an object")
        kind = _field(s, "kind", str, where)
        if kind not in PRIMITIVE_KINDS:
            raise PlanFileError(
                f"{where}: unknown kind {kind!r} (one of {', '.join(PRIMITIVE_KINDS)})"
            )
        extra = {name: _field(s, name, str, where) for name in FIELDS_BY_KIND[kind]}
        start, end = _field(s, "start", int, where), _field(s, "end", int, where)
        steps.append(
            Step(
                start=start,
                end=end,
                arm=_field(s, "arm", str, where),
                kind=kind,
                text=s.get("text", "") if isinstance(s.get("text", ""), str) else "",
                **extra,
            )
        )
    plan = Plan(
        object=_field(data, "object", str, source),
        goals=goals,
        steps=steps,
        optimal=_optimal(data, source),
        makespan=_field(data, "makespan", int, source),
    )
    return plan


def load_plan(path: str) -> Plan:
    """Read a plan file from `path`, through the input guard of rplanes.inputs."""
    try:
        data = load_json(read_text(path, "plan file"), path, "plan file")
    except InputError as error:
        raise PlanFileError(str(error.problem)) from None
    return plan_from_json(data, path)

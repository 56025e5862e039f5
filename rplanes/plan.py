"""The plan: steps on a tick axis, and the plan file of docs/reference.md."""

from __future__ import annotations

import json
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

from rplanes.errors import PlanFileError
from rplanes.inputs import InputError, load_json, read_text
from rplanes.model import STEP_KINDS, Faults, Goal
from rplanes.outcome import PLAN_OUTCOMES, Outcome, plan_outcome

# Which optional fields each kind of step carries in the plan file, in print order.
FIELDS_BY_KIND: Mapping[str, tuple[str, ...]] = {
    "move": ("place",),
    "release": ("tool", "place"),
    "acquire": ("tool", "place"),
    "act": ("unit", "action", "verb", "place"),
    "unplug": ("unit", "verb", "place"),
    "plug": ("unit", "verb", "place"),
    "hand-over": ("unit", "place"),  # and `to`, written after `arm`
}
# Fields a kind of step has only sometimes: an act's tool, where its action has its own.
OPTIONAL_BY_KIND: Mapping[str, tuple[str, ...]] = {"act": ("tool",)}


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
    to: str | None = None  # a hand-over's taking arm (`arm` gives)

    def arms(self) -> tuple[str, ...]:
        """Return every arm busy with this step: its own, and a hand-over's taking arm."""
        return (self.arm,) if self.to is None else (self.arm, self.to)

    def to_json(self) -> dict[str, Any]:
        """Return the step as a plan-file object."""
        out: dict[str, Any] = {"start": self.start, "end": self.end, "arm": self.arm}
        if self.kind == "hand-over":
            out["to"] = self.to
        out["kind"] = self.kind
        for name in FIELDS_BY_KIND[self.kind]:
            out[name] = getattr(self, name)
        for name in OPTIONAL_BY_KIND.get(self.kind, ()):
            if getattr(self, name) is not None:
                out[name] = getattr(self, name)
        out["text"] = self.text
        return out


@dataclass(frozen=True)
class Dropped:
    """A goal asked for that the plan does not do, and why."""

    goal: Goal
    reason: str


@dataclass
class Plan:
    """A whole plan: the goals it serves, its steps, and what the solver proved."""

    object: str
    goals: list[Goal]
    steps: list[Step]
    optimal: bool = False
    makespan: int = field(default=-1)
    # not proven optimal because the caller's stop (a signal, the page's stop button)
    # ended the search first, rather than a time limit
    stopped: bool = False
    # the largest makespan proven a lower bound (the makespan itself when optimal);
    # None: not known (a plan file written before the field)
    lower_bound: int | None = None
    dropped: list[Dropped] = field(default_factory=list)
    # a replanned timeline (docs/replan.md): the tick it was replanned at, the faults met there
    replanned_at: int | None = None
    faults: Faults = field(default_factory=Faults)

    def __post_init__(self) -> None:
        self.steps.sort(key=lambda s: (s.start, s.arm, s.end))
        if self.makespan < 0:
            self.makespan = max((s.end for s in self.steps), default=0)

    @property
    def outcome(self) -> Outcome:
        """Return how the solve that made the plan ended: optimal, feasible or stopped."""
        return plan_outcome(self.optimal, self.stopped)

    def to_json(self) -> dict[str, Any]:
        """Return the plan file object (docs/reference.md, The plan file)."""
        out: dict[str, Any] = {
            "object": self.object,
            "goals": [_goal_json(g) for g in self.goals],
            "makespan": self.makespan,
            "outcome": self.outcome.value,
            "optimal": self.optimal,
            **({} if self.lower_bound is None else {"lower_bound": self.lower_bound}),
        }
        if self.replanned_at is not None:
            out["replanned_at"] = self.replanned_at
            out["faults"] = {
                "lost_arms": list(self.faults.lost_arms),
                "stuck": list(self.faults.stuck),
            }
        if self.dropped:  # each as a goal is written, with its reason
            out["dropped"] = [{**_goal_json(d.goal), "reason": d.reason} for d in self.dropped]
        out["steps"] = [s.to_json() for s in self.steps]
        return out

    def dumps(self) -> str:
        """Return the plan file text: one JSON object, one step a line."""
        head = self.to_json()
        steps = head.pop("steps")
        body = json.dumps(head, ensure_ascii=False)[:-1]
        lines = ",\n  ".join(json.dumps(s, ensure_ascii=False) for s in steps)
        return f'{body}, "steps": [\n  {lines}]}}' if steps else f'{body}, "steps": []}}'


def _goal_json(goal: Goal) -> dict[str, Any]:
    return {"script": goal.script, "target": goal.target, "replacement": goal.replacement}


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


def _outcome(data: Mapping[str, Any], source: str) -> tuple[bool, bool]:
    """Return `optimal` and `stopped` of a plan file, from `outcome` and `optimal`.

    A file without `outcome` (written before the field) means what it meant:
    optimal when `optimal` is true, else feasible.
    """
    if "outcome" not in data:
        return _optimal(data, source), False
    words = ", ".join(o.value for o in Outcome if o in PLAN_OUTCOMES)
    try:
        outcome = Outcome(data["outcome"])
    except (ValueError, TypeError):
        outcome = None
    if outcome not in PLAN_OUTCOMES:
        raise PlanFileError(
            f"{source}: 'outcome' must be one of {words}, not {data['outcome']!r} "
            "(a plan file holds a plan)"
        )
    optimal = outcome is Outcome.OPTIMAL
    if "optimal" in data and _optimal(data, source) != optimal:
        raise PlanFileError(
            f"{source}: 'outcome' is {outcome.value!r} but 'optimal' is "
            f"{str(data['optimal']).lower()}: they disagree; set 'optimal' to "
            f"{str(optimal).lower()}, or leave it out"
        )
    return optimal, outcome is Outcome.STOPPED


def _lower_bound(data: Mapping[str, Any], makespan: int, optimal: bool, source: str) -> int | None:
    """Return the plan file's `lower_bound` (None when absent), checked against the makespan."""
    if "lower_bound" not in data or data["lower_bound"] is None:
        return None
    value = _field(data, "lower_bound", int, source)
    if value < 0:
        raise PlanFileError(
            f"{source}: 'lower_bound' is {value}: a makespan is 0 or more; "
            "give the bound the solver proved, or leave the key out"
        )
    if value > makespan:
        raise PlanFileError(
            f"{source}: 'lower_bound' is {value}, above the plan's own 'makespan' {makespan}: "
            "the plan itself shows that makespan can be reached; "
            f"set 'lower_bound' to at most {makespan}, or leave the key out"
        )
    if optimal and value != makespan:
        raise PlanFileError(
            f"{source}: 'lower_bound' is {value}, but the plan claims 'optimal': true with "
            f"'makespan' {makespan}: a proven optimum is its own lower bound; set "
            f"'lower_bound' to {makespan}, or 'optimal' to false"
        )
    return int(value)


def gap_ratio(makespan: int, lower_bound: int) -> float:
    """Return makespan / lower bound (1.0 for an empty plan, whose bound is 0)."""
    return makespan / lower_bound if lower_bound > 0 else 1.0


def plan_from_json(data: Any, source: str = "plan") -> Plan:
    """Build a Plan from a parsed plan file, with a clear error for any malformed part."""
    if not isinstance(data, dict):
        raise PlanFileError(f"{source}: a plan file holds one JSON object")
    goals = [
        _goal(g, f"{source}: goals[{i}]") for i, g in enumerate(_field(data, "goals", list, source))
    ]
    steps: list[Step] = []
    for i, s in enumerate(_field(data, "steps", list, source)):
        where = f"{source}: steps[{i}]"
        if not isinstance(s, dict):
            raise PlanFileError(f"{where}: a step is an object")
        kind = _field(s, "kind", str, where)
        if kind not in STEP_KINDS:
            raise PlanFileError(f"{where}: unknown kind {kind!r} (one of {', '.join(STEP_KINDS)})")
        extra = {name: _field(s, name, str, where) for name in FIELDS_BY_KIND[kind]}
        for name in OPTIONAL_BY_KIND.get(kind, ()):
            if s.get(name) is not None:
                extra[name] = _field(s, name, str, where)
        if kind == "hand-over":
            extra["to"] = _field(s, "to", str, where)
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
    makespan = _field(data, "makespan", int, source)
    optimal, stopped = _outcome(data, source)
    return Plan(
        object=_field(data, "object", str, source),
        goals=goals,
        steps=steps,
        optimal=optimal,
        makespan=makespan,
        stopped=stopped,
        lower_bound=_lower_bound(data, makespan, optimal, source),
        dropped=_dropped(data, source),
        **_replan_fields(data, source),
    )


def _goal(g: Any, where: str) -> Goal:
    if not isinstance(g, dict):
        raise PlanFileError(f"{where}: a goal is an object")
    replacement = g.get("replacement")
    if replacement is not None and not isinstance(replacement, str):
        raise PlanFileError(f"{where}: 'replacement' must be a string or null")
    return Goal(_field(g, "script", str, where), _field(g, "target", str, where), replacement)


def _names(obj: Mapping[str, Any], key: str, where: str) -> tuple[str, ...]:
    value = obj.get(key, [])
    if not isinstance(value, list) or not all(isinstance(v, str) for v in value):
        raise PlanFileError(f"{where}: '{key}' must be a list of names")
    return tuple(value)


def _replan_fields(data: Mapping[str, Any], source: str) -> dict[str, Any]:
    """Read the optional fields of a replanned timeline: its tick and its faults."""
    if "replanned_at" not in data:
        return {}
    faults = data.get("faults", {})
    if not isinstance(faults, dict):
        raise PlanFileError(f"{source}: 'faults' must be an object with lost_arms and stuck")
    where = f"{source}: faults"
    return {
        "replanned_at": _field(data, "replanned_at", int, source),
        "faults": Faults(_names(faults, "lost_arms", where), _names(faults, "stuck", where)),
    }


def _dropped(data: Mapping[str, Any], source: str) -> list[Dropped]:
    """Read the optional `dropped` list: each a goal as in `goals`, with its reason."""
    dropped = data.get("dropped", [])
    if not isinstance(dropped, list):
        raise PlanFileError(f"{source}: 'dropped' must be a list of goals with reasons")
    out: list[Dropped] = []
    for i, d in enumerate(dropped):
        where = f"{source}: dropped[{i}]"
        if not isinstance(d, dict):
            raise PlanFileError(f"{where}: a dropped goal is an object")
        out.append(Dropped(_goal(d, where), _field(d, "reason", str, where)))
    return out


def load_plan(path: str) -> Plan:
    """Read a plan file from `path`, through the input guard of rplanes.inputs."""
    try:
        data = load_json(read_text(path, "plan file"), path, "plan file")
    except InputError as error:
        raise PlanFileError(str(error.problem)) from None
    return plan_from_json(data, path)

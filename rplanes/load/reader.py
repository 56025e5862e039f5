"""Read a model file's YAML into a `Draft`: what it says, with where each key is written.

The form of the file (keys, types, required fields, the abstract actions) is
checked by `rplanes.load.form` against `model.schema.json`, which places every
problem at its line and column; this module only takes what the form check
found readable into a `Draft`. `rplanes.load.checks` checks what a draft means,
`rplanes.load.loader` builds its `Model`.

A key added to the schema needs here only what puts its value into the draft:
a family field added to `Fields` is taken by name (`put-back` as `put_back`); a
value the schema types (a count, a flag) is read with `doc.get(key, typed=True)`.
"""

from __future__ import annotations

from dataclasses import dataclass, field, fields, replace
from typing import Any

from rplanes.load.form import Document, check_form, compose, form_schema
from rplanes.load.real_keys import Places, read_places, read_tools
from rplanes.load.validate import Key, Report
from rplanes.model import (
    DEFAULT_DISMANTLE,
    DEFAULT_REASSEMBLE,
    ActionEntry,
    Robot,
    ScriptStep,
)

__all__ = [
    "Draft",
    "Fields",
    "WrittenPart",
    "comes_before",
    "merged",
    "part_label",
    "read_draft",
    "with_defaults",
]

ROBOT_FIELDS = ("arms", "bare", "tools", "tool-rack")


def read_draft(report: Report, text: str) -> Draft | None:
    """Return what YAML `text` says, reporting its problems of form into `report`.

    Returns None for a file with no YAML node at all (empty, or a syntax error,
    which is reported).
    """
    root = compose(report, text, "model file")
    if root is None:
        return None
    return _draft(check_form(report, root, form_schema("rplanes.load", "model.schema.json")))


@dataclass
class Fields:
    """The family fields (docs/reference.md) as written in one place; None: not written."""

    tool: str | None = None
    arms: tuple[str, ...] | None = None
    actions: dict[str, ActionEntry] | None = None
    dismantle: tuple[str, ...] | None = None
    reassemble: tuple[str, ...] | None = None
    unplug: str | None = None
    plug: str | None = None
    put_back: bool | None = None
    durations: dict[str, int] | None = None

    def written(self) -> frozenset[str]:
        """Return the names of the fields that have a value."""
        return frozenset(f.name for f in fields(self) if getattr(self, f.name) is not None)


@dataclass
class WrittenPart:
    """A family, unit or spare as written: its key path, its family fields, and the rest."""

    key: Key
    own: Fields = field(default_factory=Fields)
    bad: set[str] = field(default_factory=set)  # fields written but unreadable
    family: str | None = None
    comes_before: list[str] = field(default_factory=list)
    comes_after: list[str] = field(default_factory=list)
    connects: list[str] = field(default_factory=list)
    location: str | None = None

    @property
    def name(self) -> str:
        """Return the family, unit or spare name (the last part of its key path)."""
        return str(self.key[-1])


@dataclass
class Draft:
    """Everything a model file says, before merging and checking its meaning."""

    name: str | None = None
    robot: Robot = field(default_factory=lambda: Robot((), {}, (), ""))
    robot_bad: set[str] = field(default_factory=set)  # robot fields missing or unreadable
    families: dict[str, WrittenPart] = field(default_factory=dict)
    units: dict[str, WrittenPart] = field(default_factory=dict)
    spares: dict[str, WrittenPart] = field(default_factory=dict)
    scripts: dict[str, tuple[ScriptStep, ...]] = field(default_factory=dict)
    durations: dict[str, int] = field(default_factory=dict)
    storage: dict[str, int] = field(default_factory=dict)  # place -> parts it holds at once
    # sites, travel, tool copies and hand-over, checked by rplanes.load.robotics
    places: Places = field(default_factory=Places)


def _draft(doc: Document) -> Draft:
    """Return the draft of a checked document: every value the form check found readable."""
    out = Draft()
    out.robot_bad = set(ROBOT_FIELDS)
    if not isinstance(doc.written, dict):
        return out
    out.name = doc.get(("object",))
    robot = {name: doc.get(("robot", name)) for name in ROBOT_FIELDS}
    if robot["tools"] is None and doc.ok(("robot", "tools")):
        robot["tools"] = []  # no shared tools
    elif robot["tools"] is not None:
        robot["tools"] = read_tools(robot["tools"], out.places)  # `{name: copies}` entries
    read_places(doc, out.places)
    arms, bare, tools, rack = (robot[name] for name in ROBOT_FIELDS)
    out.robot = Robot(
        tuple(arms or ()),
        bare or {},
        tuple(tools or ()),
        rack or "",
        copies=dict(out.places.copies),
        hand_over=out.places.hand_over,
    )
    out.robot_bad = {name for name, value in robot.items() if value is None}
    out.families = _parts(doc, "families")
    out.units = _parts(doc, "units")
    out.spares = _parts(doc, "spares")
    for name, steps in doc.entries(("scripts",)):
        if doc.ok(("scripts", name)):
            out.scripts[name] = tuple(ScriptStep(*step.split()) for step in steps)
    for name, ticks in doc.entries(("durations",)):
        if doc.ok(("durations", name)):
            out.durations[name] = int(ticks)
    for name, capacity in doc.entries(("storage",)):
        if doc.ok(("storage", name)):
            out.storage[name] = int(capacity)
    return out


def _parts(doc: Document, section: str) -> dict[str, WrittenPart]:
    """Read the families, units or spares section.

    An entry that is not a mapping is kept, empty, so that naming it is no error.
    """
    out: dict[str, WrittenPart] = {}
    for name, written in doc.entries((section,)):
        part = out[name] = WrittenPart((section, name))
        for field_name in written if isinstance(written, dict) else ():
            _field(doc, part, field_name)
    return out


_OWN_FIELDS = frozenset(f.name for f in fields(Fields))


def _field(doc: Document, part: WrittenPart, name: str) -> None:
    """Read key `name` of a family, unit or spare into `part` (`comes-before`: `comes_before`)."""
    value: Any = doc.get((*part.key, name))
    attribute = name.replace("-", "_")
    if attribute in _OWN_FIELDS:
        if value is None:  # written, but not readable: reported by the form check
            part.bad.add(attribute)
        elif attribute == "actions":
            part.own.actions = {action: ActionEntry(*entry) for action, entry in value.items()}
        elif attribute == "put_back":
            flag = doc.get((*part.key, name), typed=True)  # false, or a quoted 'false'
            part.own.put_back = flag if isinstance(flag, bool) else flag == "true"
        elif attribute == "durations":
            part.own.durations = {key: int(ticks) for key, ticks in value.items()}
        else:
            setattr(part.own, attribute, tuple(value) if isinstance(value, list) else value)
    elif attribute in ("family", "location"):
        setattr(part, attribute, value)
    elif attribute in ("comes_before", "comes_after", "connects"):
        setattr(part, attribute, list(value or ()))


def merged(family: WrittenPart, part: WrittenPart) -> tuple[Fields, set[str]]:
    """Return a part's family fields merged under its own, and those that are unreadable.

    The part's own value of a field wins; its action table is merged with the
    family's action by action. dismantle and reassemble default as docs/reference.md,
    Family fields, says.
    """
    own = part.own.written()
    out = replace(family.own, **{name: getattr(part.own, name) for name in own})
    if family.own.actions is not None and part.own.actions is not None:
        out.actions = {**family.own.actions, **part.own.actions}
    if family.own.durations is not None and part.own.durations is not None:
        out.durations = {**family.own.durations, **part.own.durations}
    inherited = {name for name in family.bad if name == "actions" or name not in own}
    bad = part.bad | inherited
    return with_defaults(out), bad


def with_defaults(own: Fields) -> Fields:
    """Return `own` with the default dismantle and reassemble lists where none is written."""
    return replace(
        own,
        dismantle=own.dismantle if own.dismantle is not None else DEFAULT_DISMANTLE,
        reassemble=own.reassemble if own.reassemble is not None else DEFAULT_REASSEMBLE,
    )


def comes_before(model: Draft) -> tuple[dict[str, list[str]], dict[tuple[str, str], Key]]:
    """Return each unit's comes-before list with comes-after folded in, and where each edge is.

    A unit's own comes-before come first, in order; each `comes-after: [X]` on
    unit U then appends U to X's list, in file order; no name is listed twice.
    """
    after: dict[str, list[str]] = {name: [] for name in model.units}
    where: dict[tuple[str, str], Key] = {}
    for unit in model.units.values():
        for index, other in enumerate(unit.comes_before):
            if other in after and other not in after[unit.name]:
                after[unit.name].append(other)
                where[(unit.name, other)] = (*unit.key, "comes-before", index)
    for unit in model.units.values():
        for index, other in enumerate(unit.comes_after):
            if other in after and unit.name not in after[other]:
                after[other].append(unit.name)
                where[(other, unit.name)] = (*unit.key, "comes-after", index)
    return after, where


def part_label(part: WrittenPart) -> str:
    """Return `family NAME`, `unit NAME` or `spare NAME`, for messages."""
    kind = {"families": "family", "units": "unit", "spares": "spare"}[str(part.key[0])]
    return f"{kind} {part.name}"

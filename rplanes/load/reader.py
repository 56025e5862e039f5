"""Read a model file's YAML into a `Draft`: what it says, with where each key is written.

The YAML is composed into a node tree and walked by hand, so every scalar stays the
string written (`no`, `on`, `1` are names) and every key keeps its line and column
(in the `Report`). Only problems of form are reported here: YAML syntax, unknown,
duplicate and missing keys, values of the wrong shape. `rplanes.load.checks`
checks what a draft means, `rplanes.load.loader` builds its `Model`.
"""

from __future__ import annotations

import re
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field, fields, replace

import yaml

from rplanes.errors import Problem
from rplanes.inputs import InputError, check_text, compose_yaml
from rplanes.load.real_keys import Places, read_hand_over, read_places, read_tool_entry
from rplanes.load.validate import Key, Report, suggest
from rplanes.model import (
    ABSTRACT_ACTIONS,
    DEFAULT_DISMANTLE,
    DEFAULT_REASSEMBLE,
    ROLES,
    ActionEntry,
    Robot,
    ScriptStep,
)

__all__ = [
    "FAMILY_KEYS",
    "ROBOT_KEYS",
    "SPARE_KEYS",
    "TOP_KEYS",
    "UNIT_KEYS",
    "Draft",
    "Fields",
    "WrittenPart",
    "comes_before",
    "merged",
    "part_label",
    "read_draft",
    "with_defaults",
]

TOP_KEYS = (
    "object", "robot", "families", "units", "spares", "scripts", "durations", "sites", "travel",
)  # fmt: skip
ROBOT_KEYS = ("arms", "bare", "tools", "tool-rack", "hand-over")
FAMILY_KEYS = ("tool", "arms", "actions", "dismantle", "reassemble", "unplug", "plug")
UNIT_KEYS = ("family", "comes-before", "comes-after", "connects", *FAMILY_KEYS)
SPARE_KEYS = ("family", "location", *FAMILY_KEYS)


def read_draft(report: Report, text: str) -> Draft | None:
    """Return what YAML `text` says, reporting its problems of form into `report`.

    Returns None for a file with no YAML node at all (empty, or a syntax error,
    which is reported).
    """
    root = _compose(report, text)
    return None if root is None else _Reader(report).model(root)


def _compose(report: Report, text: str) -> yaml.Node | None:
    """Return the YAML node tree of `text`, or None after reporting a syntax error."""
    try:
        return compose_yaml(check_text(text, report.file, "model file"), report.file, "model file")
    except InputError as error:
        report.problems.append(error.problem)
    except yaml.MarkedYAMLError as error:
        mark = error.problem_mark or error.context_mark
        message = f"YAML syntax error: {error.problem or error.context}"
        if error.context and error.problem:
            message += f" ({error.context})"
        fix = "fix the YAML syntax at this line and column"
        line, column = (mark.line + 1, mark.column + 1) if mark is not None else (None, None)
        report.problems.append(Problem(report.file, "", message, fix, line, column))
    except yaml.YAMLError as error:
        report.problems.append(Problem(report.file, "", f"YAML error: {error}", "fix the file"))
    return None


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
    # sites, travel, tool copies and hand-over, read and checked by rplanes.load.robotics
    places: Places = field(default_factory=Places)


def _describe(node: yaml.Node) -> str:
    """Return what a node is, for messages: a list, a mapping, nothing, or `the text`."""
    if isinstance(node, yaml.SequenceNode):
        return f"a list of {len(node.value)}"
    if isinstance(node, yaml.MappingNode):
        return "a mapping"
    return f"`{node.value}`" if str(node.value).strip() else "nothing"


class _Reader:
    """Turn a YAML node tree into a `Draft`, reporting problems of form."""

    def __init__(self, report: Report) -> None:
        self.report = report

    def mark(self, key: Key, node: yaml.Node) -> None:
        """Remember where `key` is written (1-based line and column)."""
        self.report.marks[key] = (node.start_mark.line + 1, node.start_mark.column + 1)

    def mapping(
        self,
        node: yaml.Node,
        key: Key,
        allowed: Sequence[str] | None = None,
        required: Sequence[str] = (),
        noun: str = "key",
    ) -> dict[str, yaml.Node] | None:
        """Return a mapping node's entries by key, reporting unknown, duplicate and missing keys.

        `allowed` None allows any key. An unknown or duplicate key is left out.
        """
        if not isinstance(node, yaml.MappingNode):
            self.report.add(key, f"expected a mapping, found {_describe(node)}", "write key: value")
            return None
        out: dict[str, yaml.Node] = {}
        for key_node, value in node.value:
            name = self.name(key_node, key)
            if name is None:
                continue
            self.mark((*key, name), key_node)
            if allowed is not None and name not in allowed:
                self.report.add(
                    (*key, name),
                    f"unknown {noun} {name}{suggest(name, allowed)}",
                    f"use one of: {', '.join(allowed)}",
                )
            elif name in out:
                self.report.add((*key, name), f"duplicate key {name}", "write each key once")
            else:
                out[name] = value
        for name in required:
            if name not in out:
                self.report.add((*key, name), f"missing required key {name}", f"add {name}")
        return out

    def name(self, node: yaml.Node, key: Key) -> str | None:
        """Return a scalar's text as written, or None after reporting a non-name."""
        if isinstance(node, yaml.ScalarNode) and str(node.value).strip():
            return str(node.value)
        self.report.add(key, f"expected a name, found {_describe(node)}", "write a name")
        return None

    def names(self, node: yaml.Node, key: Key, unique: bool = False) -> list[str] | None:
        """Return a list of names, or None after reporting what is wrong with it."""
        if not isinstance(node, yaml.SequenceNode):
            value = f"[{node.value}]" if isinstance(node, yaml.ScalarNode) else "[a, b]"
            self.report.add(key, f"expected a list, found {_describe(node)}", f"write {value}")
            return None
        out: list[str] = []
        for index, item in enumerate(node.value):
            self.mark((*key, index), item)
            name = self.name(item, (*key, index))
            if name is not None and unique and name in out:
                self.report.add((*key, index), f"{name} is listed twice", "list it once")
            elif name is not None:
                out.append(name)
        return out if len(out) == len(node.value) else None

    def model(self, root: yaml.Node) -> Draft:
        """Read the top-level mapping of a model file."""
        out = Draft()
        self.mark((), root)
        top = self.mapping(root, (), TOP_KEYS, ("object", "robot", "units"))
        if top is None:
            out.robot_bad.update(ROBOT_KEYS)
            return out
        if "object" in top:
            out.name = self.name(top["object"], ("object",))
        self.robot(top.get("robot"), out)
        out.families = self.parts(top.get("families"), "families", FAMILY_KEYS, ())
        out.units = self.parts(top.get("units"), "units", UNIT_KEYS, ("family",))
        if "units" in top and isinstance(top["units"], yaml.MappingNode) and not out.units:
            self.report.add(("units",), "the object has no units", "add at least one unit")
        out.spares = self.parts(top.get("spares"), "spares", SPARE_KEYS, ("family", "location"))
        if "scripts" in top:
            out.scripts = self.scripts(top["scripts"])
        if "durations" in top:
            out.durations = self.durations(top["durations"])
        read_places(self.report, top, out.places)
        return out

    def robot(self, node: yaml.Node | None, out: Draft) -> None:
        """Read the robot: its arms, their bare tools, the shared tools and the tool rack."""
        out.robot_bad.update(ROBOT_KEYS)
        entries = (
            None
            if node is None
            else self.mapping(node, ("robot",), ROBOT_KEYS, ("arms", "bare", "tool-rack"))
        )
        if entries is None:
            return
        arms = self.names(entries["arms"], ("robot", "arms"), True) if "arms" in entries else None
        if arms == []:
            self.report.add(("robot", "arms"), "the robot has no arms", "list its arms")
        bare = self.bare(entries["bare"]) if "bare" in entries else None
        tools = self.tools(entries["tools"], out) if "tools" in entries else []
        rack = None
        if "tool-rack" in entries:
            rack = self.name(entries["tool-rack"], ("robot", "tool-rack"))
        hand_over = read_hand_over(self.report, entries.get("hand-over"))
        out.robot = Robot(
            tuple(arms or ()), bare or {}, tuple(tools or ()), rack or "",
            copies=dict(out.places.copies), hand_over=hand_over,
        )  # fmt: skip
        values: dict[str, object] = {"arms": arms, "bare": bare, "tools": tools, "tool-rack": rack}
        out.robot_bad = {name for name, value in values.items() if value is None}

    def tools(self, node: yaml.Node, out: Draft) -> list[str] | None:
        """Read the shared tools: names, or one-key mappings `{name: copies}` (R2)."""
        key: Key = ("robot", "tools")
        if not isinstance(node, yaml.SequenceNode):
            return self.names(node, key, True)
        names: list[str] = []
        for index, item in enumerate(node.value):
            self.mark((*key, index), item)
            if isinstance(item, yaml.MappingNode):
                found = read_tool_entry(self.report, item, (*key, index))
                name = None if found is None else found[0]
                if found is not None and found[1] != 1:
                    out.places.copies[found[0]] = found[1]
            else:
                name = self.name(item, (*key, index))
            if name is not None and name in names:
                self.report.add((*key, index), f"{name} is listed twice", "list it once")
            elif name is not None:
                names.append(name)
        return names if len(names) == len(node.value) else None

    def bare(self, node: yaml.Node) -> dict[str, str] | None:
        """Read the robot's bare tools: arm -> tool name."""
        entries = self.mapping(node, ("robot", "bare"))
        if entries is None:
            return None
        out = {arm: self.name(value, ("robot", "bare", arm)) for arm, value in entries.items()}
        return (
            {arm: tool for arm, tool in out.items() if tool is not None}
            if all(out.values())
            else None
        )

    def parts(
        self, node: yaml.Node | None, section: str, allowed: Sequence[str], required: Sequence[str]
    ) -> dict[str, WrittenPart]:
        """Read the families, units or spares section.

        An entry that is not a mapping is kept, empty, so that naming it is no error.
        """
        if node is None:
            return {}
        entries = self.mapping(node, (section,))
        out: dict[str, WrittenPart] = {}
        for name, value in (entries or {}).items():
            out[name] = WrittenPart((section, name))
            part = self.mapping(value, out[name].key, allowed, required)
            if part is not None:
                self.part(part, out[name])
        return out

    def part(self, entries: Mapping[str, yaml.Node], out: WrittenPart) -> None:
        """Read one family, unit or spare's keys into `out`."""
        key = out.key
        for name, value in entries.items():
            if name in ("family", "location"):
                setattr(out, name, self.name(value, (*key, name)))
            elif name in ("comes-before", "comes-after", "connects"):
                setattr(out, name.replace("-", "_"), self.names(value, (*key, name)) or [])
            elif name in ("tool", "unplug", "plug"):
                self.own(out, name, self.name(value, (*key, name)))
            elif name == "arms":
                arms = self.names(value, (*key, name), unique=True)
                if arms == []:
                    self.report.add((*key, name), "arms is empty", "list at least one arm")
                self.own(out, name, tuple(arms) if arms else None)
            elif name == "actions":
                self.own(out, name, self.actions(value, (*key, name)))
            else:
                self.own(out, name, self.action_list(value, (*key, name)))

    def own(self, out: WrittenPart, name: str, value: object) -> None:
        """Set family field `name` of `out`, or mark it unreadable when `value` is None."""
        if value is None:
            out.bad.add(name)
        else:
            setattr(out.own, name, value)

    def actions(self, node: yaml.Node, key: Key) -> dict[str, ActionEntry] | None:
        """Read an action table: abstract action -> [verb, where]."""
        entries = self.mapping(node, key, ABSTRACT_ACTIONS, noun="abstract action")
        if entries is None:
            return None
        table: dict[str, ActionEntry] = {}
        for action, value in entries.items():
            entry = self.entry(value, (*key, action))
            if entry is not None:
                table[action] = entry
        return table if len(table) == len(entries) else None

    def entry(self, node: yaml.Node, key: Key) -> ActionEntry | None:
        """Read one action entry: [verb, where], or [verb, where, tool] (its own tool)."""
        if isinstance(node, yaml.SequenceNode) and len(node.value) in (2, 3):
            words = self.names(node, key)
            if not words:
                return None
            return ActionEntry(words[0], words[1], words[2] if len(words) == 3 else None)
        self.report.add(
            key,
            "an action entry is a list [verb, where] or [verb, where, tool], "
            f"found {_describe(node)}",
            f"write e.g. {key[-1]}: [unscrew, outset] or [unscrew, outset, power-tool]",
        )
        return None

    def action_list(self, node: yaml.Node, key: Key) -> tuple[str, ...] | None:
        """Read a dismantle or reassemble list of abstract actions."""
        actions = self.names(node, key)
        if actions is None:
            return None
        for index, action in enumerate(actions):
            self.abstract(action, (*key, index))
        return tuple(actions)

    def abstract(self, action: str, key: Key) -> bool:
        """Return whether `action` is an abstract action, reporting it if not."""
        if action in ABSTRACT_ACTIONS:
            return True
        self.report.add(
            key,
            f"unknown abstract action {action}{suggest(action, ABSTRACT_ACTIONS)}",
            f"use one of: {', '.join(ABSTRACT_ACTIONS)}",
        )
        return False

    def scripts(self, node: yaml.Node) -> dict[str, tuple[ScriptStep, ...]]:
        """Read the model's own scripts: name -> list of `ACTION ROLE` steps."""
        out: dict[str, tuple[ScriptStep, ...]] = {}
        for name, value in (self.mapping(node, ("scripts",)) or {}).items():
            key: Key = ("scripts", name)
            texts = self.names(value, key)
            if texts == []:
                self.report.add(key, "a script needs at least one step", "add a step")
            steps = [self.step(text, (*key, i)) for i, text in enumerate(texts or ())]
            if texts and all(steps):
                out[name] = tuple(s for s in steps if s is not None)
        return out

    def step(self, text: str, key: Key) -> ScriptStep | None:
        """Read one script step such as `remove target`."""
        words = text.split()
        if len(words) != 2:
            self.report.add(
                key, f"a step is `ACTION ROLE`, found `{text}`", "write e.g. `remove target`"
            )
            return None
        action, role = words
        ok = self.abstract(action, key)
        if role not in ROLES:
            self.report.add(
                key, f"unknown role {role}{suggest(role, ROLES)}", "use target or replacement"
            )
            ok = False
        return ScriptStep(action, role) if ok else None

    def durations(self, node: yaml.Node) -> dict[str, int]:
        """Read durations: primitive kind or verb -> a positive number of ticks."""
        out: dict[str, int] = {}
        for name, value in (self.mapping(node, ("durations",)) or {}).items():
            text = self.name(value, ("durations", name))
            if text is None:
                continue
            if re.fullmatch(r"[0-9]+", text) and int(text) > 0:
                out[name] = int(text)
            else:
                self.report.add(
                    ("durations", name),
                    f"a duration is a positive whole number of ticks, found `{text}`",
                    "write e.g. 1 or 3",
                )
        return out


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

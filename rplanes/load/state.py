"""State files: where the robot and the parts stand in mid-work, as YAML (docs/replan.md).

`rplanes state` writes one (`state_text`); `solve` and `replan` read one with
`--start` (`load_state`), e.g. a state that telemetry reports. Its form is
checked by `rplanes.load.form` against `state.schema.json`, as a model's is,
so a state file gets the same guard and the same kind of report: every
problem at once, each with its line, column, key path and a fix. What only a
model can tell (names of arms, tools and parts; a tool held twice; a status
that the last action cannot leave) is checked here.
"""

from __future__ import annotations

import os
from collections.abc import Mapping, Sequence
from typing import Any

import yaml

from rplanes.errors import ModelError, Problem
from rplanes.inputs import InputError, read_text
from rplanes.load.form import Document, check_form, compose, form_schema
from rplanes.load.state_consistency import contradictions
from rplanes.load.validate import Key, Report, brief, suggest
from rplanes.model import (
    LEAVES_STATUS,
    Model,
    StartState,
    UnderWay,
    default_start,
)

__all__ = ["load_state", "state_data", "state_from_text", "state_text"]


def load_state(path: str | os.PathLike[str], model: Model) -> StartState:
    """Read the state file at `path` for `model`; raise ModelError with every problem in it."""
    name = os.fspath(path)
    try:
        text = read_text(name, "state file")
    except InputError as error:
        raise ModelError([error.problem]) from None
    return state_from_text(text, model, name)


def state_from_text(text: str, model: Model, path: str = "<string>") -> StartState:
    """Read a state of `model` from YAML `text`; `path` names it in problems."""
    report = Report(path)
    root = compose(report, text, "state file")
    if root is None:
        report.raise_if_any()
        raise ModelError(
            [Problem(path, "", "the state file is empty", "write `rplanes state` output")]
        )
    doc = check_form(report, root, form_schema("rplanes.load", "state.schema.json"))
    state = _StateReader(report, doc, model).read_state()
    if not report.problems:  # well formed: is it a world at all?
        for key, message, fix in contradictions(model, state):
            report.add(key, message, fix)
    report.sort()
    report.raise_if_any()
    return state


class _StateReader:
    """Turn a state file whose form is checked into a StartState, checking its names."""

    def __init__(self, report: Report, doc: Document, model: Model) -> None:
        self.report = report
        self.doc = doc
        self.known = model

    def known_name(
        self, key: Key, options: Mapping[str, Any] | tuple[str, ...], noun: str
    ) -> str | None:
        """Return the name at `key` if it is one of `options`, else None (reported if written)."""
        name = self.doc.get(key)
        if name is not None and name not in options:
            known = list(options)
            self.report.add(
                key, f"unknown {noun} {name}{suggest(name, known)}", f"use one of: {brief(known)}"
            )
            return None
        return None if name is None else str(name)

    def known_entries(self, key: Key, options: Sequence[str], noun: str) -> list[tuple[str, Any]]:
        """Return the entries of the mapping at `key` that name one of `options`."""
        out = []
        for name, value in self.doc.entries(key):
            if name in options:
                out.append((name, value))
            else:
                self.report.add(
                    (*key, name),
                    f"unknown {noun} {name}{suggest(name, options)}",
                    f"use one of: {', '.join(options)}",
                )
        return out

    def read_state(self) -> StartState:
        """Return the state the file says, the model's start where it says nothing."""
        model, doc = self.known, self.doc
        name = doc.get(("object",))
        if name is not None and name != model.name:
            self.report.add(
                ("object",),
                f"the state is of {name!r}, not {model.name!r}",
                f"use a state of {model.name}",
            )
        base = default_start(model)
        place, tool = dict(base.arm_place), dict(base.arm_tool)
        carrying: dict[str, str] = {}
        lost: set[str] = set()
        for arm, _ in self.known_entries(("arms",), model.robot.arms, "arm"):
            self.arm_entry(arm, place, tool, carrying, lost)
        status, stored = dict(base.status), dict(base.stored_at)
        after: dict[str, str] = {}
        plugged = set(base.plugged)
        for part, _ in self.known_entries(("parts",), [*model.units, *model.spares], "part"):
            self.part_entry(part, status, stored, after, plugged)
        stuck = set(doc.get(("stuck",)) or ())
        for unit in sorted(stuck):
            if unit not in model.units:
                self.report.add(
                    ("stuck",),
                    f"{unit} is no unit{suggest(unit, model.units)}",
                    "name units of the model",
                )
        ways = self.ways()
        self.consistent(tool, carrying, status)
        return StartState(
            arm_place=place,
            arm_tool=tool,
            status=status,
            stored_at={p: w for p, w in stored.items() if status.get(p) == "stowed"},
            plugged=frozenset(plugged),
            after=after,
            carrying=carrying,
            under_way=ways,
            lost=frozenset(lost),
            stuck=frozenset(stuck & set(model.units)),
        )

    def arm_entry(
        self,
        arm: str,
        place: dict[str, str],
        tool: dict[str, str | None],
        carrying: dict[str, str],
        lost: set[str],
    ) -> None:
        """Read where `arm` is, what it holds and carries, and whether it is lost."""
        key: Key = ("arms", arm)
        doc = self.doc
        place[arm] = doc.get((*key, "place")) or place[arm]
        node = doc.nodes.get((*key, "holds"))
        if isinstance(node, yaml.ScalarNode) and node.tag.endswith(":null"):
            tool[arm] = None  # `holds: null`: between a release and an acquire
        elif node is not None:
            tools = (*self.known.robot.tools, *self.known.robot.bare.values())
            tool[arm] = self.known_name((*key, "holds"), tools, "tool") or tool[arm]
        part = self.known_name((*key, "carries"), (*self.known.units, *self.known.spares), "part")
        if part is not None:
            carrying[arm] = part
        if doc.get((*key, "lost"), typed=True):
            lost.add(arm)

    def part_entry(
        self,
        part: str,
        status: dict[str, str],
        stored: dict[str, str],
        after: dict[str, str],
        plugged: set[tuple[str, str]],
    ) -> None:
        """Read a part's status, place, last action and plugs; check they fit together."""
        key: Key = ("parts", part)
        doc = self.doc
        status[part] = doc.get((*key, "status")) or status[part]
        where = doc.get((*key, "place"))
        if where is not None:
            stored[part] = where
        if status[part] == "stowed" and part not in stored:
            self.report.add(
                (*key, "status"),
                f"{part} is stowed, but the state says not where",
                f"add `place:` with the place {part} is stowed at",
            )
        action = doc.get((*key, "after"))
        if action is not None:
            after[part] = action
            if LEAVES_STATUS[action] != status[part]:
                self.report.add(
                    (*key, "after"),
                    f"{action} leaves a part {LEAVES_STATUS[action]}, but {part} is {status[part]}",
                    "correct `status` or `after`",
                )
        mine = doc.get((*key, "plugged"))
        if mine is not None:
            plugged -= {(p, k) for p, k in plugged if p == part}
            plugged |= {(part, k) for k in mine}

    def ways(self) -> tuple[UnderWay, ...]:
        """Return the primitives under way, each of a known arm."""
        out: list[UnderWay] = []
        for i, _ in enumerate(self.doc.elements(("under-way",))):
            key: Key = ("under-way", i)
            arm = self.known_name((*key, "arm"), self.known.robot.arms, "arm")
            if arm is None or not self.doc.ok(key):
                continue  # reported
            ticks = int(self.doc.get((*key, "ticks"), typed=True))
            extra = {n: self.doc.get((*key, n)) for n in ("place", "part", "action", "tool")}
            out.append(UnderWay(arm, ticks, self.doc.get((*key, "kind")), **extra))
        return tuple(out)

    def consistent(
        self, tool: Mapping[str, str | None], carrying: Mapping[str, str], status: Mapping[str, str]
    ) -> None:
        """Report what no robot can be in: a tool in two hands, a part carried without a grip."""
        holders: dict[str, str] = {}
        for arm, held in tool.items():
            if held is None:
                continue
            owner = self.known.robot.owner_of_bare(held)
            if owner is not None and owner != arm:
                self.report.add(
                    ("arms", arm, "holds"),
                    f"{held} is the bare tool of {owner}",
                    f"give {arm} its own bare tool, {self.known.robot.bare_of(arm)}",
                )
            if held in holders:
                self.report.add(
                    ("arms", arm, "holds"),
                    f"{held} is held by {holders[held]} too",
                    "one arm holds a tool at a time: correct one of them",
                )
            holders[held] = arm
        for arm, part in carrying.items():
            if tool.get(arm) is None:
                self.report.add(
                    ("arms", arm, "carries"),
                    f"{arm} carries {part} but holds no tool to grip it",
                    f"say what {arm} holds (`holds:`)",
                )
            if status.get(part) != "loose":
                self.report.add(
                    ("arms", arm, "carries"),
                    f"{part} is carried, so it is loose, not {status.get(part)}",
                    f"set parts.{part}.status: loose",
                )


def state_data(model: Model, state: StartState, tick: int | None = None) -> dict[str, Any]:
    """Return `state` as the mapping a state file holds (what differs from the model's start)."""
    base = default_start(model)
    arms: dict[str, Any] = {}
    for arm in model.robot.arms:
        entry: dict[str, Any] = {"place": state.arm_place[arm], "holds": state.arm_tool[arm]}
        if arm in state.carrying:
            entry["carries"] = state.carrying[arm]
        if arm in state.lost:
            entry["lost"] = True
        arms[arm] = entry
    parts: dict[str, Any] = {}
    for part in [*model.units, *model.spares]:
        entry = {"status": state.status.get(part, base.status[part])}
        if entry["status"] == "stowed":
            entry["place"] = state.stored_at.get(part, base.stored_at.get(part, ""))
        if part in state.after:
            entry["after"] = state.after[part]
        mine = sorted(k for p, k in state.plugged if p == part)
        if mine != sorted(k for p, k in base.plugged if p == part):
            entry["plugged"] = mine
        if entry != {
            "status": base.status[part],
            **({"place": base.stored_at[part]} if part in base.stored_at else {}),
        }:
            parts[part] = entry
    data: dict[str, Any] = {"object": model.name}
    if tick is not None:
        data["tick"] = tick
    data["arms"] = arms
    data["parts"] = parts
    data["stuck"] = sorted(state.stuck)
    data["under-way"] = [
        {
            k: v
            for k, v in (
                ("arm", w.arm),
                ("ticks", w.ticks),
                ("kind", w.kind),
                ("place", w.place),
                ("part", w.part),
                ("action", w.action),
                ("tool", w.tool),
            )
            if v is not None
        }
        for w in state.under_way
    ]
    return data


def state_text(model: Model, state: StartState, tick: int | None = None) -> str:
    """Return `state` as the text of a state file."""
    head = (
        f"# the state of {model.name}"
        + (f" at tick {tick}" if tick is not None else "")
        + " (rplanes state; docs/replan.md)\n"
    )
    # SafeDumper quotes every name YAML 1.1 would read as something else (`no`, `1`)
    return head + yaml.dump(
        state_data(model, state, tick),
        Dumper=yaml.SafeDumper,
        sort_keys=False,
        allow_unicode=True,
        default_flow_style=None,
    )

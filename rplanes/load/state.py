"""State files: where the robot and the parts stand in mid-work, as YAML (docs/replan.md).

`rplanes state` writes one (`state_text`); `solve` and `replan` read one with
`--start` (`load_state`), e.g. a state that telemetry reports. It is read
through the model loader's own YAML reading, so a state file gets the same
guard and the same kind of report: every problem at once, each with its
line, column, key path and a fix. The form is `rplanes/load/state.schema.json`;
what only a model can tell (names of arms, tools and parts; a tool held twice)
is checked here.
"""

from __future__ import annotations

import os
from collections.abc import Mapping
from typing import Any

import yaml

from rplanes.errors import ModelError, Problem
from rplanes.load.loader import _reading_order, read_model_file
from rplanes.load.reader import _compose, _Reader
from rplanes.load.state_consistency import contradictions
from rplanes.load.validate import Key, Report, brief, suggest
from rplanes.model import (
    ABSTRACT_ACTIONS,
    LEAVES_STATUS,
    STEP_KINDS,
    Model,
    StartState,
    UnderWay,
    default_start,
)

STATE_KEYS = ("object", "tick", "arms", "parts", "stuck", "under-way")
ARM_KEYS = ("place", "holds", "carries", "lost")
PART_KEYS = ("status", "place", "after", "plugged")
WAY_KEYS = ("arm", "ticks", "kind", "place", "part", "action", "tool")
STATUSES = ("attached", "loose", "stowed")


def load_state(path: str | os.PathLike[str], model: Model) -> StartState:
    """Read the state file at `path` for `model`; raise ModelError with every problem in it."""
    text, name = read_model_file(path, "state file")
    return state_from_text(text, model, name)


def state_from_text(text: str, model: Model, path: str = "<string>") -> StartState:
    """Read a state of `model` from YAML `text`; `path` names it in problems."""
    report = Report(path)
    root = _compose(report, text)
    if root is None:
        report.raise_if_any()
        raise ModelError(
            [Problem(path, "", "the state file is empty", "write `rplanes state` output")]
        )
    state = _StateReader(report, model).read_state(root)
    if state is not None and not report.problems:  # well formed: is it a world at all?
        for key, message, fix in contradictions(model, state):
            report.add(key, message, fix)
    report.problems.sort(key=_reading_order)
    report.raise_if_any()
    assert state is not None
    return state


class _StateReader(_Reader):
    """Turn a state file's node tree into a StartState, reporting every problem."""

    def __init__(self, report: Report, model: Model) -> None:
        super().__init__(report)
        self.known = model

    def known_name(
        self, node: yaml.Node, key: Key, options: Mapping[str, Any] | tuple[str, ...]
    ) -> str | None:
        """Return a name that must be one of `options`, or None after reporting it."""
        name = self.name(node, key)
        if name is not None and name not in options:
            known = list(options)
            self.report.add(
                key, f"unknown name {name}{suggest(name, known)}", f"use one of: {brief(known)}"
            )
            return None
        return name

    def ticks(self, node: yaml.Node, key: Key) -> int | None:
        if isinstance(node, yaml.ScalarNode) and node.value.isdigit():
            return int(node.value)
        self.report.add(
            key,
            f"expected a whole number of ticks, found `{getattr(node, 'value', '')}`",
            "write 0, 1, 2, ...",
        )
        return None

    def flag(self, node: yaml.Node, key: Key) -> bool:
        if isinstance(node, yaml.ScalarNode) and node.value in ("true", "false"):
            return bool(node.value == "true")
        self.report.add(key, "expected true or false", "write true or false")
        return False

    def read_state(self, root: yaml.Node) -> StartState | None:
        top = self.mapping(root, (), STATE_KEYS)
        if top is None:
            return None
        model = self.known
        if "object" in top:
            name = self.name(top["object"], ("object",))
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
        for arm, node in (
            (self.mapping(top["arms"], ("arms",), model.robot.arms, noun="arm") or {}).items()
            if "arms" in top
            else ()
        ):
            self.arm_entry(arm, node, place, tool, carrying, lost)
        status, stored = dict(base.status), dict(base.stored_at)
        after: dict[str, str] = {}
        plugged = set(base.plugged)
        parts = [*model.units, *model.spares]
        for part, node in (
            (self.mapping(top["parts"], ("parts",), parts, noun="part") or {}).items()
            if "parts" in top
            else ()
        ):
            self.part_entry(part, node, status, stored, after, plugged)
        stuck = (
            set(self.names(top["stuck"], ("stuck",), unique=True) or [])
            if "stuck" in top
            else set()
        )
        for unit in sorted(stuck):
            if unit not in model.units:
                self.report.add(
                    ("stuck",),
                    f"{unit} is no unit{suggest(unit, model.units)}",
                    "name units of the model",
                )
        ways = self.ways(top["under-way"]) if "under-way" in top else ()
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
        node: yaml.Node,
        place: dict[str, str],
        tool: dict[str, str | None],
        carrying: dict[str, str],
        lost: set[str],
    ) -> None:
        key: Key = ("arms", arm)
        fields = self.mapping(node, key, ARM_KEYS)
        if fields is None:
            return
        if "place" in fields:
            where = self.name(fields["place"], (*key, "place"))
            if where is not None:
                place[arm] = where
        if "holds" in fields:
            held = fields["holds"]
            if isinstance(held, yaml.ScalarNode) and held.tag.endswith(":null"):
                tool[arm] = None
            else:
                tools = (*self.known.robot.tools, *self.known.robot.bare.values())
                tool[arm] = self.known_name(held, (*key, "holds"), tools) or tool[arm]
        if "carries" in fields:
            part = self.known_name(
                fields["carries"], (*key, "carries"), (*self.known.units, *self.known.spares)
            )
            if part is not None:
                carrying[arm] = part
        if "lost" in fields and self.flag(fields["lost"], (*key, "lost")):
            lost.add(arm)

    def part_entry(
        self,
        part: str,
        node: yaml.Node,
        status: dict[str, str],
        stored: dict[str, str],
        after: dict[str, str],
        plugged: set[tuple[str, str]],
    ) -> None:
        key: Key = ("parts", part)
        fields = self.mapping(node, key, PART_KEYS)
        if fields is None:
            return
        if "status" in fields:
            status[part] = (
                self.known_name(fields["status"], (*key, "status"), STATUSES) or status[part]
            )
        if "place" in fields:
            where = self.name(fields["place"], (*key, "place"))
            if where is not None:
                stored[part] = where
        if status[part] == "stowed" and part not in stored:
            self.report.add(
                (*key, "status"),
                f"{part} is stowed, but the state says not where",
                f"add `place:` with the place {part} is stowed at",
            )
        if "after" in fields:
            action = self.known_name(fields["after"], (*key, "after"), ABSTRACT_ACTIONS)
            if action is not None:
                after[part] = action
                if LEAVES_STATUS[action] != status[part]:
                    self.report.add(
                        (*key, "after"),
                        f"{action} leaves a part {LEAVES_STATUS[action]}, "
                        f"but {part} is {status[part]}",
                        "correct `status` or `after`",
                    )
        if "plugged" in fields:
            ks = self.names(fields["plugged"], (*key, "plugged"), unique=True)
            if ks is not None:
                plugged -= {(p, k) for p, k in plugged if p == part}
                plugged |= {(part, k) for k in ks}

    def ways(self, node: yaml.Node) -> tuple[UnderWay, ...]:
        if not isinstance(node, yaml.SequenceNode):
            self.report.add(
                ("under-way",),
                "expected a list of primitives under way",
                "write - {arm: A, ticks: N, kind: K}",
            )
            return ()
        out: list[UnderWay] = []
        for i, item in enumerate(node.value):
            key: Key = ("under-way", i)
            self.mark(key, item)
            fields = self.mapping(item, key, WAY_KEYS, required=("arm", "ticks", "kind"))
            if fields is None or not {"arm", "ticks", "kind"} <= fields.keys():
                continue
            arm = self.known_name(fields["arm"], (*key, "arm"), self.known.robot.arms)
            ticks = self.ticks(fields["ticks"], (*key, "ticks"))
            kind = self.known_name(fields["kind"], (*key, "kind"), STEP_KINDS)
            extra = {
                n: self.name(fields[n], (*key, n))
                for n in ("place", "part", "action", "tool")
                if n in fields
            }
            if arm is not None and ticks is not None and kind is not None:
                out.append(UnderWay(arm, ticks, kind, **extra))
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

"""Read the form of what real jobs add to a model: sites, travel, tool copies and
hand-over (docs/reference.md, Real jobs). `rplanes.load.robotics` checks what they mean.
"""

from __future__ import annotations

import re
from collections.abc import Mapping
from dataclasses import dataclass, field

import yaml

from rplanes.load.validate import Key, Report

__all__ = ["Places", "TravelEntry", "read_hand_over", "read_places", "read_tool_entry"]


@dataclass(frozen=True)
class TravelEntry:
    """One `travel` entry as written: two sites and the ticks of a move between them."""

    first: str
    second: str
    ticks: int
    key: Key


@dataclass
class Places:
    """The keys of real jobs as written: sites, travel, tool copies."""

    sites: dict[str, list[str]] = field(default_factory=dict)  # site -> its places, in order
    travel: list[TravelEntry] = field(default_factory=list)
    copies: dict[str, int] = field(default_factory=dict)  # tool -> copies, when written


def _count(text: str) -> int | None:
    return int(text) if re.fullmatch(r"[0-9]+", text) else None


def _scalar(node: yaml.Node) -> str | None:
    if isinstance(node, yaml.ScalarNode) and str(node.value).strip():
        return str(node.value)
    return None


def _mark(report: Report, key: Key, node: yaml.Node) -> None:
    report.marks[key] = (node.start_mark.line + 1, node.start_mark.column + 1)


def read_tool_entry(report: Report, node: yaml.MappingNode, key: Key) -> tuple[str, int] | None:
    """Read `{tool: copies}` in robot.tools; None after reporting what is wrong."""
    example = "write e.g. {power-tool: 2}"
    if len(node.value) != 1:
        report.add(key, "a tool with copies is a one-key mapping {tool: copies}", example)
        return None
    name_node, count_node = node.value[0]
    name, text = _scalar(name_node), _scalar(count_node)
    if name is None:
        report.add(key, "expected a tool name as the key", example)
        return None
    _mark(report, (*key, name), count_node)
    count = None if text is None else _count(text)
    if count is None or count < 1:
        found = "nothing" if text is None else f"`{text}`"
        report.add(
            (*key, name),
            f"a tool's copies are a whole number, 1 or more, found {found}",
            f"write e.g. {{{name}: 2}}",
        )
        return None
    return name, count


def read_hand_over(report: Report, node: yaml.Node | None) -> bool:
    """Read robot.hand-over: true or false (default false)."""
    if node is None:
        return False
    text = _scalar(node)
    if text in ("true", "false"):
        return text == "true"
    report.add(
        ("robot", "hand-over"),
        f"hand-over is true or false, found `{node.value}`",
        "write hand-over: true",
    )
    return False


def read_places(report: Report, top: Mapping[str, yaml.Node], out: Places) -> None:
    """Read the top-level `sites` and `travel` keys, if written, into `out`."""
    if "sites" in top:
        _read_sites(report, top["sites"], out)
    if "travel" in top:
        _read_travel(report, top["travel"], out)


def _read_sites(report: Report, node: yaml.Node, out: Places) -> None:
    if not isinstance(node, yaml.MappingNode):
        report.add(
            ("sites",),
            "sites is a mapping site -> [places]",
            "write e.g. sites: {bay2: [door, bolt-1]}",
        )
        return
    for name_node, value in node.value:
        site = _scalar(name_node)
        if site is None:
            report.add(("sites",), "expected a site name", "write a name")
            continue
        key: Key = ("sites", site)
        _mark(report, key, name_node)
        if site in out.sites:
            report.add(key, f"duplicate key {site}", "write each site once")
            continue
        if not isinstance(value, yaml.SequenceNode) or not value.value:
            report.add(key, "a site is a list of one or more places", f"write {site}: [a, b]")
            continue
        places: list[str] = []
        for index, item in enumerate(value.value):
            _mark(report, (*key, index), item)
            place = _scalar(item)
            if place is None:
                report.add((*key, index), "expected a place name", "write a name")
            elif place in places:
                report.add((*key, index), f"{place} is listed twice", "list it once")
            else:
                places.append(place)
        out.sites[site] = places


def _read_travel(report: Report, node: yaml.Node, out: Places) -> None:
    example = "write e.g. [bay2, carrier, 6]"
    if not isinstance(node, yaml.SequenceNode):
        report.add(("travel",), "travel is a list of [site, site, ticks]", example)
        return
    for index, item in enumerate(node.value):
        key: Key = ("travel", index)
        _mark(report, key, item)
        words = (
            [_scalar(w) for w in item.value]
            if isinstance(item, yaml.SequenceNode) and len(item.value) == 3
            else None
        )
        if words is None or None in words:
            report.add(key, "a travel entry is a list [site, site, ticks]", example)
            continue
        first, second, text = (str(w) for w in words)
        ticks = _count(text)
        if ticks is None or ticks < 1:
            _mark(report, (*key, 2), item.value[2])
            report.add(
                (*key, 2),
                f"travel ticks are a whole number, 1 or more, found `{text}`",
                "write e.g. 6",
            )
            continue
        out.travel.append(TravelEntry(first, second, ticks, key))

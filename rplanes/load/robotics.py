"""Read and check what real jobs add to a model: sites, travel, tool copies, per-action tools
and hand-over (docs/reference.md, Sites and travel; Copies of a tool; Hand-over).

The reader calls the `read_*` functions for the form of these keys; `check_robotics`
checks what they mean once the whole draft is read: every site and place named is a
place of the model, no place is in two sites, no pair of sites is given twice nor a
site paired with itself, every action's own tool is a tool an allowed arm can hold, a
hand-over has two arms to pass between, and no verb is spelled like a kind.
"""

from __future__ import annotations

import re
from collections.abc import Iterable, Mapping
from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import yaml

from rplanes.load.validate import Key, Report, brief, check_reach, known_tools, suggest
from rplanes.model import HAND_OVER, HOME, TRAVEL

if TYPE_CHECKING:
    from rplanes.load.reader import Draft, WrittenPart

__all__ = [
    "Places",
    "check_robotics",
    "model_places",
    "read_hand_over",
    "read_places",
    "read_tool_entry",
]

KIND_WORDS = (TRAVEL, HAND_OVER)  # kinds of `durations` that no verb may be spelled as
_NOUN = {"families": "family", "units": "unit", "spares": "spare"}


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


def model_places(draft: Draft) -> set[str]:
    """Return every place of the draft: home, the tool rack, units, spare locations, stows."""
    places = {HOME, draft.robot.tool_rack, *draft.units}
    parts: Iterable[WrittenPart] = [*draft.families.values(), *draft.units.values()]
    for part in [*parts, *draft.spares.values()]:
        if part.location is not None:
            places.add(part.location)
        stow = (part.own.actions or {}).get("stow")
        if stow is not None:
            places.add(stow.where)
    places.discard("")
    return places


def check_robotics(report: Report, draft: Draft) -> None:
    """Report what sites, travel, copies, per-action tools and hand-over mean wrongly."""
    _check_sites(report, draft)
    _check_travel(report, draft)
    _check_copies(report, draft)
    _check_action_tools(report, draft)
    _check_kind_verbs(report, draft)
    robot = draft.robot
    if robot.hand_over and "arms" not in draft.robot_bad and len(robot.arms) < 2:
        report.add(
            ("robot", "hand-over"),
            "a hand-over needs two arms; the robot has one",
            "drop hand-over or add an arm",
        )


def _check_sites(report: Report, draft: Draft) -> None:
    places = model_places(draft)
    seen: dict[str, str] = {}
    for site, members in draft.places.sites.items():
        if site in places and site not in members:
            report.add(
                ("sites", site),
                f"site {site} is named like a place it does not hold",
                f"rename the site, or list {site} in it",
            )
        for index, place in enumerate(members):
            key: Key = ("sites", site, index)
            if place not in places:
                report.add(
                    key,
                    f"{place} is no place of the model{suggest(place, places)}",
                    f"name one of the places: {brief(sorted(places))}",
                )
            elif place in seen:
                report.add(
                    key,
                    f"{place} is already in site {seen[place]}",
                    "list each place in at most one site",
                )
            else:
                seen[place] = site


def _check_travel(report: Report, draft: Draft) -> None:
    sites = draft.places.sites
    in_site = {p for members in sites.values() for p in members}
    names = {*sites, *(model_places(draft) - in_site)}
    given: dict[frozenset[str], Key] = {}
    for entry in draft.places.travel:
        bad = False
        for index, name in ((0, entry.first), (1, entry.second)):
            if name not in names:
                bad = True
                if name in in_site:
                    found = f"{name} is a place of a site; travel names the site"
                else:
                    found = f"unknown site {name}{suggest(name, names)}"
                report.add(
                    (*entry.key, index),
                    found,
                    f"name a site or a place in no site: {brief(sorted(names))}",
                )
        if bad:
            continue
        if entry.first == entry.second:
            report.add(
                entry.key,
                f"site {entry.first} is paired with itself",
                "a move within a site lasts durations.move; drop this entry",
            )
            continue
        pair = frozenset((entry.first, entry.second))
        if pair in given:
            report.add(
                entry.key,
                f"{entry.first} and {entry.second} are already paired",
                "give each pair of sites once, in either order",
            )
        else:
            given[pair] = entry.key


def _check_copies(report: Report, draft: Draft) -> None:
    for index, tool in enumerate(draft.robot.tools):
        if tool in draft.robot.bare.values() and tool in draft.places.copies:
            report.add(
                ("robot", "tools", index),
                f"{tool} is a bare tool, which has no copies",
                "rename the tool",
            )


def _check_action_tools(report: Report, draft: Draft) -> None:
    if draft.robot_bad & {"tools", "bare", "arms"}:
        return
    tools = known_tools(draft.robot)
    for part in [*draft.families.values(), *draft.units.values(), *draft.spares.values()]:
        arms = part.own.arms
        if arms is None and part.family in draft.families:
            arms = draft.families[part.family].own.arms
        for action, entry in (part.own.actions or {}).items():
            if entry.tool is None:
                continue
            key: Key = (*part.key, "actions", action, 2)
            if entry.tool not in tools:
                report.add(
                    key,
                    f"unknown tool {entry.tool}{suggest(entry.tool, tools)}",
                    f"use one of: {', '.join(tools)}",
                )
            elif arms:
                label = f"{_NOUN[str(part.key[0])]} {part.name}"
                check_reach(report, key, f"{action} of {label}", entry.tool, arms, draft.robot)


def _check_kind_verbs(report: Report, draft: Draft) -> None:
    for part in [*draft.families.values(), *draft.units.values(), *draft.spares.values()]:
        for action, entry in (part.own.actions or {}).items():
            if entry.verb in KIND_WORDS:
                report.add(
                    (*part.key, "actions", action, 0),
                    f"a verb may not be spelled {entry.verb}: it is a kind of durations",
                    "spell the verb otherwise",
                )
        for name in ("unplug", "plug"):
            verb = getattr(part.own, name)
            if verb in KIND_WORDS:
                report.add(
                    (*part.key, name),
                    f"a verb may not be spelled {verb}: it is a kind of durations",
                    "spell the verb otherwise",
                )

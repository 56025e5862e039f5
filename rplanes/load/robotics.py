"""Check what real jobs add to a model once the whole draft is read (docs/reference.md,
Real jobs): every site and place named is a place of the model, no place is in two
sites, no pair of sites is given twice nor a site paired with itself, no move lasts
longer than a walk by other sites (rplanes.load.walks), every action's
own tool is a tool an allowed arm can hold, a hand-over has two arms to pass between,
and no verb is spelled like a kind. `rplanes.load.real_keys` reads their form.
"""

from __future__ import annotations

from collections.abc import Iterable

from rplanes.load.reader import Draft, WrittenPart
from rplanes.load.validate import Key, Report, brief, check_reach, known_tools, suggest
from rplanes.load.walks import check_walks
from rplanes.model import HAND_OVER, HOME, TRAVEL

__all__ = ["check_robotics", "model_places"]

KIND_WORDS = (TRAVEL, HAND_OVER)  # kinds of `durations` that no verb may be spelled as
_NOUN = {"families": "family", "units": "unit", "spares": "spare"}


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
    before = len(report.problems)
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
    if len(report.problems) == before:  # every entry names two sites, once
        check_walks(report, draft, names)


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
                    f"{entry.verb} is a kind of primitive (its durations key), so it cannot"
                    " be a verb",
                    f"call the verb something else, e.g. {entry.verb}-part",
                )
        for name in ("unplug", "plug"):
            verb = getattr(part.own, name)
            if verb in KIND_WORDS:
                report.add(
                    (*part.key, name),
                    f"{verb} is a kind of primitive (its durations key), so it cannot be a verb",
                    f"call the verb something else, e.g. {verb}-part",
                )

"""What no robot can be in: the contradictions of a well-formed state file (docs/replan.md).

The form of a state file (keys, names, types) is checked as it is read
(rplanes.load.state); this module holds the state read against the model and
against itself: a part in two hands, or carried with a tool that cannot grip
it; a part stowed where it is never stowed; a connection the part does not
have; two primitives under way on one arm, or one that the rest of the state
contradicts (its arm's place or tool, its part's status, a lost arm, a stuck
unit). Each is a problem at the key path that says it, with a fix, so that a
state file never reaches the planner with a world that the checker's replay
would reject or that no plan could start from.
"""

from __future__ import annotations

from collections.abc import Iterator

from rplanes.load.validate import Key
from rplanes.model import (
    ABSTRACT_ACTIONS,
    BARE,
    HOME,
    LEAVES_STATUS,
    Model,
    Part,
    StartState,
    UnderWay,
)

# (key path, what is wrong, how to fix it)
Contradiction = tuple[Key, str, str]


def contradictions(model: Model, state: StartState) -> list[Contradiction]:
    """Return every contradiction of `state` (read from a state file) for `model`."""
    return [
        *_carried(model, state),
        *_stowed(model, state),
        *_plugged(model, state),
        *_places(model, state),
        *_under_way(model, state),
    ]


def _grip(model: Model, part: Part, arm: str) -> str:
    """Return the tool `arm` holds while it works on `part`."""
    return model.robot.bare_of(arm) if part.tool == BARE else part.tool


def _carried(model: Model, state: StartState) -> Iterator[Contradiction]:
    holders: dict[str, str] = {}
    for arm, name in sorted(state.carrying.items()):
        key: Key = ("arms", arm, "carries")
        if name in holders:
            yield key, f"{name} is carried by {holders[name]} too", "one arm carries a part"
        holders.setdefault(name, arm)
        part = model.part(name)
        if arm not in part.arms:
            yield (
                key,
                f"{arm} carries {name}, but {name} may be handled only by {', '.join(part.arms)}",
                f"name an arm of {name}'s `arms`",
            )
            continue
        grip, held = _grip(model, part, arm), state.arm_tool.get(arm)
        if held is not None and held != grip:
            yield (
                ("arms", arm, "holds"),
                f"{arm} carries {name} holding {held}, but {name} is gripped with {grip}",
                f"set arms.{arm}.holds: {grip}",
            )


def _stow_places(model: Model, name: str) -> set[str]:
    part = model.part(name)
    places = {entry.where for action, entry in part.actions.items() if action == "stow"}
    location = getattr(part, "location", "")
    return places | ({location} if location else set())


def _stowed(model: Model, state: StartState) -> Iterator[Contradiction]:
    for name, where in sorted(state.stored_at.items()):
        places = _stow_places(model, name)
        if where not in places:
            fix = f"use {' or '.join(sorted(places))}" if places else "it is never stowed"
            yield (
                ("parts", name, "place"),
                f"{name} is stowed at {where}, where it is never stowed",
                fix,
            )


def _connections(model: Model, name: str) -> set[str]:
    """Return where `name` may be plugged: its own connections, and for a spare those
    of the units of its family (it plugs in where its target was)."""
    part = model.part(name)
    ks = set(part.connects)
    if name in model.spares:
        ks |= {k for u in model.units.values() if u.family == part.family for k in u.connects}
    return ks


def _plugged(model: Model, state: StartState) -> Iterator[Contradiction]:
    for name, k in sorted(state.plugged):
        ks = _connections(model, name)
        if k not in ks:
            have = f"its connections are {', '.join(sorted(ks))}" if ks else "it has none"
            yield (
                ("parts", name, "plugged"),
                f"{name} is plugged into {k}, which is no connection of {name}",
                f"list only connections of {name} ({have})",
            )


def known_places(model: Model) -> set[str]:
    """Return every place of docs/reference.md, Places (home, units, tool rack, storage)."""
    places = {HOME, model.robot.tool_rack, *model.units}
    for name in [*model.units, *model.spares]:
        places |= _stow_places(model, name)
    return places


def _places(model: Model, state: StartState) -> Iterator[Contradiction]:
    places = known_places(model)
    for arm, where in sorted(state.arm_place.items()):
        if where not in places:
            yield (
                ("arms", arm, "place"),
                f"{where} is no place of {model.name}",
                "name home, the tool rack, a unit or a storage place",
            )


def _under_way(model: Model, state: StartState) -> Iterator[Contradiction]:
    busy: dict[str, int] = {}
    for i, way in enumerate(state.under_way):
        key: Key = ("under-way", i)
        if way.arm in busy:
            yield (
                (*key, "arm"),
                f"{way.arm} has under-way[{busy[way.arm]}] under way too",
                "an arm does one primitive at a time: keep one of them",
            )
        busy.setdefault(way.arm, i)
        if way.ticks < 1:
            yield (*key, "ticks"), "a primitive under way has a tick or more left", "write 1+"
        if way.arm in state.lost:
            yield (
                (*key, "arm"),
                f"{way.arm} is lost, and a lost arm's primitive under way never completes",
                "leave it out of under-way",
            )
        yield from _way_fields(model, state, key, way)


def _way_fields(
    model: Model, state: StartState, key: Key, way: UnderWay
) -> Iterator[Contradiction]:
    """Check one primitive under way against the model and the rest of the state, which
    already holds its effects (docs/replan.md, The state at a tick)."""
    held = state.arm_tool.get(way.arm)
    if way.kind == "move":
        return
    if way.kind == "release":
        if way.tool is None:
            yield key, "a release under way names the tool it puts back", "add `tool:`"
        if held is not None:
            yield (
                ("arms", way.arm, "holds"),
                f"{way.arm} is releasing {way.tool}, so it holds nothing yet",
                f"set arms.{way.arm}.holds: null",
            )
        return
    if way.kind == "acquire":
        if held is None:
            yield (
                ("arms", way.arm, "holds"),
                f"{way.arm} is acquiring a tool, so it holds it",
                f"say what {way.arm} holds",
            )
        return
    parts = (*model.units, *model.spares)
    if way.part is None or way.part not in parts:
        yield (
            (*key, "part"),
            f"an {way.kind} under way names {way.part or 'no part'}, which is no part of "
            f"{model.name}",
            "name a unit or a spare",
        )
        return
    part = model.part(way.part)
    if way.place is not None and state.arm_place.get(way.arm) != way.place:
        yield (
            ("arms", way.arm, "place"),
            f"{way.arm} works at {way.place} (under-way), not at {state.arm_place.get(way.arm)}",
            f"set arms.{way.arm}.place: {way.place}",
        )
    if way.kind == "hand-over":  # its effect is in the state: the taking arm carries the part
        if way.part not in state.carrying.values():
            yield (
                (*key, "part"),
                f"a hand-over of {way.part} is under way, but no arm carries it",
                "say which arm `carries` it: the one that takes it",
            )
        return
    if way.kind in ("unplug", "plug"):
        if way.place not in _connections(model, way.part):
            yield (
                (*key, "place"),
                f"{way.part} has no connection at {way.place}",
                f"name a connection of {way.part}",
            )
        elif ((way.part, way.place) in state.plugged) != (way.kind == "plug"):
            done = "plugged into" if way.kind == "plug" else "unplugged from"
            yield (
                ("parts", way.part, "plugged"),
                f"the {way.kind} under way leaves {way.part} {done} {way.place}",
                "correct `plugged`",
            )
        return
    action = way.action or ""
    if action not in ABSTRACT_ACTIONS or action not in part.actions:
        yield (
            (*key, "action"),
            f"{way.part} has no action {action or '(none)'}",
            f"name one of {', '.join(part.actions)}",
        )
        return
    if way.part in state.stuck:
        yield (
            (*key, "part"),
            f"{way.part} is stuck, and an act on a stuck unit under way does not happen",
            "leave it out of under-way",
        )
    if state.status.get(way.part) != LEAVES_STATUS[action]:
        yield (
            ("parts", way.part, "status"),
            f"the {action} under way leaves {way.part} {LEAVES_STATUS[action]}, "
            f"not {state.status.get(way.part)}",
            f"set parts.{way.part}.status: {LEAVES_STATUS[action]}",
        )
    grip = _grip(model, part, way.arm)
    if held is not None and held != grip:
        yield (
            ("arms", way.arm, "holds"),
            f"{way.arm} does {action} on {way.part} holding {held}, but that needs {grip}",
            f"set arms.{way.arm}.holds: {grip}",
        )

"""Check what the keys of real jobs mean, and read the spares that units hold down.

These are the meaning checks of docs/reference.md, "Real jobs": `put-back` on a
spare (a spare is never dismantled); a part's own `durations` naming a verb the
part has not or a kind that is no primitive of a part; a `storage` place that no
part is stowed at and no spare kept at, or that the spares alone overfill; a
spare held down by itself, by a spare, or held by a unit it would hold. (A verb
spelled `travel` or `hand-over` is `rplanes.load.robotics`' to report.)
`rplanes.load.checks` calls `check_real_jobs` after its own checks and
`spare_reference` where it checks the names of comes-before and comes-after;
each problem names its key path, so the `Report` gives its line and column.
"""

from __future__ import annotations

from collections import Counter
from collections.abc import Iterable

from rplanes.load.reader import Draft, Fields, WrittenPart, merged, part_label
from rplanes.load.validate import Key, Report, brief, suggest
from rplanes.model import PART_DURATION_KINDS, PRIMITIVE_KINDS

__all__ = ["check_real_jobs", "held_down", "spare_reference"]


def held_down(draft: Draft) -> dict[str, list[str]]:
    """Return, for each unit, the spares it holds down, in file order (R14).

    A unit's `comes-before` naming a spare and a spare's `comes-after` naming a
    unit say the same; each pair is listed once.
    """
    holds: dict[str, list[str]] = {name: [] for name in draft.units}
    for unit in draft.units.values():
        for name in unit.comes_before:
            if name in draft.spares and name not in holds[unit.name]:
                holds[unit.name].append(name)
    for spare in draft.spares.values():
        for name in spare.comes_after:
            if name in holds and spare.name not in holds[name]:
                holds[name].append(spare.name)
    return holds


def spare_reference(
    report: Report, draft: Draft, part: WrittenPart, field: str, index: int, name: str
) -> bool:
    """Return whether `name`, no unit, at `part`'s `field`[index] is a spare rightly named
    or a misuse of one that is reported here; False leaves it to be an unknown unit."""
    key: Key = (*part.key, field, index)
    if name not in draft.spares and not (part.key[0] == "spares" and field == "comes-after"):
        return False
    if part.key[0] == "units" and field == "comes-before":
        return True  # the unit holds the spare down
    if part.key[0] == "units" and field == "comes-after":
        holds = name in part.comes_before or part.name in draft.spares[name].comes_after
        found = (
            f"unit {part.name} both holds spare {name} down and is held by it"
            if holds
            else f"spare {name} cannot come before unit {part.name}: a spare holds nothing down"
        )
        report.add(key, found, f"take {name} out of the comes-after of unit {part.name}")
        return True
    if part.key[0] == "spares" and field == "comes-after":
        if name == part.name:
            report.add(key, f"spare {name} cannot hold itself down", f"take {name} out")
            return True
        if name in draft.spares:
            report.add(
                key,
                f"spare {part.name} is held down by units, not by spare {name}",
                f"name the units that hold it: {brief(list(draft.units))}",
            )
            return True
    return False


def check_real_jobs(report: Report, draft: Draft) -> None:
    """Report the real-job keys of `draft` that cannot mean anything."""
    for spare in draft.spares.values():
        if spare.own.put_back is not None:
            report.add(
                (*spare.key, "put-back"),
                f"{part_label(spare)} is never dismantled, so put-back means nothing on it",
                f"take put-back out of {part_label(spare)}",
            )
    members: dict[str, list[Fields]] = {name: [] for name in draft.families}
    for part in [*draft.units.values(), *draft.spares.values()]:
        family = draft.families.get(part.family or "")
        if family is None:
            continue
        values, _ = merged(family, part)
        members[family.name].append(values)
        _check_part_durations(report, part, _verbs([values]))
    for family in draft.families.values():
        _check_part_durations(report, family, _verbs([family.own, *members[family.name]]))
    if draft.storage:
        _check_storage(report, draft, [v for vs in members.values() for v in vs])


def _check_storage(report: Report, draft: Draft, parts: list[Fields]) -> None:
    """Report a storage place that no part can be in, or that the spares overfill at tick 0."""
    tables = [values.actions or {} for values in parts]
    places = {table["stow"].where for table in tables if "stow" in table}
    kept = Counter(spare.location for spare in draft.spares.values() if spare.location)
    places |= set(kept)
    for place, capacity in draft.storage.items():
        key: Key = ("storage", place)
        if place not in places:
            report.add(
                key,
                f"no part is stowed at {place} and no spare is kept there"
                f"{suggest(place, sorted(places))}",
                f"name a stow location or spare location: {brief(sorted(places))}",
            )
        elif kept[place] > capacity:
            report.add(
                key,
                f"{place} holds {capacity}, but {kept[place]} spares are kept there at the start",
                f"raise the capacity to {kept[place]} or keep some spares elsewhere",
            )


def _verbs(fields: Iterable[Fields]) -> set[str]:
    """Return every verb of the action tables, unplug and plug of `fields`."""
    verbs: set[str] = set()
    for values in fields:
        verbs.update(entry.verb for entry in (values.actions or {}).values())
        verbs.update(v for v in (values.unplug, values.plug) if v is not None)
    return verbs


def _check_part_durations(report: Report, part: WrittenPart, verbs: set[str]) -> None:
    """Report a key of the part's own durations that is neither its verb nor a part's kind."""
    label = part_label(part)
    for name in part.own.durations or {}:
        if name in verbs or name in PART_DURATION_KINDS:
            continue
        key = (*part.key, "durations", name)
        if name in PRIMITIVE_KINDS:
            report.add(
                key,
                f"{name} is a primitive of the robot, not of {label}",
                f"give {name} in the model's top-level durations",
            )
            continue
        known = [*PART_DURATION_KINDS, *sorted(verbs - set(PART_DURATION_KINDS))]
        report.add(
            key,
            f"{name} is neither a verb of {label} nor a kind of its primitives"
            f"{suggest(name, known)}",
            f"use one of: {', '.join(known)}",
        )

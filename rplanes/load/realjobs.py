"""Check what the keys of real jobs mean: parts that stay off, a part's own durations.

These are the meaning checks of docs/reference.md, "Real jobs": `put-back` on a
spare (a spare is never dismantled), and a part's own `durations` naming a verb
the part has not or a kind that is no primitive of a part. `rplanes.load.checks`
calls `check_real_jobs` after its own checks; each problem names its key path, so
the `Report` gives its line and column.
"""

from __future__ import annotations

from collections.abc import Iterable

from rplanes.load.reader import Draft, Fields, WrittenPart, merged, part_label
from rplanes.load.validate import Report, suggest
from rplanes.model import PART_DURATION_KINDS, PRIMITIVE_KINDS

__all__ = ["check_real_jobs"]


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

"""Check what a model's draft means, before its `Model` is built.

Each check names the key path of what it checks; the `Report` places it at the
line and column the form check saw. `check_draft` runs them in the order that puts
problems at one key in a stable order; the loader then sorts them by position.
"""

from __future__ import annotations

from dataclasses import replace

from rplanes.load.reader import (
    Draft,
    Fields,
    WrittenPart,
    comes_before,
    merged,
    part_label,
    with_defaults,
)
from rplanes.load.realjobs import check_real_jobs, spare_reference
from rplanes.load.robotics import check_robotics
from rplanes.load.validate import (
    Key,
    Report,
    brief,
    check_lists,
    check_reach,
    find_cycles,
    known_tools,
    script_problems,
    suggest,
)
from rplanes.model import BARE, DURATION_KINDS

__all__ = ["check_draft"]

# Which family fields each check of a part's fields reads.
_REACH = frozenset({"tool", "arms"})
_LISTS = frozenset({"actions", "dismantle", "reassemble"})


def check_draft(report: Report, draft: Draft, meaning: bool = True) -> None:
    """Report the problems of reference in `draft`, and with `meaning` those of meaning too.

    Of reference: unknown tools, arms, units and families, the robot's bare tools, a
    part with no tool or arms, durations of unknown verbs. Of meaning: tools no
    permitted arm can hold, action lists out of order, comes-before cycles, scripts
    out of order; `rplanes explain` leaves those to the solver's cores.
    """
    _check_robot(report, draft)
    for kin in draft.families.values():
        _check_refs(report, draft, kin)
        if meaning:
            _check_family(report, draft, kin)
    for part in [*draft.units.values(), *draft.spares.values()]:
        _check_refs(report, draft, part)
        family = _family_of(report, draft, part)
        if family is not None:
            _check_merged(report, draft, family, part, meaning)
    if meaning:
        _check_graph(report, draft)
        for name, steps in draft.scripts.items():
            for index, message in script_problems(steps):
                key: Key = ("scripts", name) if index is None else ("scripts", name, index)
                report.add(key, message, "reorder or change the script's steps")
    _check_durations(report, draft)
    check_real_jobs(report, draft)
    check_robotics(report, draft)


def _check_robot(report: Report, model: Draft) -> None:
    """Report bare tools of unknown arms, arms without one, shared ones, and tools named bare."""
    robot = model.robot
    if "arms" not in model.robot_bad and "bare" not in model.robot_bad:
        for arm in robot.bare:
            if arm not in robot.arms:
                report.add(
                    ("robot", "bare", arm),
                    f"unknown arm {arm}{suggest(arm, robot.arms)}",
                    f"give bare tools to the robot's arms: {', '.join(robot.arms)}",
                )
        for arm in robot.arms:
            if arm not in robot.bare:
                report.add(("robot", "bare"), f"arm {arm} has no bare tool", f"add {arm}: NAME")
    owner: dict[str, str] = {}
    for arm, tool in robot.bare.items():
        if tool in owner:
            report.add(
                ("robot", "bare", arm),
                f"{tool} is already the bare tool of {owner[tool]}",
                "give each arm a bare tool of its own",
            )
        elif tool in robot.tools:
            report.add(
                ("robot", "bare", arm),
                f"{tool} is a robot tool, so it cannot be a bare tool too",
                "rename the bare tool",
            )
        elif tool == BARE:
            report.add(("robot", "bare", arm), f"a tool may not be called {BARE}", "rename it")
        owner.setdefault(tool, arm)
    for index, tool in enumerate(robot.tools):
        if tool == BARE:
            report.add(("robot", "tools", index), f"a tool may not be called {BARE}", "rename it")


def _check_refs(report: Report, model: Draft, part: WrittenPart) -> None:
    """Report unknown tools, arms and units named in one family, unit or spare."""
    robot = model.robot
    tool = part.own.tool
    if tool is not None and not model.robot_bad & {"tools", "bare"}:
        tools = known_tools(robot)
        if tool not in tools:
            report.add(
                (*part.key, "tool"),
                f"unknown tool {tool}{suggest(tool, tools)}",
                f"use one of: {', '.join(tools)}",
            )
    if "arms" not in model.robot_bad:
        for index, arm in enumerate(part.own.arms or ()):
            if arm not in robot.arms:
                report.add(
                    (*part.key, "arms", index),
                    f"unknown arm {arm}{suggest(arm, robot.arms)}",
                    f"use the robot's arms: {', '.join(robot.arms)}",
                )
    for name in ("comes-before", "comes-after", "connects"):
        for index, unit in enumerate(getattr(part, name.replace("-", "_"))):
            if unit not in model.units and spare_reference(report, model, part, name, index, unit):
                continue  # a spare held down, rightly or reported there
            if unit not in model.units:
                report.add(
                    (*part.key, name, index),
                    f"unknown unit {unit}{suggest(unit, model.units)}",
                    f"name one of the units: {brief(list(model.units))}",
                )
            elif unit == part.name and name == "connects":
                report.add(
                    (*part.key, name, index),
                    "a unit cannot plug into itself",
                    "name the units it plugs into",
                )
    if part.key[0] == "spares" and part.name in model.units:
        report.add(part.key, f"a unit is also called {part.name}", "give the spare its own name")


def _family_of(report: Report, model: Draft, part: WrittenPart) -> WrittenPart | None:
    """Return a unit or spare's family, or None after reporting an unknown one."""
    if part.family is None:
        return None
    if part.family not in model.families:
        report.add(
            (*part.key, "family"),
            f"unknown family {part.family}{suggest(part.family, model.families)}",
            f"name one of the families: {brief(list(model.families))}",
        )
        return None
    return model.families[part.family]


def _readable(values: Fields, bad: set[str], check: frozenset[str]) -> bool:
    """Return whether every field `check` reads has a readable value."""
    return not bad & check and all(getattr(values, name) is not None for name in check)


def _check_family(report: Report, model: Draft, family: WrittenPart) -> None:
    """Check a family's own fields together, so that its units need not repeat the problem."""
    values = with_defaults(family.own)
    label = part_label(family)
    if _readable(values, family.bad, _REACH) and not model.robot_bad & {"arms", "bare"}:
        check_reach(
            report, (*family.key, "tool"), label, str(values.tool), values.arms or (), model.robot
        )
    if _readable(values, family.bad, _LISTS):
        _check_lists(report, family, values)


def _check_merged(
    report: Report, model: Draft, family: WrittenPart, part: WrittenPart, meaning: bool
) -> None:
    """Check a unit or spare's merged fields, where its own fields change what its family had.

    A check that reads only fields the family sets has been done on the family.
    The action lists of spares are not checked: a spare is never dismantled.
    """
    values, bad = merged(family, part)
    family_values = with_defaults(family.own)
    mine = part.own.written() | part.bad
    label = part_label(part)
    for name in ("tool", "arms"):
        if getattr(values, name) is None and name not in bad:
            report.add(
                part.key,
                f"{label} has no {name}: neither it nor its family sets one",
                f"add {name} to {label} or to its family",
            )
    if not meaning:
        return

    def run(check: frozenset[str]) -> bool:
        done_by_family = _readable(family_values, family.bad, check)
        return bool(check & mine or not done_by_family) and not bad & check

    if run(_REACH) and _readable(values, bad, _REACH) and not model.robot_bad & {"arms", "bare"}:
        check_reach(
            report, (*part.key, "tool"), label, str(values.tool), values.arms or (), model.robot
        )
    if part.key[0] == "units" and (run(_LISTS) or "put_back" in mine):
        _check_lists(report, part, replace(values, actions=values.actions or {}))
    if part.connects and "unplug" not in bad and "plug" not in bad:
        lacking = [name for name in ("unplug", "plug") if getattr(values, name) is None]
        if lacking:
            report.add(
                (*part.key, "connects"),
                f"{part.name} connects to {', '.join(part.connects)} "
                f"but has no {' or '.join(lacking)} verb",
                f"add {': VERB, '.join(lacking)}: VERB to {label} or to its family",
            )


def _check_lists(report: Report, part: WrittenPart, values: Fields) -> None:
    """Check the dismantle and reassemble lists of a family or unit against its action table."""
    mine = part.own.written()

    def key_of(name: str, index: int | None) -> Key:
        if name in mine:
            return (*part.key, name) if index is None else (*part.key, name, index)
        return (*part.key, "actions") if "actions" in mine else part.key

    label = part_label(part)
    # an unreadable put-back has been reported; its reassemble list is not judged on a guess
    put_back = values.put_back is not False and "put_back" not in part.bad
    check_lists(
        report,
        key_of,
        label,
        values.actions or {},
        values.dismantle or (),
        () if not put_back else values.reassemble or (),
        put_back=put_back,
    )


def _check_graph(report: Report, model: Draft) -> None:
    """Report every comes-before cycle, naming it in order."""
    after, where = comes_before(model)
    for cycle in find_cycles(list(model.units), after):
        report.add(
            where[(cycle[0], cycle[1])],
            f"comes-before cycle: {' -> '.join(cycle)}",
            "drop one of these comes-before or comes-after relations",
        )


def _check_durations(report: Report, model: Draft) -> None:
    """Report a duration key that is neither a primitive kind nor a verb of the model."""
    verbs: set[str] = set()
    for part in [*model.families.values(), *model.units.values(), *model.spares.values()]:
        verbs.update(entry.verb for entry in (part.own.actions or {}).values())
        verbs.update(v for v in (part.own.unplug, part.own.plug) if v is not None)
    names = [*DURATION_KINDS, *sorted(verbs)]
    for name in model.durations:
        if name not in names:
            report.add(
                ("durations", name),
                f"{name} is neither a primitive kind nor a verb{suggest(name, names)}",
                f"use a kind ({', '.join(DURATION_KINDS)}) or a verb of an action table",
            )

"""Check what a model means: statuses, arms and tools, cycles, and the goals against a model.

Nothing here reads YAML. `rplanes.load.loader` reads the file and calls these checks with
the key path of whatever it checks; problems go into a `Report`, which keeps the
line and column of every key path the loader saw, so a check only names a key.
"""

from __future__ import annotations

import difflib
import math
import re
from collections.abc import Callable, Iterable, Mapping, Sequence
from dataclasses import dataclass, field

from rplanes.errors import ModelError, Problem
from rplanes.model import (
    BARE,
    FIX,
    LEAVES_STATUS,
    ActionEntry,
    Goal,
    Model,
    Robot,
    ScriptStep,
)

Key = tuple[str | int, ...]  # a key path: ("units", "door1", "comes-before", 0)

# The status each abstract action needs, and the status it leaves
# (docs/reference.md, Abstract actions and status).
NEEDS: Mapping[str, str] = {
    "detach": "attached",
    "remove": "attached",
    "stow": "loose",
    "unstow": "stowed",
    "attach": "loose",
    "replace": "loose",
    "adjust-in": "attached",
    "adjust-out": "attached",
}
LEAVES: Mapping[str, str] = LEAVES_STATUS  # the status each action leaves
_ORDER = "order the list by status: detach/remove, stow, unstow, attach/replace"
_PLAIN = re.compile(r"[A-Za-z0-9_][A-Za-z0-9_+-]*")


def render_key(key: Key) -> str:
    """Return a key path as text, e.g. `units.door1.comes-before[0]`.

    A name that is not plain (a space, a dot, a quote...) is written as `["a b"]`.
    """
    text = ""
    for part in key:
        if isinstance(part, int):
            text += f"[{part}]"
        elif _PLAIN.fullmatch(part):
            text += f".{part}" if text else part
        else:
            text += '["' + part.replace("\\", "\\\\").replace('"', '\\"') + '"]'
    return text


@dataclass
class Report:
    """Collect problems for one file; `marks` holds the (line, column) of each key path seen."""

    file: str
    marks: dict[Key, tuple[int, int]] = field(default_factory=dict)
    problems: list[Problem] = field(default_factory=list)

    def add(self, key: Key, message: str, fix: str = "") -> None:
        """Record a problem at `key`, placed at the nearest enclosing key path with a position."""
        line, column = self._position(key)
        self.problems.append(Problem(self.file, render_key(key), message, fix, line, column))

    def _position(self, key: Key) -> tuple[int | None, int | None]:
        while key:
            if key in self.marks:
                return self.marks[key]
            key = key[:-1]
        return self.marks.get((), (None, None))

    def sort(self) -> None:
        """Put the problems in file order, those with no line last."""
        self.problems.sort(key=lambda p: (math.inf if p.line is None else p.line, p.column or 0))

    def raise_if_any(self) -> None:
        """Raise one ModelError with every problem recorded, if there is any."""
        if self.problems:
            raise ModelError(self.problems)


def suggest(name: str, options: Iterable[str]) -> str:
    """Return ` (did you mean X?)` for the closest of `options` to `name`, or ``."""
    close = difflib.get_close_matches(name, list(options), n=1)
    return f" (did you mean {close[0]}?)" if close else ""


def brief(names: Sequence[str], most: int = 6) -> str:
    """Return names joined by commas, at most `most` of them, saying how many more there are."""
    if not names:
        return "none"
    shown = ", ".join(names[:most])
    return shown if len(names) <= most else f"{shown} and {len(names) - most} more"


def first_misstep(actions: Sequence[str], status: str) -> tuple[int | None, str]:
    """Walk `actions` from `status`; return the index of the first one not allowed, and the status.

    The index is None when every action is allowed; the status is the one reached
    just before the misstep (or at the end). Actions that are not abstract actions
    are skipped: they have been reported where they are written.
    """
    for index, action in enumerate(actions):
        if action not in NEEDS:
            continue
        if NEEDS[action] != status:
            return index, status
        status = LEAVES[action]
    return None, status


def misstep_message(action: str, status: str) -> str:
    """Return why `action` cannot run on a part that is `status`."""
    return f"{action} needs the part {NEEDS[action]}, but at that point it is {status}"


def check_lists(
    report: Report,
    key_of: Callable[[str, int | None], Key],
    label: str,
    actions: Mapping[str, ActionEntry],
    dismantle: Sequence[str],
    reassemble: Sequence[str],
) -> None:
    """Check that a unit's action table has every action its lists need and the lists fit together.

    The dismantle list runs from `attached` and must leave the unit not attached;
    the reassemble list runs on from there and must end attached. `key_of(field,
    index)` names where the list (or, with index None, the whole field) is written.
    """
    for name, steps in (("dismantle", dismantle), ("reassemble", reassemble)):
        for position, action in enumerate(steps):
            if action in NEEDS and action not in actions:
                report.add(
                    key_of(name, position),
                    f"{name} needs {action}, which the action table of {label} lacks",
                    f"add `{action}: [VERB, WHERE]` to the actions of {label}, "
                    f"or take {action} out of {name}",
                )
    if any(action not in NEEDS for action in (*dismantle, *reassemble)):
        return  # reported where written; the statuses cannot be followed
    index, status = first_misstep(dismantle, "attached")
    if index is not None:
        report.add(key_of("dismantle", index), misstep_message(dismantle[index], status), _ORDER)
        return
    if status == "attached":
        report.add(
            key_of("dismantle", None),
            f"dismantle leaves {label} attached, so it would still be in the way",
            "include detach or remove in dismantle",
        )
        return
    index, status = first_misstep(reassemble, status)
    if index is not None:
        report.add(
            key_of("reassemble", index),
            misstep_message(reassemble[index], status) + " (after dismantle)",
            _ORDER,
        )
    elif status != "attached":
        report.add(
            key_of("reassemble", None),
            f"reassemble leaves {label} {status}, not attached again",
            "end reassemble with attach or replace",
        )


def check_reach(
    report: Report, key: Key, label: str, tool: str, arms: Sequence[str], robot: Robot
) -> None:
    """Report a part whose tool is the bare tool of an arm that may not act on it."""
    owner = robot.owner_of_bare(tool)
    if owner is not None and owner not in arms and all(arm in robot.bare for arm in arms):
        report.add(
            key,
            f"the tool of {label}, {tool}, is the bare tool of {owner}, "
            f"which is not one of its arms ({', '.join(arms)}): no arm can ever act on it",
            f"add {owner} to its arms, or use tool: {BARE}",
        )


def known_tools(robot: Robot) -> list[str]:
    """Return every name a tool field may take: bare, the robot's tools, the bare tools."""
    return [BARE, *robot.tools, *robot.bare.values()]


def find_cycles(order: Sequence[str], edges: Mapping[str, Sequence[str]]) -> list[list[str]]:
    """Return comes-before cycles as name lists that end where they start, e.g. [a, b, a].

    Each unit on a cycle lies on at least one cycle returned; each cycle returned is a
    shortest one through its first unit in `order`.
    """
    cycles: list[list[str]] = []
    on_cycle: set[str] = set()
    for start in order:
        if start in on_cycle:
            continue
        path = _path_back(start, edges)
        if path is not None:
            cycles.append(path)
            on_cycle.update(path)
    return cycles


def _path_back(start: str, edges: Mapping[str, Sequence[str]]) -> list[str] | None:
    """Return a shortest path start -> ... -> start along `edges`, or None."""
    came_from: dict[str, str] = {}
    frontier = [start]
    while frontier:
        following: list[str] = []
        for node in frontier:
            for nxt in edges.get(node, ()):
                if nxt == start:
                    path = [start, node]
                    while path[-1] != start:
                        path.append(came_from[path[-1]])
                    return path[::-1]
                if nxt not in came_from:
                    came_from[nxt] = node
                    following.append(nxt)
        frontier = following
    return None


def script_problems(steps: Sequence[ScriptStep]) -> list[tuple[int | None, str]]:
    """Return (step index or None, message) for each way a script's steps cannot run.

    The target's steps run from `attached`, the replacement's from `stowed`; a
    replacement that is fixed in place needs the target out of it.
    """
    found: list[tuple[int | None, str]] = []
    ends: dict[str, str] = {}
    for role, start in (("target", "attached"), ("replacement", "stowed")):
        mine = [(i, s.action) for i, s in enumerate(steps) if s.role == role]
        index, ends[role] = first_misstep([a for _, a in mine], start)
        if index is not None:
            at, action = mine[index]
            found.append((at, f"the {role}: " + misstep_message(action, ends[role])))
    fixes_spare = any(s.role == "replacement" and s.action in FIX for s in steps)
    if fixes_spare and ends["target"] == "attached" and not found:
        found.append((None, "the replacement is put in place while the target stays attached"))
    return found


def dismantle_set(model: Model, target: str) -> list[str]:
    """Return every unit that comes before `target`, transitively, in file order.

    For display (`rplanes show`); the planner derives the same set in ASP.
    Raises KeyError for a target that is not a unit.
    """
    before: dict[str, list[str]] = {name: [] for name in model.units}
    for first, then in model.edges():
        before[then].append(first)
    found: set[str] = set()
    todo = list(before[target])
    while todo:
        name = todo.pop()
        if name not in found:
            found.add(name)
            todo.extend(before[name])
    return [name for name in model.units if name in found]


def resolve_goals(
    model: Model, goals: Sequence[Goal], source: str = "goals", meaning: bool = True
) -> list[Goal]:
    """Check `goals` against `model`; return them with every swap's replacement filled in.

    A swap given no replacement gets the first spare, in file order, of the target's
    family that no goal names or has been given. `source` says where the goals came
    from (a file, "command line") and is the file of every problem; keys are
    `goals[i].script`, `goals[i].target`, `goals[i].replacement`. Without `meaning`
    only the names are checked, not whether each part can run its script's actions
    (`rplanes explain` leaves that to the solver). Raises one ModelError with every
    problem found.
    """
    report = Report(source)
    chosen = _check_named(report, model, goals)
    _choose_spares(report, model, goals, chosen)
    if meaning and not report.problems:
        _check_parts(report, model, goals, chosen)
    report.raise_if_any()
    return [Goal(g.script, g.target, chosen.get(i)) for i, g in enumerate(goals)]


def _needs_spare(model: Model, script: str) -> bool:
    """Return whether `script` has steps on the replacement."""
    return any(step.role == "replacement" for step in model.scripts.get(script, ()))


def _check_named(report: Report, model: Model, goals: Sequence[Goal]) -> dict[int, str]:
    """Check each goal's script, target and named replacement; return the replacements named."""
    chosen: dict[int, str] = {}
    target_of: dict[str, int] = {}
    spare_of: dict[str, int] = {}
    for i, goal in enumerate(goals):
        if goal.script not in model.scripts:
            report.add(
                ("goals", i, "script"),
                f"unknown script {goal.script}{suggest(goal.script, model.scripts)}",
                f"use one of {', '.join(model.scripts)}, or add it to the model's scripts",
            )
        _check_target(report, model, i, goal.target, target_of)
        if goal.replacement is not None and _check_replacement(report, model, i, goal, spare_of):
            chosen[i] = goal.replacement
    return chosen


def _check_target(
    report: Report, model: Model, i: int, target: str, target_of: dict[str, int]
) -> None:
    """Check that `target` is a unit no earlier goal targets."""
    key: Key = ("goals", i, "target")
    if target not in model.units:
        what = "a spare, not a unit" if target in model.spares else "not a unit"
        hint = "" if target in model.spares else suggest(target, model.units)
        report.add(
            key,
            f"{target} is {what} of {model.name}{hint}",
            f"target one of its units: {brief(list(model.units))}",
        )
    elif target in target_of:
        report.add(
            key,
            f"{target} is already the target of goals[{target_of[target]}]",
            "give each unit at most one goal; write a script that does both",
        )
    else:
        target_of[target] = i


def _check_replacement(
    report: Report, model: Model, i: int, goal: Goal, spare_of: dict[str, int]
) -> bool:
    """Check a replacement named by a goal; return whether it may be used."""
    key: Key = ("goals", i, "replacement")
    spare = str(goal.replacement)
    if goal.script in model.scripts and not _needs_spare(model, goal.script):
        report.add(key, f"script {goal.script} takes no replacement", "leave out the replacement")
        return False
    if spare not in model.spares:
        report.add(
            key,
            f"{spare} is not a spare of {model.name}{suggest(spare, model.spares)}",
            f"name one of its spares: {brief(list(model.spares))}",
        )
        return False
    if spare in spare_of:
        report.add(
            key,
            f"{spare} is already the replacement of goals[{spare_of[spare]}]",
            "give each goal its own spare",
        )
        return False
    spare_of[spare] = i
    target = model.units.get(goal.target)
    family = model.spares[spare].family
    if target is not None and target.family != family:
        report.add(
            key,
            f"{spare} is of family {family}, but {goal.target} is of family {target.family}",
            f"name a spare of family {target.family}",
        )
        return False
    return True


def _choose_spares(
    report: Report, model: Model, goals: Sequence[Goal], chosen: dict[int, str]
) -> None:
    """Give each swap that names no replacement the first unused spare of its target's family."""
    used = {goal.replacement for goal in goals} | set(chosen.values())
    for i, goal in enumerate(goals):
        target = model.units.get(goal.target)
        if goal.replacement is not None or target is None or not _needs_spare(model, goal.script):
            continue
        free = [
            s.name
            for s in model.spares.values()
            if s.family == target.family and s.name not in used
        ]
        if not free:
            report.add(
                ("goals", i, "replacement"),
                f"a swap with no spare of the target's family: no unused spare of family "
                f"{target.family} for {goal.target}",
                f"add a spare of family {target.family} to the model's spares",
            )
            continue
        chosen[i] = free[0]
        used.add(free[0])


def _check_parts(
    report: Report, model: Model, goals: Sequence[Goal], chosen: Mapping[int, str]
) -> None:
    """Check each part's action table and whole action list for the goals' scripts.

    A target whose script leaves it attached and that another goal needs out of the
    way also runs its dismantle and reassemble lists after its script.
    """
    taken_out = {
        g.target
        for g in goals
        if first_misstep(_actions(model, g.script, "target"), "attached")[1] != "attached"
    }
    dismantled = {u for g in goals for u in dismantle_set(model, g.target)} - taken_out
    for i, goal in enumerate(goals):
        target = model.units[goal.target]
        mine = _actions(model, goal.script, "target")
        if goal.target in dismantled:
            mine += [*target.dismantle, *target.reassemble]
        _check_part(report, model, ("goals", i, "target"), goal.script, target.name, mine)
        if i in chosen:
            theirs = _actions(model, goal.script, "replacement")
            _check_part(report, model, ("goals", i, "replacement"), goal.script, chosen[i], theirs)
            _check_plugs(report, model, ("goals", i, "replacement"), target.name, chosen[i])
        for index, message in script_problems(model.scripts[goal.script]):
            if index is None:
                report.add(
                    ("goals", i, "script"),
                    f"script {goal.script}: {message}",
                    "take the target out before the replacement is put in its place",
                )


def _check_plugs(report: Report, model: Model, key: Key, target: str, spare: str) -> None:
    """Check that a spare taking a plugged unit's place can be plugged in where it was."""
    part = model.part(spare)
    if model.units[target].connects and part.plug is None:
        report.add(
            key,
            f"{spare} takes the place of {target}, which plugs into "
            f"{', '.join(model.units[target].connects)}, but {spare} has no plug verb",
            f"add `plug: VERB` to {spare} or to family {part.family}",
        )


def _actions(model: Model, script: str, role: str) -> list[str]:
    """Return the actions of `script` on `role`, in order."""
    return [step.action for step in model.scripts[script] if step.role == role]


def _check_part(
    report: Report, model: Model, key: Key, script: str, name: str, actions: list[str]
) -> None:
    """Check that part `name` has every action in `actions` and can run them in order.

    A unit starts attached, a spare stowed.
    """
    part = model.part(name)
    lacking = [a for a in dict.fromkeys(actions) if a not in part.actions]
    for action in lacking:
        report.add(
            key,
            f"script {script} needs {action} on {name}, which its action table lacks",
            f"add `{action}: [VERB, WHERE]` to the actions of {name} or of family {part.family}",
        )
    start = "attached" if name in model.units else "stowed"
    index, status = first_misstep(actions, start)
    if index is not None and not lacking:
        report.add(
            key,
            f"{name} cannot run {', '.join(actions)} from {start}: "
            + misstep_message(actions[index], status),
            "change the script or the unit's dismantle and reassemble lists",
        )

"""Derive the work a plan must do from the model, its goals and the start state.

This is the "The jobs" section of docs/reference.md, computed
without the solver: the checker compares a plan's steps against these jobs.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass

from rplanes.model import (
    IN_PLACE,
    ROLES,
    SEED_SCRIPTS,
    UNFIX,
    Goal,
    Model,
    Part,
    ScriptStep,
    Spare,
    StartState,
)

ATTACHED, LOOSE, STOWED = "attached", "loose", "stowed"

# The status an abstract action needs at its start, and the one it leaves (R6).
NEEDS: Mapping[str, str] = {
    "detach": ATTACHED,
    "remove": ATTACHED,
    "stow": LOOSE,
    "unstow": STOWED,
    "attach": LOOSE,
    "replace": LOOSE,
    **{a: ATTACHED for a in IN_PLACE},
}
LEAVES: Mapping[str, str] = {
    "detach": LOOSE,
    "remove": LOOSE,
    "stow": STOWED,
    "unstow": LOOSE,
    "attach": ATTACHED,
    "replace": ATTACHED,
    **{a: ATTACHED for a in IN_PLACE},
}


@dataclass(frozen=True)
class Job:
    """One abstract action of a part's action list, and which of its lists it came from."""

    action: str
    segment: str  # "script <goal index>", "dismantle" or "reassemble"; R7 never joins two


@dataclass(frozen=True)
class Jobs:
    """Everything the goals ask for, per part, with the guards R5 needs."""

    lists: Mapping[str, tuple[Job, ...]]  # part -> its action list, in order
    unplugs: Mapping[str, frozenset[str]]  # part -> connection places to unplug
    plugs: Mapping[str, frozenset[str]]  # part -> connection places to plug
    connections: Mapping[str, tuple[str, ...]]  # part -> its places K (a target's, for a spare)
    guards: Mapping[str, frozenset[str]]  # part -> the parts that must not be attached
    target_of: Mapping[str, str]  # replacement -> the target it takes the place of
    problems: tuple[str, ...]  # why some goals could not be read

    def own_place(self, part: str) -> str:
        """Return where a part's detach, remove, attach, replace and adjusts happen."""
        return self.target_of.get(part, part)


def all_scripts(model: Model) -> Mapping[str, tuple[ScriptStep, ...]]:
    """Return the seed scripts overridden and extended by the model's own."""
    return {**SEED_SCRIPTS, **model.scripts}


def predecessors(model: Model) -> dict[str, set[str]]:
    """Return, for each unit, the units that come directly before it."""
    before: dict[str, set[str]] = {name: set() for name in model.units}
    for first, then in model.edges():
        if then in before:
            before[then].add(first)
    return before


def ancestors(unit: str, before: Mapping[str, set[str]]) -> frozenset[str]:
    """Return every unit that comes before `unit`, transitively (a cycle cannot loop)."""
    seen: set[str] = set()
    todo = list(before.get(unit, ()))
    while todo:
        name = todo.pop()
        if name not in seen:
            seen.add(name)
            todo.extend(before.get(name, ()))
    seen.discard(unit)
    return frozenset(seen)


def goal_problems(model: Model, goal: Goal) -> list[str]:
    """Return why `goal` cannot be planned on `model`, or nothing."""
    script = all_scripts(model).get(goal.script)
    if script is None:
        return [f"goal {goal.script} {goal.target}: unknown script {goal.script!r}"]
    name = f"goal {goal.script} {goal.target}"
    problems: list[str] = []
    if goal.target not in model.units:
        problems.append(f"{name}: the target {goal.target!r} is not a unit")
    wants_spare = any(step.role == "replacement" for step in script)
    if wants_spare and goal.replacement not in model.spares:
        problems.append(f"{name}: the replacement {goal.replacement!r} is not a spare")
    if not wants_spare and goal.replacement is not None:
        problems.append(f"{name}: the script uses no replacement, yet names {goal.replacement}")
    if problems:
        return problems
    if wants_spare and goal.replacement is not None:
        spare, target = model.spares[goal.replacement], model.units[goal.target]
        if spare.family != target.family:
            problems.append(f"{name}: {spare.name} is a {spare.family}, not a {target.family}")
    for step in script:
        part = _role_part(goal, step)
        if step.role not in ROLES or part is None:
            problems.append(f"{name}: script step {step.action} {step.role} names no part")
        elif step.action not in model.part(part).actions:
            problems.append(f"{name}: {part} has no {step.action!r} in its action table")
    return problems


def _role_part(goal: Goal, step: ScriptStep) -> str | None:
    if step.role == "target":
        return goal.target
    return goal.replacement if step.role == "replacement" else None


def _final_status(status: str, actions: Iterable[str]) -> str:
    for action in actions:
        status = LEAVES.get(action, status)
    return status


def _default_status(part: Part) -> str:
    return STOWED if isinstance(part, Spare) else ATTACHED


def _trim(
    jobs: Sequence[Job], status: str, default: str, after: str | None = None
) -> tuple[Job, ...]:
    """Drop the jobs a mid-plan start state shows as done (docs/reference.md, The jobs).

    When the state says which action was done last (`after`), the list goes on
    after its first such action that leaves the part in the status it is in.
    """
    if after is not None:
        for i, job in enumerate(jobs):
            if job.action == after and LEAVES.get(after) == status:
                return tuple(jobs[i + 1 :])
    if status == default:
        return tuple(jobs)
    for i, job in enumerate(jobs):
        if NEEDS.get(job.action) == status:
            return tuple(jobs[i:])
    return ()


def _script_lists(model: Model, goals: Sequence[Goal]) -> dict[str, list[Job]]:
    lists: dict[str, list[Job]] = {}
    scripts = all_scripts(model)
    for index, goal in enumerate(goals):
        for step in scripts[goal.script]:
            part = _role_part(goal, step)
            if part is not None:
                lists.setdefault(part, []).append(Job(step.action, f"script {index}"))
    return lists


def _taken_out(model: Model, goals: Sequence[Goal], start: StartState) -> set[str]:
    """Return the goal targets whose scripts leave them not attached."""
    out: set[str] = set()
    for goal in goals:
        steps = all_scripts(model)[goal.script]
        actions = [s.action for s in steps if s.role == "target"]
        if _final_status(start.status.get(goal.target, ATTACHED), actions) != ATTACHED:
            out.add(goal.target)
    return out


def _action_lists(
    model: Model, goals: Sequence[Goal], start: StartState, dismantled: set[str]
) -> tuple[dict[str, tuple[Job, ...]], list[str]]:
    lists = _script_lists(model, goals)
    problems: list[str] = []
    # a unit out of place at a mid-work start goes back, unless a goal takes it out or it
    # stays off (R10)
    out_of_place = {
        n
        for n, unit in model.units.items()
        if start.status.get(n, ATTACHED) != ATTACHED and unit.put_back
    }
    for name in sorted((dismantled | out_of_place) - _taken_out(model, goals, start)):
        unit = model.units[name]
        # a unit that stays off has no reassemble list (put-back: false)
        reassemble = unit.reassemble if unit.put_back else ()
        for segment, actions in (("dismantle", unit.dismantle), ("reassemble", reassemble)):
            for action in actions:
                if action not in unit.actions:
                    problems.append(f"{name} has no {action!r} in its action table")
                    continue
                lists.setdefault(name, []).append(Job(action, segment))
    trimmed: dict[str, tuple[Job, ...]] = {}
    for name, jobs in lists.items():
        part = model.part(name)
        status = start.status.get(name, _default_status(part))
        trimmed[name] = _trim(jobs, status, _default_status(part), start.after.get(name))
    return trimmed, problems


def _connection_jobs(
    model: Model,
    lists: Mapping[str, tuple[Job, ...]],
    connections: Mapping[str, tuple[str, ...]],
    start: StartState,
) -> tuple[dict[str, frozenset[str]], dict[str, frozenset[str]]]:
    unplugs: dict[str, frozenset[str]] = {}
    plugs: dict[str, frozenset[str]] = {}
    for name, jobs in lists.items():
        actions = [job.action for job in jobs]
        status = start.status.get(name, _default_status(model.part(name)))
        taken = any(a in UNFIX for a in actions)
        plugged = {k for k in connections.get(name, ()) if (name, k) in start.plugged}
        unplugs[name] = frozenset(plugged) if taken else frozenset()
        # A connection stays plugged unless the unit is taken; it must end plugged if attached.
        if _final_status(status, actions) == ATTACHED:
            keep = set() if taken else plugged
            plugs[name] = frozenset(set(connections.get(name, ())) - keep)
        else:
            plugs[name] = frozenset()
    # an attached unit that no goal works on is plugged in again where it is not (R10)
    for name, unit in model.units.items():
        loose_ends = {k for k in unit.connects if (name, k) not in start.plugged}
        if name not in lists and start.status.get(name, ATTACHED) == ATTACHED and loose_ends:
            plugs[name] = frozenset(loose_ends)
    return unplugs, plugs


def _guards(model: Model, goals: Sequence[Goal]) -> dict[str, frozenset[str]]:
    before = predecessors(model)
    guards = {name: ancestors(name, before) for name in model.units}
    guards.update({name: frozenset() for name in model.spares})
    for goal in goals:
        spare = goal.replacement
        if spare is None or spare not in model.spares or goal.target not in guards:
            continue
        # The spare is blocked as its target is, and blocks what the target blocked.
        guards[spare] = guards[spare] | guards[goal.target] | {goal.target}
        for name, theirs in list(guards.items()):
            if goal.target in theirs and name != spare:
                guards[name] = theirs | {spare}
    return guards


def derive_jobs(model: Model, goals: Sequence[Goal], start: StartState) -> Jobs:
    """Return the jobs of `goals` on `model` from `start`; unreadable goals become problems."""
    problems: list[str] = []
    good: list[Goal] = []
    for goal in goals:
        found = goal_problems(model, goal)
        problems.extend(found)
        if not found:
            good.append(goal)
    before = predecessors(model)
    dismantled = {name for goal in good for name in ancestors(goal.target, before)}
    # the restraints of a goal's spare, and what comes before them (R14)
    dismantled |= {n for g in good if g.replacement for n in model.holders(g.replacement)}
    lists, table_problems = _action_lists(model, good, start, dismantled)
    target_of = {g.replacement: g.target for g in good if g.replacement is not None}
    connections = {name: unit.connects for name, unit in model.units.items()}
    connections.update({spare: model.units[t].connects for spare, t in target_of.items()})
    unplugs, plugs = _connection_jobs(model, lists, connections, start)
    return Jobs(
        lists=lists,
        unplugs=unplugs,
        plugs=plugs,
        connections=connections,
        guards=_guards(model, good),
        target_of=target_of,
        problems=tuple(problems + table_problems),
    )

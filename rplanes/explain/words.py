"""The statements of a model that `rplanes explain` makes assumptions, and their sentences.

Each statement restricts what a plan may do, so that dropping it only relaxes
the task (asp/assumptions.lp): while it holds its facts (`stated`) hold; once
dropped, its relaxed facts (`unless`) may take over. The statements, by kind:

- goal: goal N (its facts goal/target/replacement); dropped, the goal is gone.
- unit: a comes-before between two units; dropped, the order is gone.
- tool: every action on a part needs a named tool; dropped, the acting arm's
  bare tool will do. A bare tool that a part names belongs to its arm alone;
  dropped, any arm may hold it. An action with a tool of its own needs it;
  dropped, the part's tool will do.
- arm: only the listed arms may act on a part (when they are not all the
  robot's arms); dropped, any arm may. In first-choice mode, only the part's
  first arm may; dropped, any listed arm may. A robot without hand-over makes
  the arm that takes a part set it down; dropped, the arms may hand it over.
- table: a part's action table has no entry for an action its lists or a
  goal's script may need, or a part that plugs in has no unplug or plug verb;
  dropped, an entry with an unknown verb (and place) takes over.
- list: a unit's dismantle or reassemble list, where it is not the default;
  dropped, the default list may take over. A unit that stays off once
  dismantled (`put-back: false`); dropped, it is put back.
- storage: a storage place holds at most so many parts at once (R13); dropped,
  it holds any number. A unit holds a spare down (R14); dropped, the spare is
  free to be taken.

Every name goes in as a clingo String symbol; nothing here writes program text.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field

from clingo import Function, Number, String, Symbol

from rplanes.explain.relaxed import Origins
from rplanes.ground.facts import action_symbol
from rplanes.model import (
    ABSTRACT_ACTIONS,
    BARE,
    DEFAULT_DISMANTLE,
    DEFAULT_REASSEMBLE,
    SEED_SCRIPTS,
    Goal,
    Model,
    Part,
)

UNKNOWN = Function("unknown")  # the verb and place of a table entry that is missing


@dataclass(frozen=True)
class Conflict:
    """One statement of a model that takes part in a conflict, as a sentence in its names."""

    text: str  # e.g. "every action on knob1 needs tool null-tool-2 (families.knob.tool)"
    kind: str  # goal, unit, tool, arm, table, list or storage (model: none of these)
    key: str = ""  # where it is written, e.g. "families.knob.tool"; "" for a goal


@dataclass(frozen=True)
class Statement:
    """A statement of the model made an assumption: its sentence and its facts."""

    conflict: Conflict
    stated: tuple[Symbol, ...] = ()  # facts that hold while it holds
    unless: tuple[Symbol, ...] = ()  # facts that may hold once it is dropped


@dataclass
class _Statements:
    origins: Origins
    out: list[Statement] = field(default_factory=list)

    def add(
        self,
        kind: str,
        text: str,
        key: str,
        stated: Sequence[Symbol] = (),
        unless: Sequence[Symbol] = (),
    ) -> None:
        where = f" ({key})" if key else ""
        self.out.append(Statement(Conflict(text + where, kind, key), tuple(stated), tuple(unless)))


def _f(name: str, *args: Symbol) -> Symbol:
    return Function(name, list(args))


def goal_words(goal: Goal) -> str:
    """Return a goal as written on the command line, e.g. `swap door1 new-door`."""
    return " ".join(w for w in (goal.script, goal.target, goal.replacement) if w)


def statements(
    model: Model, goals: Sequence[Goal], origins: Origins, first_choice: bool = False
) -> list[Statement]:
    """Return the statements of `model` and `goals` that explain makes assumptions, in order."""
    said = _Statements(origins)
    for number, goal in enumerate(goals, start=1):
        _goal(said, model, number, goal)
    for unit in model.units.values():
        for then in unit.comes_before:
            said.add(
                "unit",
                f"{unit.name} comes before {then}",
                origins.edge(unit.name, then),
                [_f("comes_before", String(unit.name), String(then))],
            )
    for unit in model.units.values():
        for held in unit.holds_down:
            said.add(
                "storage",
                f"{unit.name} holds spare {held} down: it must be out of the way to unstow it",
                origins.edge(unit.name, held),
                [_f("holds_down", String(unit.name), String(held))],
            )
    for place, capacity in model.storage.items():
        said.add(
            "storage",
            f"{place} holds at most {capacity} part{'s' * (capacity != 1)} at once",
            f"storage.{place}" if place.replace("-", "").isalnum() else "storage",
            [_f("capacity", String(place), Number(capacity))],
        )
    tools_named = {part.tool for part in [*model.units.values(), *model.spares.values()]}
    for arm in model.robot.arms:
        bare = model.robot.bare_of(arm)
        if bare in tools_named:
            others = [a for a in model.robot.arms if a != arm]
            said.add(
                "tool",
                f"{bare} is the bare tool of {arm}, which no other arm may hold",
                origins.bare(arm),
                unless=[_f("can_take", String(a), String(bare)) for a in others],
            )
    if not model.robot.hand_over and len(model.robot.arms) > 1 and not first_choice:
        said.add(
            "arm",
            "an arm that takes a part must set it down itself: the robot hands nothing over",
            origins.robot("hand-over"),
            unless=[_f("hand_over")],
        )
    for part in [*model.units.values(), *model.spares.values()]:
        _part(said, model, goals, part, first_choice)
    return said.out


def _goal(said: _Statements, model: Model, number: int, goal: Goal) -> None:
    g = Number(number)
    facts = [_f("goal", g, String(goal.script)), _f("target", g, String(goal.target))]
    if goal.replacement is not None:
        facts.append(_f("replacement", g, String(goal.replacement)))
    text = f"goal {number}: {goal_words(goal)}"
    steps = model.scripts[goal.script]
    if SEED_SCRIPTS.get(goal.script) != steps:
        where = said.origins.script(goal.script)
        written = ", ".join(f"{s.action} {s.role}" for s in steps)
        text += f" (script {goal.script}: {written}{'; ' + where if where else ''})"
    said.add("goal", text, "", facts)


def _part(
    said: _Statements, model: Model, goals: Sequence[Goal], part: Part, first_choice: bool
) -> None:
    """Add the statements of one unit or spare: tool, arms, lists, table and verbs."""
    name = String(part.name)
    origins = said.origins
    if part.tool != BARE:
        said.add(
            "tool",
            f"every action on {part.name} needs tool {part.tool}",
            origins.field(part.name, "tool"),
            [_f("part_tool", name, String(part.tool))],
            [_f("part_bare", name)],
        )
    for action, entry in part.actions.items():  # an action's own tool, over the part's
        if entry.tool is None:
            continue
        own = (
            _f("action_bare", name, action_symbol(action))
            if entry.tool == BARE
            else _f("action_tool", name, action_symbol(action), String(entry.tool))
        )
        said.add(
            "tool",
            f"{action} on {part.name} needs tool {entry.tool}",
            origins.action(part.name, action),
            [own],
        )
    unlisted = [a for a in model.robot.arms if a not in part.arms]
    if unlisted:
        said.add(
            "arm",
            f"only {_either(part.arms)} may act on {part.name}",
            origins.field(part.name, "arms"),
            unless=[
                _f("may_act", name, String(arm), Number(len(part.arms) + i))
                for i, arm in enumerate(unlisted, start=1)
            ],
        )
    if first_choice and len(part.arms) > 1:
        said.add(
            "arm",
            f"in first-choice mode only the first arm of {part.name}, "
            f"{part.arms[0]}, may act on it",
            origins.field(part.name, "arms", 0),
            [_f("first_only", name)],
        )
    needed: set[str] = set()
    if part.name in model.units and not part.put_back:
        said.add(
            "list",
            f"{part.name} stays off once dismantled (put-back: false)",
            origins.field(part.name, "put_back").replace("put_back", "put-back"),
            [_f("stays_off", name)],
        )
    if part.name in model.units:
        for key, written, default in (
            ("dismantle", part.dismantle, DEFAULT_DISMANTLE),
            ("reassemble", part.reassemble, DEFAULT_REASSEMBLE),
        ):
            needed.update(written, default)
            if written != default:
                fact = f"{key}_step"
                said.add(
                    "list",
                    f"the {key} list of {part.name} is [{', '.join(written)}]",
                    origins.field(part.name, key),
                    [_f(fact, name, Number(i), action_symbol(c)) for i, c in enumerate(written, 1)],
                    [_f(fact, name, Number(i), action_symbol(c)) for i, c in enumerate(default, 1)],
                )
    for goal in goals:
        for role, who in (("target", goal.target), ("replacement", goal.replacement)):
            if who == part.name:
                needed.update(s.action for s in model.scripts[goal.script] if s.role == role)
    for action in ABSTRACT_ACTIONS:
        if action in needed and action not in part.actions:
            said.add(
                "table",
                f"the action table of {part.name} has no {action} entry",
                origins.action(part.name, action),
                unless=[_f("table", name, action_symbol(action), UNKNOWN, UNKNOWN)],
            )
    _verbs(said, model, goals, part)


def _verbs(said: _Statements, model: Model, goals: Sequence[Goal], part: Part) -> None:
    """Add the statements that a part that plugs in has no unplug or plug verb."""
    name = String(part.name)
    wires = list(part.connects)
    for goal in goals:
        if goal.replacement == part.name:
            wires += model.units[goal.target].connects
    if not wires:
        return
    lacking = [("plug", part.plug)]
    if part.name in model.units:
        lacking.insert(0, ("unplug", part.unplug))
    for key, verb in lacking:
        if verb is None:
            said.add(
                "table",
                f"{part.name} plugs into {', '.join(dict.fromkeys(wires))} but has no {key} verb",
                said.origins.field(part.name, key),
                unless=[_f(f"{key}_verb", name, UNKNOWN)],
            )


def _either(names: Sequence[str]) -> str:
    """Return `a`, `a and b` or `a, b and c`."""
    return names[0] if len(names) == 1 else f"{', '.join(names[:-1])} and {names[-1]}"

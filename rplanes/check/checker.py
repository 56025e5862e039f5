"""Check a plan against the rules of docs/reference.md, independently of the solver.

The checker is a plain simulation of the world: it derives the jobs from the
model and the plan's goals itself (`rplanes.check.jobs`), replays the steps
tick by tick (`rplanes.check.world`) and compares the steps over time
(`rplanes.check.rules`). It shares nothing with the ASP encodings, so that
it can prove them right. A step it cannot make sense of (an unknown arm,
kind or part, or no positive length) is reported under "plan" and left out
of every other check.
"""

from __future__ import annotations

from collections.abc import Iterator, Sequence

from rplanes.check.core import PART_KINDS, Context, Violation, at
from rplanes.check.jobs import derive_jobs
from rplanes.check.midwork import midwork
from rplanes.check.realjobs import restraints, storage
from rplanes.check.replanned import check_replanned
from rplanes.check.robotics import hand_overs, travel
from rplanes.check.rules import (
    access,
    arms,
    carrying,
    connections,
    crowding,
    jobs_done,
    one_at_a_time,
    one_in_robot,
    order,
    tool_changes,
)
from rplanes.check.world import replay
from rplanes.model import (
    ABSTRACT_ACTIONS,
    BARE,
    HAND_OVER,
    HOME,
    STEP_KINDS,
    Model,
    StartState,
    default_start,
)
from rplanes.plan import Plan, Step

__all__ = ["Violation", "check_plan", "format_violations"]


def check_plan(
    model: Model,
    plan: Plan,
    *,
    serial: bool = False,
    first_choice: bool = False,
    start: StartState | None = None,
) -> list[Violation]:
    """Return every rule `plan` breaks on `model`, sorted by tick; empty when it is valid.

    `start` is where the world stands when the plan begins (the start of
    docs/reference.md, The start state, by default); jobs it shows as done are not asked for.
    """
    begin = default_start(model) if start is None else start
    replanned = plan.replanned_at is not None
    # a replanned timeline's steps before the tick serve every goal asked, dropped ones too
    asked = [*plan.goals, *(d.goal for d in plan.dropped)] if replanned else plan.goals
    jobs = derive_jobs(model, asked, begin)
    found = [Violation("plan", None, None, problem) for problem in jobs.problems]
    found += _header(model, plan)
    sound: list[Step] = []
    for step in plan.steps:
        broken = _unreadable(model, step)
        if broken is None:
            found += _fields(model, step)
            sound.append(step)
        else:
            found.append(at("plan", step, broken))
    ctx = Context(model, jobs, begin, tuple(sorted(sound, key=lambda s: (s.start, s.arm, s.end))))
    if replanned:
        lost = begin.lost | frozenset(plan.faults.lost_arms)
        found += [
            v
            for v in replay(ctx)
            if not (v.arm in lost and v.message == "the plan ends with no tool held")
        ]
        found += _over_time(ctx, serial, first_choice, whole=False)
        found += check_replanned(model, plan, ctx)
    else:
        found += replay(ctx)
        found += _over_time(ctx, serial, first_choice)
    return sorted(set(found), key=Violation.sort_key)


def format_violations(violations: Sequence[Violation]) -> str:
    """Return one line per violation, or the empty string when there is none."""
    return "\n".join(str(v) for v in violations)


def _over_time(
    ctx: Context, serial: bool, first_choice: bool, whole: bool = True
) -> Iterator[Violation]:
    """Yield the rules that compare steps; `whole`: also those that need one list per part."""
    yield from one_at_a_time(ctx)
    yield from tool_changes(ctx)
    yield from crowding(ctx)
    yield from access(ctx)
    yield from connections(ctx)
    yield from arms(ctx, first_choice)
    yield from midwork(ctx)
    yield from restraints(ctx)
    yield from storage(ctx)
    yield from travel(ctx)
    yield from hand_overs(ctx, first_choice)
    if whole:  # a replanned timeline's lists change at the tick (check_replanned)
        yield from order(ctx)
        yield from carrying(ctx)
        yield from jobs_done(ctx)
    if serial:
        yield from one_in_robot(ctx)


def _header(model: Model, plan: Plan) -> list[Violation]:
    found: list[Violation] = []
    if plan.object != model.name:
        found.append(
            Violation("plan", None, None, f"the plan is for {plan.object!r}, not {model.name!r}")
        )
    makespan = max((s.end for s in plan.steps), default=0)
    if plan.makespan != makespan:
        found.append(
            Violation(
                "plan", None, None, f"the makespan field says {plan.makespan}, not {makespan}"
            )
        )
    return found


def _unreadable(model: Model, step: Step) -> str | None:
    """Return why `step` cannot be replayed at all, or None."""
    if step.kind not in STEP_KINDS:
        return f"has an unknown kind {step.kind!r}"
    if step.arm not in model.robot.arms:
        return f"names an unknown arm {step.arm!r}"
    if step.end <= step.start or step.start < 0:
        return f"runs from {step.start} to {step.end}, which is no span of ticks"
    if step.kind == HAND_OVER and (step.to not in model.robot.arms or step.to == step.arm):
        return f"hands over to {step.to!r}, which is no other arm of the robot"
    if step.kind not in PART_KINDS | {HAND_OVER}:
        return None
    unit = step.unit or ""
    if unit not in model.units and unit not in model.spares:
        return f"names an unknown unit {step.unit!r}"
    if step.kind == "act" and step.action not in ABSTRACT_ACTIONS:
        return f"names an unknown action {step.action!r}"
    if step.kind == "act" and step.action not in model.part(unit).actions:
        return f"does {step.action}, which {step.unit} has no entry for"
    return None


def _fields(model: Model, step: Step) -> list[Violation]:
    """Check the fields the step repeats from the model: verb, tool, place name, duration."""
    found: list[Violation] = []
    verb = _table_verb(model, step)
    # Each under the rule whose part of the model it misstates: the unit's action
    # (R6), the tools (R2), the places (R3), the ticks an arm is busy (R1).
    if step.kind in PART_KINDS and step.verb != verb:
        if verb is None:  # an unplug or plug of a part with no such verb
            found.append(at("R6", step, f"{step.kind}s {step.unit}, which has no {step.kind} verb"))
        else:
            found.append(at("R6", step, f"has verb {step.verb!r}, but {step.unit}'s is {verb!r}"))
    known_tools = set(model.robot.tools) | set(model.robot.bare.values())
    if step.kind in ("release", "acquire") and step.tool not in known_tools:
        found.append(at("R2", step, f"names an unknown tool {step.tool!r}"))
    if step.kind == "move" and step.place not in _places(model):
        found.append(at("R3", step, f"moves to an unknown place {step.place!r}"))
    if step.kind == "act" and step.tool is not None:
        tool = model.part(step.unit or "").tool_for(step.action)
        own = model.robot.bare.get(step.arm, tool) if tool == BARE else tool
        if step.tool != own:
            found.append(at("R2", step, f"names tool {step.tool!r}, but {step.action} needs {own}"))
    if step.kind == "move":
        return found  # a move's length depends on where it comes from (R11)
    ticks = model.duration(step.kind, verb, step.unit if step.kind in PART_KINDS else None)
    if step.end - step.start != ticks:
        span = step.end - step.start
        found.append(
            at("R1", step, f"lasts {span} tick{'s' * (span != 1)}, not the model's {ticks}")
        )
    return found


def _table_verb(model: Model, step: Step) -> str | None:
    if step.kind not in PART_KINDS or step.unit is None:
        return None
    part = model.part(step.unit)
    if step.kind == "act":
        return part.actions[step.action or ""].verb
    return part.unplug if step.kind == "unplug" else part.plug


def _places(model: Model) -> set[str]:
    """Return every place of docs/reference.md, Places (home, units, tool rack, storage)."""
    places = {HOME, model.robot.tool_rack, *model.units}
    places |= {spare.location for spare in model.spares.values()}
    for name in [*model.units, *model.spares]:
        stow = model.part(name).actions.get("stow")
        if stow is not None:
            places.add(stow.where)
    return places

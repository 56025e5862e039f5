"""The state of the world at tick T of a plan under way, with the faults met at T.

Every step that started before T stays, and its effects happen at its end as
planned, except a step of a lost arm still running at T (it never completes)
and an act on a stuck unit still running at T (it does not happen): both are
cut from the timeline with no effect at all. A step still running at T has
its effects in the state and is recorded as under way (docs/replan.md).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

from rplanes.decode.replay import UnmatchedStep, plan_starts
from rplanes.errors import ModelError, PlanFileError, Problem
from rplanes.ground.facts import build_facts
from rplanes.ground.tasks import build_task_graph
from rplanes.model import (
    LEAVES_STATUS,
    Faults,
    Model,
    StartState,
    UnderWay,
    default_start,
)
from rplanes.plan import Plan, Step


@dataclass(frozen=True)
class Cut:
    """A plan cut at a tick: the steps kept before it, those the faults cut, and the state."""

    at: int
    prefix: tuple[Step, ...]  # steps started before `at` that happen, as they were
    cut: tuple[Step, ...]  # steps started before `at` that a fault keeps from completing
    state: StartState


def check_faults(model: Model, faults: Faults) -> None:
    """Raise ModelError for a fault that names no arm or no unit of `model`."""
    problems = [
        Problem(
            model.path,
            f"--lost-arm {arm}",
            f"{arm!r} is no arm of the robot",
            f"name one of {', '.join(model.robot.arms)}",
        )
        for arm in faults.lost_arms
        if arm not in model.robot.arms
    ]
    problems += [
        Problem(
            model.path,
            f"--stuck {unit}",
            f"{unit!r} is no unit of {model.name}",
            "name a unit of the model's `units`",
        )
        for unit in faults.stuck
        if unit not in model.units
    ]
    if problems:
        raise ModelError(problems)


def _carried_puts(model: Model, plan: Plan, start: StartState) -> dict[Step, Step | None]:
    """Return each take step that picks a part up (R7), with the step that sets it down."""
    graph = build_task_graph(build_facts(model, plan.goals, start))
    try:
        atoms = plan_starts(plan, graph)
    except UnmatchedStep as exc:
        raise PlanFileError(f"the plan does not fit its goals: {exc}") from exc
    moving = [
        twin
        for s in sorted((s for s in plan.steps if s.kind != "move"), key=lambda s: (s.start, s.arm))
        for twin in ((s, s) if s.kind == "hand-over" else (s,))  # its hand and its recv
    ]
    step_of = {atom.arguments[1]: step for atom, step in zip(atoms, moving, strict=True)}
    return {step_of[take]: step_of.get(put) for take, put in graph.carry.items() if take in step_of}


def cut_plan(
    model: Model,
    plan: Plan,
    at: int,
    faults: Faults | None = None,
    start: StartState | None = None,
) -> Cut:
    """Cut `plan` at tick `at`; `plan` began at `start` (by default docs/reference.md,
    The start state)."""
    if plan.replanned_at is not None:
        # its steps from the tick on are not the jobs of its goals alone (the restore
        # work), and an earlier fault would be forgotten: replan the plan it came from
        raise PlanFileError(
            f"the plan was itself replanned at tick {plan.replanned_at}; replan the plan it "
            "continues, from the tick of the new fault, with every fault met so far"
        )
    if at < 0:
        raise ValueError(f"the replan tick {at} is before the plan's start")
    faults = faults or Faults()
    check_faults(model, faults)
    begin = start or default_start(model)
    lost, stuck = set(faults.lost_arms), set(faults.stuck)

    def fails(step: Step) -> bool:
        running = step.end > at
        return running and (step.arm in lost or (step.kind == "act" and step.unit in stuck))

    before = [s for s in plan.steps if s.start < at]
    prefix = [s for s in before if not fails(s)]
    carries = _carried_puts(model, plan, begin)
    state = _replay(model, begin, prefix, at, carries)
    state = StartState(**{**state.__dict__, "lost": frozenset(lost), "stuck": frozenset(stuck)})
    return Cut(at, tuple(prefix), tuple(s for s in before if fails(s)), state)


def state_at(
    model: Model,
    plan: Plan,
    at: int,
    faults: Faults | None = None,
    start: StartState | None = None,
) -> StartState:
    """Return the state of the world at tick `at` of `plan`, with `faults` met there."""
    return cut_plan(model, plan, at, faults, start).state


def _replay(
    model: Model,
    begin: StartState,
    prefix: Sequence[Step],
    at: int,
    carries: dict[Step, Step | None],
) -> StartState:
    """Apply the effects of `prefix` to `begin` in the order the steps end."""
    place = dict(begin.arm_place)
    tool = dict(begin.arm_tool)
    status = dict(begin.status)
    stored = dict(begin.stored_at)
    plugged = set(begin.plugged)
    after = dict(begin.after)
    carrying = dict(begin.carrying)
    kept = set(prefix)
    for step in sorted(prefix, key=lambda s: (s.end, s.start, s.arm)):
        if step.kind == "move":
            place[step.arm] = step.place
        elif step.kind == "release":
            tool[step.arm] = None
        elif step.kind == "acquire":
            tool[step.arm] = step.tool
        elif step.kind == "unplug":
            plugged.discard((step.unit or "", step.place))
        elif step.kind == "plug":
            plugged.add((step.unit or "", step.place))
        elif step.kind == "hand-over":  # from its end the taking arm carries the part
            carrying.pop(step.arm, None)
            carrying[step.to or ""] = step.unit or ""
            place[step.to or ""] = step.place
        else:
            part, action = step.unit or "", step.action or ""
            status[part] = LEAVES_STATUS[action]
            after[part] = action
            if action == "stow":
                stored[part] = model.part(part).actions["stow"].where
            elif action == "unstow":
                stored.pop(part, None)
            if carrying.get(step.arm) == part:
                del carrying[step.arm]  # the put that sets it down
            put = carries.get(step)
            if step in carries and (put is None or put not in kept):
                carrying[step.arm] = part
    under_way = tuple(
        UnderWay(
            arm=s.arm,
            ticks=s.end - at,
            kind=s.kind,
            place=None if s.kind == "move" else s.place,
            part=s.unit,
            action=s.action,
            tool=s.tool if s.kind == "release" else None,
        )
        for s in prefix
        if s.end > at
    ) + tuple(  # a hand-over under way keeps its taking arm busy too
        UnderWay(s.to or "", s.end - at, s.kind, place=s.place, part=s.unit)
        for s in prefix
        if s.end > at and s.kind == "hand-over"
    )
    return StartState(
        arm_place=place,
        arm_tool=tool,
        status=status,
        stored_at={p: w for p, w in stored.items() if status.get(p) == "stowed"},
        plugged=frozenset(plugged),
        after=after,
        carrying=carrying,
        under_way=under_way,
    )

"""Check a replanned timeline: the steps kept before the replan tick, then the continuation.

The checker reads the plan file's `replanned_at`, `faults` and `dropped`
(docs/replan.md) and works out the state at the tick by its own replay of the
steps before it. The whole timeline obeys the rules that compare steps
(R1-R5, R8, R9) and the world's replay (R2, R3, R6, R8) from the original
start; each step before the tick is a job of the goals asked (those done and
those dropped); from the tick on, the continuation does exactly the work left
from the state at the tick (R6 order, R7, R10) and respects the faults.
"""

from __future__ import annotations

from collections.abc import Iterable, Iterator
from dataclasses import replace

from rplanes.check.core import PART_KINDS, Context, Violation, at
from rplanes.check.jobs import Jobs, derive_jobs
from rplanes.check.midwork import midwork
from rplanes.check.rules import carrying, jobs_done, order
from rplanes.check.world import simulate
from rplanes.model import PUTS, TAKES, Model, StartState, UnderWay
from rplanes.plan import Plan, Step


def _carried(jobs: Jobs, prefix: Iterable[Step], at_tick: int) -> dict[str, str]:
    """Return arm -> part for parts picked up before the tick and not yet set down (R7)."""
    done: dict[str, list[Step]] = {}
    for step in sorted(prefix, key=lambda s: (s.start, s.arm)):
        if step.kind == "act" and step.unit:
            done.setdefault(step.unit, []).append(step)
    carried: dict[str, str] = {}
    for part, acts in done.items():
        wanted = jobs.lists.get(part, ())
        i = len(acts) - 1  # the list position of the last act done, when done in order
        if i + 1 >= len(wanted) or [a.action for a in acts] != [j.action for j in wanted[: i + 1]]:
            continue
        take, put = wanted[i], wanted[i + 1]
        if take.action in TAKES and put.action in PUTS and take.segment == put.segment:
            carried[acts[-1].arm] = part
    for step in sorted(prefix, key=lambda s: s.start):  # a hand-over passes the part on (R12)
        if step.kind == "hand-over" and carried.get(step.arm) == step.unit and step.to:
            carried[step.to] = carried.pop(step.arm)
    return carried


def state_at_tick(
    ctx: Context, at_tick: int, lost: frozenset[str], stuck: frozenset[str]
) -> StartState:
    """Return the state at `at_tick` after replaying the steps of `ctx` that start before it."""
    prefix = tuple(s for s in ctx.steps if s.start < at_tick)
    world = simulate(replace(ctx, steps=prefix))
    plugged = set(ctx.start.plugged)
    last: dict[str, str] = dict(ctx.start.after)
    for step in sorted(prefix, key=lambda s: (s.end, s.start, s.arm)):
        if step.kind == "unplug":
            plugged.discard((step.unit or "", step.place))
        elif step.kind == "plug":
            plugged.add((step.unit or "", step.place))
        elif step.kind == "act":
            last[step.unit or ""] = step.action or ""
    running = [s for s in prefix if s.end > at_tick]
    place = {arm: p for arm, p in world.place.items() if p is not None}
    for step in running:
        if step.kind == "move":
            place[step.arm] = step.place  # on its way there
    return StartState(
        arm_place={
            arm: place.get(arm, ctx.start.arm_place.get(arm, "home")) for arm in world.place
        },
        arm_tool=dict(world.held),
        status=dict(world.status),
        stored_at=dict(world.stored_at),
        plugged=frozenset(plugged),
        after=last,
        carrying=_carried(ctx.jobs, prefix, at_tick),
        under_way=tuple(
            UnderWay(
                s.arm,
                s.end - at_tick,
                s.kind,
                None if s.kind == "move" else s.place,
                s.unit,
                s.action,
                s.tool if s.kind == "release" else None,
            )
            for s in running
        )
        + tuple(  # a hand-over under way keeps its taking arm busy too
            UnderWay(s.to or "", s.end - at_tick, s.kind, s.place, s.unit)
            for s in running
            if s.kind == "hand-over"
        ),
        lost=lost,
        stuck=stuck,
    )


def _shift(found: Iterable[Violation], ticks: int) -> Iterator[Violation]:
    for v in found:
        yield v if v.tick is None else replace(v, tick=v.tick + ticks)


def _prefix_jobs(ctx: Context, at_tick: int) -> Iterator[Violation]:
    """Find steps before the tick that are no job of any goal asked (R10)."""
    wanted: dict[tuple[str, str, str], int] = {}
    for part, jobs in ctx.jobs.lists.items():
        for job in jobs:
            key = ("act", part, job.action)
            wanted[key] = wanted.get(key, 0) + 1
    for kind, places in (("unplug", ctx.jobs.unplugs), ("plug", ctx.jobs.plugs)):
        for part, ks in places.items():
            for k in ks:
                wanted[(kind, part, k)] = 1
    done: dict[tuple[str, str, str], int] = {}
    for step in ctx.steps:
        if step.start >= at_tick or step.kind not in PART_KINDS:
            continue
        key = (
            step.kind,
            step.unit or "",
            (step.action if step.kind == "act" else step.place) or "",
        )
        done[key] = done.get(key, 0) + 1
        if done[key] > wanted.get(key, 0):
            yield at("R10", step, "is no job of the goals asked, before the replan tick")


def check_replanned(model: Model, plan: Plan, ctx: Context) -> list[Violation]:
    """Return what breaks the job-based rules of a replanned timeline.

    `ctx` holds the whole timeline, with the jobs of every goal asked (kept and
    dropped) from the original start; the caller checks the rules that compare steps.
    """
    assert plan.replanned_at is not None
    tick = plan.replanned_at
    faults = plan.faults
    found: list[Violation] = []
    for step in ctx.steps:
        if step.start < tick < step.end and step.arm in faults.lost_arms:
            found.append(at("fault", step, f"runs past tick {tick}, when {step.arm} is lost"))
        if step.start < tick < step.end and step.kind == "act" and step.unit in faults.stuck:
            found.append(at("fault", step, f"runs past tick {tick}, when {step.unit} is stuck"))
    found += _prefix_jobs(ctx, tick)
    state = state_at_tick(ctx, tick, frozenset(faults.lost_arms), frozenset(faults.stuck))
    later = tuple(
        replace(s, start=s.start - tick, end=s.end - tick) for s in ctx.steps if s.start >= tick
    )
    jobs = derive_jobs(model, plan.goals, state)
    found += [Violation("plan", None, None, p) for p in jobs.problems]
    rest = Context(model, jobs, state, later)
    found += _shift([*order(rest), *carrying(rest), *jobs_done(rest), *midwork(rest)], tick)
    return found

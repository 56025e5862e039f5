"""The rules that compare steps with each other over time, and with the jobs (R1, R4-R10)."""

from __future__ import annotations

from collections import Counter
from collections.abc import Iterator
from itertools import pairwise

from rplanes.check.core import PART_KINDS, Context, Violation, at, describe, overlapping_pairs
from rplanes.check.jobs import ATTACHED
from rplanes.check.robotics import carried, carry_spans
from rplanes.model import FIX, UNFIX
from rplanes.plan import Step

NOT_TOUCHING = frozenset({"stow", "unstow"})  # done at a storage place, they need no access


def by_arm(ctx: Context, arm: str) -> list[Step]:
    """Return the steps of `arm`, in start order."""
    return [s for s in ctx.steps if arm in s.arms()]


def on_part(ctx: Context, part: str, kind: str | None = None) -> list[Step]:
    """Return the acts, unplugs and plugs on `part` (only of `kind` if given), in start order."""
    kinds = PART_KINDS if kind is None else {kind}
    return [s for s in ctx.steps if s.kind in kinds and s.unit == part]


def one_at_a_time(ctx: Context) -> Iterator[Violation]:
    """Find arms running two primitives at one tick (R1)."""
    for arm in ctx.model.robot.arms:
        for first, second in overlapping_pairs(by_arm(ctx, arm)):
            yield at("R1", second, f"overlaps {describe(first)} on the same arm")


def tool_changes(ctx: Context) -> Iterator[Violation]:
    """Find anything an arm does between a release and the acquire that must follow (R2)."""
    for arm in ctx.model.robot.arms:
        for first, second in pairwise(by_arm(ctx, arm)):
            if first.kind == "release" and second.kind != "acquire":
                yield at("R2", second, f"comes after {describe(first)} before any acquire")


def crowding(ctx: Context) -> Iterator[Violation]:
    """Find two arms running non-move primitives at one place and tick (R4)."""
    working = [s for s in ctx.steps if s.kind != "move"]
    for first, second in overlapping_pairs(working):
        if first.arm != second.arm and first.place == second.place:
            found = f"crowds {second.place} while {first.arm} runs {describe(first)}"
            yield at("R4", second, found)


def one_in_robot(ctx: Context) -> Iterator[Violation]:
    """Find two arms running primitives at one tick, for serial mode."""
    for first, second in overlapping_pairs(ctx.steps):
        if first.arm != second.arm:
            yield at("serial", second, f"overlaps {describe(first)} of {first.arm}")


def free_spans(ctx: Context, part: str) -> list[tuple[int, int | None]]:
    """Return the spans in which `part` is not attached; None is an open end (R5)."""
    attached = ctx.start.status.get(part, ATTACHED if part in ctx.model.units else "") == ATTACHED
    spans: list[tuple[int, int | None]] = []
    since = 0
    for step in on_part(ctx, part, "act"):
        if step.action in UNFIX and attached:
            since, attached = step.end, False  # a take blocks until its end
        elif step.action in FIX and not attached:
            spans.append((since, step.start))  # a put blocks from its start
            attached = True
    if not attached:
        spans.append((since, None))
    return spans


def access(ctx: Context) -> Iterator[Violation]:
    """Find touches of a part while one of its guards is attached (R5)."""
    spans = {name: free_spans(ctx, name) for name in ctx.model.units}
    spans.update({name: free_spans(ctx, name) for name in ctx.model.spares})
    for step in ctx.steps:
        if step.kind not in PART_KINDS or step.action in NOT_TOUCHING:
            continue
        part = step.unit or ""
        for guard in sorted(ctx.jobs.guards.get(part, ())):
            if not any(a <= step.start and (b is None or step.end <= b) for a, b in spans[guard]):
                yield at("R5", step, f"touches {part} while {guard} is attached")


def order(ctx: Context) -> Iterator[Violation]:
    """Find steps on one part that overlap, or acts out of their list's order (R6)."""
    for part in ctx.jobs.lists.keys() | {s.unit for s in ctx.steps if s.unit}:
        for first, second in overlapping_pairs(on_part(ctx, part)):
            yield at("R6", second, f"overlaps {describe(first)} of {first.arm} on {part}")
        acts = on_part(ctx, part, "act")
        done = [s.action for s in acts]
        wanted = [job.action for job in ctx.jobs.lists.get(part, ())]
        if Counter(done) != Counter(wanted) or done == wanted:
            continue  # a different count is R10's to report
        first_wrong = next(i for i, (d, w) in enumerate(zip(done, wanted, strict=True)) if d != w)
        found = f"is out of order: {part} does {', '.join(wanted)}"
        yield at("R6", acts[first_wrong], found)


def carrying(ctx: Context) -> Iterator[Violation]:
    """Find carried parts put down by another arm, or held through anything but moves (R7).

    A hand-over (R12) passes the part on: from its end the taking arm carries it.
    """
    for part, took, puts in carry_spans(ctx):
        yield from _carried(ctx, part, took, puts)


def _carried(ctx: Context, part: str, took: Step, puts: Step) -> Iterator[Violation]:
    yield from carried(ctx, part, took.arm, took.end, puts, took)


def connections(ctx: Context) -> Iterator[Violation]:
    """Find unplugs after their unit is taken and plugs before it is fixed (R8)."""
    for part in ctx.jobs.lists:
        acts = on_part(ctx, part, "act")
        unfix = next((s for s in acts if s.action in UNFIX), None)
        fix = next((s for s in reversed(acts) if s.action in FIX), None)
        for step in on_part(ctx, part, "unplug"):
            if unfix is not None and step.end > unfix.start:
                yield at("R8", step, f"ends after {describe(unfix)} starts")
        for step in on_part(ctx, part, "plug"):
            if fix is not None and step.start < fix.end:
                yield at("R8", step, f"starts before {describe(fix)} ends")


def arms(ctx: Context, first_choice: bool) -> Iterator[Violation]:
    """Find parts worked on by an arm they do not allow (R9), or not their first (first-choice)."""
    for step in ctx.steps:
        if step.kind not in PART_KINDS:
            continue
        allowed = ctx.model.part(step.unit or "").arms
        if step.arm not in allowed:
            yield at("R9", step, f"is by {step.arm}, not one of {', '.join(allowed)}")
        elif first_choice and step.arm != allowed[0]:
            yield at("first-choice", step, f"is by {step.arm}, not the first choice {allowed[0]}")


def _job_key(step: Step) -> tuple[str, str, str]:
    last = step.action if step.kind == "act" else step.place
    return (step.kind, step.unit or "", last or "")


def _job_name(key: tuple[str, str, str]) -> str:
    kind, part, last = key
    return f"{last} {part}" if kind == "act" else f"{kind} {part} at {last}"


def jobs_done(ctx: Context) -> Iterator[Violation]:
    """Find jobs not done, done twice, or not asked for (R10)."""
    wanted: Counter[tuple[str, str, str]] = Counter()
    for part, jobs in ctx.jobs.lists.items():
        wanted.update(("act", part, job.action) for job in jobs)
    for kind, places in (("unplug", ctx.jobs.unplugs), ("plug", ctx.jobs.plugs)):
        for part, ks in places.items():
            wanted.update((kind, part, k) for k in ks)
    done: Counter[tuple[str, str, str]] = Counter()
    for step in ctx.steps:
        if step.kind not in PART_KINDS:
            continue
        key = _job_key(step)
        done[key] += 1
        if done[key] > wanted[key]:
            why = "is done more than once" if wanted[key] else "is no job of the goals"
            yield at("R10", step, why)
    for key in sorted(wanted):
        if done[key] < wanted[key]:
            yield Violation("R10", None, None, f"{_job_name(key)} is never done")

"""The rules of real jobs: a move's length from its sites (R11) and hand-overs (R12).

A move lasts what the sites of where its arm comes from and where it goes
say (docs/reference.md, Sites and travel). A hand-over passes a carried part
from the step's `arm` to its `to`, both at its place and busy for its length;
the taking arm may act on the part and already holds the tool of the put that
follows, which it then does (R7 as rplanes.check.rules.carrying reads it).
"""

from __future__ import annotations

from collections.abc import Iterator
from itertools import pairwise

from rplanes.check.core import Context, Violation, at, describe
from rplanes.model import HOME, PUTS, TAKES
from rplanes.plan import Step

__all__ = ["CarrySpan", "carry_spans", "hand_overs", "held_at", "travel"]

CarrySpan = tuple[str, Step, Step]  # the part, its take and its put


def travel(ctx: Context) -> Iterator[Violation]:
    """Find moves that last other than the sites of their two ends say (R11)."""
    for arm in ctx.model.robot.arms:
        place = ctx.start.arm_place.get(arm, HOME)
        for step in (s for s in ctx.steps if arm in s.arms()):
            if step.kind == "move":
                ticks = ctx.model.move_ticks(place, step.place)
                span = step.end - step.start
                if span != ticks:
                    found = f"lasts {span} tick{'s' * (span != 1)}, but a move from {place} "
                    found += f"to {step.place} lasts {ticks}"
                    yield at("R11", step, found)
            place = step.place


def _acts(ctx: Context, part: str) -> list[Step]:
    return [s for s in ctx.steps if s.kind == "act" and s.unit == part]


def _occurrence(acts: list[Step], action: str, n: int) -> Step | None:
    matching = [s for s in acts if s.action == action]
    return matching[n] if n < len(matching) else None


def carry_spans(ctx: Context) -> Iterator[CarrySpan]:
    """Yield each take that a put of its own list follows, with that put (R7)."""
    for part, jobs in ctx.jobs.lists.items():
        acts = _acts(ctx, part)
        nth = [sum(1 for j in jobs[:i] if j.action == job.action) for i, job in enumerate(jobs)]
        for i, (take, put) in enumerate(pairwise(jobs)):
            if take.action not in TAKES or put.action not in PUTS or take.segment != put.segment:
                continue
            took = _occurrence(acts, take.action, nth[i])
            puts = _occurrence(acts, put.action, nth[i + 1])
            if took is not None and puts is not None:  # a missing act is R10's to report
                yield part, took, puts


def passes_of(ctx: Context, part: str, since: int, puts: Step) -> list[Step]:
    """Return the hand-overs of `part` from tick `since` (its take's end) to its put."""
    return [
        s
        for s in ctx.steps
        if s.kind == "hand-over" and s.unit == part and since <= s.start and s.end <= puts.start
    ]


def carried(
    ctx: Context, part: str, carrier: str, since: int, puts: Step, took: Step | None = None
) -> Iterator[Violation]:
    """Find breaks of R7 and R12 while `part` is carried from tick `since` to its put,
    by `carrier` first and, after each hand-over, by the arm that took it."""
    passes = passes_of(ctx, part, since, puts)
    spans = []
    for step in passes:
        if step.arm != carrier:
            yield at("R12", step, f"hands over {part}, which {carrier} carries")
        spans.append((carrier, since, step.start))
        carrier, since = step.to or "", step.end
    spans.append((carrier, since, puts.start))
    if puts.arm != carrier:
        yield at("R7", puts, f"puts down {part}, which {carrier} carries")
    for arm, begin, end in spans:
        for step in (s for s in ctx.steps if arm in s.arms()):
            busy = step.kind != "move" and step not in (took, puts) and step not in passes
            if busy and step.start < end and step.end > begin:
                yield at("R7", step, f"runs while the arm carries {part}")


def start_carries(ctx: Context) -> Iterator[tuple[str, str, Step]]:
    """Yield each part an arm carries at the start, with that arm and its first act (the put)."""
    for arm, part in sorted(ctx.start.carrying.items()):
        acts = _acts(ctx, part)
        if acts:  # the put that is never done is R10's to report
            yield arm, part, acts[0]


def held_at(ctx: Context, arm: str, tick: int) -> str | None:
    """Return the tool `arm` holds at `tick`, from its tool changes that ended by then."""
    held = ctx.start.arm_tool.get(arm, ctx.model.robot.bare.get(arm))
    for step in ctx.steps:
        if step.arm == arm and step.end <= tick and step.kind in ("release", "acquire"):
            held = step.tool if step.kind == "acquire" else None
    return held


def hand_overs(ctx: Context, first_choice: bool) -> Iterator[Violation]:
    """Find hand-overs the robot, the mode or the part does not allow (R12)."""
    steps = [s for s in ctx.steps if s.kind == "hand-over"]
    if not steps:
        return
    inside: dict[Step, Step] = {}  # hand-over -> the put it leads to
    for part, took, puts in carry_spans(ctx):
        for step in passes_of(ctx, part, took.end, puts):
            inside[step] = puts
    for _, part, puts in start_carries(ctx):
        for step in passes_of(ctx, part, 0, puts):
            inside[step] = puts
    for step in steps:
        part = step.unit or ""
        taker = step.to or ""
        if not ctx.model.robot.hand_over:
            yield at("R12", step, "hands over, but the robot does not (robot.hand-over is false)")
        if first_choice:
            yield at("first-choice", step, "hands over, which first-choice mode does not allow")
        if taker not in ctx.model.part(part).arms:
            found = f"hands {part} to {taker}, not one of {', '.join(ctx.model.part(part).arms)}"
            yield at("R12", step, found)
        put = inside.get(step)
        if put is None:
            yield at("R12", step, f"hands over {part}, which no arm carries then")
            continue
        tool = ctx.tool_for(part, taker, put.action)
        held = held_at(ctx, taker, step.start)
        if held != tool:
            found = f"hands {part} to {taker}, which holds {held or 'nothing'}, "
            found += f"not the {tool} that {describe(put)} needs"
            yield at("R12", step, found)

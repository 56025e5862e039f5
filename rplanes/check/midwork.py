"""The rules a plan from a mid-work start obeys besides R1-R10 (docs/replan.md).

A lost arm does nothing; no act happens on a stuck unit; a part an arm
carries at the start is set down by that arm, which meanwhile only moves
(R7); a primitive under way at the start keeps its arm, its place, its part
and the tool it puts back busy until it ends (R1, R4, R6, R2), and a take
under way keeps what its unit guards out of reach until then (R5).
"""

from __future__ import annotations

from collections.abc import Iterator

from rplanes.check.core import PART_KINDS, Context, Violation, at
from rplanes.check.robotics import carried, start_carries
from rplanes.check.rules import NOT_TOUCHING
from rplanes.model import UNFIX, UnderWay


def faults(ctx: Context) -> Iterator[Violation]:
    """Find steps of lost arms and acts on stuck units."""
    for step in ctx.steps:
        if step.arm in ctx.start.lost:
            yield at("fault", step, f"is by {step.arm}, which is lost")
        if step.kind == "act" and step.unit in ctx.start.stuck:
            yield at("fault", step, f"acts on {step.unit}, which is stuck")


def carried_at_start(ctx: Context) -> Iterator[Violation]:
    """Find parts carried at the start that another arm sets down, or held through work (R7)."""
    for arm, part, put in start_carries(ctx):
        yield from carried(ctx, part, arm, 0, put)


def _under_way(ctx: Context, way: UnderWay) -> Iterator[Violation]:
    early = [s for s in ctx.steps if s.start < way.ticks]
    doing = f"{way.kind} of {way.arm} under way until tick {way.ticks}"
    for step in early:
        if step.arm == way.arm:
            yield at("R1", step, f"starts during the {doing}")
        elif way.place is not None and step.kind != "move" and step.place == way.place:
            yield at("R4", step, f"crowds {way.place} during the {doing}")
        if way.part is not None and step.kind in PART_KINDS and step.unit == way.part:
            yield at("R6", step, f"works on {way.part} during the {doing}")
        if way.kind == "release" and step.kind == "acquire" and step.tool == way.tool:
            yield at("R2", step, f"acquires {way.tool} before the {doing} puts it back")
        touches = step.kind in PART_KINDS and step.action not in NOT_TOUCHING
        guarded = way.part in ctx.jobs.guards.get(step.unit or "", ())
        if touches and guarded and way.action in UNFIX:
            yield at("R5", step, f"touches {step.unit} while the {doing} still holds it")


def under_way(ctx: Context) -> Iterator[Violation]:
    """Find steps that start before a primitive under way at the start lets them."""
    for way in ctx.start.under_way:
        yield from _under_way(ctx, way)


def midwork(ctx: Context) -> Iterator[Violation]:
    """Find every break of the rules of a mid-work start."""
    yield from faults(ctx)
    yield from carried_at_start(ctx)
    yield from under_way(ctx)

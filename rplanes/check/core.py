"""The pieces every part of the plan checker shares: a violation, and what it checks against."""

from __future__ import annotations

from collections.abc import Iterator, Sequence
from dataclasses import dataclass

from rplanes.check.jobs import Jobs
from rplanes.model import BARE, Model, StartState
from rplanes.plan import Step

# The order violations of one tick are listed in.
RULES: tuple[str, ...] = ("plan", "R1", "R2", "R3", "R4", "R5", "R6", "R7", "R8", "R9", "R10")
RULES += ("R11", "R12", "R13", "R14", "serial", "first-choice", "fault")
PART_KINDS = frozenset({"act", "unplug", "plug"})  # the primitives that work on a part


@dataclass(frozen=True)
class Violation:
    """One broken rule: which, when, on which arm, and what happened."""

    rule: str  # "R1".."R10", "serial", "first-choice", "fault" (docs/replan.md), or "plan"
    tick: int | None
    arm: str | None
    message: str

    def __str__(self) -> str:
        where = self.rule
        if self.tick is not None:
            where += f" tick {self.tick}"
        if self.arm is not None:
            where += f" {self.arm}"
        return f"{where}: {self.message}"

    def sort_key(self) -> tuple[bool, int, int, str, str]:
        """Return the key that orders violations by tick, the plan-wide ones last."""
        rank = RULES.index(self.rule) if self.rule in RULES else len(RULES)
        tick = -1 if self.tick is None else self.tick
        return (self.tick is None, tick, rank, self.arm or "", self.message)


@dataclass(frozen=True)
class Context:
    """What the rules check a plan against; `steps` holds only the well-formed steps."""

    model: Model
    jobs: Jobs
    start: StartState
    steps: tuple[Step, ...]  # sorted by start, then arm

    def tool_for(self, part: str, arm: str, action: str | None = None) -> str:
        """Return the tool `arm` must hold for `action` on `part` (None: an unplug or plug; R2)."""
        tool = self.model.part(part).tool_for(action)
        return self.model.robot.bare.get(arm, BARE) if tool == BARE else tool


def describe(step: Step) -> str:
    """Return the step's own text, or a stand-in when the plan has none."""
    if step.text:
        return step.text
    what = step.unit or step.tool or step.place or ""
    return f"({step.kind.upper()} {what.upper()})"


def at(rule: str, step: Step, message: str) -> Violation:
    """Return a violation of `rule` by `step`, at its start tick."""
    return Violation(rule, step.start, step.arm, f"{describe(step)} {message}")


def overlap(a: Step, b: Step) -> bool:
    """Say whether two steps share a tick."""
    return a.start < b.end and b.start < a.end


def overlapping_pairs(steps: Sequence[Step]) -> Iterator[tuple[Step, Step]]:
    """Yield every pair of steps that share a tick; `steps` must be sorted by start."""
    for i, first in enumerate(steps):
        for second in steps[i + 1 :]:
            if second.start >= first.end:
                break
            yield first, second

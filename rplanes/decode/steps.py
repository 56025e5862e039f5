"""Turn a job, move or tool change on an arm into its plan `Step`, printed as Figure 9 does.

`step_of` is the one place that builds a step: the quick plans, the decoder and
the PDDL plan reader all call it, so their plans print alike.
"""

from __future__ import annotations

from dataclasses import dataclass

from rplanes.ground.tasks import Job
from rplanes.model import FIX, TAKES
from rplanes.plan import Step

__all__ = ["HandOver", "Move", "ToolChange", "step_of"]

TO_ACTIONS = FIX | {"adjust-in", "adjust-out"}


@dataclass(frozen=True)
class Move:
    """An arm's move to `place`."""

    place: str


@dataclass(frozen=True)
class ToolChange:
    """A release (putting a tool back) or an acquire of `tool` at the tool rack `rack`."""

    kind: str  # "release" or "acquire"
    tool: str
    rack: str


@dataclass(frozen=True)
class HandOver:
    """A hand-over of `part` at `place` to the arm `to` (R12)."""

    part: str
    place: str
    to: str


def step_of(what: Job | Move | ToolChange | HandOver, arm: str, start: int, end: int) -> Step:
    """Return the step of `what` on `arm` over the ticks [start, end), with its text."""
    if isinstance(what, HandOver):
        text = f"(HAND-OVER {_up(what.part)} FROM {_up(arm)} TO {_up(what.to)})"
        return Step(start, end, arm, "hand-over", what.place, text, unit=what.part, to=what.to)
    if isinstance(what, Move):
        return Step(start, end, arm, "move", what.place, _move_text(arm, what.place))
    if isinstance(what, ToolChange):
        if what.kind not in ("release", "acquire"):
            raise ValueError(f"a tool change is a release or an acquire, not {what.kind!r}")
        text = _release_text(what.tool) if what.kind == "release" else _acquire_text(what.tool)
        return Step(start, end, arm, what.kind, what.rack, text, tool=what.tool)
    if what.kind == "act":
        if what.action is None or what.where is None:
            raise ValueError(f"the act {what.term} has no abstract action or location")
        text = _act_text(what.verb, what.part, what.action, what.where)
        return Step(
            start, end, arm, "act", what.place, text,
            unit=what.part, action=what.action, verb=what.verb,
            tool=what.tools.get(arm) if what.own_tool else None,
        )  # fmt: skip
    text = _wire_text(what.verb, what.part)
    return Step(start, end, arm, what.kind, what.place, text, unit=what.part, verb=what.verb)


def _up(name: str) -> str:
    return name.upper()


def _move_text(arm: str, place: str) -> str:
    """Return `(MOVE ARM TO PLACE)`."""
    return f"(MOVE {_up(arm)} TO {_up(place)})"


def _release_text(tool: str) -> str:
    """Return the seed's `(REPLACE TOOL)`: putting a tool back in the rack."""
    return f"(REPLACE {_up(tool)})"


def _acquire_text(tool: str) -> str:
    """Return `(ACQUIRE TOOL)`."""
    return f"(ACQUIRE {_up(tool)})"


def _act_text(verb: str, part: str, action: str, where: str) -> str:
    """Return an act: `(VERB PART)` for takes, `... IN WHERE` for stow, `... TO WHERE` for fixes."""
    if action == "stow":
        return f"({_up(verb)} {_up(part)} IN {_up(where)})"
    if action in TO_ACTIONS and action not in TAKES:
        return f"({_up(verb)} {_up(part)} TO {_up(where)})"
    return f"({_up(verb)} {_up(part)})"


def _wire_text(verb: str, part: str) -> str:
    """Return an unplug or plug: `(UNPLUG CABLE)`."""
    return f"({_up(verb)} {_up(part)})"

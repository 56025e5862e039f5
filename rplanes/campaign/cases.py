"""The cases of a fault campaign: one single fault at one tick of a plan.

At each tick T of the plan (every K-th with `every`), from 0 to the last tick
before the makespan, the faults are: each arm of the robot lost, and each unit
the plan still acts on from T (an act that runs past T) stuck. A stuck unit
blocks acts only (docs/replan.md, Faults), so a unit the plan only unplugs or
plugs from T on is no case: stuck, it changes nothing. A spare is no unit of
the model, so it is never stuck.

Each case carries the model file's text and the plan as JSON, so that a worker
on any machine needs nothing else, and has a stable id: a hash of the model
text, the plan, the tick, the fault and the options.
"""

from __future__ import annotations

import hashlib
import json
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

from rplanes.model import Faults, Model
from rplanes.plan import Plan

LOST_ARM, STUCK = "lost-arm", "stuck"
FAULT_KINDS = (LOST_ARM, STUCK)
# Seconds per replan by default: the laser station's replans are proven in a few
# seconds; a limit keeps one hard case from holding the campaign up.
TIME_LIMIT = 30.0


@dataclass(frozen=True)
class CaseOptions:
    """How every replan of a campaign is solved and checked."""

    time_limit: float | None = TIME_LIMIT  # seconds per replan
    serial: bool = False
    first_choice: bool = False

    def to_json(self) -> dict[str, Any]:
        return {
            "time-limit": self.time_limit,
            "serial": self.serial,
            "first-choice": self.first_choice,
        }


@dataclass(frozen=True)
class Case:
    """One fault at one tick, with what a worker needs to replan and check it."""

    id: str
    tick: int
    kind: str  # LOST_ARM or STUCK
    subject: str  # the arm lost, or the unit stuck
    model: str  # the model path as given
    text: str  # the model file's content
    plan: str  # the plan, as the JSON of a plan file
    options: CaseOptions

    def faults(self) -> Faults:
        if self.kind == LOST_ARM:
            return Faults(lost_arms=(self.subject,))
        return Faults(stuck=(self.subject,))


def plan_text(plan: Plan) -> str:
    """Return the plan as canonical JSON (what the ids hash, what the workers read)."""
    return json.dumps(plan.to_json(), sort_keys=True, ensure_ascii=False, separators=(",", ":"))


def case_id(text: str, plan: str, tick: int, kind: str, subject: str, options: CaseOptions) -> str:
    """Return the stable id of a case: 16 hex digits of a SHA-256 (not the model's path)."""
    payload = {
        "model": hashlib.sha256(text.encode("utf-8")).hexdigest(),
        "plan": hashlib.sha256(plan.encode("utf-8")).hexdigest(),
        "tick": tick,
        "fault": [kind, subject],
        "options": options.to_json(),
    }
    blob = json.dumps(payload, sort_keys=True).encode("utf-8")
    return hashlib.sha256(blob).hexdigest()[:16]


def campaign_ticks(plan: Plan, every: int = 1) -> list[int]:
    """Return the ticks faults happen at: 0, every, 2 every, ... before the makespan."""
    return list(range(0, plan.makespan, every))


def stuck_units(model: Model, plan: Plan, tick: int) -> list[str]:
    """Return the units the plan acts on from `tick` (an act that ends after it), by name.

    Spares are not among them: a fault names a unit of the model's `units`.
    """
    acted = {s.unit for s in plan.steps if s.kind == "act" and s.unit and s.end > tick}
    return sorted(u for u in acted if u in model.units)


def faults_at(model: Model, plan: Plan, tick: int, kinds: Sequence[str]) -> list[tuple[str, str]]:
    """Return the (kind, subject) faults of `kinds` at `tick`: arms in the model's order."""
    out: list[tuple[str, str]] = []
    if LOST_ARM in kinds:
        out += [(LOST_ARM, arm) for arm in model.robot.arms]
    if STUCK in kinds:
        out += [(STUCK, unit) for unit in stuck_units(model, plan, tick)]
    return out


def campaign_cases(
    model: Model,
    text: str,
    path: str,
    plan: Plan,
    every: int = 1,
    kinds: Sequence[str] = FAULT_KINDS,
    options: CaseOptions | None = None,
) -> list[Case]:
    """Return every case of the campaign, by tick, then kind, then subject."""
    options = options or CaseOptions()
    body = plan_text(plan)
    return [
        Case(
            case_id(text, body, t, kind, subject, options),
            t,
            kind,
            subject,
            path,
            text,
            body,
            options,
        )
        for t in campaign_ticks(plan, every)
        for kind, subject in faults_at(model, plan, t, kinds)
    ]

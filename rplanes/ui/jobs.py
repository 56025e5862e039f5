"""Plan jobs: one solve in a thread, its progress, its result, and a stop button.

A job starts in state `running` (or `conflict` at once when the goals fail the
goal checks) and ends in `done` (a plan: optimal, or the best one found before
its time limit or a stop), `conflict` (the goals conflict with the model, or no
plan exists) or `failed` (an error rplanes did not expect; the page shows it,
the server goes on).
"""

from __future__ import annotations

import sys
import threading
import time
import traceback
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any

from rplanes import plan as solve_plan
from rplanes.check.checker import check_plan
from rplanes.errors import ModelError, NoPlanError, RplanesError
from rplanes.explain.conflicts import UndecidedError, conflicts, why
from rplanes.load.validate import dismantle_set, resolve_goals
from rplanes.model import Faults, Goal, Model
from rplanes.plan import Plan, gap_ratio
from rplanes.render.gantt import gantt_svg
from rplanes.render.graph import structure_svg
from rplanes.render.text import makespan_line, plan_arms
from rplanes.replan.core import replan
from rplanes.search.solve import SolveOptions, SolveResult
from rplanes.ui.menus import problem_json

RUNNING, DONE, CONFLICT, FAILED = "running", "done", "conflict", "failed"
# matplotlib's rc_context (render.pictures) sets global parameters: draw one picture at a time
PICTURES = threading.Lock()
EXPLAIN_SECONDS = 60.0  # how long explain may look for the conflict when the solve had no limit


def gantt_picture(plan: Plan, arms: Sequence[str]) -> str:
    """Return the plan's Gantt chart (SVG), drawn under the pictures lock."""
    with PICTURES:
        return gantt_svg(plan, arms)


def structure_picture(model: Model, targets: Sequence[str] = ()) -> str:
    """Return the model's comes-before graph (SVG) with the targets' dismantle set marked."""
    with PICTURES:
        return structure_svg(model, targets)


def goal_json(goal: Goal) -> dict[str, Any]:
    """Return a goal as the plan file writes it."""
    return {"script": goal.script, "target": goal.target, "replacement": goal.replacement}


def arm_lists(plan: Plan, arms: Sequence[str]) -> list[dict[str, Any]]:
    """Return the primitives of each arm in start order, as the page lists them."""
    return [
        {
            "arm": arm,
            "steps": [
                {"start": s.start, "end": s.end, "kind": s.kind, "text": s.text or s.kind}
                for s in plan.steps
                if arm in s.arms()  # a hand-over is in both arms' lists
            ],
        }
        for arm in plan_arms(plan, arms)
    ]


@dataclass
class Job:
    """One plan request: its goals, its thread's progress and its outcome."""

    id: str
    model_id: str
    model: Model
    goals: list[Goal]
    options: SolveOptions
    stop: threading.Event = field(default_factory=threading.Event)
    state: str = RUNNING
    progress: list[str] = field(default_factory=list)
    began: float = field(default_factory=time.monotonic)
    ended: float | None = None
    outcome: dict[str, Any] = field(default_factory=dict)
    plan_text: str | None = None
    lock: threading.Lock = field(default_factory=threading.Lock)
    # a replan job: the plan under way, the tick and the faults (docs/replan.md)
    replan_of: tuple[Plan, int, Faults] | None = None

    def say(self, message: str) -> None:
        """Record one progress line (the solver's `progress` callback)."""
        with self.lock:
            self.progress.append(message)

    def finish(self, state: str, outcome: dict[str, Any], plan_text: str | None = None) -> None:
        """End the job in `state` with what the page shows."""
        with self.lock:
            self.state, self.outcome, self.plan_text = state, outcome, plan_text
            self.ended = time.monotonic()

    def view(self) -> dict[str, Any]:
        """Return the job as the page polls it."""
        with self.lock:
            end = self.ended if self.ended is not None else time.monotonic()
            return {
                "id": self.id,
                "model": self.model_id,
                "state": self.state,
                "goals": [goal_json(g) for g in self.goals],
                "progress": list(self.progress),
                "seconds": round(end - self.began, 2),
                "stop_requested": self.stop.is_set(),
                **self.outcome,
            }

    def check_goals(self) -> bool:
        """Resolve the goals against the model; on a conflict end the job and return False."""
        try:
            self.goals = resolve_goals(self.model, self.goals)
        except ModelError as error:
            self.finish(
                CONFLICT,
                {"kind": "goals", "problems": [problem_json(p) for p in error.problems]},
            )
            return False
        return True

    def run(self) -> None:
        """Solve (in the job's thread) and record the outcome; never raises."""
        try:
            if self.replan_of is not None:
                base, at, faults = self.replan_of
                result = replan(self.model, base, at, faults, self.options, self.say, self.stop)
            else:
                result = solve_plan(self.model, self.goals, self.options, self.say, self.stop)
        except ModelError as error:
            problems = [problem_json(p) for p in error.problems]
            self.finish(CONFLICT, {"kind": "goals", "problems": problems})
        except NoPlanError as error:
            self.finish(CONFLICT, self.no_plan(error))
        except RplanesError as error:
            self.finish(FAILED, {"error": str(error)})
        except Exception as error:  # a bug: show it on the page, keep the server up
            traceback.print_exc(file=sys.stderr)
            self.finish(FAILED, {"error": f"internal error: {type(error).__name__}: {error}"})
        else:
            self.done(result)

    def no_plan(self, error: NoPlanError) -> dict[str, Any]:
        """Return why there is no plan, with the conflicting statements `explain` finds."""
        outcome: dict[str, Any] = {
            "kind": "no-plan",
            "reason": error.reason,
            "proven": error.proven,
            "stopped": self.stop.is_set(),
            "conflicts": None,
        }
        if self.stop.is_set() or self.replan_of is not None:
            # stopped before any plan, or a replan (its reason names the fault): no model
            # statement to explain
            return outcome
        limit = self.options.time_limit or EXPLAIN_SECONDS
        self.say(f"no plan: looking for the conflicting statements (at most {limit:g} s)")
        try:
            found = conflicts(
                self.model,
                self.goals,
                time_limit=limit,
                first_choice=self.options.first_choice,
                serial=self.options.serial,
            )
        except UndecidedError as undecided:
            outcome["conflicts_error"] = str(undecided)
        except Exception as failure:  # explain is a help, never the reason the page fails
            traceback.print_exc(file=sys.stderr)
            outcome["conflicts_error"] = f"{type(failure).__name__}: {failure}"
        else:
            outcome["conflicts"] = [{"text": c.text, "kind": c.kind} for c in found]
        return outcome

    def done(self, result: SolveResult) -> None:
        """Record a plan and everything the page draws from it."""
        plan = result.plan
        model = self.model
        if self.replan_of is not None:  # the goals the timeline achieves
            self.goals = list(plan.goals)
        targets = [g.target for g in self.goals]
        stopped = result.stopped or (self.stop.is_set() and not plan.optimal)
        reason = result.reason  # the solver's own: it names the stop or the time limit
        outcome: dict[str, Any] = {
            "status": result.status.value,
            "optimal": plan.optimal,
            "stopped": stopped,
            "makespan": plan.makespan,
            "lower_bound": result.lower_bound,
            "ratio": gap_ratio(plan.makespan, result.lower_bound),
            "quick_makespan": result.quick_makespan,
            "makespan_line": makespan_line(plan, result.lower_bound),
            "reason": reason,
            "steps": len(plan.steps),
            "goals": [goal_json(g) for g in self.goals],
            "dismantle": {t: dismantle_set(model, t) for t in targets},
            "arms": arm_lists(plan, model.robot.arms),
            "violations": [str(v) for v in check_plan(model, plan)],
            "gantt_svg": gantt_picture(plan, model.robot.arms),
            "replanned_at": plan.replanned_at,
            "dropped": [{**goal_json(d.goal), "reason": d.reason} for d in plan.dropped],
            "structure_svg": structure_picture(model, targets),
            "why": None,
        }
        try:
            outcome["why"] = why(model, self.goals)
        except RplanesError as failure:  # the goals are resolved: this is not expected
            outcome["why_error"] = str(failure)
        self.finish(DONE, outcome, plan.dumps())


def start(job: Job) -> None:
    """Check the job's goals, then solve them in a daemon thread unless they conflict."""
    if job.replan_of is not None or job.check_goals():
        threading.Thread(target=job.run, name=f"rplanes-job-{job.id}", daemon=True).start()

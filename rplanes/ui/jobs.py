"""Plan jobs: one solve in a thread, its progress, its result, and a stop button.

A job is `running`, then `done` with an outcome (rplanes.outcome,
docs/reference.md): optimal, feasible or stopped with a plan; infeasible or
no-plan with the reason and the conflicting statements `explain` finds;
bad-input with the goal checks' problems (at once, before any solve); or
internal-error (an error rplanes did not expect, or a plan that broke a rule:
the page shows it, the server goes on).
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
from rplanes.outcome import Outcome, plan_outcome
from rplanes.plan import Plan, gap_ratio
from rplanes.render.gantt import gantt_svg
from rplanes.render.graph import structure_svg
from rplanes.render.text import makespan_line, plan_arms
from rplanes.replan.core import replan
from rplanes.search.solve import SolveOptions, SolveResult
from rplanes.ui.menus import problem_json

RUNNING, DONE = "running", "done"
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
    outcome: Outcome | None = None  # how it ended; None while it runs
    progress: list[str] = field(default_factory=list)
    began: float = field(default_factory=time.monotonic)
    ended: float | None = None
    shown: dict[str, Any] = field(default_factory=dict)  # what the page shows of the end
    plan_text: str | None = None
    lock: threading.Lock = field(default_factory=threading.Lock)
    # a replan job: the plan under way, the tick and the faults (docs/replan.md)
    replan_of: tuple[Plan, int, Faults] | None = None

    def say(self, message: str) -> None:
        """Record one progress line (the solver's `progress` callback)."""
        with self.lock:
            self.progress.append(message)

    def finish(self, outcome: Outcome, shown: dict[str, Any], plan_text: str | None = None) -> None:
        """End the job with its outcome and what the page shows."""
        with self.lock:
            self.state, self.outcome, self.shown, self.plan_text = DONE, outcome, shown, plan_text
            self.ended = time.monotonic()

    def view(self) -> dict[str, Any]:
        """Return the job as the page polls it."""
        with self.lock:
            end = self.ended if self.ended is not None else time.monotonic()
            return {
                "id": self.id,
                "model": self.model_id,
                "state": self.state,
                "outcome": None if self.outcome is None else self.outcome.value,
                "goals": [goal_json(g) for g in self.goals],
                "progress": list(self.progress),
                "seconds": round(end - self.began, 2),
                "stop_requested": self.stop.is_set(),
                **self.shown,
            }

    def check_goals(self) -> bool:
        """Resolve the goals against the model; on a conflict end the job and return False."""
        try:
            self.goals = resolve_goals(self.model, self.goals)
        except ModelError as error:
            self.finish(Outcome.BAD_INPUT, {"problems": [problem_json(p) for p in error.problems]})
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
            self.finish(Outcome.BAD_INPUT, {"problems": problems})
        except NoPlanError as error:
            self.finish(error.outcome, self.no_plan(error))
        except RplanesError as error:  # bad input, or an internal error rplanes caught
            self.finish(error.outcome, {"error": str(error)})
        except Exception as error:  # a bug: show it on the page, keep the server up
            traceback.print_exc(file=sys.stderr)
            message = f"internal error: {type(error).__name__}: {error}"
            self.finish(Outcome.INTERNAL_ERROR, {"error": message})
        else:
            self.done(result)

    def no_plan(self, error: NoPlanError) -> dict[str, Any]:
        """Return why there is no plan, with the conflicting statements `explain` finds."""
        shown: dict[str, Any] = {
            "reason": error.reason,
            "stopped": self.stop.is_set(),
            "conflicts": None,
        }
        if self.stop.is_set() or self.replan_of is not None:
            # stopped before any plan, or a replan (its reason names the fault): no model
            # statement to explain
            return shown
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
            shown["conflicts_error"] = str(undecided)
        except Exception as failure:  # explain is a help, never the reason the page fails
            traceback.print_exc(file=sys.stderr)
            shown["conflicts_error"] = f"{type(failure).__name__}: {failure}"
        else:
            shown["conflicts"] = [{"text": c.text, "kind": c.kind} for c in found]
        return shown

    def done(self, result: SolveResult) -> None:
        """Record a plan and everything the page draws from it."""
        plan = result.plan
        model = self.model
        if self.replan_of is not None:  # the goals the timeline achieves
            self.goals = list(plan.goals)
        targets = [g.target for g in self.goals]
        stopped = result.stopped or (self.stop.is_set() and not plan.optimal)
        reason = result.reason  # the solver's own: it names the stop or the time limit
        violations = [str(v) for v in check_plan(model, plan)]
        shown: dict[str, Any] = {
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
            "violations": violations,
            "gantt_svg": gantt_picture(plan, model.robot.arms),
            "replanned_at": plan.replanned_at,
            "dropped": [{**goal_json(d.goal), "reason": d.reason} for d in plan.dropped],
            "structure_svg": structure_picture(model, targets),
            "why": None,
        }
        try:
            shown["why"] = why(model, self.goals)
        except RplanesError as failure:  # the goals are resolved: this is not expected
            shown["why_error"] = str(failure)
        # a plan that breaks a rule is the solver's defect: shown, with its violations
        ended = Outcome.INTERNAL_ERROR if violations else plan_outcome(plan.optimal, stopped)
        self.finish(ended, shown, plan.dumps())


def start(job: Job) -> None:
    """Check the job's goals, then solve them in a daemon thread unless they conflict."""
    if job.replan_of is not None or job.check_goals():
        threading.Thread(target=job.run, name=f"rplanes-job-{job.id}", daemon=True).start()

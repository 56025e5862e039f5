"""Replan and check each case of a fault campaign; stream the outcomes into JSON Lines.

One line per case, written as it finishes (rplanes.parallel: resumable,
locally or on Dask, exactly as `rplanes batch`)::

    {"id": "9c41...", "status": "restored", "tick": 12, "fault": "stuck", "subject": "door1",
     "object": "laser-station", "goals": ["swap door1 new-door"], "plan_makespan": 22,
     "kept": [], "dropped": [{"goal": "swap door1 new-door", "reason": "..."}],
     "makespan": 16, "delay": -6, "proven": true, "valid": true, "reason": null, "error": null}

`status` is the outcome: `kept` (every goal still done, `delay` ticks later than
the plan), `restored` (some goals dropped, the object put back in a safe
state), `no-safe-end` (proven: no way back; `reason` says why in the model's
words), `unknown` (no timeline found within the time limit, not proven
impossible), or `error` (the worker failed; done again by the next run). A timeline
the checker rejects (here, or already at the replan's own gate) is a bug of
rplanes: `valid` is false and `error` names the rules broken. The
line holds no times and no steps: a replan proven optimal has one makespan
however fast the machine, so the same campaign gives the same lines locally
and on a cluster (`proven` says which lines that holds for). `valid` is the
checker's verdict on the timeline, replayed from the model's start.
"""

from __future__ import annotations

import functools
import json
import traceback
from collections.abc import Callable, Sequence
from typing import Any

from rplanes.campaign.cases import Case
from rplanes.check.checker import check_plan, format_violations
from rplanes.check.gate import InvalidPlanError
from rplanes.errors import NoPlanError
from rplanes.explain.words import goal_words
from rplanes.load.loader import model_from_text
from rplanes.model import Model
from rplanes.parallel.results import Record
from rplanes.parallel.streams import Ran, Runner, run_into
from rplanes.plan import Plan, plan_from_json
from rplanes.replan.core import replan
from rplanes.search.options import SolveOptions

KEPT, RESTORED, NO_SAFE_END, UNKNOWN, ERROR = (
    "kept",
    "restored",
    "no-safe-end",
    "unknown",
    "error",
)
OUTCOMES = (KEPT, RESTORED, NO_SAFE_END, UNKNOWN)  # a rerun skips these; ERROR is done again


@functools.lru_cache(maxsize=4)
def _model(text: str, path: str) -> Model:
    """Read a model once per worker: every case of a campaign carries the same text."""
    return model_from_text(text, path)


@functools.lru_cache(maxsize=4)
def _plan(body: str) -> Plan:
    return plan_from_json(json.loads(body), "the campaign's plan")


def _record(case: Case) -> Record:
    plan = _plan(case.plan)
    return {
        "id": case.id,
        "status": ERROR,
        "tick": case.tick,
        "fault": case.kind,
        "subject": case.subject,
        "object": plan.object,
        "goals": [goal_words(g) for g in plan.goals],
        "plan_makespan": plan.makespan,
        "kept": None,
        "dropped": None,
        "makespan": None,
        "delay": None,
        "proven": None,
        "valid": None,
        "reason": None,
        "error": None,
    }


def run_case(case: Case) -> Record:
    """Replan one case, check its timeline, and return its line; never raises.

    What a worker runs: the case carries the model's text and the plan.
    """
    out = _record(case)
    try:
        _replan_into(case, out)
    except Exception as exc:  # a bug, or a worker out of memory: record it, retry next run
        out["status"] = ERROR
        out["error"] = "".join(traceback.format_exception_only(type(exc), exc)).strip()
    return out


def _replan_into(case: Case, out: Record) -> None:
    model = _model(case.text, case.model)
    plan = _plan(case.plan)
    opts = case.options
    options = SolveOptions(
        serial=opts.serial, first_choice=opts.first_choice, time_limit=opts.time_limit
    )
    try:
        result = replan(model, plan, case.tick, case.faults(), options)
    except InvalidPlanError as exc:  # the replan's own gate refused its timeline: a bug
        out["valid"] = False
        out["error"] = str(exc)
        return
    except NoPlanError as exc:
        out["status"] = NO_SAFE_END if exc.proven else UNKNOWN
        out["proven"] = exc.proven
        out["reason"] = exc.reason
        return
    timeline = result.plan
    out["status"] = RESTORED if timeline.dropped else KEPT
    out["kept"] = [goal_words(g) for g in timeline.goals]
    out["dropped"] = [{"goal": goal_words(d.goal), "reason": d.reason} for d in timeline.dropped]
    out["makespan"] = timeline.makespan
    out["delay"] = timeline.makespan - plan.makespan
    out["proven"] = timeline.optimal
    violations = check_plan(model, timeline, serial=opts.serial, first_choice=opts.first_choice)
    out["valid"] = not violations
    if violations:
        out["error"] = "the timeline breaks rules:\n" + format_violations(violations)


def crash_line(case: Case, exc: BaseException) -> Record:
    """Return the line of a case whose worker died."""
    out = _record(case)
    out["error"] = f"the worker failed: {type(exc).__name__}: {exc}"
    return out


def run_campaign(
    cases: Sequence[Case],
    out: str,
    *,
    workers: int | None = None,
    scheduler: Any = None,
    progress: bool = True,
    on_record: Callable[[Record], None] | None = None,
) -> Ran:
    """Replan every case not yet in the results file `out`, appending one line per case.

    Cases run in `workers` local processes (default: the CPU count) or, given a
    `scheduler` (an address or a dask Client), on that Dask cluster.
    """
    runner: Runner[Case] = Runner(
        work=run_case,
        crash=crash_line,
        ident=lambda case: case.id,
        finished=OUTCOMES,
        writer="rplanes campaign",
        unit="fault",
        workers=workers,
        scheduler=scheduler,
    )
    return run_into(runner, cases, out, progress, on_record)

"""Plan many independent tasks in parallel, streaming results into a JSON Lines file.

`run_batch` solves the tasks of a tasks file (`rplanes.batch.tasks`) in worker
processes (`concurrent.futures.ProcessPoolExecutor`), or on a Dask cluster when
given a scheduler address. Each result is written as one line of the results
file the moment its task finishes, and flushed, so that a crash loses at most
the tasks still running; a rerun reads the file back, skips every task already
recorded and tolerates a truncated last line. docs/batch.md has the formats.

One line per task::

    {"id": "3f2a...", "task": "tasks[0]", "model": "facts/laser-station.yaml",
     "object": "laser-station", "goals": [...], "options": {...},
     "outcome": "optimal", "makespan": 30, "lower_bound": 30, "ratio": 1.0, "seconds": 0.71,
     "valid": true, "plan": {...the plan file...}, "error": null}

`outcome` is one of rplanes.outcome.Outcome (docs/reference.md, Outcomes):
optimal, feasible (a plan not proven optimal in the time limit), infeasible
(proven impossible), no-plan (none found in time) or bad-input (the model or
goals cannot be used); internal-error when the worker failed for any other
reason or its plan broke a rule (a defect), and such a task is planned again
by the next run. A results file written before `outcome` has `status` instead,
read as the outcome it meant.
"""

from __future__ import annotations

import time
import traceback
from collections import Counter
from collections.abc import Callable, Iterable
from dataclasses import dataclass
from typing import Any, TextIO

from rplanes.batch.tasks import Task, goals_json, options_json
from rplanes.check.checker import check_plan, format_violations
from rplanes.errors import ModelError, NoPlanError
from rplanes.load.loader import model_from_text
from rplanes.outcome import PLAN_OUTCOMES, Outcome
from rplanes.parallel import results as parallel_results
from rplanes.parallel.results import Record, Results, RunError
from rplanes.parallel.streams import Runner, run_into
from rplanes.plan import gap_ratio
from rplanes.search.solve import solve_goals

# The outcomes a rerun skips: all but an internal error, which a fixed rplanes may not meet.
# A line written before `outcome` says `status`, in words that are outcomes too ("no-plan"
# then also meant proven impossible: a rerun skips both alike), but for "error".
DONE = frozenset(o.value for o in Outcome if o is not Outcome.INTERNAL_ERROR)
PLANNED = frozenset(o.value for o in PLAN_OUTCOMES)
OLD_STATUS = {"error": Outcome.INTERNAL_ERROR.value}


def outcome_of(record: Record) -> str:
    """Return the outcome of a results line, also of one written before `outcome`."""
    ended = str(parallel_results.ended(record))
    return ended if "outcome" in record else OLD_STATUS.get(ended, ended)


# A batch that cannot run: an unreadable results file, a missing Dask, no scheduler.
BatchError = RunError


# ---------------------------------------------------------------- one task (in a worker)


def _record(task: Task) -> Record:
    """Return the results line of `task` with nothing solved yet."""
    return {
        "id": task.id,
        "task": task.key,
        "model": task.model,
        "object": None,
        "goals": goals_json(task.goals),
        **({"each": task.each} if task.each is not None and not task.goals else {}),
        "options": options_json(task.options),
        "outcome": Outcome.BAD_INPUT.value,
        "makespan": None,
        "lower_bound": None,
        "ratio": None,
        "seconds": 0.0,
        "valid": None,
        "plan": None,
        "error": task.error,
    }


def run_task(task: Task) -> Record:
    """Solve one task, check its plan, and return its results line; never raises.

    This is what a worker runs: it needs only the task (which carries the model
    file's text), so it runs on any machine with rplanes installed.
    """
    began = time.perf_counter()
    out = _record(task)
    try:
        _solve_into(task, out)
    except Exception as exc:  # a bug, or a worker out of memory: record it, retry next run
        out["outcome"] = Outcome.INTERNAL_ERROR.value
        out["error"] = "".join(traceback.format_exception_only(type(exc), exc)).strip()
    out["seconds"] = round(time.perf_counter() - began, 3)
    return out


def _solve_into(task: Task, out: Record) -> None:
    if task.error is not None or task.text is None:
        out["error"] = task.error or f"{task.model}: cannot read the model file"
        return
    try:
        model = model_from_text(task.text, task.model)
    except ModelError as exc:
        out["error"] = str(exc)
        return
    out["object"] = model.name
    try:
        result = solve_goals(model, task.goals, task.options)
    except ModelError as exc:
        out["error"] = str(exc)
        return
    except NoPlanError as exc:
        out["outcome"] = exc.outcome.value  # infeasible, or no plan within the limit
        proof = "proven impossible" if exc.proven else "none found (not proven impossible)"
        out["error"] = f"{proof}: {exc.reason}"
        return
    plan = result.plan
    out["outcome"] = result.status.value  # optimal, feasible or stopped
    out["makespan"] = plan.makespan
    out["lower_bound"] = result.lower_bound
    out["ratio"] = round(gap_ratio(plan.makespan, result.lower_bound), 4)
    out["plan"] = plan.to_json()
    opts = task.options
    violations = check_plan(model, plan, serial=opts.serial, first_choice=opts.first_choice)
    out["valid"] = not violations
    if violations:  # the solver's answer failed the checker: a defect, planned again next run
        out["outcome"] = Outcome.INTERNAL_ERROR.value
        out["error"] = "the plan breaks rules:\n" + format_violations(violations)


# ---------------------------------------------------------------- the results file


def read_results(path: str) -> Results:
    """Read the results file at `path` (rplanes.parallel.results); none yet is fine."""
    return parallel_results.read_results(path, DONE)


def open_results(path: str) -> tuple[TextIO, Results]:
    """Open the results file to append lines, locked; return it and what it already holds."""
    return parallel_results.open_results(path, DONE, "rplanes batch")


# ---------------------------------------------------------------- running


@dataclass
class Summary:
    """How a batch ended: the record of every task of the tasks file, and counts."""

    out: str
    records: dict[str, Record]  # task id -> its line (this run's or an earlier run's)
    skipped: int  # tasks already recorded before this run
    ran: int  # tasks recorded by this run
    duplicates: int = 0

    def counts(self) -> Counter[str]:
        return Counter(outcome_of(r) for r in self.records.values())

    def failed(self) -> list[Record]:
        """Return the lines of the tasks with no valid plan."""
        return [
            r
            for r in self.records.values()
            if outcome_of(r) not in PLANNED or r.get("valid") is not True
        ]

    def exit_code(self) -> int:
        """0 if every task has a valid plan, else 1."""
        return 0 if not self.failed() else 1

    def text(self) -> str:
        counts = self.counts()
        known = [o.value for o in Outcome]  # in the vocabulary's order, then any other
        parts = [f"{counts[s]} {s}" for s in [*known, *sorted(set(counts) - set(known))]]
        parts = [p for p in parts if not p.startswith("0 ")] or ["nothing"]
        invalid = sum(1 for r in self.records.values() if r.get("valid") is False)
        parts += [f"{invalid} invalid plan{'s' * (invalid != 1)}"] if invalid else []
        head = f"{len(self.records)} tasks ({self.skipped} already done, {self.ran} run)"
        return f"batch: {head}: {', '.join(parts)}; results in {self.out}"


def _crash(task: Task, exc: BaseException) -> Record:
    out = _record(task)
    out["outcome"] = Outcome.INTERNAL_ERROR.value
    out["error"] = f"the worker failed: {type(exc).__name__}: {exc}"
    return out


def _unique(tasks: Iterable[Task]) -> tuple[list[Task], int]:
    """Return the tasks with each id once (first written wins), and how many were dropped."""
    seen: dict[str, Task] = {}
    dropped = 0
    for task in tasks:
        if task.id in seen:
            dropped += 1
        else:
            seen[task.id] = task
    return list(seen.values()), dropped


def run_batch(
    tasks: Iterable[Task],
    out: str,
    *,
    workers: int | None = None,
    scheduler: Any = None,
    progress: bool = True,
    on_record: Callable[[Record], None] | None = None,
) -> Summary:
    """Plan every task not yet in the results file `out`, appending one line per task.

    Tasks run in `workers` local processes (default: the CPU count) or, given a
    `scheduler` (an address or a dask Client), on that Dask cluster. Lines are
    written and flushed as tasks finish; `on_record` is called after each line
    is written. A task that cannot be used (its `error` set) is recorded
    without being solved. The progress bar (tqdm) goes to stderr.
    """
    unique, duplicates = _unique(tasks)
    runner = Runner(
        work=run_task,
        crash=_crash,
        ident=lambda task: task.id,
        finished=DONE,
        writer="rplanes batch",
        workers=workers,
        scheduler=scheduler,
        inline=lambda task: task.error is not None,  # recorded without being solved
    )
    ran = run_into(runner, unique, out, progress, on_record)
    return Summary(out, ran.records, ran.skipped, ran.ran, duplicates)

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

import importlib
import json
import multiprocessing
import os
import signal
import sys
import threading
import time
import traceback
from collections import Counter
from collections.abc import Callable, Iterable, Iterator
from concurrent.futures import Future, ProcessPoolExecutor, as_completed
from contextlib import contextmanager
from dataclasses import dataclass, field
from typing import Any, TextIO

from rplanes.batch.tasks import Task, goals_json, options_json
from rplanes.check.checker import check_plan, format_violations
from rplanes.errors import ModelError, NoPlanError, RplanesError
from rplanes.load.loader import model_from_text
from rplanes.outcome import PLAN_OUTCOMES, Outcome
from rplanes.plan import gap_ratio
from rplanes.search.solve import solve_goals

# The outcomes a rerun skips: all but an internal error, which a fixed rplanes may not meet.
DONE = frozenset(o.value for o in Outcome if o is not Outcome.INTERNAL_ERROR)
PLANNED = frozenset(o.value for o in PLAN_OUTCOMES)
# The `status` of a results line written before `outcome`, as an outcome: "no-plan" then
# also meant proven impossible, and is kept as no-plan (a rerun skips both alike).
OLD_STATUS = {"error": Outcome.INTERNAL_ERROR.value}

Record = dict[str, Any]


class BatchError(RplanesError):
    """A batch that cannot run: an unreadable results file, a missing Dask, no scheduler."""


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


@dataclass
class Results:
    """What a results file already holds: the latest line of each task id, and where it ends."""

    path: str
    records: dict[str, Record] = field(default_factory=dict)
    keep: int = 0  # bytes of whole lines; anything after is a truncated line
    size: int = 0
    needs_newline: bool = False  # the last line is whole but has no newline

    def done(self) -> dict[str, Record]:
        """Return the lines of the tasks a rerun skips."""
        return {i: r for i, r in self.records.items() if r.get("outcome") in DONE}

    def truncated(self) -> bool:
        return self.keep < self.size


def _parse(line: bytes) -> Record | None:
    try:
        data = json.loads(line.decode("utf-8"))
    except (UnicodeDecodeError, json.JSONDecodeError):
        return None
    if not isinstance(data, dict) or not isinstance(data.get("id"), str):
        return None
    if "outcome" not in data and "status" in data:  # written before `outcome`
        status = data["status"]
        data["outcome"] = OLD_STATUS.get(status, status) if isinstance(status, str) else None
    return data if "outcome" in data else None


def read_results(path: str) -> Results:
    """Read the results file at `path` (none yet is fine).

    A last line with no newline that is not a whole results line is what a
    crash mid-write leaves: it is ignored (and cut off before appending). Any
    other line that is not a results line raises BatchError naming it.
    """
    results = Results(path)
    try:
        with open(path, "rb") as handle:
            data = handle.read()
    except FileNotFoundError:
        return results
    except OSError as exc:
        raise BatchError(f"{path}: cannot read the results file: {exc.strerror}") from exc
    results.size = len(data)
    lines = data.split(b"\n")
    tail = lines.pop()  # b"" when the file ends with a newline
    offset = 0
    for number, line in enumerate(lines, 1):
        offset += len(line) + 1
        if not line.strip():
            continue
        record = _parse(line)
        if record is None:
            raise BatchError(
                f"{path}:{number}: not a results line (a JSON object with an id and an outcome); "
                "fix or delete that line, or write the results to another file with --out"
            )
        results.records[record["id"]] = record
    results.keep = offset
    if tail.strip():
        record = _parse(tail)
        if record is not None:
            results.records[record["id"]] = record
            results.keep = len(data)
            results.needs_newline = True
    return results


def open_results(path: str) -> tuple[TextIO, Results]:
    """Open the results file to append lines; return it and what it already holds.

    The file is locked (on POSIX) so that two batches cannot interleave their
    lines in it, and a truncated last line is cut off before anything is appended.
    """
    directory = os.path.dirname(path)
    try:
        if directory:
            os.makedirs(directory, exist_ok=True)
        handle = open(path, "a", encoding="utf-8")  # noqa: SIM115 (closed by the caller)
    except OSError as exc:
        raise BatchError(f"{path}: cannot write the results file: {exc.strerror}") from exc
    try:
        _lock(handle, path)
        results = read_results(path)
        if results.truncated():
            os.truncate(path, results.keep)
        if results.needs_newline:
            handle.write("\n")
    except BaseException:
        handle.close()
        raise
    return handle, results


def _lock(handle: TextIO, path: str) -> None:
    try:
        import fcntl
    except ImportError:  # not POSIX: no lock
        return
    try:
        fcntl.flock(handle.fileno(), fcntl.LOCK_EX | fcntl.LOCK_NB)
    except BlockingIOError:
        raise BatchError(
            f"{path}: another rplanes batch is writing this results file; "
            "wait for it to end, or give another --out"
        ) from None


def results_line(record: Record) -> str:
    """Return a record as one line of the results file (with its newline)."""
    return json.dumps(record, ensure_ascii=False, separators=(", ", ": ")) + "\n"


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
        return Counter(str(r.get("outcome")) for r in self.records.values())

    def failed(self) -> list[Record]:
        """Return the lines of the tasks with no valid plan."""
        return [
            r
            for r in self.records.values()
            if r.get("outcome") not in PLANNED or r.get("valid") is not True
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


Stream = Callable[[list[Task]], Iterator[tuple[Task, Record]]]

_HELD = {signal.SIGINT, signal.SIGTERM}


@contextmanager
def _signals_held() -> Iterator[None]:
    """Hold SIGINT and SIGTERM back inside the block (main thread, POSIX), then deliver them."""
    if not hasattr(signal, "pthread_sigmask") or threading.current_thread() is not (
        threading.main_thread()
    ):
        yield
        return
    old = signal.pthread_sigmask(signal.SIG_BLOCK, _HELD)
    try:
        yield
    finally:
        signal.pthread_sigmask(signal.SIG_SETMASK, old)


def _crash(task: Task, exc: BaseException) -> Record:
    out = _record(task)
    out["outcome"] = Outcome.INTERNAL_ERROR.value
    out["error"] = f"the worker failed: {type(exc).__name__}: {exc}"
    return out


# Seconds between a worker's looks at its parent: an orphaned worker ends this soon after.
PARENT_POLL_SECONDS = 0.5


def _worker_start(parent: int) -> None:
    """Start a worker: only the parent handles Ctrl-C, and the worker dies with its parent.

    The parent stops its workers itself (see local_stream) unless it is killed outright
    (`kill -9`); then each worker sees that its parent changed and exits, instead of
    running on for ever with its 130 MB.
    """
    signal.signal(signal.SIGINT, signal.SIG_IGN)

    def watch() -> None:
        while os.getppid() == parent:
            time.sleep(PARENT_POLL_SECONDS)
        os._exit(1)  # no clean-up to run: the parent that wanted the result is gone

    threading.Thread(target=watch, name="rplanes-parent-watch", daemon=True).start()


def _stop_workers(pool: ProcessPoolExecutor) -> None:
    """Cancel the tasks not started and end the worker processes now."""
    # No public way before Python 3.14 (terminate_workers); shutdown forgets them.
    processes = list((getattr(pool, "_processes", None) or {}).values())
    for process in processes:
        process.terminate()
    pool.shutdown(wait=False, cancel_futures=True)
    for process in processes:
        process.join(5)


def local_stream(workers: int | None) -> Stream:
    """Return a stream that solves tasks in `workers` processes (default: the CPU count)."""

    def stream(tasks: list[Task]) -> Iterator[tuple[Task, Record]]:
        count = max(1, min(workers or os.cpu_count() or 1, len(tasks)))
        # spawn, not fork: the parent may run threads (the progress bar), and fork
        # copies a process mid-thread; each worker imports rplanes once.
        context = multiprocessing.get_context("spawn")
        pool = ProcessPoolExecutor(
            max_workers=count,
            mp_context=context,
            initializer=_worker_start,
            initargs=(os.getpid(),),
        )
        finished = False
        try:
            futures: dict[Future[Record], Task] = {pool.submit(run_task, t): t for t in tasks}
            for future in as_completed(futures):
                task = futures[future]
                try:
                    yield task, future.result()
                except Exception as exc:  # the worker process died (BrokenProcessPool)
                    yield task, _crash(task, exc)
            finished = True
        finally:
            # Interrupted (Ctrl-C) or failed: the tasks still running are dropped,
            # unrecorded, so that the next run plans them.
            if finished:
                pool.shutdown(wait=True)
            else:
                _stop_workers(pool)

    return stream


def dask_stream(scheduler: Any) -> Stream:
    """Return a stream that solves tasks on a Dask cluster.

    `scheduler` is the scheduler's address (`tcp://host:port`) or a
    `dask.distributed.Client`. dask is imported only here: the default path
    does not need it.
    """

    def stream(tasks: list[Task]) -> Iterator[tuple[Task, Record]]:
        try:
            distributed: Any = importlib.import_module("dask.distributed")
        except ImportError as exc:
            raise BatchError(
                "--scheduler needs dask.distributed, which is not installed: "
                "pip install 'rplanes[dask]' (or drop --scheduler to use local processes)"
            ) from exc
        own = not isinstance(scheduler, distributed.Client)
        if own:
            try:
                client = distributed.Client(scheduler, timeout="10s")
            except (OSError, TimeoutError, ValueError) as exc:
                raise BatchError(
                    f"cannot reach the Dask scheduler at {scheduler}: {exc} "
                    "(start one with `dask scheduler` and workers with `dask worker ADDRESS`)"
                ) from exc
        else:
            client = scheduler
        try:
            futures = {client.submit(run_task, t, pure=False): t for t in tasks}
            for future in distributed.as_completed(futures):
                task = futures[future]
                try:
                    yield task, future.result()
                except Exception as exc:  # the worker died, or the task was lost
                    yield task, _crash(task, exc)
            futures.clear()
        finally:
            if own:
                client.close()

    return stream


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
    from tqdm import tqdm  # here, so that importing rplanes.batch.run stays light

    unique, duplicates = _unique(tasks)
    handle, results = open_results(out)
    done = results.done()
    records: dict[str, Record] = {t.id: done[t.id] for t in unique if t.id in done}
    todo = [t for t in unique if t.id not in done]
    skipped = len(records)
    bar = tqdm(
        total=len(unique),
        initial=skipped,
        unit="task",
        file=sys.stderr,
        disable=not progress,
        dynamic_ncols=True,
    )
    counts: Counter[str] = Counter()

    def write(record: Record) -> None:
        line = results_line(record)
        with _signals_held():  # a Ctrl-C or SIGTERM lands after the whole line
            handle.write(line)
            handle.flush()
        records[record["id"]] = record
        counts[record["outcome"]] += 1
        bar.set_postfix_str(", ".join(f"{n} {s}" for s, n in sorted(counts.items())))
        bar.update(1)
        if on_record is not None:
            on_record(record)

    try:
        for task in [t for t in todo if t.error is not None]:
            write(run_task(task))
        solvable = [t for t in todo if t.error is None]
        if solvable:
            stream = dask_stream(scheduler) if scheduler is not None else local_stream(workers)
            for _task, record in stream(solvable):
                write(record)
    finally:
        handle.close()
        bar.close()
    return Summary(out, records, skipped, len(todo), duplicates)

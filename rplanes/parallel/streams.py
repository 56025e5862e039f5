"""Run independent pieces of work in local worker processes or on a Dask cluster.

A stream takes the pieces and yields each with its results line as it
finishes. `run_into` appends those lines to a results file
(rplanes.parallel.results), skipping the pieces a rerun finds done, with a
progress bar on stderr; a Ctrl-C or SIGTERM lands between whole lines, and
the workers are stopped rather than waited for (docs/batch.md, How it runs).
"""

from __future__ import annotations

import importlib
import multiprocessing
import os
import signal
import sys
import threading
import time
from collections import Counter
from collections.abc import Callable, Collection, Iterator, Sequence
from concurrent.futures import Future, ProcessPoolExecutor, as_completed
from contextlib import contextmanager
from dataclasses import dataclass
from typing import Any, Generic, TypeVar

from rplanes.parallel.results import Record, RunError, ended, open_results, results_line

Item = TypeVar("Item")
Work = Callable[[Item], Record]  # a module-level function: it is pickled to the workers
Crash = Callable[[Item, BaseException], Record]  # the line of a piece whose worker died
Stream = Callable[[list[Item]], Iterator[tuple[Item, Record]]]

_HELD = {signal.SIGINT, signal.SIGTERM}


@contextmanager
def signals_held() -> Iterator[None]:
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
    """Cancel the pieces not started and end the worker processes now."""
    # No public way before Python 3.14 (terminate_workers); shutdown forgets them.
    processes = list((getattr(pool, "_processes", None) or {}).values())
    for process in processes:
        process.terminate()
    pool.shutdown(wait=False, cancel_futures=True)
    for process in processes:
        process.join(5)


def local_stream(work: Work[Item], crash: Crash[Item], workers: int | None) -> Stream[Item]:
    """Return a stream that runs `work` in `workers` processes (default: the CPU count)."""

    def stream(items: list[Item]) -> Iterator[tuple[Item, Record]]:
        count = max(1, min(workers or os.cpu_count() or 1, len(items)))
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
            futures: dict[Future[Record], Item] = {pool.submit(work, i): i for i in items}
            for future in as_completed(futures):
                item = futures[future]
                try:
                    yield item, future.result()
                except Exception as exc:  # the worker process died (BrokenProcessPool)
                    yield item, crash(item, exc)
            finished = True
        finally:
            # Interrupted (Ctrl-C) or failed: the pieces still running are dropped,
            # unrecorded, so that the next run does them.
            if finished:
                pool.shutdown(wait=True)
            else:
                _stop_workers(pool)

    return stream


def dask_stream(work: Work[Item], crash: Crash[Item], scheduler: Any) -> Stream[Item]:
    """Return a stream that runs `work` on a Dask cluster.

    `scheduler` is the scheduler's address (`tcp://host:port`) or a
    `dask.distributed.Client`. dask is imported only here: the default path
    does not need it.
    """

    def stream(items: list[Item]) -> Iterator[tuple[Item, Record]]:
        try:
            distributed: Any = importlib.import_module("dask.distributed")
        except ImportError as exc:
            raise RunError(
                "--scheduler needs dask.distributed, which is not installed: "
                "pip install 'rplanes[dask]' (or drop --scheduler to use local processes)"
            ) from exc
        own = not isinstance(scheduler, distributed.Client)
        if own:
            try:
                client = distributed.Client(scheduler, timeout="10s")
            except (OSError, TimeoutError, ValueError) as exc:
                raise RunError(
                    f"cannot reach the Dask scheduler at {scheduler}: {exc} "
                    "(start one with `dask scheduler` and workers with `dask worker ADDRESS`)"
                ) from exc
        else:
            client = scheduler
        try:
            futures = {client.submit(work, i, pure=False): i for i in items}
            for future in distributed.as_completed(futures):
                item = futures[future]
                try:
                    yield item, future.result()
                except Exception as exc:  # the worker died, or the piece was lost
                    yield item, crash(item, exc)
            futures.clear()
        finally:
            if own:
                client.close()

    return stream


@dataclass
class Ran:
    """What `run_into` did: the line of every piece asked (this run's or an earlier one's)."""

    records: dict[str, Record]  # id -> its line
    skipped: int  # pieces already recorded before this run
    ran: int  # pieces recorded by this run


@dataclass(frozen=True)
class Runner(Generic[Item]):
    """How to run pieces: the work, the line of a crashed worker, and where."""

    work: Work[Item]
    crash: Crash[Item]
    ident: Callable[[Item], str]  # the piece's id in the results file
    finished: Collection[str]  # the statuses a rerun skips
    writer: str  # the command, for the lock's message
    unit: str = "task"  # the progress bar's
    workers: int | None = None
    scheduler: Any = None
    inline: Callable[[Item], bool] = lambda _item: False  # done in this process, not sent

    def stream(self) -> Stream[Item]:
        if self.scheduler is not None:
            return dask_stream(self.work, self.crash, self.scheduler)
        return local_stream(self.work, self.crash, self.workers)


def run_into(
    runner: Runner[Item],
    items: Sequence[Item],
    out: str,
    progress: bool = True,
    on_record: Callable[[Record], None] | None = None,
) -> Ran:
    """Run every piece not yet finished in the results file `out`, appending one line each.

    Lines are written and flushed as pieces finish; `on_record` is called after
    each line is written. The progress bar (tqdm) goes to stderr.
    """
    from tqdm import tqdm  # here, so that importing this module stays light

    handle, results = open_results(out, runner.finished, runner.writer)
    done = results.done()
    records: dict[str, Record] = {}
    for item in items:
        if (key := runner.ident(item)) in done:
            records[key] = done[key]
    todo = [i for i in items if runner.ident(i) not in done]
    skipped = len(records)
    bar = tqdm(
        total=len(items),
        initial=skipped,
        unit=runner.unit,
        file=sys.stderr,
        disable=not progress,
        dynamic_ncols=True,
    )
    counts: Counter[str] = Counter()

    def write(record: Record) -> None:
        line = results_line(record)
        with signals_held():  # a Ctrl-C or SIGTERM lands after the whole line
            handle.write(line)
            handle.flush()
        records[record["id"]] = record
        counts[str(ended(record))] += 1
        bar.set_postfix_str(", ".join(f"{n} {s}" for s, n in sorted(counts.items())))
        bar.update(1)
        if on_record is not None:
            on_record(record)

    try:
        for item in [i for i in todo if runner.inline(i)]:
            write(runner.work(item))
        sent = [i for i in todo if not runner.inline(i)]
        if sent:
            for _item, record in runner.stream()(sent):
                write(record)
    finally:
        handle.close()
        bar.close()
    return Ran(records, skipped, len(todo))

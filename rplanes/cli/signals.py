"""SIGINT and SIGTERM on a long command: stop a solve or replan as a time limit would;
interrupt a batch or campaign between two lines of its results file."""

from __future__ import annotations

import signal
import threading
from collections.abc import Iterator
from contextlib import contextmanager
from types import FrameType


@contextmanager
def stop_on_signals(stop: threading.Event) -> Iterator[None]:
    """Inside the block, SIGINT and SIGTERM set `stop` (a second one ends at once).

    The solver looks at `stop` within half a second in every phase (rplanes.stopping)
    and returns the best plan so far; without one it raises NoPlanError (exit 1).
    """
    if threading.current_thread() is not threading.main_thread():
        yield  # signals reach only the main thread
        return
    signals = (signal.SIGINT, signal.SIGTERM)

    def handler(signum: int, _frame: FrameType | None) -> None:
        stop.set()
        for number in previous:  # the second signal acts as it would without this block
            signal.signal(number, previous[number])

    # A signal ignored on the way in (a shell's background job, nohup) stays ignored.
    ignored = [n for n in signals if signal.getsignal(n) == signal.SIG_IGN]
    previous = {n: signal.signal(n, handler) for n in signals if n not in ignored}
    try:
        yield
    finally:
        for number, old in previous.items():
            signal.signal(number, old)


@contextmanager
def sigterm_interrupts() -> Iterator[None]:
    """Inside the block SIGTERM interrupts as Ctrl-C does: the line being written is
    finished, the workers are stopped, and the command exits 130 (rplanes.cli.main).
    For the commands whose workers run in other processes (batch, campaign)."""

    def interrupt(signum: int, _frame: FrameType | None) -> None:
        raise KeyboardInterrupt

    if threading.current_thread() is not threading.main_thread():
        yield
        return
    previous = signal.signal(signal.SIGTERM, interrupt)
    try:
        yield
    finally:
        signal.signal(signal.SIGTERM, previous)

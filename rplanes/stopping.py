"""Stopping a solve from another thread (or a signal): the checkpoints its phases look at.

A caller's stop event (the web page's Stop button, SIGINT on `rplanes solve`) must end
every phase within half a second: the bounds and the list scheduler are pure Python
loops, which call `checkpoint()` once per round; clingo's grounding cannot be
interrupted, so it runs in a helper thread that is waited on in short polls and
abandoned (it ends by itself, its result unused) when the stop comes; clingo's search
is cancelled through its solve handle (rplanes.search.session). A process that
exits after a stop waits for an abandoned grounding to end (`interruptible`).

The event is kept in a context variable for the duration of `watching(stop)`, so
that the loops deep in rplanes.bounds and rplanes.quick need no extra parameter.
"""

from __future__ import annotations

import threading
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from contextvars import ContextVar
from typing import TypeVar

from rplanes.errors import RplanesError

T = TypeVar("T")

# Seconds between two looks at the stop event while clingo grounds in its thread.
POLL_SECONDS = 0.05

_STOP: ContextVar[threading.Event | None] = ContextVar("rplanes_stop", default=None)


class Stopped(RplanesError):
    """The caller's stop event was set; the phase running gave up its work."""


@contextmanager
def watching(stop: threading.Event | None) -> Iterator[None]:
    """Make `checkpoint()` look at `stop` inside the block (None: never stop)."""
    token = _STOP.set(stop)
    try:
        yield
    finally:
        _STOP.reset(token)


def stop_requested() -> bool:
    """Say whether the stop event watched now is set."""
    event = _STOP.get()
    return event is not None and event.is_set()


def checkpoint() -> None:
    """Raise Stopped if the stop event watched now is set."""
    if stop_requested():
        raise Stopped("stopped on request")


def interruptible(work: Callable[[], T], stop: threading.Event | None) -> T:
    """Return `work()`, run in a helper thread; raise Stopped as soon as `stop` is set.

    For calls into clingo that cannot be interrupted (grounding). The abandoned thread
    runs to its end and its result is dropped; clingo releases the GIL while it grounds.
    The thread is not a daemon: the interpreter waits for it before it exits, since
    tearing the interpreter down under a clingo call still running crashes it (SIGSEGV).
    """
    if stop is None:
        return work()
    box: list[T] = []
    failure: list[BaseException] = []

    def run() -> None:
        try:
            box.append(work())
        except BaseException as error:  # handed to the waiting thread below
            failure.append(error)

    helper = threading.Thread(target=run, name="rplanes-ground", daemon=False)
    helper.start()
    while helper.is_alive():
        helper.join(POLL_SECONDS)
        if helper.is_alive() and stop.is_set():
            raise Stopped("stopped on request while grounding")
    if failure:
        raise failure[0]
    return box[0]

"""The stop event ends a solve within half a second in every phase.

On a 25-unit generated satellite, a stop is set from another thread at several
moments: while the bounds are computed, while the list scheduler searches, while the
neighbourhoods and the bisecting search run; clingo's grounding is stopped through
`rplanes.stopping.interruptible`. The tests allow 1.5 s (the machine they run on may
be shared); bench/probes.py measures the real figure (docs/hardening.md).
"""

from __future__ import annotations

import threading
import time
from collections.abc import Callable

import clingo
import pytest

from rplanes import check_plan
from rplanes.errors import NoPlanError
from rplanes.generate.satellite import generate_model
from rplanes.model import Goal
from rplanes.search.solve import SolveOptions, solve_goals
from rplanes.stopping import Stopped, interruptible

ALLOWED = 1.5  # seconds from the stop to the return, on a loaded 2-core machine

SATELLITE = generate_model(25, 1)
GOALS = [Goal("stow", SATELLITE.target, None)]


def _stopped_solve(arm: Callable[[threading.Event, str], None]) -> tuple[float, object]:
    """Solve with `arm(stop, message)` called on each progress line; return the seconds
    from the stop to the return, and the result (or the NoPlanError)."""
    stop = threading.Event()
    when: list[float] = []
    original_set = stop.set

    def timed_set() -> None:
        if not when:
            when.append(time.perf_counter())
        original_set()

    stop.set = timed_set  # type: ignore[method-assign]
    arm(stop, "")
    outcome: object
    try:
        outcome = solve_goals(SATELLITE.model, GOALS, SolveOptions(), lambda m: arm(stop, m), stop)
    except NoPlanError as error:
        outcome = error
    ended = time.perf_counter()
    assert when, "the stop was never set: the solve ended first"
    return ended - when[0], outcome


def _after(seconds: float) -> Callable[[threading.Event, str], None]:
    started: list[bool] = []

    def arm(stop: threading.Event, message: str) -> None:
        if not started:
            started.append(True)
            threading.Timer(seconds, stop.set).start()

    return arm


def _on(prefix: str, delay: float) -> Callable[[threading.Event, str], None]:
    def arm(stop: threading.Event, message: str) -> None:
        if message.startswith(prefix):
            threading.Timer(delay, stop.set).start()

    return arm


def _assert_best_so_far(outcome: object) -> None:
    if isinstance(outcome, NoPlanError):
        assert not outcome.proven and "stopped" in outcome.reason
        return
    plan = getattr(outcome, "plan", None)
    assert plan is not None and not plan.optimal
    assert check_plan(SATELLITE.model, plan) == []
    reason = getattr(outcome, "reason", "")
    assert "time limit" not in reason  # was "no better plan than the quick one"


def test_an_early_stop_ends_the_solve_at_once() -> None:
    # on a busy machine 0.8 s is while bounding (about 10 s late before the bounds looked
    # at the stop); on an idle one it may be later: either way the stop ends it at once
    latency, outcome = _stopped_solve(_after(0.8))
    assert latency < ALLOWED
    _assert_best_so_far(outcome)


def test_a_stop_while_searching_keeps_the_best_plan() -> None:
    latency, outcome = _stopped_solve(_on("strategy:", 1.0))
    assert latency < ALLOWED
    _assert_best_so_far(outcome)


@pytest.mark.slow
@pytest.mark.parametrize("seconds", [0.2, 0.8, 3.0, 6.0, 12.0])
def test_a_stop_at_any_moment_ends_the_solve_at_once(seconds: float) -> None:
    latency, outcome = _stopped_solve(_after(seconds))
    assert latency < ALLOWED
    _assert_best_so_far(outcome)


@pytest.mark.slow
def test_a_stop_while_list_scheduling_keeps_the_best_plan() -> None:
    latency, outcome = _stopped_solve(_on("quick plan:", 0.3))
    assert latency < ALLOWED
    _assert_best_so_far(outcome)


def test_a_stop_while_clingo_grounds_returns_at_once() -> None:
    ctl = clingo.Control(["--warn=none"])
    ctl.add("base", [], "p(X,Y) :- X=1..1500, Y=1..1500.")
    stop = threading.Event()
    threading.Timer(0.3, stop.set).start()
    began = time.perf_counter()
    with pytest.raises(Stopped):
        interruptible(lambda: ctl.ground([("base", [])]), stop)
    assert time.perf_counter() - began < 0.3 + ALLOWED


def test_interruptible_returns_the_result_and_passes_on_errors() -> None:
    stop = threading.Event()
    assert interruptible(lambda: 41 + 1, stop) == 42
    with pytest.raises(ZeroDivisionError):
        interruptible(lambda: 1 // 0, stop)


def test_a_process_that_exits_after_a_stop_while_grounding_exits_cleanly() -> None:
    # Regression: the interpreter tore itself down under the abandoned grounding (SIGSEGV).
    import subprocess
    import sys
    from pathlib import Path

    code = (
        "import threading, clingo\n"
        "from rplanes.stopping import Stopped, interruptible\n"
        "ctl = clingo.Control(['--warn=none'])\n"
        "ctl.add('base', [], 'p(X,Y) :- X=1..1200, Y=1..1200.')\n"
        "stop = threading.Event(); threading.Timer(0.2, stop.set).start()\n"
        "try:\n"
        "    interruptible(lambda: ctl.ground([('base', [])]), stop)\n"
        "except Stopped:\n"
        "    print('stopped')\n"
    )
    root = Path(__file__).resolve().parent.parent
    done = subprocess.run(
        [sys.executable, "-c", code], cwd=root, capture_output=True, text=True, timeout=120
    )
    assert done.returncode == 0, done.stderr

"""The search strategy: a table of (size, gap, options) -> Strategy, and solves that run it."""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path
from typing import Any

import pytest

from rplanes import Goal, SolveOptions, Status, check_plan, load_model, plan, resolve_goals
from rplanes.generate.satellite import generate_model
from rplanes.model import Model
from rplanes.search import formulations, lns, session
from rplanes.search import solve as solve_module
from rplanes.search.strategy import (
    BIG_DIVISOR,
    GROUND_LIMIT,
    LIST,
    TOP_DOWN_GAP,
    Strategy,
    plan_strategy,
)

LASER = load_model(Path(__file__).resolve().parent.parent / "facts" / "laser-station.yaml")
SMALL = 1000  # start atoms: well under a third of the default ground limit
BIG = GROUND_LIMIT // BIG_DIVISOR + 1  # just over a third
OVER = GROUND_LIMIT + 1


def opts(**fields: Any) -> SolveOptions:
    return SolveOptions(**fields)


# (size, gap, options) -> the Strategy expected; one row per branch of plan_strategy
TABLE: list[tuple[str, int, int, SolveOptions, Strategy]] = [
    ("small, near the bound", SMALL, 0, opts(), Strategy("incremental")),
    ("small, one below the gap", SMALL, TOP_DOWN_GAP - 1, opts(), Strategy("incremental")),
    ("small, --lns ignored", SMALL, 3, opts(lns=2.0), Strategy("incremental")),
    ("small, at the gap", SMALL, TOP_DOWN_GAP, opts(), Strategy("fixed", 1.0, 1)),
    ("small, far, --lns 2.5", SMALL, 40, opts(lns=2.5), Strategy("fixed", 2.5, 1)),
    ("small, far, --lns 0", SMALL, 40, opts(lns=0.0), Strategy("fixed")),
    (
        "small, far, time limit",
        SMALL,
        40,
        opts(time_limit=30.0),
        Strategy("fixed", 1.0, 1, search_until=30.0),
    ),
    ("a third of the limit is small", BIG - 1, 0, opts(), Strategy("incremental")),
    ("big, no time limit", BIG, 0, opts(), Strategy("bisect", 1.0, None, list_seconds=2.0)),
    (
        "big, time limit",
        BIG,
        50,
        opts(time_limit=30.0),
        Strategy("bisect", 1.0, None, list_seconds=6.0, search_until=30.0),
    ),
    ("big, serial", BIG, 0, opts(serial=True), Strategy("bisect", 1.0, None, nogap=True)),
    ("big, --lns 0", BIG, 0, opts(lns=0.0), Strategy("bisect", list_seconds=2.0)),
    (
        "big under a small limit",
        34,
        0,
        opts(ground_limit=100),
        Strategy("bisect", 1.0, None, list_seconds=2.0),
    ),
    ("no limit: never big", 10**9, 0, opts(ground_limit=None), Strategy("incremental")),
    ("no limit, far", 10**9, 12, opts(ground_limit=None), Strategy("fixed", 1.0, 1)),
    ("over the limit", OVER, 0, opts(), Strategy(LIST, list_seconds=54.0, search_until=54.0)),
    (
        "over the limit, time limit",
        OVER,
        0,
        opts(time_limit=10.0),
        Strategy(LIST, list_seconds=9.0, search_until=9.0),
    ),
    (
        "over the limit, serial",
        OVER,
        0,
        opts(serial=True),
        Strategy(LIST, search_until=54.0, nogap=True),
    ),
    (
        "over the limit, --lns: bands",
        OVER,
        0,
        opts(time_limit=10.0, lns=1.5),
        Strategy(LIST, 1.5, list_seconds=2.0, bands=True, search_until=9.5),
    ),
    (
        "over the limit, serial, --lns: bands only",
        OVER,
        0,
        opts(serial=True, lns=1.0),
        Strategy(LIST, 1.0, bands=True, search_until=57.0, nogap=True),
    ),
    (
        "over the limit whatever the formulation",
        OVER,
        0,
        opts(formulation="fixed"),
        Strategy(LIST, list_seconds=54.0, search_until=54.0),
    ),
    ("incremental asked, far", SMALL, 40, opts(formulation="incremental"), Strategy("incremental")),
    (
        "incremental asked, big, --lns: no windows to shorten",
        BIG,
        0,
        opts(formulation="incremental", lns=2.0),
        Strategy("incremental", list_seconds=2.0),
    ),
    ("fixed asked, near", SMALL, 0, opts(formulation="fixed"), Strategy("fixed")),
    (
        "fixed asked, --lns",
        SMALL,
        0,
        opts(formulation="fixed", lns=0.5),
        Strategy("fixed", 0.5, 1),
    ),
    ("bisect asked, small", SMALL, 0, opts(formulation="bisect"), Strategy("bisect")),
    (
        "bisect asked, big, --lns",
        BIG,
        0,
        opts(formulation="bisect", lns=3.0),
        Strategy("bisect", 3.0, None, list_seconds=2.0),
    ),
    (
        "nogap asked in parallel mode",
        SMALL,
        0,
        opts(nogap=True),
        Strategy("incremental", nogap=True),
    ),
    (
        "nogap refused in serial mode",
        SMALL,
        0,
        opts(serial=True, nogap=False),
        Strategy("incremental"),
    ),
]


@pytest.mark.parametrize(
    ("size", "gap", "options", "expected"),
    [row[1:] for row in TABLE],
    ids=[row[0] for row in TABLE],
)
def test_the_strategy_table(size: int, gap: int, options: SolveOptions, expected: Strategy) -> None:
    assert plan_strategy(size, gap, options) == expected


def test_what_the_strategies_load_and_ground() -> None:
    fixed, bisect, incremental = (
        plan_strategy(SMALL, 40, opts()),
        plan_strategy(BIG, 0, opts()),
        plan_strategy(SMALL, 0, opts()),
    )
    assert (fixed.top_down, fixed.many_horizons) == (True, True)  # the windows ask others
    assert (bisect.top_down, bisect.many_horizons) == (True, True)
    assert (incremental.top_down, incremental.many_horizons) == (False, False)
    alone = plan_strategy(SMALL, 40, opts(lns=0.0))
    assert (alone.top_down, alone.many_horizons) == (True, False)  # one horizon, one call


@pytest.mark.parametrize(
    ("strategy", "text"),
    [
        (Strategy("incremental"), "incremental"),
        (Strategy("incremental", nogap=True), "incremental, no idle ticks"),
        (Strategy("fixed", 1.0, 1), "fixed after LNS 1 s windows (1 round)"),
        (
            Strategy("fixed", 1.0, 1, search_until=5.0),
            "fixed after LNS 1 s windows (1 round), stopping at 5 s",
        ),
        (Strategy("bisect", 0.5, None), "bisect after LNS 0.5 s windows"),
        (
            Strategy("bisect", 1.0, None, list_seconds=6.0, search_until=30.0),
            "list scheduling 6 s, then bisect after LNS 1 s windows, stopping at 30 s",
        ),
        (
            Strategy(LIST, list_seconds=54.0, search_until=54.0),
            "list scheduling 54 s, no grounding of the whole schedule",
        ),
        (
            Strategy(LIST, 1.5, list_seconds=2.0, bands=True, search_until=9.5),
            "list scheduling 2 s, then LNS 1.5 s windows in bands until 9.5 s, "
            "no grounding of the whole schedule",
        ),
        (
            Strategy(LIST, search_until=54.0, nogap=True),
            "the quick plan, no grounding of the whole schedule",
        ),
    ],
)
def test_the_strategy_says_what_runs(strategy: Strategy, text: str) -> None:
    assert strategy.describe() == text


def test_with_no_plan_to_start_from_no_neighbourhood_search_runs() -> None:
    far = plan_strategy(SMALL, 40, opts(time_limit=30.0))
    assert far.without_a_plan() == Strategy("fixed", search_until=30.0)
    assert not far.without_a_plan().many_horizons  # one horizon, one call
    big = plan_strategy(BIG, 0, opts())
    assert big.without_a_plan() == Strategy("bisect", list_seconds=2.0)


@pytest.mark.parametrize(
    ("strategy", "elapsed", "seconds"),
    [
        (Strategy(LIST, list_seconds=54.0, search_until=54.0), 0.5, 53.5),  # the time left
        (Strategy("bisect", 1.0, list_seconds=6.0, search_until=30.0), 1.0, 6.0),
        (Strategy("bisect", 1.0, list_seconds=6.0, search_until=30.0), 29.0, 1.0),
        (Strategy("bisect", 1.0, list_seconds=6.0, search_until=30.0), 31.0, 0.0),
        (Strategy("bisect", 1.0, list_seconds=2.0), 100.0, 2.0),  # no time limit
    ],
)
def test_list_scheduling_never_runs_past_the_search(
    strategy: Strategy, elapsed: float, seconds: float
) -> None:
    assert strategy.list_share(elapsed) == seconds


class Spy:
    """Record which stages a solve runs, and with what."""

    def __init__(self, monkeypatch: pytest.MonkeyPatch) -> None:
        self.formulations: list[str] = []
        self.list_seconds: list[float] = []
        self.lns: list[tuple[float, int | None]] = []
        self.files: list[str] = []
        for name, search in list(formulations.FORMULATIONS.items()):
            monkeypatch.setitem(formulations.FORMULATIONS, name, self._wrap(name, search))
        improve, shorten, paths = (
            solve_module.improve_list_plan,
            lns.shorten,
            session.encoding_paths,
        )

        def listed(*args: Any, **kwargs: Any) -> Any:
            self.list_seconds.append(args[2].seconds)  # improve_list_plan(task, steps, budget)
            return improve(*args, **kwargs)

        def shortened(*args: Any) -> Any:
            self.lns.append((args[6], args[8]))  # shorten(..., call_seconds, exists, rounds)
            return shorten(*args)

        def loaded(names: tuple[str, ...]) -> list[str]:
            self.files.extend(names)
            return paths(names)

        monkeypatch.setattr(solve_module, "improve_list_plan", listed)
        monkeypatch.setattr(lns, "shorten", shortened)
        monkeypatch.setattr(session, "encoding_paths", loaded)

    def _wrap(self, name: str, search: Callable[..., Any]) -> Callable[..., Any]:
        def wrapped(*args: Any) -> Any:
            self.formulations.append(name)
            return search(*args)

        return wrapped


def solved(
    model: Model, goals: list[Goal], options: SolveOptions, monkeypatch: pytest.MonkeyPatch
) -> tuple[Spy, Strategy, list[str]]:
    spy = Spy(monkeypatch)
    said: list[str] = []
    result = plan(model, goals, options, progress=said.append)
    assert check_plan(model, result.plan, serial=options.serial) == []
    assert result.strategy is not None
    assert f"strategy: {result.strategy.describe()}, about" in "\n".join(said)
    return spy, result.strategy, said


def test_a_small_task_runs_the_incremental_search_it_is_given(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    spy, strategy, said = solved(LASER, [Goal("stow", "radar-rt-cable")], opts(), monkeypatch)
    assert strategy == Strategy("incremental")
    assert spy.formulations == ["incremental"] and spy.lns == [] and spy.list_seconds == []
    assert "deadline.lp" not in spy.files and "nogap.lp" not in spy.files
    assert any(line.startswith("strategy: incremental, about ") for line in said)


def test_a_small_task_far_from_its_bound_runs_one_sweep_then_fixed(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    # swap radar-power-cable: the quick plan is more than TOP_DOWN_GAP above the bound
    goals = resolve_goals(LASER, [Goal("swap", "radar-power-cable")])
    spy, strategy, said = solved(LASER, goals, opts(), monkeypatch)
    assert strategy == Strategy("fixed", 1.0, 1)
    assert spy.formulations == ["fixed"] and spy.lns == [(1.0, 1)] and spy.list_seconds == []
    assert "deadline.lp" in spy.files
    assert any(line.startswith("strategy: fixed after LNS 1 s windows (1 round)") for line in said)


def test_a_big_task_runs_list_scheduling_then_bisect_after_lns(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    generated = generate_model(25, seed=1)
    goals = resolve_goals(generated.model, generated.goals()[:1])
    spy, strategy, said = solved(generated.model, goals, opts(time_limit=10.0), monkeypatch)
    assert strategy == Strategy("bisect", 1.0, None, list_seconds=2.0, search_until=10.0)
    assert spy.formulations == ["bisect"] and spy.lns == [(1.0, None)]
    # a fifth of the time limit, less only on a machine too busy to leave it
    assert len(spy.list_seconds) == 1 and 0 < spy.list_seconds[0] <= 2.0
    assert "deadline.lp" in spy.files
    assert any(line.startswith("strategy: list scheduling 2 s, then bisect") for line in said)


def test_a_task_over_the_limit_runs_list_scheduling_only(monkeypatch: pytest.MonkeyPatch) -> None:
    options = opts(ground_limit=100, time_limit=2.0)
    spy, strategy, said = solved(LASER, [Goal("swap", "radar-antenna")], options, monkeypatch)
    assert strategy == Strategy(LIST, list_seconds=1.8, search_until=1.8)
    assert spy.formulations == [] and spy.lns == [] and spy.files == []
    assert len(spy.list_seconds) == 1 and 0 < spy.list_seconds[0] <= 1.8
    assert any("(over the limit 100)" in line for line in said)


def test_a_task_with_nothing_to_do_has_no_strategy() -> None:
    result = solve_module.solve_goals(LASER, [], opts())
    assert result.status is Status.OPTIMAL and result.strategy is None

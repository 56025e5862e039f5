"""The benchmarks' capped-subprocess runner (bench/isolated.py) and the long-run
script's summary and resume file (bench/long_run.py).

The runner's tests start real workers of bench/portfolio.py on the smallest
generated satellite with a limit of a second or two, so they show what the
benchmark scripts get back: a checked plan, or why there is none.
"""

from __future__ import annotations

import sys
from pathlib import Path

import pytest

from bench import isolated
from bench.long_run import moved, summarize
from bench.portfolio import (
    Row,
    append_resume,
    cells,
    generated_size,
    never_worse,
    read_resume,
    run_isolated,
    run_limit,
)


def test_a_capped_run_returns_the_workers_checked_result() -> None:
    row = run_isolated("gen:10/1", "incremental", 1.0, 2.0)
    assert row.error == ""
    assert row.valid
    assert row.best and row.bound
    assert row.bound[-1][1] <= row.best[-1][1]
    assert all(isinstance(step, tuple) for step in row.best + row.bound)


def test_a_run_over_the_memory_cap_says_out_of_memory() -> None:
    done = isolated.run_capped("bench.portfolio", ["gen:10/1", "incremental"], 1.0, 0.2)
    assert done == isolated.Outcome(None, "out of memory")


def test_a_run_past_its_limit_and_the_grace_is_killed(monkeypatch: pytest.MonkeyPatch) -> None:
    # no grace: a worker cannot even import clingo within 0.1 s
    monkeypatch.setattr(isolated, "GRACE", 0.0)
    done = isolated.run_capped("bench.portfolio", ["gen:10/1", "incremental"], 0.1, 2.0)
    assert done == isolated.Outcome(None, "hard timeout")


def test_a_failing_worker_gives_its_last_error_line() -> None:
    done = isolated.run_capped("bench.portfolio", ["gen:10/1", "no-such-variant"], 1.0, 2.0)
    assert done.data is None
    assert "unknown variant 'no-such-variant'" in done.error


def test_the_worker_side_answers_only_when_started_as_a_worker(
    monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    monkeypatch.setattr(sys, "argv", ["bench.portfolio", "--limits", "10"])
    assert not isolated.serve_worker(lambda *_: pytest.fail("not a worker"))
    monkeypatch.setattr(sys, "argv", ["bench.portfolio", "--worker", "gen:10/1", "fixed", "7"])
    assert isolated.serve_worker(lambda name, variant, limit: Row(name, f"{variant} {limit}"))
    assert '"task": "gen:10/1", "variant": "fixed 7.0"' in capsys.readouterr().out


def row(variant: str, best: list[tuple[float, int]], bound: list[tuple[float, int]]) -> Row:
    return Row("gen:25/1", variant, best, bound, valid=True)


def test_the_summary_takes_the_best_plan_and_bound_of_any_strategy_and_when() -> None:
    rows = [
        row("auto", [(0.5, 90), (40.0, 80), (3600.0, 80)], [(0.5, 60), (3600.0, 62)]),
        row("fixed", [(0.6, 90), (20.0, 80), (3600.0, 80)], [(0.6, 60), (3600.0, 60)]),
        row("incremental", [(0.4, 90), (3600.0, 90)], [(0.4, 60), (900.0, 70), (3600.0, 70)]),
        Row("gen:25/1", "bisect", error="out of memory"),
    ]
    summary = summarize("gen:25/1", rows)
    assert summary is not None
    assert (summary.quick, summary.start_bound) == (90, 60)
    assert (summary.best.value, summary.best.strategy, summary.best.seconds) == (80, "fixed", 20.0)
    assert (summary.bound.value, summary.bound.strategy, summary.bound.seconds) == (
        70,
        "incremental",
        900.0,
    )
    assert summary.valid
    assert moved(summary) == "plan -10, bound +10 (gap 30 to 10)"


def test_an_invalid_plan_shows_in_the_summary() -> None:
    bad = Row("gen:25/1", "auto", [(0.5, 90), (5.0, 90)], [(0.5, 60), (5.0, 60)], valid=False)
    summary = summarize("gen:25/1", [bad])
    assert summary is not None and not summary.valid
    assert summarize("gen:25/1", [Row("gen:25/1", "auto", error="hard timeout")]) is None


def test_the_resume_file_gives_back_the_runs_at_the_same_limit(tmp_path: Path) -> None:
    path = tmp_path / "runs.jsonl"
    first = row("auto", [(0.5, 90), (60.0, 85)], [(0.5, 60), (60.0, 61)])
    append_resume(path, first, 3600.0)
    append_resume(path, row("fixed", [(0.5, 90)], [(0.5, 60)]), 60.0)
    assert read_resume(path, 3600.0) == {("gen:25/1", "auto"): first}
    assert read_resume(tmp_path / "none.jsonl", 3600.0) == {}


def test_the_portfolio_table_leaves_blank_what_a_run_did_not_reach() -> None:
    steps = row("auto", [(0.5, 90), (8.0, 85), (60.0, 80)], [(0.5, 60), (60.0, 61)])
    assert cells(steps, [10.0, 60.0], 60.0) == "85 | 60 | 80 | 61"
    assert cells(steps, [10.0, 60.0], 10.0) == "85 | 60 |  | "
    assert cells(Row("gen:25/1", "auto", error="hard timeout"), [10.0, 60.0], 60.0) == (
        "hard timeout |  |  | "
    )


def test_auto_without_a_plan_by_the_limit_is_worse_only_if_another_had_one() -> None:
    late = row("auto", [(12.0, 90)], [(12.0, 60)])
    nobody = row("fixed", [(11.0, 90)], [(11.0, 60)])
    assert never_worse({"auto": late, "fixed": nobody}, 10.0) == (True, True)
    assert never_worse({"auto": late, "fixed": row("fixed", [(9.0, 95)], [(9.0, 50)])}, 10.0) == (
        False,
        False,
    )
    assert never_worse({"auto": late, "fixed": late}, 12.0) == (True, True)


def test_short_sizes_run_only_to_the_smallest_limit() -> None:
    assert generated_size("gen:many-tools:200/3") == 200
    assert generated_size("facts/laser-station.yaml:swap radar-antenna") is None
    assert run_limit("gen:200/1", [10.0, 60.0], {100, 200}) == 10.0
    assert run_limit("gen:50/1", [10.0, 60.0], {100, 200}) == 60.0
    assert run_limit("gen:50/1", [10.0], set()) == 10.0  # `--limits 10` alone: 10 s a run
    assert run_limit("facts/laser-station.yaml:swap door1", [10.0, 60.0], {100, 200}) == 60.0

"""How far from the truth: every strategy for a long time on generated satellites.

Usage: python -m bench.long_run [--sizes 25] [--seeds 1,2,3] [--styles standard]
       [--strategies auto,incremental,fixed,bisect] [--time-limit 3600]
       [--memory-gib 8] [--resume FILE] [--dry-run] [--markdown FILE]

Each instance is the swap of the deep target of `rplanes generate --units N
--seed S --style STYLE`, named as bench/portfolio.py names it (`gen:N/S`,
`gen:STYLE:N/S`). Every strategy runs on it for the whole time limit, one
after the other (one run at a time has the whole machine), each in its own
process with an address-space cap: `auto` is the portfolio on every core,
`incremental`, `fixed` and `bisect` each formulation alone on one thread
(`auto1`, `auto` on one thread, may be asked too). The best makespan and the
bound over time are read off each run's progress lines (bench/portfolio.py's
worker), and every final plan is checked with rplanes.check.checker.

With `--resume FILE` each finished run is appended to FILE (JSON Lines) as it
ends, and the runs FILE already holds (same instance, strategy and time limit)
are not run again: a sweep stopped with Ctrl-C goes on where it stopped.
`--dry-run` says how many runs are left and how long they take at most.

Columns of the first table, per instance: the quick plan and the bound at the
start (the best of the strategies' own: each begins with the same list
scheduler and bound), the best plan any strategy reached (which, and the
seconds it took), the best bound any reached (which, when), best / best bound,
and which side moved: how far the best plan fell below the quick plan and the
best bound rose above the start bound, out of the gap at the start. The
second table has each run.
"""

from __future__ import annotations

import argparse
import sys
from dataclasses import dataclass
from pathlib import Path

from bench.portfolio import (
    VARIANTS,
    Row,
    append_resume,
    options,
    read_resume,
    run_isolated,
)
from bench.run import machine
from rplanes.search.portfolio import cores

STRATEGIES = ("auto", "incremental", "fixed", "bisect")


@dataclass(frozen=True)
class Reached:
    """A value one strategy reached, and when (seconds into its run)."""

    value: int
    strategy: str
    seconds: float


@dataclass(frozen=True)
class Summary:
    """What all strategies together reached on one instance."""

    task: str
    quick: int
    start_bound: int
    best: Reached
    bound: Reached
    valid: bool


def first_time(steps: list[tuple[float, int]], value: int) -> float:
    """Return the first second at which `steps` reached `value`."""
    return min(t for t, v in steps if v == value)


def lowest(row: Row) -> Reached:
    """Return the makespan of a run's final plan (its best, the one checked), and when it
    first came."""
    value = row.best[-1][1]
    return Reached(value, row.variant, first_time(row.best, value))


def highest(row: Row) -> Reached:
    """Return the highest bound a run reached, and when it first did."""
    value = max(v for _, v in row.bound)
    return Reached(value, row.variant, first_time(row.bound, value))


def summarize(task: str, rows: list[Row]) -> Summary | None:
    """Return the best plan and bound of a task's runs, None when every run failed."""
    ran = [r for r in rows if not r.error and r.best and r.bound]
    if not ran:
        return None
    # the quick plan and the bound each run began with (the first progress line)
    quick = min(r.best[0][1] for r in ran)
    start_bound = max(r.bound[0][1] for r in ran)
    bests = [lowest(r) for r in ran]
    bounds = [highest(r) for r in ran]
    best = min(bests, key=lambda b: (b.value, b.seconds))
    bound = min(bounds, key=lambda b: (-b.value, b.seconds))
    return Summary(task, quick, start_bound, best, bound, all(r.valid for r in ran))


def moved(summary: Summary) -> str:
    """Say how far each side moved, out of the gap between quick plan and start bound."""
    plan = summary.quick - summary.best.value
    bound = summary.bound.value - summary.start_bound
    gap = summary.quick - summary.start_bound
    left = summary.best.value - summary.bound.value
    return f"plan -{plan}, bound +{bound} (gap {gap} to {left})"


SUMMARY_HEADER = (
    "| instance | quick plan | bound at start | best plan | by | at s | best bound | by "
    "| at s | best / best bound | which side moved | valid |"
)


def summary_line(summary: Summary) -> str:
    ratio = summary.best.value / summary.bound.value if summary.bound.value else 1.0
    return (
        f"| {summary.task} | {summary.quick} | {summary.start_bound} "
        f"| {summary.best.value} | {summary.best.strategy} | {summary.best.seconds:.1f} "
        f"| {summary.bound.value} | {summary.bound.strategy} | {summary.bound.seconds:.1f} "
        f"| {ratio:.2f} | {moved(summary)} | {'yes' if summary.valid else 'INVALID'} |"
    )


RUN_HEADER = (
    "| instance | strategy | quick plan | best | at s | bound at start | bound | at s "
    "| proven at s | valid |"
)


def run_line(row: Row) -> str:
    if row.error or not row.best or not row.bound:
        return f"| {row.task} | {row.variant} | {row.error or 'no plan'} |" + " |" * 7
    best, bound = lowest(row), highest(row)
    proven = "" if row.proven_at is None else f"{row.proven_at:.1f}"
    return (
        f"| {row.task} | {row.variant} | {row.best[0][1]} | {best.value} | {best.seconds:.1f} "
        f"| {row.bound[0][1]} | {bound.value} | {bound.seconds:.1f} | {proven} "
        f"| {'yes' if row.valid else 'INVALID'} |"
    )


def task_names(args: argparse.Namespace) -> list[str]:
    return [
        f"gen:{'' if style == 'standard' else style + ':'}{size}/{seed}"
        for style in args.styles.split(",")
        if style
        for size in args.sizes.split(",")
        if size
        for seed in args.seeds.split(",")
        if seed
    ]


def sweep(
    names: list[str],
    strategies: list[str],
    args: argparse.Namespace,
    done: dict[tuple[str, str], Row],
    resume: Path | None,
) -> list[Row]:
    """Run every strategy on every instance, one at a time, but those already done."""
    runs: list[Row] = []
    for name in names:
        for strategy in strategies:
            row = done.get((name, strategy))
            if row is None:
                row = run_isolated(name, strategy, args.time_limit, args.memory_gib)
                if resume:
                    append_resume(resume, row, args.time_limit)
            runs.append(row)
            print(run_line(row), file=sys.stderr, flush=True)
    return runs


def main() -> int:
    parser = argparse.ArgumentParser(description=(__doc__ or "").splitlines()[0])
    parser.add_argument("--sizes", default="25", help="units, comma-separated")
    parser.add_argument("--seeds", default="1,2,3")
    parser.add_argument("--styles", default="standard", help="generator styles, comma-separated")
    parser.add_argument("--strategies", default=",".join(STRATEGIES), help=", ".join(VARIANTS))
    parser.add_argument("--time-limit", type=float, default=3600.0, help="seconds per run")
    # one run at a time: room for an hour of clingo's learnt constraints
    parser.add_argument("--memory-gib", type=float, default=8.0)
    parser.add_argument("--resume", metavar="FILE", help="JSON Lines of finished runs")
    parser.add_argument("--dry-run", action="store_true", help="count the runs and stop")
    parser.add_argument("--markdown", metavar="FILE", help="also write the tables here")
    args = parser.parse_args()
    strategies = [s for s in args.strategies.split(",") if s]
    for strategy in strategies:
        options(strategy, False, 1.0)  # an unknown strategy stops here, before any run
    resume = Path(args.resume) if args.resume else None
    done = read_resume(resume, args.time_limit) if resume else {}
    names = task_names(args)
    left = sum((n, s) not in done for n in names for s in strategies)
    print(
        f"{len(names)} instances x {len(strategies)} strategies x {args.time_limit:g} s: "
        f"{left} runs to go, {left * args.time_limit / 3600:.1f} h at most",
        file=sys.stderr,
        flush=True,
    )
    if args.dry_run:
        return 0
    try:
        runs = sweep(names, strategies, args, done, resume)
    except KeyboardInterrupt:
        where = (
            f"the runs that ended are in {resume}; the same command goes on"
            if resume
            else ("nothing kept (no --resume FILE)")
        )
        print(f"stopped: {where}", file=sys.stderr)
        return 130
    lines = [
        f"`python -m bench.long_run {' '.join(sys.argv[1:])}`",
        "",
        f"Machine: {machine()}; `auto` runs {cores()} threads, each formulation one. "
        f"Time limit {args.time_limit:g} s, memory cap {args.memory_gib:g} GiB per run.",
        "",
        SUMMARY_HEADER,
        "|" + " --- |" * 12,
    ]
    for name in names:
        summary = summarize(name, [r for r in runs if r.task == name])
        lines.append(summary_line(summary) if summary else f"| {name} | every run failed |")
    lines += ["", RUN_HEADER, "|" + " --- |" * 10, *(run_line(r) for r in runs)]
    print("\n".join(lines), flush=True)
    if args.markdown:
        Path(args.markdown).write_text("\n".join(lines) + "\n")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

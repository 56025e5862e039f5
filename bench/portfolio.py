"""Benchmark `auto` (the portfolio on every core) against each strategy alone, side by side.

Usage: python -m bench.portfolio [--limits 10,60] [--variants auto,auto1,incremental,...]
       [--laser] [--sizes 10,25,50,100,200] [--seeds 1] [--styles standard,deep,...]
       [--task "FILE:SCRIPT TARGET[;SCRIPT TARGET...]" ...] [--short 100,200]
       [--memory-gib 2] [--resume FILE] [--dry-run] [--markdown FILE]

Tasks: with `--laser`, every goal bench/run.py plans on the bundled models (the
laser station and the simple satellite); the swap of the deep target of
`rplanes generate --units N --seed S --style STYLE` for each size, seed and
style (`gen:N/S`, `gen:STYLE:N/S`); and each `--task`, a model file with its
goals (e.g. a bundled real model). Variants: `auto` is `rplanes solve`'s
default (the portfolio, one thread per core this process may use), `auto1` is
`auto` on one thread, `incremental`, `fixed` and `bisect` each formulation
alone (one thread, their defaults).

Each (task, variant) runs once, in its own process with an address-space cap,
for the largest limit (the smallest with `--short`); the best makespan and the
bound at each smaller limit are read off the progress lines as they came (the
bound rises on `lower bound N at T s` lines, the best falls on `makespan N at
T s` lines), so one run gives every column. Every final plan is checked with rplanes.check.checker.

To fit a sweep in the time there is: `--variants` picks the variants,
`--short SIZES` runs the generated tasks of those sizes only to the smallest
limit (their columns past it blank, and out of the count at those limits),
and `--dry-run` prints how many runs there are and how long they take at most
(a run that proves the optimum ends sooner). With `--resume FILE` each
finished run is appended to FILE (JSON Lines) as it ends and the runs FILE
holds are not run again: a sweep stopped with Ctrl-C goes on where it stopped.

Columns per limit L: the best makespan within L s, the bound then, and `*`
when the plan was proven optimal within L s. The last lines count, per limit,
the tasks where `auto` is at least as good as the best of the other variants
(its makespan no longer, its bound no lower).
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any

from bench.isolated import run_capped, serve_worker
from bench.run import SCRIPTS, machine, tasks
from rplanes import Goal, SolveOptions, check_plan, load_model, resolve_goals
from rplanes.generate.satellite import generate_model
from rplanes.model import Model
from rplanes.search.portfolio import cores
from rplanes.search.solve import solve_goals

ROOT = Path(__file__).resolve().parent.parent
VARIANTS = ("auto", "auto1", "incremental", "fixed", "bisect")
BUNDLED = ("laser-station", "simple-satellite")


@dataclass
class Row:
    """What one run measured: (seconds, value) steps of the best and the bound."""

    task: str
    variant: str
    best: list[tuple[float, int]] = field(default_factory=list)
    bound: list[tuple[float, int]] = field(default_factory=list)
    proven_at: float | None = None
    valid: bool = False
    error: str = ""

    def at(self, seconds: float) -> tuple[int | None, int | None, bool]:
        """Return the best makespan, the bound and whether proven within `seconds`."""
        best = [v for t, v in self.best if t <= seconds]
        bound = [v for t, v in self.bound if t <= seconds]
        proven = self.proven_at is not None and self.proven_at <= seconds
        return (
            min(best) if best else None,
            max(bound) if bound else None,
            proven,
        )


def task_names(args: argparse.Namespace) -> list[str]:
    """Return the names of the tasks asked, in order."""
    names: list[str] = []
    if args.laser:
        for task in tasks(list(BUNDLED), list(SCRIPTS)):
            goals = ";".join(f"{g.script} {g.target}" for g in task.goals)
            serial = "serial:" if task.serial else ""
            names.append(f"{serial}facts/{task.model}.yaml:{goals}")
    for style in (s for s in args.styles.split(",") if s):
        prefix = "" if style == "standard" else f"{style}:"
        for size in (n for n in args.sizes.split(",") if n):
            for seed in (s for s in args.seeds.split(",") if s):
                names.append(f"gen:{prefix}{size}/{seed}")
    return names + list(args.task)


def instance(name: str) -> tuple[Model, list[Goal], bool]:
    """Return the model, the goals and the serial mode of a task name."""
    if name.startswith("gen:"):
        *style, size = name.removeprefix("gen:").split(":")
        units, seed = (int(x) for x in size.split("/"))
        made = generate_model(units, seed, style=style[0] if style else "standard")
        return made.model, resolve_goals(made.model, made.goals()[:1]), False
    serial = name.startswith("serial:")
    path, goals = name.removeprefix("serial:").split(":", 1)
    model = load_model(ROOT / path if not Path(path).is_absolute() else Path(path))
    wanted = []
    for text in goals.split(";"):
        script, target, *spare = text.split()
        wanted.append(Goal(script, target, spare[0] if spare else None))
    return model, resolve_goals(model, wanted), serial


def options(variant: str, serial: bool, limit: float) -> SolveOptions:
    """Return the solve options of a variant."""
    if variant == "auto":
        return SolveOptions(serial=serial, time_limit=limit, threads=cores())
    if variant == "auto1":
        return SolveOptions(serial=serial, time_limit=limit, threads=1)
    if variant in ("incremental", "fixed", "bisect"):
        return SolveOptions(serial=serial, time_limit=limit, formulation=variant)
    raise SystemExit(f"unknown variant {variant!r} (one of {', '.join(VARIANTS)})")


def worker(name: str, variant: str, limit: float) -> Row:
    """Run one task with one variant in this process; return what it measured."""
    row = Row(name, variant)
    model, goals, serial = instance(name)
    began = time.perf_counter()

    def progress(message: str) -> None:
        now = time.perf_counter() - began
        words = message.replace(",", " ").split()
        if message.startswith("quick plan:"):  # quick plan: makespan X, lower bound Y (...)
            row.best.append((now, int(words[3])))
            row.bound.append((now, int(words[6])))
        elif message.startswith("makespan "):  # makespan N at T s (...)
            row.best.append((now, int(words[1])))
        elif message.startswith("lower bound "):  # lower bound N at T s (...)
            row.bound.append((now, int(words[2])))

    result = solve_goals(model, goals, options(variant, serial, limit), progress)
    ended = time.perf_counter() - began
    row.best.append((ended, result.plan.makespan))
    row.bound.append((ended, result.lower_bound))
    row.proven_at = ended if result.plan.optimal else None
    row.valid = check_plan(model, result.plan, serial=serial) == []
    return row


def run_isolated(name: str, variant: str, limit: float, memory_gib: float) -> Row:
    """Run `worker` in a fresh process with a memory cap and a hard timeout."""
    done = run_capped("bench.portfolio", [name, variant], limit, memory_gib)
    return row_from(done.data) if done.data is not None else Row(name, variant, error=done.error)


def row_from(data: dict[str, Any]) -> Row:
    """Return the row a JSON object holds, its (seconds, value) steps as tuples again."""
    steps = {key: [tuple(x) for x in data[key]] for key in ("best", "bound")}
    return Row(**{**data, **steps})


def read_resume(path: Path, limit: float) -> dict[tuple[str, str], Row]:
    """Return the runs a resume file (JSON Lines) holds at this limit, by (task, variant)."""
    done: dict[tuple[str, str], Row] = {}
    for text in path.read_text().splitlines() if path.exists() else []:
        if text.strip():
            data = json.loads(text)
            if data.pop("limit") == limit:  # a run at another limit measures something else
                done[(data["task"], data["variant"])] = row_from(data)
    return done


def append_resume(path: Path, row: Row, limit: float) -> None:
    """Add a finished run to a resume file, as it ends."""
    with path.open("a") as out:
        out.write(json.dumps({"limit": limit, **asdict(row)}) + "\n")


def generated_size(name: str) -> int | None:
    """Return the units of a generated task's name (`gen:STYLE:N/S`), None for others."""
    if not name.startswith("gen:"):
        return None
    return int(name.split(":")[-1].split("/")[0])


def run_limit(name: str, limits: list[float], short: set[int]) -> float:
    """Return how long a task runs: to the largest limit, or the smallest for short sizes."""
    return limits[0] if generated_size(name) in short else limits[-1]


def cells(row: Row, limits: list[float], ran: float) -> str:
    """Return a run's cells per limit; those past the limit it ran to stay blank."""
    if row.error:
        return " | ".join([row.error] + [""] * (2 * len(limits) - 1))
    out: list[str] = []
    for limit in limits:
        best, bound, proven = row.at(limit) if limit <= ran else (None, None, False)
        out.append("" if best is None else f"{best}{'*' if proven else ''}")
        out.append("" if bound is None else str(bound))
    return " | ".join(out)


def never_worse(rows: dict[str, Row], limit: float) -> tuple[bool, bool] | None:
    """Say whether `auto`'s best and bound within `limit` are at least the others' best."""
    if "auto" not in rows or rows["auto"].error:
        return None
    best, bound, _ = rows["auto"].at(limit)
    others = [r.at(limit) for v, r in rows.items() if v != "auto" and not r.error]
    bests = [b for b, _, _ in others if b is not None]
    bounds = [b for _, b, _ in others if b is not None]
    # no plan (or bound) by then is worse only when another variant had one
    plan_ok = not bests if best is None else not bests or best <= min(bests)
    bound_ok = not bounds if bound is None else not bounds or bound >= max(bounds)
    return plan_ok, bound_ok


def arguments() -> argparse.Namespace:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--limits", default="10,60", help="seconds, comma-separated")
    parser.add_argument("--variants", default=",".join(VARIANTS))
    parser.add_argument("--laser", action="store_true", help="every goal of the bundled models")
    parser.add_argument("--sizes", default="10,25,50,100,200")
    parser.add_argument("--seeds", default="1")
    parser.add_argument("--styles", default="standard", help="generator styles, comma-separated")
    parser.add_argument(
        "--short",
        default="",
        metavar="SIZES",
        help="generated sizes that run only to the smallest limit, comma-separated",
    )
    parser.add_argument(
        "--task", action="append", default=[], help='a model and its goals: "FILE:SCRIPT TARGET"'
    )
    parser.add_argument("--memory-gib", type=float, default=2.0)
    parser.add_argument("--resume", metavar="FILE", help="JSON Lines of finished runs")
    parser.add_argument("--dry-run", action="store_true", help="count the runs and stop")
    parser.add_argument("--markdown", metavar="FILE", help="also write the table here")
    return parser.parse_args()


def plan_runs(args: argparse.Namespace, limits: list[float]) -> list[tuple[str, float]]:
    """Return each task with the limit it runs to; with --dry-run, say how long at most."""
    short = {int(x) for x in args.short.split(",") if x}
    runs = [(name, run_limit(name, limits, short)) for name in task_names(args)]
    variants = len(args.variants.split(","))
    if args.dry_run:
        most = sum(limit for _, limit in runs) * variants
        print(
            f"{len(runs)} tasks x {variants} variants = {len(runs) * variants} runs, "
            f"{most:.0f} s ({most / 3600:.1f} h) if none ends before its limit"
        )
    return runs


def main() -> int:
    if serve_worker(worker):
        return 0
    args = arguments()
    limits = sorted(float(x) for x in args.limits.split(","))
    variants = args.variants.split(",")
    for variant in variants:
        options(variant, False, 1.0)  # an unknown variant stops here, before any run
    runs = plan_runs(args, limits)
    if args.dry_run:
        return 0
    resume = Path(args.resume) if args.resume else None
    heads = [f"{h} {limit:g} s" for limit in limits for h in ("best", "bound")]
    lines = [
        f"`python -m bench.portfolio {' '.join(sys.argv[1:])}`",
        "",
        f"Machine: {machine()}; `auto` runs {cores()} threads. A `*`: proven optimal by then.",
        "",
        "| task | variant | " + " | ".join(heads) + " | valid |",
        "|" + " --- |" * (3 + len(heads)),
    ]
    print("\n".join(lines), flush=True)
    tally = {limit: [0, 0, 0] for limit in limits}  # tasks, plan never worse, bound never worse
    done = {limit: read_resume(resume, limit) if resume else {} for limit in limits}
    for name, ran in runs:
        rows: dict[str, Row] = {}
        for variant in variants:
            row = done[ran].get((name, variant))
            if row is None:
                row = run_isolated(name, variant, ran, args.memory_gib)
                if resume:
                    append_resume(resume, row, ran)
            rows[variant] = row
            valid = "" if row.error else "yes" if row.valid else "INVALID"
            text = f"| {name} | {variant} | {cells(row, limits, ran)} | {valid} |"
            lines.append(text)
            print(text, flush=True)
        for limit in (x for x in limits if x <= ran):
            verdict = never_worse(rows, limit)
            if verdict is not None:
                tally[limit][0] += 1
                tally[limit][1] += verdict[0]
                tally[limit][2] += verdict[1]
    lines.append("")
    for limit, (count, plans, bounds) in tally.items():
        lines.append(
            f"Within {limit:g} s, `auto` against the best of the other variants: plan no "
            f"longer on {plans} of {count} tasks, bound no lower on {bounds} of {count}."
        )
    print("\n".join(lines[-len(tally) - 1 :]), flush=True)
    if args.markdown:
        Path(args.markdown).write_text("\n".join(lines) + "\n")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

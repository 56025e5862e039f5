"""Benchmark rplanes on every goal the tests plan, formulations side by side.

Usage: python bench/run.py [--time-limit S] [--formulations incremental,fixed,...]
       [--models laser-station,simple-satellite] [--scripts stow,swap,...]
       [--markdown FILE]

For each goal it prints ground time, solve time, makespan, the lower bound
rplanes.bounds.compute computes before solving, the quick serial plan's makespan, and
whether the optimum was proven, for each formulation in the same run. Every
plan is checked with rplanes.check.checker; a plan that fails is reported as INVALID.

A formulation may carry variants of the encodings: `incremental+nogap` adds
the no-gap dominance (asp/nogap.lp) in parallel mode too, `incremental-nogap`
drops it in serial mode too.
"""

from __future__ import annotations

import argparse
import os
import platform
import sys
import time
from dataclasses import dataclass
from pathlib import Path

import clingo

from rplanes import Goal, ModelError, SolveOptions, check_plan, load_model, resolve_goals
from rplanes.bounds.compute import compute_bounds
from rplanes.ground.facts import build_facts
from rplanes.ground.tasks import build_task_graph
from rplanes.model import default_start
from rplanes.search.solve import FORMULATION_NAMES, solve_goals

ROOT = Path(__file__).resolve().parent.parent
SCRIPTS = ("stow", "swap", "adjust-in", "adjust-out")


@dataclass(frozen=True)
class Task:
    """One benchmark instance: a model, its goals and the solving modes."""

    model: str
    goals: tuple[Goal, ...]
    serial: bool = False
    label: str = ""

    def name(self) -> str:
        text = " + ".join(f"{g.script} {g.target}" for g in self.goals)
        return f"{text}{' (serial)' if self.serial else ''}{self.label}"


def tasks(models: list[str], scripts: list[str], extra: bool = True) -> list[Task]:
    """Return every single goal the tests plan, then the multi-goal and durations ones."""
    out: list[Task] = []
    for name in models:
        model = load_model(ROOT / "facts" / f"{name}.yaml")
        for unit in model.units:
            for script in scripts:
                try:
                    goals = resolve_goals(model, [Goal(script, unit)])
                except ModelError:
                    continue  # the unit's table does not allow this script
                out.append(Task(name, tuple(goals)))
    if extra and "laser-station" in models:
        out.append(Task("laser-station", (Goal("stow", "radar-rt-cable"),), serial=True))
        out.append(
            Task(
                "laser-station", (Goal("swap", "radar-antenna"), Goal("stow", "comm-antenna-cable"))
            )
        )
    return out


def lower_bound(model_name: str, task: Task) -> int:
    """Return the lower bound rplanes computes before solving."""
    model = load_model(ROOT / "facts" / f"{model_name}.yaml")
    goals = resolve_goals(model, list(task.goals))
    start = default_start(model)
    graph = build_task_graph(build_facts(model, goals, start))
    return compute_bounds(graph, start, task.serial).lower


def options_for(name: str, task: Task, limit: float) -> SolveOptions:
    """Return the solve options a formulation name with its variants stands for."""
    base = name.replace("+nogap", "").replace("-nogap", "")
    if base not in FORMULATION_NAMES:
        raise ValueError(f"unknown formulation {name!r} (one of {', '.join(FORMULATION_NAMES)})")
    return SolveOptions(
        serial=task.serial,
        formulation=base,
        time_limit=limit,
        nogap=True if "+nogap" in name else False if "-nogap" in name else None,
    )


def run(task: Task, formulation: str, limit: float) -> dict[str, object]:
    """Solve one task with one formulation and return its row."""
    model = load_model(ROOT / "facts" / f"{task.model}.yaml")
    goals = resolve_goals(model, list(task.goals))
    options = options_for(formulation, task, limit)
    began = time.perf_counter()
    result = solve_goals(model, goals, options)
    wall = time.perf_counter() - began
    valid = not check_plan(model, result.plan, serial=task.serial)
    return {
        "ground": result.ground_seconds,
        "solve": result.solve_seconds,
        "wall": wall,
        "makespan": result.plan.makespan,
        "proven": result.plan.optimal,
        "lower": result.lower_bound,
        "quick": result.quick_makespan,
        "valid": valid,
    }


def machine() -> str:
    """Return one line naming this machine and the versions used."""
    cpu = platform.processor() or platform.machine()
    try:
        with open("/proc/cpuinfo", encoding="utf-8") as handle:
            for line in handle:
                if line.startswith("model name"):
                    cpu = line.split(":", 1)[1].strip()
                    break
    except OSError:
        pass
    return (
        f"{cpu}, {os.cpu_count()} cores; Python {platform.python_version()}, "
        f"clingo {clingo.__version__}"
    )


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--time-limit", type=float, default=60.0)
    parser.add_argument("--formulations", default="incremental,fixed")
    parser.add_argument("--models", default="laser-station,simple-satellite")
    parser.add_argument("--scripts", default=",".join(SCRIPTS))
    parser.add_argument(
        "--no-extra", action="store_true", help="skip the serial and multi-goal tasks"
    )
    parser.add_argument("--markdown", help="also write the table to this file")
    args = parser.parse_args()
    formulations = args.formulations.split(",")
    for f in formulations:
        try:
            options_for(f, Task("", ()), 0)
        except ValueError as exc:
            parser.error(str(exc))
    head = "| model | goal | lower bound | quick plan |"
    rule = "| --- | --- | ---: | ---: |"
    for f in formulations:
        head += f" {f}: ground s | solve s | makespan | proven |"
        rule += " ---: | ---: | ---: | :---: |"
    lines = [f"Machine: {machine()}. Time limit {args.time_limit:g} s per solve.", "", head, rule]
    print("\n".join(lines), flush=True)
    for task in tasks(args.models.split(","), args.scripts.split(","), not args.no_extra):
        row = f"| {task.model} | {task.name()} | {lower_bound(task.model, task)} |"
        quick = None
        cells = ""
        for f in formulations:
            r = run(task, f, args.time_limit)
            quick = r["quick"]
            mark = "yes" if r["proven"] else "no"
            if not r["valid"]:
                mark = "INVALID"
            cells += f" {r['ground']:.2f} | {r['solve']:.2f} | {r['makespan']} | {mark} |"
        row += f" {quick} |{cells}"
        lines.append(row)
        print(row, flush=True)
    if args.markdown:
        Path(args.markdown).write_text("\n".join(lines) + "\n", encoding="utf-8")
    return 0


if __name__ == "__main__":
    sys.exit(main())

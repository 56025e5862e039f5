"""Benchmark the two-arm list scheduler's improvers side by side.

Usage: python -m bench.list_quality [--sizes 25,50,100,200] [--seeds 1,2,3]
       [--methods noisy,search,balance] [--seconds 10] [--passes N]
       [--no-laser] [--workers 1] [--markdown FILE]

Per instance (the swap of the deep target of `rplanes generate --units N
--seed S`, and the deepest laser-station goals of bench/scale.py), each
method (a name of `IMPROVERS` in bench/list_improvers.py) starts from its own quick plan and then
improves it for `--seconds` of this process's CPU time (not wall time: the
machine may be shared):

- *noisy*, the first method: `list_plan` with the first rules
  (`FIRST_RULES`), then independent randomised passes;
- any other (*search*, *balance*): `list_plan` with every rule, then that
  search over sequences; with `--passes N` it runs exactly N passes instead,
  which gives the same makespans on any machine.

Columns: jobs, the lower bound (`rplanes.bounds.compute`), then per method its quick
plan, best makespan, passes and CPU seconds (quick plan included) and best /
lower bound, and whether every plan shown passes the independent checker.
`--workers N` runs N instances at once in their own processes (each method
still gets its own CPU seconds).
"""

from __future__ import annotations

import argparse
import sys
import time
from concurrent.futures import ProcessPoolExecutor
from dataclasses import dataclass
from pathlib import Path

from bench.list_improvers import FIRST_RULES, IMPROVERS
from bench.run import machine
from bench.scale import LASER_GOALS, instance
from rplanes import Goal, Plan, check_plan
from rplanes.bounds.compute import Bounds, compute_bounds
from rplanes.ground.facts import build_facts
from rplanes.ground.tasks import TaskGraph, build_task_graph
from rplanes.model import Model, StartState, default_start
from rplanes.plan import Step
from rplanes.quick.list_schedule import RULES, list_plan
from rplanes.quick.list_search import Budget, improve_list_plan
from rplanes.quick.list_search import Task as ListTask


@dataclass
class Outcome:
    """What one method made of one instance."""

    quick: int
    best: int
    passes: int
    cpu_s: float
    valid: bool


@dataclass
class Task:
    model: Model
    goals: list[Goal]
    graph: TaskGraph
    bounds: Bounds
    start: StartState

    def valid(self, steps: list[Step]) -> bool:
        return check_plan(self.model, Plan(self.model.name, self.goals, steps)) == []


def makespan(steps: list[Step]) -> int:
    return max((s.end for s in steps), default=0)


def task_of(name: str) -> Task:
    model, goals, _ = instance(name)
    start = default_start(model)
    graph = build_task_graph(build_facts(model, goals, start))
    return Task(model, goals, graph, compute_bounds(graph, start), start)


def run_method(task: Task, method: str, seconds: float, passes: int | None) -> Outcome:
    """Make the quick plan and improve it with `method` ("noisy" is the old one)."""
    began = time.process_time()
    rules = FIRST_RULES if method == "noisy" else tuple(RULES)
    args = (task.model, task.graph, task.bounds, task.start)
    quick = list_plan(*args, rules=rules)
    left = max(0.0, seconds - (time.process_time() - began))
    best, done = improve_list_plan(
        ListTask(*args),
        quick,
        Budget(left, passes=passes, clock=time.process_time),
        improver=IMPROVERS[method],
    )
    cpu = time.process_time() - began
    return Outcome(
        makespan(quick), makespan(best), done, cpu, task.valid(quick) and task.valid(best)
    )


def header(methods: list[str]) -> list[str]:
    cols = ["instance", "jobs", "lower bound"]
    for m in methods:
        cols += [f"{m} quick", f"{m} best", f"{m} passes", f"{m} CPU s"]
    cols += [f"{m} / lower" for m in methods] + ["valid"]
    align = ["---", "---:", "---:"] + ["---:"] * (5 * len(methods)) + [":---:"]
    return ["| " + " | ".join(cols) + " |", "| " + " | ".join(align) + " |"]


def line(name: str, task: Task, outcomes: list[Outcome]) -> str:
    lower = max(1, task.bounds.lower)
    cells = [name, str(len(task.graph.jobs)), str(task.bounds.lower)]
    for o in outcomes:
        cells += [str(o.quick), str(o.best), str(o.passes), f"{o.cpu_s:.1f}"]
    cells += [f"{o.best / lower:.2f}" for o in outcomes]
    cells.append("yes" if all(o.valid for o in outcomes) else "INVALID")
    return "| " + " | ".join(cells) + " |"


def row(name: str, methods: list[str], seconds: float, passes: int | None) -> str:
    """Return the table row of instance `name`, every method run on it in turn."""
    task = task_of(name)
    # the first method keeps its independent passes; only the searches count passes
    outcomes = [run_method(task, m, seconds, None if m == "noisy" else passes) for m in methods]
    return line(name, task, outcomes)


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--sizes", default="25,50,100,200")
    parser.add_argument("--seeds", default="1,2,3")
    parser.add_argument("--seconds", type=float, default=10.0, help="CPU seconds per method")
    parser.add_argument("--passes", type=int, help="run the search exactly this many passes")
    parser.add_argument("--methods", default="noisy,search,balance")
    parser.add_argument("--workers", type=int, default=1, help="instances run at once")
    parser.add_argument("--no-laser", action="store_true", help="leave out the laser goals")
    parser.add_argument("--markdown", metavar="FILE", help="also write the table here")
    args = parser.parse_args()
    names = [] if args.no_laser else [f"laser:{g}" for g in LASER_GOALS]
    names += [
        f"gen:{n}/{s}" for n in args.sizes.split(",") if n for s in args.seeds.split(",") if s
    ]
    methods = [m for m in args.methods.split(",") if m]
    unknown = [m for m in methods if m not in IMPROVERS]
    if unknown:
        parser.error(f"unknown method {', '.join(unknown)}: one of {', '.join(IMPROVERS)}")
    budget = f"{args.seconds:g} CPU s per method" + (
        f", the searches {args.passes} passes" if args.passes is not None else ""
    )
    lines = [
        f"`python -m bench.list_quality {' '.join(sys.argv[1:])}`",
        "",
        f"Machine: {machine()}. {budget}.",
        "",
        *header(methods),
    ]
    print("\n".join(lines), flush=True)
    n = len(names)
    with ProcessPoolExecutor(max(1, args.workers)) as pool:
        for text in pool.map(row, names, [methods] * n, [args.seconds] * n, [args.passes] * n):
            lines.append(text)
            print(text, flush=True)
    if args.markdown:
        Path(args.markdown).write_text("\n".join(lines) + "\n")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

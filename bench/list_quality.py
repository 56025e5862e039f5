"""Benchmark the two-arm list scheduler: the first method against the search, side by side.

Usage: python bench/list_quality.py [--sizes 25,50,100,200] [--seeds 1,2,3]
       [--seconds 10] [--passes N] [--no-laser] [--markdown FILE]

Per instance (the swap of the deep target of `rplanes generate --units N
--seed S`, and the deepest laser-station goals of bench/scale.py), both
methods start from their own quick plan and then improve it for `--seconds`
of this process's CPU time (not wall time: the machine may be shared):

- *old*: `list_plan` with the first rules (`FIRST_RULES`), then independent
  randomised passes (`improve_list_plan(method="noisy")`);
- *new*: `list_plan` with every rule, then the iterated greedy search over
  sequences (`method="search"`); with `--passes N` it runs exactly N passes
  instead, which gives the same makespans on any machine.

Columns: jobs, the lower bound (`rplanes.bounds`), each method's quick plan,
best makespan, passes and CPU seconds (quick plan included), best / lower
bound, and whether every plan shown passes the independent checker.
"""

from __future__ import annotations

import argparse
import sys
import time
from dataclasses import dataclass
from pathlib import Path

from run import machine  # bench/run.py, beside this script
from scale import LASER_GOALS, instance  # bench/scale.py, beside this script

from rplanes import Goal, Plan, check_plan
from rplanes.bounds import Bounds, compute_bounds
from rplanes.facts import build_facts
from rplanes.list_schedule import FIRST_RULES, RULES, improve_list_plan, list_plan
from rplanes.model import Model, StartState, default_start
from rplanes.plan import Step
from rplanes.tasks import TaskGraph, build_task_graph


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
        *args,
        quick,
        left,
        passes=passes,
        method=method,
        clock=time.process_time,
    )
    cpu = time.process_time() - began
    return Outcome(
        makespan(quick), makespan(best), done, cpu, task.valid(quick) and task.valid(best)
    )


HEADER = (
    "| instance | jobs | lower bound | old quick | old best | old passes | old CPU s "
    "| new quick | new best | new passes | new CPU s | old / lower | new / lower | valid |"
)


def line(name: str, task: Task, old: Outcome, new: Outcome) -> str:
    lower = max(1, task.bounds.lower)
    cells = [
        name,
        str(len(task.graph.jobs)),
        str(task.bounds.lower),
        *(str(x) for x in (old.quick, old.best, old.passes)),
        f"{old.cpu_s:.1f}",
        *(str(x) for x in (new.quick, new.best, new.passes)),
        f"{new.cpu_s:.1f}",
        f"{old.best / lower:.2f}",
        f"{new.best / lower:.2f}",
        "yes" if old.valid and new.valid else "INVALID",
    ]
    return "| " + " | ".join(cells) + " |"


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--sizes", default="25,50,100,200")
    parser.add_argument("--seeds", default="1,2,3")
    parser.add_argument("--seconds", type=float, default=10.0, help="CPU seconds per method")
    parser.add_argument("--passes", type=int, help="run the search exactly this many passes")
    parser.add_argument("--no-laser", action="store_true", help="leave out the laser goals")
    parser.add_argument("--markdown", metavar="FILE", help="also write the table here")
    args = parser.parse_args()
    names = [] if args.no_laser else [f"laser:{g}" for g in LASER_GOALS]
    names += [
        f"gen:{n}/{s}" for n in args.sizes.split(",") if n for s in args.seeds.split(",") if s
    ]
    budget = f"{args.seconds:g} CPU s per method" + (
        f", the search {args.passes} passes" if args.passes is not None else ""
    )
    lines = [
        f"`python bench/list_quality.py {' '.join(sys.argv[1:])}`",
        "",
        f"Machine: {machine()}. {budget}.",
        "",
        HEADER,
        "| --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: "
        "| ---: | ---: | :---: |",
    ]
    print("\n".join(lines), flush=True)
    for name in names:
        task = task_of(name)
        old = run_method(task, "noisy", args.seconds, None)
        new = run_method(task, "search", args.seconds, args.passes)
        text = line(name, task, old, new)
        lines.append(text)
        print(text, flush=True)
    if args.markdown:
        Path(args.markdown).write_text("\n".join(lines) + "\n")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

"""Measure the lower bound: an older revision's against this one's, with the best plans known.

Usage: python bench/bounds.py [--old REV] [--sizes 10,25,50,100,200] [--seeds 1,2,3]
       [--models laser-station,simple-satellite] [--repeat 3]

Instances: every goal of the bundled models that bench/run.py plans (with its
serial and two-goal tasks), then the swap of the deep target of `rplanes
generate --units N --seed S` for each size and seed. Columns: jobs; the
bound of revision `--old` (default: the commit before the bound2 work; its
rplanes/bounds/compute.py and rplanes/bounds/tools.py are read from git and run on
the same task graph) and this tree's; the *optimum* from docs/benchmarks.md's
"All goals" table (the makespan the solver reached, proven or reached horizon
by horizon; `-` where there is none); the makespan of the list-scheduled plan
(`rplanes.quick.list_schedule.list_plan`, checked by the independent checker);
*best / new*, the best known makespan over the new bound; and the CPU
seconds (`time.process_time`, least of `--repeat` runs) of each bound.

A new bound above the optimum or above a checked plan's makespan would be
wrong: the script marks such a row with `BAD` and exits 1.
"""

from __future__ import annotations

import argparse
import subprocess
import sys
import time
import types
from collections.abc import Callable
from dataclasses import dataclass

from run import ROOT, Task, machine, tasks  # bench/run.py, beside this script

from rplanes import Goal, Plan, check_plan, load_model, resolve_goals
from rplanes.bounds.compute import compute_bounds
from rplanes.ground.facts import build_facts
from rplanes.ground.tasks import TaskGraph, build_task_graph
from rplanes.load.generate import generate_model
from rplanes.model import Model, StartState, default_start
from rplanes.quick.list_schedule import list_plan

BASE = "48d78e3"  # main when the bound2 work began
Bound = Callable[[TaskGraph, StartState, bool], int]


def old_bound(rev: str) -> Bound:
    """Return the lower bound of revision `rev`, loaded from git beside this tree's."""

    def source(path: str) -> str:
        return subprocess.run(
            ["git", "show", f"{rev}:{path}"], cwd=ROOT, check=True, capture_output=True, text=True
        ).stdout

    def load(name: str, text: str) -> types.ModuleType:
        module = types.ModuleType(name)
        sys.modules[name] = module  # dataclasses look their module up
        exec(compile(text, f"{rev}:{name}", "exec"), module.__dict__)
        return module

    load("_old_bounds_tools", source("rplanes/bounds/tools.py"))
    text = source("rplanes/bounds/compute.py").replace("rplanes.bounds.tools", "_old_bounds_tools")
    module = load("_old_bounds", text)

    def bound(graph: TaskGraph, start: StartState, serial: bool) -> int:
        return int(module.compute_bounds(graph, start, serial).lower)

    return bound


def new_bound(graph: TaskGraph, start: StartState, serial: bool) -> int:
    return compute_bounds(graph, start, serial).lower


def timed(
    bound: Bound, graph: TaskGraph, start: StartState, serial: bool, repeat: int
) -> tuple[int, float]:
    """Return the bound and the least CPU seconds of `repeat` runs."""
    best = float("inf")
    value = 0
    for _ in range(repeat):
        began = time.process_time()
        value = bound(graph, start, serial)
        best = min(best, time.process_time() - began)
    return value, best


def optima() -> dict[tuple[str, str], int]:
    """Return the makespans of docs/benchmarks.md's "All goals" table, by model and goal."""
    out: dict[tuple[str, str], int] = {}
    section = False
    for line in (ROOT / "docs" / "benchmarks.md").read_text(encoding="utf-8").splitlines():
        if line.startswith("## "):
            section = line == "## All goals"
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if section and len(cells) == 8 and cells[6].isdigit():
            out[(cells[0], cells[1])] = int(cells[6])
    return out


@dataclass
class Instance:
    """One task to bound."""

    name: str
    model: Model
    goals: list[Goal]
    serial: bool = False
    optimum: int | None = None


def instances(models: list[str], sizes: list[int], seeds: list[int]) -> list[Instance]:
    known = optima()
    out: list[Instance] = []
    bundled: list[Task] = (
        tasks(models, ["stow", "swap", "adjust-in", "adjust-out"]) if models else []
    )
    for task in bundled:
        model = load_model(ROOT / "facts" / f"{task.model}.yaml")
        label = f"{task.model}: {task.name()}"
        optimum = known.get((task.model, task.name()))
        out.append(Instance(label, model, list(task.goals), task.serial, optimum))
    for units in sizes:
        for seed in seeds:
            generated = generate_model(units, seed)
            out.append(Instance(f"gen {units}/{seed}", generated.model, generated.goals()[:1]))
    return out


def row(instance: Instance, old: Bound, repeat: int) -> tuple[list[str], bool]:
    """Return one table row and whether the new bound is valid against the plans known."""
    model = instance.model
    goals = resolve_goals(model, instance.goals)
    start = default_start(model)
    graph = build_task_graph(build_facts(model, goals, start))
    old_value, old_s = timed(old, graph, start, instance.serial, repeat)
    new_value, new_s = timed(new_bound, graph, start, instance.serial, repeat)
    cells = [instance.name, str(len(graph.jobs)), str(old_value), str(new_value)]
    cells.append("-" if instance.optimum is None else str(instance.optimum))
    best = instance.optimum
    if instance.serial:
        cells.append("-")  # the list schedule plans two arms
    else:
        steps = list_plan(model, graph, compute_bounds(graph, start), start)
        listed = Plan(model.name, goals, steps)
        assert not check_plan(model, listed), instance.name
        cells.append(str(listed.makespan))
        best = listed.makespan if best is None else min(best, listed.makespan)
    ok = best is None or new_value <= best
    cells.append("-" if best is None else f"{best / max(1, new_value):.2f}")
    cells += [f"{old_s:.3f}", f"{new_s:.3f}", "" if ok else "BAD"]
    return cells, ok


HEADER = ["instance", "jobs", "old bound", "new bound", "optimum", "list plan", "best / new"]
HEADER += ["old CPU s", "new CPU s", ""]


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--old", default=BASE, help="the git revision to compare against")
    parser.add_argument("--models", default="laser-station,simple-satellite")
    parser.add_argument("--sizes", default="10,25,50,100,200")
    parser.add_argument("--seeds", default="1,2,3")
    parser.add_argument("--repeat", type=int, default=3)
    args = parser.parse_args()

    def numbers(text: str) -> list[int]:
        return [int(x) for x in text.split(",") if x]

    models = [m for m in args.models.split(",") if m]
    old = old_bound(args.old)
    print(f"Machine: {machine()}. Old bound: {args.old}.\n")
    print("| " + " | ".join(HEADER) + " |")
    print("| --- |" + " ---: |" * (len(HEADER) - 2) + " --- |")
    valid = True
    for instance in instances(models, numbers(args.sizes), numbers(args.seeds)):
        cells, ok = row(instance, old, args.repeat)
        valid = valid and ok
        print("| " + " | ".join(cells) + " |", flush=True)
    return 0 if valid else 1


if __name__ == "__main__":
    raise SystemExit(main())

"""Measure the lower bound: today's (`rplanes.bounds.compute`) and the destructive one on top.

Usage: python -m bench.bounds [--sizes 10,25,50,100,200] [--seeds 1,2,3]
       [--models laser-station,simple-satellite] [--repeat 3] [--seconds 2]

Instances: every goal of the bundled models that bench/run.py plans (with its
serial and two-goal tasks), then the swap of the deep target of `rplanes
generate --units N --seed S` for each size and seed. Columns: jobs; *today*,
the bound of `rplanes.bounds.compute.compute_bounds`; *new*, the destructive
bound on top of it (`rplanes.bounds.destructive`: the largest makespan that
propagation alone refutes, plus one, bisected from today's bound for at most
`--seconds`), with how many makespans it proposed; the *optimum* from
docs/benchmarks.md's "All goals" table (the makespan the solver reached,
proven or reached horizon by horizon; `-` where there is none); the makespan
of the list-scheduled plan (`rplanes.quick.list_schedule.list_plan`, checked
by the independent checker); *best / new*, the best known makespan over the
new bound; the CPU seconds (`time.process_time`, least of `--repeat` runs) of
today's bound and of the destructive one on top of it; and *atoms*, the start
atoms the schedule encoding grounds up to the list plan's makespan with
today's windows and with the windows narrowed under that makespan
(`rplanes.bounds.destructive.narrowed`, what `rplanes solve` grounds).

A new bound above the optimum or above a checked plan's makespan, or a
narrowed window that the list plan leaves, would be wrong: the script marks
such a row with `BAD` and exits 1.
"""

from __future__ import annotations

import argparse
import time
from collections.abc import Callable
from dataclasses import dataclass

from bench.run import ROOT, Task, machine, tasks
from rplanes import Goal, Plan, check_plan, load_model, resolve_goals
from rplanes.bounds.compute import Bounds, compute_bounds
from rplanes.bounds.destructive import destructive_bound, narrowed
from rplanes.decode.replay import plan_starts
from rplanes.generate.satellite import generate_model
from rplanes.ground.facts import build_facts
from rplanes.ground.tasks import TaskGraph, build_task_graph
from rplanes.model import Model, StartState, default_start
from rplanes.quick.list_schedule import list_plan
from rplanes.search.solve import ground_estimate

Bound = Callable[[TaskGraph, StartState, bool], int]


def today_bound(graph: TaskGraph, start: StartState, serial: bool) -> int:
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
        # the makespans reached by each formulation (columns 7, 11, ...): the least
        reached = [int(c) for c in cells[6::4] if c.isdigit()] if len(cells) >= 8 else []
        if section and reached:
            out[(cells[0], cells[1])] = min(reached)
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


def row(instance: Instance, repeat: int, seconds: float) -> tuple[list[str], bool]:
    """Return one table row and whether the new bound is valid against the plans known."""
    model = instance.model
    goals = resolve_goals(model, instance.goals)
    start = default_start(model)
    graph = build_task_graph(build_facts(model, goals, start))
    today, today_s = timed(today_bound, graph, start, instance.serial, repeat)
    bounds = compute_bounds(graph, start, instance.serial)
    new_s = float("inf")
    for _ in range(repeat):
        began = time.process_time()
        found = destructive_bound(graph, bounds, instance.serial, seconds)
        new_s = min(new_s, time.process_time() - began)
    new_value = max(today, found.lower)
    cells = [instance.name, str(len(graph.jobs)), str(today), f"{new_value} ({found.tried})"]
    cells.append("-" if instance.optimum is None else str(instance.optimum))
    best = instance.optimum
    ok = True
    if instance.serial:
        cells.append("-")  # the list schedule plans two arms
        atoms = "-"
    else:
        steps = list_plan(model, graph, bounds, start)
        listed = Plan(model.name, goals, steps)
        assert not check_plan(model, listed), instance.name
        cells.append(str(listed.makespan))
        best = listed.makespan if best is None else min(best, listed.makespan)
        shaved = narrowed(graph, bounds, listed.makespan)
        ok = _inside(graph, shaved, listed)
        before = ground_estimate(graph, bounds, listed.makespan)
        atoms = f"{before} -> {ground_estimate(graph, shaved, listed.makespan)}"
    ok = ok and (best is None or new_value <= best)
    cells.append("-" if best is None else f"{best / max(1, new_value):.2f}")
    cells += [f"{today_s:.3f}", f"{new_s:.3f}", atoms, "" if ok else "BAD"]
    return cells, ok


def _inside(graph: TaskGraph, bounds: Bounds, plan: Plan) -> bool:
    """Say whether every job of `plan` starts inside its window under `plan.makespan`."""
    for atom in plan_starts(plan, graph):
        job, t = atom.arguments[1], atom.arguments[2].number
        if job in graph.jobs and not (
            bounds.earliest[job] <= t <= plan.makespan - bounds.tail[job]
        ):
            return False
    return True


HEADER = ["instance", "jobs", "today", "new (tried)", "optimum", "list plan", "best / new"]
HEADER += ["today CPU s", "new CPU s", "atoms today -> narrowed", ""]


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--models", default="laser-station,simple-satellite")
    parser.add_argument("--sizes", default="10,25,50,100,200")
    parser.add_argument("--seeds", default="1,2,3")
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument(
        "--seconds", type=float, default=2.0, help="the destructive bound's time per task"
    )
    args = parser.parse_args()

    def numbers(text: str) -> list[int]:
        return [int(x) for x in text.split(",") if x]

    models = [m for m in args.models.split(",") if m]
    print(f"Machine: {machine()}.\n")
    print("| " + " | ".join(HEADER) + " |")
    print("| --- |" + " ---: |" * (len(HEADER) - 2) + " --- |")
    valid = True
    for instance in instances(models, numbers(args.sizes), numbers(args.seeds)):
        cells, ok = row(instance, args.repeat, args.seconds)
        valid = valid and ok
        print("| " + " | ".join(cells) + " |", flush=True)
    return 0 if valid else 1


if __name__ == "__main__":
    raise SystemExit(main())

"""Solve with the windows narrowed under the quick plan's makespan and without, side by side.

Usage: python -m bench.narrowed [--time-limit 30] [--sizes 10,25,50] [--seeds 1]
       [--goals "swap radar-antenna,swap comm-receiver-transmitter"] [--ground-only]
       [--repeat 1]

With `SolveOptions(narrow=True)`, `rplanes.solve_goals` (formulation auto)
grounds the schedule with each job's window narrowed by
`rplanes.bounds.destructive.narrowed` when it grounds every tick up to the
quick plan's makespan (the fixed and bisecting formulations); *plain* is the
default, today's windows of `rplanes.bounds.compute`. For each laser-station goal given and
the swap of the deep target of each generated satellite: the grounded atoms
and rules (clingo's statistics), seconds, makespan, lower bound and status,
the two runs one after the other (`--repeat N`: N pairs, the narrowed run
first in every second pair). Every plan goes through the checker.
clingo's atoms and rules after the solve include what the neighbourhood
search adds; `--ground-only` instead grounds the schedule up to the quick
plan's makespan once per kind of window, without solving, and prints its
symbolic atoms, its `start/3` atoms and the seconds of grounding.
"""

from __future__ import annotations

import argparse
import time

from clingo import Number

from bench.run import ROOT, machine
from rplanes import Goal, Plan, SolveOptions, check_plan, load_model, resolve_goals
from rplanes.bounds.compute import compute_bounds
from rplanes.bounds.destructive import narrowed
from rplanes.generate.satellite import generate_model
from rplanes.ground.facts import build_facts
from rplanes.ground.tasks import build_task_graph
from rplanes.model import Model, default_start
from rplanes.search import solve as solving
from rplanes.search.session import bound_facts, ceiling, control
from rplanes.search.strategy import FIXED, Strategy


def run(model: Model, goals: list[Goal], limit: float, narrow: bool) -> list[str]:
    """Return the row cells of one solve."""
    options = SolveOptions(time_limit=limit, narrow=narrow)
    began = time.perf_counter()
    result = solving.solve_goals(model, resolve_goals(model, goals), options)
    seconds = time.perf_counter() - began
    assert result.plan is not None
    assert not check_plan(model, result.plan)
    return [
        str(result.atoms),
        str(result.rules),
        f"{seconds:.1f}",
        str(result.plan.makespan),
        str(result.lower_bound),
        result.status.name.lower(),
    ]


def ground(model: Model, goals: list[Goal], narrow: bool) -> list[str]:
    """Return the grounding's symbolic atoms, start atoms and seconds, up to the quick plan."""
    resolved = resolve_goals(model, goals)
    start = default_start(model)
    facts = build_facts(model, resolved, start)
    graph = build_task_graph(facts)
    bounds = compute_bounds(graph, start)
    quick = Plan(model.name, resolved, solving.quick_steps(model, graph, bounds, start, False))
    if narrow:
        bounds = narrowed(graph, bounds, quick.makespan)
    known = [*facts, *bound_facts(bounds), ceiling(quick.makespan)]
    ctl = control(SolveOptions(), Strategy(FIXED), known)
    began = time.perf_counter()
    ctl.ground([("base", [])])
    ctl.ground([("step", [Number(t)]) for t in range(quick.makespan + 1)])
    seconds = time.perf_counter() - began
    starts = sum(1 for _ in ctl.symbolic_atoms.by_signature("start", 3))
    return [str(len(ctl.symbolic_atoms)), str(starts), f"{seconds:.1f}"]


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--time-limit", type=float, default=30.0)
    parser.add_argument("--sizes", default="10,25,50")
    parser.add_argument("--seeds", default="1")
    parser.add_argument("--goals", default="swap radar-antenna,swap comm-receiver-transmitter")
    parser.add_argument("--ground-only", action="store_true", help="ground, do not solve")
    parser.add_argument("--repeat", type=int, default=1, help="pairs of runs per task")
    args = parser.parse_args()
    cases: list[tuple[str, Model, list[Goal]]] = []
    laser = load_model(ROOT / "facts" / "laser-station.yaml")
    for text in [g for g in args.goals.split(",") if g]:
        script, target = text.split()
        cases.append((f"laser-station: {text}", laser, [Goal(script, target)]))
    for units in [int(x) for x in args.sizes.split(",") if x]:
        for seed in [int(x) for x in args.seeds.split(",") if x]:
            made = generate_model(units, seed)
            cases.append((f"gen {units}/{seed} swap", made.model, made.goals()[:1]))
    print(f"Machine: {machine()}. Time limit {args.time_limit:g} s.\n")
    head = ["atoms", "rules", "s", "makespan", "lower", "status"]
    if args.ground_only:
        head = ["atoms", "start atoms", "ground s"]
    cells = ["task", *[f"plain {h}" for h in head], *[f"narrowed {h}" for h in head]]
    print("| " + " | ".join(cells) + " |")
    print("| --- |" + " ---: |" * (len(cells) - 1))
    for name, model, goals in cases:
        for n in range(args.repeat):
            first = n % 2 == 1  # the narrowed run first in every second pair
            if args.ground_only:
                plain, narrow = ground(model, goals, False), ground(model, goals, True)
            elif first:
                narrow = run(model, goals, args.time_limit, True)
                plain = run(model, goals, args.time_limit, False)
            else:
                plain = run(model, goals, args.time_limit, False)
                narrow = run(model, goals, args.time_limit, True)
            label = f"{name} (narrowed first)" if first and not args.ground_only else name
            print("| " + " | ".join([label, *plain, *narrow]) + " |", flush=True)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

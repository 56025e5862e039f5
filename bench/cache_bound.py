"""Measure what the tool changes along a chain (`rplanes.bounds.cache`) add to the bound.

Usage: python -m bench.cache_bound [--sizes 10,25,50] [--seeds 1,2,3]
       [--models laser-station] [--styles many-tools] [--serial] [--repeat 3]

Instances: those of bench/bounds.py (every goal of the bundled models, with
their serial and two-goal tasks, then the swap of the deep target of
`rplanes generate --units N --seed S`), then the same for each of
`--styles` (`--style STYLE`); with `--serial` each generated one also in
serial mode. Columns: jobs; *without*, the bound
of `rplanes.bounds.compute.compute_bounds` with the chain's tool changes left
out; *with*, the bound as it is; the chain's tool ticks (*chain*) against the
forced ones (`_forced_tool_ticks`); the *optimum* from docs/benchmarks.md
(`-` where there is none); and the CPU seconds (`time.process_time`, least
of `--repeat` runs) of the chain term alone. A bound above the optimum would
be wrong: the row says `BAD` and the script exits 1.
"""

from __future__ import annotations

import argparse
import time
from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import replace
from graphlib import TopologicalSorter

import rplanes.bounds.compute
from bench.bounds import Instance, instances
from bench.run import machine
from rplanes import resolve_goals
from rplanes.bounds.cache import chain_change_ticks
from rplanes.bounds.compute import _forced_tool_ticks, compute_bounds
from rplanes.bounds.graph import number_jobs
from rplanes.bounds.tools import tool_precedences
from rplanes.generate.satellite import generate_model
from rplanes.ground.facts import build_facts
from rplanes.ground.tasks import build_task_graph
from rplanes.model import default_start

HEADER = ("task", "jobs", "without", "with", "chain", "forced", "optimum", "chain CPU s")


@contextmanager
def without_chain() -> Iterator[None]:
    """Compute the bound as if the chain term counted nothing."""
    kept = rplanes.bounds.compute.chain_change_ticks
    rplanes.bounds.compute.chain_change_ticks = lambda *_: 0
    try:
        yield
    finally:
        rplanes.bounds.compute.chain_change_ticks = kept


def generated(
    models: list[str], sizes: list[int], seeds: list[int], args: argparse.Namespace
) -> list[Instance]:
    """Return bench/bounds.py's instances, then each style's, then the serial ones."""
    out = instances(models, sizes, seeds)
    for style in [s for s in args.styles.split(",") if s]:
        for units in sizes:
            for seed in seeds:
                made = generate_model(units, seed, style=style)
                out.append(Instance(f"gen {style} {units}/{seed}", made.model, made.goals()[:1]))
    if args.serial:
        out += [
            replace(i, name=f"{i.name} (serial)", serial=True) for i in out if i.optimum is None
        ]
    return out


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--models", default="laser-station")
    parser.add_argument("--sizes", default="10,25,50")
    parser.add_argument("--seeds", default="1,2,3")
    parser.add_argument("--styles", default="many-tools")
    parser.add_argument("--serial", action="store_true")
    parser.add_argument("--repeat", type=int, default=3)
    args = parser.parse_args()

    def numbers(text: str) -> list[int]:
        return [int(x) for x in text.split(",") if x]

    models = [m for m in args.models.split(",") if m]
    print(f"Machine: {machine()}.\n")
    print("| " + " | ".join(HEADER) + " |")
    print("| --- |" + " ---: |" * (len(HEADER) - 1))
    valid = True
    for instance in generated(models, numbers(args.sizes), numbers(args.seeds), args):
        start = default_start(instance.model)
        goals = resolve_goals(instance.model, instance.goals)
        graph = build_task_graph(build_facts(instance.model, goals, start))
        with without_chain():
            before = compute_bounds(graph, start, instance.serial).lower
        after = compute_bounds(graph, start, instance.serial).lower
        numbered = tool_precedences(number_jobs(graph)[0])
        preds = numbered.preds()
        order = list(TopologicalSorter({j: preds.get(j, []) for j in numbered.jobs}).static_order())
        seconds = float("inf")
        for _ in range(args.repeat):
            began = time.process_time()
            chain = chain_change_ticks(numbered, start, order)
            seconds = min(seconds, time.process_time() - began)
        optimum = instance.optimum
        bad = optimum is not None and after > optimum
        valid = valid and not bad
        cells = [
            instance.name + (" BAD" if bad else ""),
            str(len(graph.jobs)),
            str(before),
            str(after),
            str(chain),
            str(_forced_tool_ticks(numbered, start)),
            "-" if optimum is None else str(optimum),
            f"{seconds:.3f}",
        ]
        print("| " + " | ".join(cells) + " |", flush=True)
    return 0 if valid else 1


if __name__ == "__main__":
    raise SystemExit(main())

"""Benchmark rplanes as structures grow: generated satellites, variants side by side.

Usage: python -m bench.scale [--sizes 10,25,50,100,200] [--seeds 1,2,3]
       [--styles standard,deep,...] [--variants incremental,bisect,auto+lns0]
       [--time-limit 60] [--memory-gib 2] [--laser] [--markdown FILE]

Each instance is the swap of the deep target of `rplanes generate --units N
--seed S --style STYLE` (its dismantle set has N units), named `gen:N/S` for
the standard style and `gen:STYLE:N/S` for the others (docs/generator.md);
`--laser` adds the deepest goals of the bundled laser-station. Each (instance,
variant) runs in its own process with the time limit and an address-space cap
of `--memory-gib`, so its peak memory is its own and a run that would need
more fails as "out of memory" instead of taking the machine down. Every plan
is checked with rplanes.check.checker.

Columns: jobs (acts, unplugs and plugs), *bound* (rplanes.bounds.compute, before
solving), *lower bound* (what is proven at the end: the optimum when proven,
else the highest horizon refuted or the bound), the quick plan's
makespan and when it came (the first plan shown), the best makespan and when
it came, best / lower bound, whether all three objective levels were proven,
clingo's ground size (atoms, rules), grounding and solving seconds, and the
peak resident memory of the process.

Variants: `auto`, `incremental`, `fixed` and `bisect` are rplanes.search.solve's
formulations (with their defaults); `+nolimit` lifts the ground limit,
`+limit5000` sets it; `+lns0` turns the large-neighbourhood search off, `+lns2`
gives it two seconds per neighbourhood; `+threads2` runs clingo with two
threads (`--parallel-mode=2`).
"""

from __future__ import annotations

import argparse
import resource
import sys
import time
from dataclasses import dataclass, replace
from pathlib import Path

from bench.isolated import run_capped, serve_worker
from bench.run import machine
from rplanes import Goal, SolveOptions, check_plan, load_model, resolve_goals
from rplanes.bounds.compute import compute_bounds
from rplanes.generate.satellite import generate_model
from rplanes.ground.facts import build_facts
from rplanes.ground.tasks import build_task_graph
from rplanes.load.loader import dismantle_set
from rplanes.model import Model, default_start
from rplanes.search.solve import solve_goals

ROOT = Path(__file__).resolve().parent.parent
LASER_GOALS = ("swap radar-antenna", "swap comm-receiver-transmitter", "swap radar-power-cable")


@dataclass
class Row:
    """What one run measured."""

    instance: str
    variant: str
    dismantled: int = 0
    jobs: int = 0
    bound: int = 0  # rplanes.bounds.compute before solving
    lower: int = 0  # what is proven at the end (the optimum when proven)
    quick: int = 0
    quick_s: float = 0.0
    best: int = 0
    best_s: float = 0.0
    proven: bool = False
    valid: bool = False
    atoms: int = 0
    rules: int = 0
    ground_s: float = 0.0
    solve_s: float = 0.0
    peak_mb: float = 0.0
    error: str = ""


def instance(name: str) -> tuple[Model, list[Goal], int]:
    """Return the model, goals and dismantle-set size of an instance name."""
    if name.startswith("laser:"):
        model = load_model(ROOT / "facts" / "laser-station.yaml")
        script, target = name.split(":", 1)[1].split()
        goals = resolve_goals(model, [Goal(script, target)])
        return model, goals, len(dismantle_set(model, target))
    *style, size = name.removeprefix("gen:").split(":")
    units, seed = (int(x) for x in size.split("/"))
    generated = generate_model(units, seed, style=style[0] if style else "standard")
    goals = resolve_goals(generated.model, generated.goals()[:1])
    return generated.model, goals, generated.dismantle_size


def options(variant: str, limit: float) -> SolveOptions:
    name, *extras = variant.split("+")
    out = SolveOptions(time_limit=limit, formulation=name)
    for extra in extras:
        if extra == "nolimit":
            out = replace(out, ground_limit=None)
        elif extra.startswith("limit"):  # +limit5000: ground at most 5000 start atoms
            out = replace(out, ground_limit=int(extra[5:]))
        elif extra.startswith("lns"):  # +lns1: one second per neighbourhood; +lns0: off
            out = replace(out, lns=float(extra[3:] or 1))
        elif extra == "threads2":
            out = replace(out, threads=2)
        else:
            raise SystemExit(f"unknown variant part +{extra}")
    return out


def worker(name: str, variant: str, limit: float) -> Row:
    """Run one instance with one variant in this process; return what it measured."""
    row = Row(name, variant)
    began = time.perf_counter()
    stamps: dict[str, float] = {}

    def progress(message: str) -> None:
        now = time.perf_counter() - began
        if message.startswith("quick plan"):
            stamps["quick"] = now
        elif message.startswith("makespan"):
            stamps["best"] = now

    model, goals, row.dismantled = instance(name)
    result = solve_goals(model, goals, options(variant, limit), progress)
    row.lower, row.quick = result.lower_bound, result.quick_makespan
    row.quick_s = stamps.get("quick", 0.0)
    row.best = result.plan.makespan
    row.best_s = stamps.get("best", row.quick_s) if row.best < row.quick else row.quick_s
    row.proven = result.plan.optimal
    row.valid = check_plan(model, result.plan) == []
    row.atoms, row.rules = result.atoms, result.rules
    row.ground_s, row.solve_s = result.ground_seconds, result.solve_seconds
    start = default_start(model)
    graph = build_task_graph(build_facts(model, goals, start))
    row.jobs, row.bound = len(graph.jobs), compute_bounds(graph, start).lower
    row.peak_mb = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
    return row


def run_isolated(name: str, variant: str, limit: float, memory_gib: float) -> Row:
    """Run `worker` in a fresh process with a memory cap and a hard timeout."""
    done = run_capped("bench.scale", [name, variant], limit, memory_gib)
    return Row(**done.data) if done.data is not None else Row(name, variant, error=done.error)


HEADER = (
    "| instance | units | jobs | variant | bound | lower bound | quick plan | at s | best "
    "| at s | best / lower | proven | valid | atoms | rules | ground s | solve s | peak MB |"
)


def line(row: Row) -> str:
    if row.error:
        return f"| {row.instance} | | | {row.variant} | {row.error} |" + " |" * 14
    ratio = row.best / row.lower if row.lower else 1.0
    return (
        f"| {row.instance} | {row.dismantled} | {row.jobs} | {row.variant} | {row.bound} "
        f"| {row.lower} "
        f"| {row.quick} | {row.quick_s:.2f} | {row.best} | {row.best_s:.2f} | {ratio:.2f} "
        f"| {'yes' if row.proven else 'no'} | {'yes' if row.valid else 'INVALID'} "
        f"| {row.atoms} | {row.rules} | {row.ground_s:.1f} | {row.solve_s:.1f} "
        f"| {row.peak_mb:.0f} |"
    )


def main() -> int:
    if serve_worker(worker):
        return 0
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--sizes", default="10,25,50,100,200")
    parser.add_argument("--seeds", default="1,2,3")
    parser.add_argument("--styles", default="standard", help="generator styles, comma-separated")
    parser.add_argument("--variants", default="incremental,bisect")
    parser.add_argument("--time-limit", type=float, default=60.0)
    parser.add_argument("--memory-gib", type=float, default=2.0)
    parser.add_argument("--laser", action="store_true", help="add the deep laser-station goals")
    parser.add_argument("--markdown", metavar="FILE", help="also write the table here")
    args = parser.parse_args()
    names = [f"laser:{g}" for g in LASER_GOALS] if args.laser else []
    styles = [f"{style}:" if style != "standard" else "" for style in args.styles.split(",")]
    names += [
        f"gen:{style}{n}/{s}"
        for style in styles
        for n in args.sizes.split(",")
        if n
        for s in args.seeds.split(",")
        if s
    ]
    lines = [
        f"`python -m bench.scale {' '.join(sys.argv[1:])}`",
        "",
        f"Machine: {machine()}. Time limit {args.time_limit:g} s, memory cap "
        f"{args.memory_gib:g} GiB per run.",
        "",
        HEADER,
        "|" + " --- |" * 18,
    ]
    print("\n".join(lines), flush=True)
    for name in names:
        for variant in args.variants.split(","):
            text = line(run_isolated(name, variant, args.time_limit, args.memory_gib))
            lines.append(text)
            print(text, flush=True)
    if args.markdown:
        Path(args.markdown).write_text("\n".join(lines) + "\n")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

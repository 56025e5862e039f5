"""Benchmark real jobs against the workaround: the same models with and without them.

Usage: python bench/workaround.py [--sizes 10,25,50,100,200] [--seeds 1,2]
       [--features sites,copies,action-tools,hand-over,stay-off,storage,all]
       [--time-limit 60]
       [--threads N] [--memory-gib 2] [--no-battery] [--markdown FILE]

Each generated instance is the swap of the deep target of `rplanes generate
--units N --seed S` with one feature of real jobs (`--sites`, `--copies 2`,
`--action-tools`, `--hand-over`, `--stay-off 1`, `--storage 2`, or `all` of the
first four), solved twice: as written
with the feature (`real`) and as the same model had to be written without it
(`workaround`: `rplanes generate ... --workaround`; no sites, one tool name per
copy, no tool of an action's own, no hand-over). The bundled Hubble battery
change (facts/hubble-sm4-battery.yaml) is compared with its own workaround,
written the same way, on `--threads` threads (every core by default, as `rplanes solve`
runs). Each run is its own process with the time limit and a
memory cap; every plan is checked with rplanes.check.checker.

Columns: jobs, *bound* (rplanes.bounds.compute before solving), *lower bound*
(proven at the end), the quick plan's makespan, the best makespan and the
seconds to it, best / lower bound, whether the optimum was proven, valid.
The two sides' makespans are not comparable as plans of one robot (the
workaround's model says other things); what the table measures is what
realism costs the search: the gap and the time to the best plan.
"""

from __future__ import annotations

import argparse
import platform
import re
import sys
import time
from dataclasses import asdict, dataclass
from pathlib import Path

import clingo

from rplanes import Goal, SolveOptions, check_plan, model_from_text, resolve_goals
from rplanes.bounds.compute import compute_bounds
from rplanes.generate.real import RealOptions, realize
from rplanes.generate.satellite import generate_model
from rplanes.ground.facts import build_facts
from rplanes.ground.tasks import build_task_graph
from rplanes.model import Model, default_start
from rplanes.search.portfolio import cores
from rplanes.search.solve import solve_goals

ROOT = Path(__file__).resolve().parent.parent
if not __package__:  # run by path, `python bench/workaround.py`: the package is the folder above
    sys.path.insert(0, str(ROOT))
from bench.isolated import run_capped, serve_worker  # noqa: E402

BATTERY = ROOT / "facts" / "hubble-sm4-battery.yaml"
BATTERY_GOAL = Goal("swap", "battery-module", "new-battery-module")
FOUND = re.compile(r"makespan (\d+) at ([0-9.]+) s")
FEATURES = {
    "sites": RealOptions(sites=True),
    "copies": RealOptions(copies=2),
    "action-tools": RealOptions(action_tools=True),
    "hand-over": RealOptions(hand_over=True),
    "stay-off": RealOptions(stay_off=1),
    "storage": RealOptions(storage=2),
    "all": RealOptions(sites=True, copies=2, action_tools=True, hand_over=True),
}


def battery_workaround(text: str) -> str:
    """The battery change as it had to be written without real jobs: no sites or travel,
    one pistol-grip tool per spacewalker by name (the new module and one latch bound to
    the second), the module's tool the pistol-grip tool for all its actions (its bolts
    need it), no hand-over."""
    out, skip = [], False
    for line in text.splitlines():
        if line.startswith(("sites:", "travel:")):
            skip = True
            continue
        if skip and (line.startswith("  ") or not line.strip()):
            continue
        skip = False
        line = line.replace("[{pistol-grip-tool: 2}]", "[pistol-grip-tool, pistol-grip-tool-2]")
        line = line.replace("  hand-over: true", "  hand-over: false")
        line = line.replace(", pistol-grip-tool]", "]")
        line = line.replace("    tool: bare # the connectors", "    tool: pistol-grip-tool #")
        for part in ("new-battery-module: {family: battery-module", "bay2-latch-2: {family: latch"):
            line = line.replace(part, f"{part}, tool: pistol-grip-tool-2")  # the second one's
        out.append(line)
    return "\n".join(out) + "\n"


@dataclass
class Row:
    """What one run measured."""

    instance: str
    feature: str
    side: str  # "real" or "workaround"
    dismantled: int = 0
    jobs: int = 0
    bound: int = 0
    lower: int = 0
    quick: int = 0
    best: int = 0
    best_s: float = 0.0
    proven: bool = False
    valid: bool = False
    error: str = ""


def instance(name: str, feature: str, side: str) -> tuple[Model, list[Goal], int]:
    """Return the model, goals and dismantle-set size of one run."""
    if name == "battery":
        text = BATTERY.read_text()
        if side == "workaround":
            text = battery_workaround(text)
        model = model_from_text(text, f"battery ({side})")
        return model, resolve_goals(model, [BATTERY_GOAL]), 0
    units, seed = (int(x) for x in name.removeprefix("gen:").split("/"))
    generated = generate_model(units, seed)
    options = FEATURES[feature]
    if side == "workaround":
        options = RealOptions(**{**asdict(options), "workaround": True})
    model = model_from_text(realize(generated.text, options), f"{name} {feature} {side}")
    goals = resolve_goals(model, generated.goals()[:1])
    return model, goals, generated.dismantle_size


def worker(name: str, feature: str, side: str, threads: str, limit: float) -> Row:
    """Run one instance in this process on `threads` threads; return what it measured."""
    row = Row(name, feature, side)
    began = time.perf_counter()
    stamps: dict[str, float] = {}

    def progress(message: str) -> None:
        found = FOUND.match(message)
        if message.startswith("quick plan"):
            stamps.setdefault("quick", time.perf_counter() - began)
        elif found:  # a better plan, and when the solve found it
            stamps[found.group(1)] = float(found.group(2))

    model, goals, row.dismantled = instance(name, feature, side)
    options = SolveOptions(time_limit=limit, threads=int(threads))
    result = solve_goals(model, goals, options, progress)
    row.lower, row.quick = result.lower_bound, result.quick_makespan
    row.best = result.plan.makespan
    row.best_s = stamps.get(str(row.best), stamps.get("quick", 0.0))
    row.proven = result.plan.optimal
    row.valid = check_plan(model, result.plan) == []
    start = default_start(model)
    graph = build_task_graph(build_facts(model, goals, start))
    row.jobs, row.bound = len(graph.jobs), compute_bounds(graph, start).lower
    return row


def run_isolated(
    name: str, feature: str, side: str, threads: int, limit: float, memory_gib: float
) -> Row:
    """Run `worker` in a fresh process with a memory cap and a hard timeout."""
    done = run_capped("bench.workaround", [name, feature, side, str(threads)], limit, memory_gib)
    return Row(**done.data) if done.data is not None else Row(name, feature, side, error=done.error)


HEADER = (
    "| instance | feature | side | units | jobs | bound | lower bound | quick plan | best "
    "| at s | best / lower | proven | valid |"
)


def line(row: Row) -> str:
    if row.error:
        return f"| {row.instance} | {row.feature} | {row.side} | {row.error} |" + " |" * 9
    ratio = row.best / row.lower if row.lower else 1.0
    return (
        f"| {row.instance} | {row.feature} | {row.side} | {row.dismantled or ''} | {row.jobs} "
        f"| {row.bound} | {row.lower} | {row.quick} | {row.best} | {row.best_s:.2f} "
        f"| {ratio:.2f} | {'yes' if row.proven else 'no'} | {'yes' if row.valid else 'INVALID'} |"
    )


def machine() -> str:
    return f"{platform.machine()}, Python {platform.python_version()}, clingo {clingo.__version__}"


def main() -> int:
    if serve_worker(worker):
        return 0
    parser = argparse.ArgumentParser(description=(__doc__ or "").splitlines()[0])
    parser.add_argument("--sizes", default="10,25,50,100,200")
    parser.add_argument("--seeds", default="1,2")
    parser.add_argument("--features", default=",".join(FEATURES))
    parser.add_argument("--time-limit", type=float, default=60.0)
    parser.add_argument(
        "--threads", type=int, default=cores(), help="threads per solve (default: every core)"
    )
    parser.add_argument("--memory-gib", type=float, default=2.0)
    parser.add_argument("--no-battery", action="store_true", help="leave the battery change out")
    parser.add_argument("--markdown", metavar="FILE", help="also write the table here")
    args = parser.parse_args()
    features = [f for f in args.features.split(",") if f]
    unknown = [f for f in features if f not in FEATURES]
    if unknown:
        raise SystemExit(f"unknown feature {unknown[0]}: one of {', '.join(FEATURES)}")
    runs = [] if args.no_battery else [("battery", "all")]
    runs += [
        (f"gen:{n}/{s}", feature)
        for n in args.sizes.split(",")
        if n
        for s in args.seeds.split(",")
        if s
        for feature in features
    ]
    lines = [
        f"`python bench/workaround.py {' '.join(sys.argv[1:])}`",
        "",
        f"Machine: {machine()}; {args.threads} threads. Time limit {args.time_limit:g} s, "
        f"memory cap {args.memory_gib:g} GiB per run.",
        "",
        HEADER,
        "|" + " --- |" * 13,
    ]
    print("\n".join(lines), flush=True)
    for name, feature in runs:
        for side in ("real", "workaround"):
            row = run_isolated(name, feature, side, args.threads, args.time_limit, args.memory_gib)
            text = line(row)
            lines.append(text)
            print(text, flush=True)
    if args.markdown:
        Path(args.markdown).write_text("\n".join(lines) + "\n")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

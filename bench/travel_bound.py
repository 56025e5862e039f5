"""Measure the site-aware part of the lower bound (rplanes.bounds.travel).

Usage: python -m bench.travel_bound [--sizes 10,25,50] [--seeds 1]
       [--features sites,all] [--no-battery]

Instances: the swap of the deep target of `rplanes generate --units N --seed S`
with `--sites` (`sites`) or with every real-jobs feature (`all`: `--sites
--copies 2 --action-tools --hand-over`), and the bundled battery change
(facts/hubble-sm4-battery.yaml, optimum 48). Columns: jobs; *before*, the
bound without the travel terms (`compute_bounds` with them switched off);
*after*, with them; the seconds of the bound with them; the quick plan's
makespan (`-` where the quick plan finds none). A bound above the quick plan
is wrong: the row is marked `BAD` and the script exits 1.
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path
from unittest import mock

from rplanes import Goal, model_from_text, resolve_goals
from rplanes.bounds.compute import compute_bounds
from rplanes.errors import NoPlanError
from rplanes.generate.real import RealOptions, realize
from rplanes.generate.satellite import generate_model
from rplanes.ground.facts import build_facts
from rplanes.ground.tasks import build_task_graph
from rplanes.model import Model, default_start
from rplanes.quick.whole import quick_plan

ROOT = Path(__file__).resolve().parent.parent
FEATURES = {
    "sites": RealOptions(sites=True),
    "all": RealOptions(sites=True, copies=2, action_tools=True, hand_over=True),
}
BATTERY_OPTIMUM = 48


def _instances(args: argparse.Namespace) -> list[tuple[str, Model, list[Goal]]]:
    out = []
    for feature in args.features.split(","):
        for units in (int(x) for x in args.sizes.split(",")):
            for seed in (int(x) for x in args.seeds.split(",")):
                generated = generate_model(units, seed)
                text = realize(generated.text, FEATURES[feature])
                model = model_from_text(text, f"gen {units}/{seed} {feature}")
                goals = resolve_goals(model, generated.goals()[:1])
                out.append((f"gen {units}/{seed} {feature}", model, goals))
    if not args.no_battery:
        model = model_from_text((ROOT / "facts" / "hubble-sm4-battery.yaml").read_text(), "b")
        goal = Goal("swap", "battery-module", "new-battery-module")
        out.append(("battery", model, resolve_goals(model, [goal])))
    return out


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--sizes", default="10,25,50")
    parser.add_argument("--seeds", default="1")
    parser.add_argument("--features", default="sites,all")
    parser.add_argument("--no-battery", action="store_true")
    args = parser.parse_args()
    bad = False
    print("| instance | jobs | before | after | s | quick |")
    print("| --- | --- | --- | --- | --- | --- |")
    for name, model, goals in _instances(args):
        start = default_start(model)
        graph = build_task_graph(build_facts(model, goals, start))
        with mock.patch("rplanes.bounds.compute.travel_varies", lambda graph: False):
            before = compute_bounds(graph, start).lower
        began = time.perf_counter()
        after = compute_bounds(graph, start).lower
        seconds = time.perf_counter() - began
        try:
            quick: int | None = quick_plan(model, goals).makespan
        except NoPlanError:
            quick = None
        wrong = (quick is not None and after > quick) or (
            name == "battery" and after > BATTERY_OPTIMUM
        )
        bad = bad or wrong
        shown = "-" if quick is None else str(quick)
        mark = " BAD" if wrong else ""
        print(
            f"| {name} | {len(graph.jobs)} | {before} | {after} | {seconds:.2f} | {shown} |{mark}"
        )
    return 1 if bad else 0


if __name__ == "__main__":
    raise SystemExit(main())

"""Replanning against solving: the time of a replan from cut points of a plan (docs/replan.md).

Usage: python bench/replan.py [--goals "SCRIPT UNIT [SPARE]" ...] [--every N]
       [--time-limit S] [--lost]

For each laser-station goal: solve it (the original), then replan the
optimal plan with no fault from every N-th tick (0, N, 2N, ... up to its
makespan) and, with `--lost`, with each arm lost at those ticks. Every
timeline goes through the independent checker. It prints one Markdown row per
goal: the original's makespan and seconds; the no-fault replans' count, how
many kept a proven optimum, the slowest and how it compares with the
original (the largest replan/original ratio); the lost-arm replans' count, how
many were proven optimal, how many have no safe end, and the slowest.
Times are CPU seconds of this process for the whole call (grounding included), so
that other load on the machine changes them little.
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

from rplanes import Goal, SolveOptions, check_plan, load_model, plan, replan, resolve_goals
from rplanes.errors import NoPlanError
from rplanes.model import Faults, Model
from rplanes.plan import Plan

ROOT = Path(__file__).resolve().parent.parent
DEFAULT = [
    "stow radar-rt-cable",
    "swap door1 new-door",
    "adjust-in screw1",
    "stow radar-power-cable",
    "swap radar-receiver-transmitter new-receiver-transmitter",
    "stow radar-antenna",
]


def _lost(model: Model, base: Plan, ticks: list[int], limit: float) -> str:
    count = proven = unsafe = 0
    worst = 0.0
    for at in ticks:
        for arm in model.robot.arms:
            count += 1
            began = time.process_time()
            try:
                result = replan(
                    model, base, at, Faults(lost_arms=(arm,)), SolveOptions(time_limit=limit)
                )
            except NoPlanError:
                unsafe += 1
                worst = max(worst, time.process_time() - began)
                continue
            worst = max(worst, time.process_time() - began)
            assert result.plan is not None and check_plan(model, result.plan) == []
            proven += int(result.plan.optimal)
    return f"{count} | {proven} | {unsafe} | {worst:.2f}"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--goals", nargs="*", default=DEFAULT)
    parser.add_argument("--every", type=int, default=5, help="ticks between cut points")
    parser.add_argument("--time-limit", type=float, default=60.0)
    parser.add_argument("--lost", action="store_true", help="also replan with each arm lost")
    ns = parser.parse_args()
    model = load_model(ROOT / "facts" / "laser-station.yaml")
    head = "| goal | makespan | solve s | replans | proven | slowest s | slowest / solve |"
    rule = "| --- | --- | --- | --- | --- | --- | --- |"
    if ns.lost:
        head += " lost-arm replans | proven | no safe end | slowest s |"
        rule += " --- | --- | --- | --- |"
    print(head)
    print(rule)
    for text in ns.goals:
        goal = Goal(*text.split())
        goals = resolve_goals(model, [goal])
        options = SolveOptions(time_limit=ns.time_limit)
        began = time.process_time()
        base = plan(model, goals, options).plan
        seconds = time.process_time() - began
        assert base is not None and check_plan(model, base) == []
        ticks = list(range(0, base.makespan + 1, ns.every))
        kept, worst = 0, 0.0
        for at in ticks:
            began = time.process_time()
            timeline = replan(model, base, at, None, options).plan
            worst = max(worst, time.process_time() - began)
            assert timeline is not None and check_plan(model, timeline) == []
            kept += int(timeline.optimal and timeline.makespan == base.makespan)
        row = f"| {text} | {base.makespan}{'' if base.optimal else ' (unproven)'} | {seconds:.2f} |"
        row += f" {len(ticks)} | {kept} | {worst:.2f} | {worst / seconds:.2f} |"
        if ns.lost:
            row += f" {_lost(model, base, ticks, ns.time_limit)} |"
        print(row, flush=True)


if __name__ == "__main__":
    main()

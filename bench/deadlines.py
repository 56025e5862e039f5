"""What deadlines and optional goals cost (docs/deadlines.md).

Usage: python -m bench.deadlines [--time-limit S]

Deadlines: for each goal, a solve with no deadline, one at the optimum and one a
tick below it (refuted, then the shortest plan searched without the deadline),
each with its outcome and CPU seconds. Optional goals: for each case, the goals
done and dropped, how many bounded solves the choice asked, their CPU seconds,
and the CPU seconds of one solve of the goals it chose, with no deadline. Every
plan goes through the checker; CPU seconds, since the machine may be shared.
"""

from __future__ import annotations

import argparse
import time
from dataclasses import dataclass
from pathlib import Path

from bench.run import machine
from rplanes import DeadlineError, Goal, Model, SolveOptions, check_plan, load_model, plan
from rplanes.search.optional import goal_text

FACTS = Path(__file__).resolve().parent.parent / "facts"
# (model, goal, optimum)
DEADLINES = [
    ("laser-station", "stow radar-rt-cable", 30),
    ("simple-satellite", "stow data-cable", 31),
    ("laser-station", "swap blanket", 25),
]


@dataclass(frozen=True)
class OptionalCase:
    model: str
    goals: tuple[str, ...]
    optional: tuple[str, ...]
    deadline: int


OPTIONAL = [
    # independent goals: the greedy pass
    OptionalCase("simple-satellite", ("stow door-a",), ("stow power-cable", "stow screw-b1"), 12),
    OptionalCase("simple-satellite", ("stow door-a",), ("stow screw-b1", "stow power-cable"), 12),
    # screw-b1 is behind door-b: the search branches
    OptionalCase("simple-satellite", ("stow door-a",), ("stow door-b", "stow screw-b1"), 12),
    # the screws stay out: the goal alone (30 ticks) misses the deadline, with them it fits
    OptionalCase("laser-station", ("stow radar-rt-cable",), ("stow screw1", "stow screw2"), 25),
]


def goal(text: str) -> Goal:
    words = text.split()
    return Goal(words[0], words[1], words[2] if len(words) > 2 else None)


def timed(model: Model, goals: list[Goal], options: SolveOptions) -> tuple[str, float, int]:
    """Solve; return (outcome, CPU seconds, bounded solves asked)."""
    solves: list[str] = []
    began = time.process_time()
    try:
        result = plan(model, goals, options, progress=solves.append)
    except DeadlineError as error:
        return error.reason, time.process_time() - began, _count(solves)
    seconds = time.process_time() - began
    assert result.plan is not None and check_plan(model, result.plan) == []
    proven = "proven" if result.plan.optimal else "not proven"
    return f"makespan {result.plan.makespan} ({proven})", seconds, _count(solves)


def _count(progress: list[str]) -> int:
    return sum(1 for line in progress if line.startswith("quick plan:"))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--time-limit", type=float, default=60.0, help="seconds per solve")
    limit = parser.parse_args().time_limit
    models = {
        name: load_model(FACTS / f"{name}.yaml") for name in ("laser-station", "simple-satellite")
    }
    print(f"Machine: {machine()}. Time limit {limit:g} s.\n")
    print("| model | goal | deadline | outcome | CPU s |")
    print("| --- | --- | --- | --- | --- |")
    for name, text, optimum in DEADLINES:
        for deadline in (None, optimum, optimum - 1):
            options = SolveOptions(deadline=deadline, time_limit=limit)
            outcome, seconds, _ = timed(models[name], [goal(text)], options)
            shown = "none" if deadline is None else str(deadline)
            print(f"| {name} | {text} | {shown} | {outcome} | {seconds:.2f} |", flush=True)
    print()
    print(
        "| model | goals | optional, first first | deadline | done | solves | CPU s | "
        "one solve of the goals done, CPU s |"
    )
    print("| --- | --- | --- | --- | --- | --- | --- | --- |")
    for case in OPTIONAL:
        model = models[case.model]
        goals = [goal(t) for t in case.goals]
        optional = tuple(goal(t) for t in case.optional)
        options = SolveOptions(deadline=case.deadline, optional=optional, time_limit=limit)
        began = time.process_time()
        result = plan(model, goals, options)
        seconds = time.process_time() - began
        assert result.plan is not None and check_plan(model, result.plan) == []
        _, once, _ = timed(model, [*goals, *result.done], SolveOptions(time_limit=limit))
        _, _, solves = timed(model, goals, options)
        done = ", ".join(goal_text(g) for g in result.done) or "none"
        print(
            f"| {case.model} | {', '.join(case.goals)} | {', '.join(case.optional)} | "
            f"{case.deadline} | {done} (makespan {result.plan.makespan}) | {solves} | "
            f"{seconds:.2f} | {once:.2f} |",
            flush=True,
        )


if __name__ == "__main__":
    main()

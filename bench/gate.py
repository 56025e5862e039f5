"""What the answer gate costs: the checker's time on each plan against the solve's.

Usage: python -m bench.gate [--time-limit S] [--models laser-station] [--scripts stow,swap]

Every plan `solve_goals` returns has passed the independent checker
(rplanes.check.gate). For each goal of bench/run.py's list this solves once
(the gate included in the wall time), then times the same check on the plan
returned (the mean of 5 runs) and prints both and their ratio; the last line sums them.
"""

from __future__ import annotations

import argparse
import sys
import time

from bench.run import ROOT, SCRIPTS, tasks
from rplanes import check_plan, load_model, resolve_goals
from rplanes.search.solve import SolveOptions, solve_goals


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--time-limit", type=float, default=60.0)
    parser.add_argument("--models", default="laser-station")
    parser.add_argument("--scripts", default=",".join(SCRIPTS))
    args = parser.parse_args()
    total_solve = total_check = 0.0
    print(f"{'goal':50} {'solve s':>9} {'check s':>9} {'check %':>8}")
    for task in tasks(args.models.split(","), args.scripts.split(",")):
        model = load_model(ROOT / "facts" / f"{task.model}.yaml")
        goals = resolve_goals(model, list(task.goals))
        options = SolveOptions(serial=task.serial, time_limit=args.time_limit)
        began = time.perf_counter()
        result = solve_goals(model, goals, options)
        solve = time.perf_counter() - began
        runs = []
        for _ in range(5):
            began = time.perf_counter()
            assert check_plan(model, result.plan, serial=task.serial) == []
            runs.append(time.perf_counter() - began)
        check = sum(runs) / len(runs)
        total_solve, total_check = total_solve + solve, total_check + check
        print(f"{task.name():50} {solve:9.3f} {check:9.4f} {100 * check / solve:7.2f}%")
    share = 100 * total_check / total_solve if total_solve else 0.0
    print(f"{'all':50} {total_solve:9.3f} {total_check:9.4f} {share:7.2f}%")
    return 0


if __name__ == "__main__":
    sys.exit(main())

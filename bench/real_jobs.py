"""Benchmark the bundled real job: the Hubble STIS repair's main goals, one solve.

    python bench/real_jobs.py [--time-limit 60] [--threads 2]

Prints a markdown table row: the quick plan, the lower bound, the makespan,
when the final makespan was known and when the bound reached its last value,
the whole solve's seconds, the gap to the bound (makespan / lower bound) and
what is proven (yes: every objective level; makespan: the makespan only). The plan goes
through the independent checker; an invalid one prints INVALID.
"""

from __future__ import annotations

import argparse
import re
import time
from pathlib import Path

from rplanes import Goal, SolveOptions, Status, check_plan, load_model, plan
from rplanes.plan import gap_ratio

ROOT = Path(__file__).resolve().parents[1]
MODEL = ROOT / "facts" / "hubble-sm4-stis.yaml"
GOALS = (Goal("swap", "lvps-2", "new-lvps-2"), Goal("swap-and-test", "old-cover", "new-cover"))
FOUND = re.compile(r"makespan (\d+) at ([0-9.]+) s")
RISE = re.compile(r"lower bound (\d+) at ([0-9.]+) s")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--time-limit", type=float, default=60.0)
    parser.add_argument("--threads", type=int, default=2)
    args = parser.parse_args()
    model = load_model(MODEL)
    said: list[tuple[float, str]] = []
    began = time.perf_counter()
    options = SolveOptions(time_limit=args.time_limit, threads=args.threads)
    result = plan(model, GOALS, options, progress=lambda m: said.append((time.perf_counter(), m)))
    total = time.perf_counter() - began
    assert result.plan is not None
    valid = check_plan(model, result.plan) == []
    makespan, bound = result.plan.makespan, result.lower_bound
    found = [(float(m.group(2)), int(m.group(1))) for _, text in said if (m := FOUND.match(text))]
    rises = [(float(m.group(2)), int(m.group(1))) for _, text in said if (m := RISE.match(text))]
    # the quick plan's makespan is known before the search starts (0 s)
    final = (
        0.0 if result.quick_makespan == makespan else min(t for t, ms in found if ms == makespan)
    )
    proved = min((t for t, b in rises if b == bound), default=0.0)
    print(
        "| quick plan | lower bound | makespan | makespan at s | bound at s | total s | "
        "makespan / lower bound | proven |"
    )
    print("| ---: | ---: | ---: | ---: | ---: | ---: | ---: | :---: |")
    proven = (
        "yes"
        if result.status is Status.OPTIMAL
        else "makespan"
        if (result.lower_bound == result.plan.makespan)
        else "no"
    )
    print(
        f"| {result.quick_makespan} | {result.lower_bound} | "
        f"{makespan if valid else 'INVALID'} | {final:.2f} | {proved:.2f} | {total:.1f} | "
        f"{gap_ratio(makespan, bound):.2f} | {proven} |"
    )


if __name__ == "__main__":
    main()

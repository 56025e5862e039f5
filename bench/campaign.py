"""The fault campaign's regression table, and the robust plans measured by it (docs/replan.md).

Usage: python bench/campaign.py [--model FILE] [--goals "SCRIPT UNIT [SPARE]" ...]
       [--every K] [--workers N] [--time-limit S] [--write]

For each goal: solve it (the plain optimum, found by a search whose path does
not depend on the machine's speed: `--formulation fixed --lns 0`) and
`rplanes solve --robust` it the same way,
then run the fault campaign (`rplanes campaign`: each arm lost, each unit the
plan acts on from the tick stuck, at every K-th tick) on both plans. It prints
two Markdown tables: the plain optimum's outcomes (kept, restored, no safe
end, unknown, timelines the checker rejects, and the campaign's wall time),
and the plain optimum against the robust one (makespans, exposed ticks, and
the fault ticks that leave no safe end). With `--write` it puts both into
docs/replan.md between the markers, in place of the previous ones.
"""

from __future__ import annotations

import argparse
import re
import sys
import tempfile
import time
from collections import Counter
from pathlib import Path

from rplanes import load_model
from rplanes.campaign.cases import FAULT_KINDS, LOST_ARM, STUCK, CaseOptions, campaign_cases
from rplanes.campaign.run import ERROR, KEPT, NO_SAFE_END, RESTORED, UNKNOWN, run_campaign
from rplanes.load.goals import parse_goal
from rplanes.load.loader import resolve_goals
from rplanes.model import Model
from rplanes.parallel.results import Record
from rplanes.plan import Plan
from rplanes.search.options import SolveOptions
from rplanes.search.robust import solve_robust
from rplanes.search.solve import solve_goals

ROOT = Path(__file__).resolve().parent.parent
DOC = ROOT / "docs" / "replan.md"
BEGIN, END = "<!-- bench/campaign.py: begin -->", "<!-- bench/campaign.py: end -->"
# The plain optimum as `rplanes solve --formulation fixed --lns 0` finds it: one branch
# and bound from the quick plan, whose path (so which optimal plan) does not depend on
# the machine's speed, as the default's timed neighbourhood search does.
PLAIN = SolveOptions(formulation="fixed", lns=0.0)
SMALL = ["adjust-in screw1", "swap door1 new-door", "swap blanket new-blanket", "stow door1"]


def campaign(
    model: Model, text: str, path: str, plan: Plan, args: argparse.Namespace
) -> tuple[list[Record], float]:
    options = CaseOptions(time_limit=args.time_limit)
    cases = campaign_cases(model, text, path, plan, args.every, FAULT_KINDS, options)
    began = time.perf_counter()
    with tempfile.TemporaryDirectory() as folder:
        ran = run_campaign(cases, f"{folder}/c.jsonl", workers=args.workers, progress=False)
    return list(ran.records.values()), time.perf_counter() - began


def dead_ends(records: list[Record], kind: str) -> int:
    return sum(r["fault"] == kind and r["status"] == NO_SAFE_END for r in records)


def tables(args: argparse.Namespace) -> str:
    path = str(args.model)
    text = Path(path).read_text(encoding="utf-8")
    model = load_model(path)
    outcomes = [
        "| goal | makespan | faults | kept | restored | no safe end | unknown "
        "| invalid | seconds |",
        "| --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: |",
    ]
    robust_rows = [
        "| goal | makespan plain / robust | exposed ticks plain / robust "
        "| lost arm, no safe end: plain / robust | stuck unit, no safe end: plain / robust |",
        "| --- | ---: | ---: | ---: | ---: |",
    ]
    for written in args.goals:
        goals = resolve_goals(model, [parse_goal(written)])
        plain = solve_goals(model, goals, PLAIN).plan
        robust = solve_robust(model, goals, PLAIN)
        records, seconds = campaign(model, text, path, plain, args)
        count = Counter(r["status"] for r in records)
        invalid = sum(r["valid"] is False for r in records)
        unknown = count[UNKNOWN] + count[ERROR]
        outcomes.append(
            f"| {written} | {plain.makespan} | {len(records)} | {count[KEPT]} | {count[RESTORED]} "
            f"| {count[NO_SAFE_END]} | {unknown} | {invalid} | {seconds:.1f} |"
        )
        hardened, _ = campaign(model, text, path, robust.result.plan, args)
        robust_rows.append(
            f"| {written} | {plain.makespan} / {robust.result.plan.makespan} "
            f"| {robust.plain_exposed} / {robust.exposed} "
            f"| {dead_ends(records, LOST_ARM)} / {dead_ends(hardened, LOST_ARM)} "
            f"| {dead_ends(records, STUCK)} / {dead_ends(hardened, STUCK)} |"
        )
        print(outcomes[-1], robust_rows[-1], sep="\n", file=sys.stderr)
    every = "every tick" if args.every == 1 else f"every {args.every} ticks"
    command = "python bench/campaign.py " + " ".join(f'--goals "{g}"' for g in args.goals)
    command += f" --every {args.every}" if args.every != 1 else ""
    return "\n".join(
        [
            f"`{command} --write` ({Path(path).name}, {every}, {args.time_limit:g} s per "
            f"replan; seconds: the wall time of the plain optimum's campaign on "
            f"{args.workers} workers):",
            "",
            *outcomes,
            "",
            *robust_rows,
        ]
    )


def write(doc: Path, table: str) -> None:
    text = doc.read_text(encoding="utf-8")
    block = f"{BEGIN}\n{table}\n{END}"
    pattern = re.compile(re.escape(BEGIN) + ".*?" + re.escape(END), re.S)
    if not pattern.search(text):
        raise SystemExit(f"{doc}: no markers {BEGIN} ... {END} to write the table between")
    doc.write_text(pattern.sub(lambda _m: block, text), encoding="utf-8")


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--model", default=str(ROOT / "facts" / "laser-station.yaml"))
    parser.add_argument("--goals", action="append", help="a goal (repeat); default: a few small")
    parser.add_argument("--every", type=int, default=1)
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--time-limit", type=float, default=CaseOptions.time_limit)
    parser.add_argument("--write", action="store_true", help=f"write the tables into {DOC}")
    args = parser.parse_args()
    args.goals = args.goals or SMALL
    table = tables(args)
    if args.write:
        write(DOC, table)
    else:
        print(table)
    return 0


if __name__ == "__main__":
    sys.exit(main())

"""Record what a change that must not change behaviour must leave as it is; compare two records.

Usage: python bench/identity.py record OUT.json
       python bench/identity.py compare BEFORE.json AFTER.json

`record` writes, for every goal of facts/laser-station.yaml (each script its
unit allows), its serial stow radar-rt-cable and the swap of the deep target
of five generated models (`rplanes generate`): every job's earliest start,
tail and work, the order and the lower bound of `rplanes.bounds.compute`; the
destructive bound run to its end (tasks of up to 120 jobs); the windows
narrowed under the quick plan's makespan; the quick plan; and 60 passes of
the list scheduler's search (seed 3). Then `rplanes solve --json` (plan,
optimality, lower bound, progress lines, exit code) of a dozen laser-station
goals, formulations, a deadline, an optional goal and a bad target. All of
it is deterministic but for the seconds in the progress lines, which
`compare` ignores. Run `record` before and after the change (about a
minute), then `compare`: it lists every record that differs and exits 1 if
any does.
"""

from __future__ import annotations

import argparse
import json
import re
import subprocess
import sys
import tempfile
from pathlib import Path
from typing import Any

from clingo import Symbol

from rplanes import Goal, ModelError, load_model, resolve_goals
from rplanes.bounds.compute import compute_bounds
from rplanes.bounds.destructive import destructive_bound, narrowed
from rplanes.generate.satellite import generate_model
from rplanes.ground.facts import build_facts
from rplanes.ground.tasks import build_task_graph
from rplanes.model import Model, default_start
from rplanes.plan import Step
from rplanes.quick.list_search import Budget, Task, improve_list_plan
from rplanes.search.solve import ground_estimate, quick_steps

ROOT = Path(__file__).resolve().parent.parent
LASER = ROOT / "facts" / "laser-station.yaml"
SCRIPTS = ("stow", "swap", "adjust-in", "adjust-out")
# (units, seed, style) of the generated models whose deep target is swapped
GENERATED = (
    (25, 1, "standard"),
    (50, 2, "deep"),
    (40, 3, "many-tools"),
    (100, 4, "standard"),
    (30, 5, "long"),
)
SOLVES = (
    ("stow", "radar-rt-cable"),
    ("swap", "door1"),
    ("adjust-in", "screw1"),
    ("stow", "screw1"),
    ("swap", "blanket"),
    ("stow", "radar-rt-cable", "--serial"),
    ("stow", "radar-rt-cable", "--formulation", "bisect"),
    ("stow", "radar-rt-cable", "--formulation", "incremental"),
    ("stow", "radar-rt-cable", "--deadline", "25"),
    ("stow", "radar-rt-cable", "--deadline", "40", "--optional", "stow screw1"),
    ("stow", "nosuch"),
)
DESTRUCTIVE_JOBS = 120  # above, the destructive bound is not run (as in a solve)
PASSES = 60


def _named(values: dict[Symbol, int]) -> dict[str, int]:
    return {str(k): v for k, v in sorted(values.items(), key=lambda kv: str(kv[0]))}


def _steps(steps: list[Step]) -> list[str]:
    return [repr(s) for s in steps]


def bounds_record(model: Model, goals: list[Goal], serial: bool = False) -> dict[str, Any]:
    """Return the bounds, quick plan and list search of one task."""
    start = default_start(model)
    graph = build_task_graph(build_facts(model, goals, start))
    bounds = compute_bounds(graph, start, serial)
    out: dict[str, Any] = {
        "lower": bounds.lower,
        "earliest": _named(bounds.earliest),
        "tail": _named(bounds.tail),
        "work": _named(bounds.work),
        "order": [str(j) for j in bounds.order],
    }
    if len(graph.jobs) <= DESTRUCTIVE_JOBS:
        found = destructive_bound(graph, bounds, serial, seconds=600.0)
        out["destructive"], out["destructive_tried"] = found.lower, found.tried
    quick = quick_steps(model, graph, bounds, start, serial)
    makespan = max((s.end for s in quick), default=0)
    out["quick"] = _steps(quick)
    out["estimate"] = ground_estimate(graph, bounds, makespan)
    if graph.jobs:
        windows = narrowed(graph, bounds, makespan, serial)
        out["narrowed"] = {"earliest": _named(windows.earliest), "tail": _named(windows.tail)}
    if graph.jobs and not serial:
        task = Task(model, graph, bounds, start)
        best, passes = improve_list_plan(task, quick, Budget(passes=PASSES), seed=3)
        out["improved"], out["passes"] = _steps(best), passes
    return out


def solve_record(args: tuple[str, ...]) -> dict[str, Any]:
    """Return what `rplanes solve --json` writes and exits with."""
    command = [sys.executable, "-m", "rplanes", "solve", str(LASER), *args, "--json"]
    run = subprocess.run(command, capture_output=True, text=True, check=False)
    try:
        out: Any = json.loads(run.stdout)
    except json.JSONDecodeError:
        out = run.stdout
    return {"exit": run.returncode, "stdout": out, "stderr": run.stderr}


def record(path: Path) -> None:
    out: dict[str, Any] = {}
    laser = load_model(LASER)
    for unit in laser.units:
        for script in SCRIPTS:
            try:
                goals = resolve_goals(laser, [Goal(script, unit)])
            except ModelError:
                continue  # the unit's table does not allow this script
            out[f"bounds laser-station {script} {unit}"] = bounds_record(laser, goals)
    serial = resolve_goals(laser, [Goal("stow", "radar-rt-cable")])
    out["bounds laser-station stow radar-rt-cable serial"] = bounds_record(laser, serial, True)
    with tempfile.TemporaryDirectory() as folder:
        for units, seed, style in GENERATED:
            made = generate_model(units, seed, style=style)
            model_path = Path(folder) / f"gen-{units}-{seed}-{style}.yaml"
            model_path.write_text(made.text, encoding="utf-8")
            model = load_model(model_path)  # read back, as a user's file is
            goals = resolve_goals(model, [Goal("swap", made.target)])
            out[f"bounds gen {units}/{seed} {style} swap"] = bounds_record(model, goals)
    for args in SOLVES:
        out["solve " + " ".join(args)] = solve_record(args)
    path.write_text(json.dumps(out, indent=1, sort_keys=True), encoding="utf-8")
    print(f"{len(out)} records written to {path}")


def _timeless(value: Any) -> Any:
    """Return `value` with the seconds of progress lines ("at 0.41 s") blanked."""
    if isinstance(value, dict):
        return {k: _timeless(v) for k, v in value.items()}
    if isinstance(value, list):
        return [_timeless(v) for v in value]
    if isinstance(value, str):
        return re.sub(r"\d+\.\d+ s\b", "_ s", value)
    return value


def compare(before: Path, after: Path) -> int:
    a, b = (_timeless(json.loads(p.read_text(encoding="utf-8"))) for p in (before, after))
    differ = [k for k in sorted(set(a) | set(b)) if a.get(k) != b.get(k)]
    for key in differ:
        print(f"differs: {key}")
    print(f"{len(a)} records before, {len(b)} after, {len(differ)} differ")
    return 1 if differ else 0


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    commands = parser.add_subparsers(dest="command", required=True)
    commands.add_parser("record").add_argument("out", type=Path)
    both = commands.add_parser("compare")
    both.add_argument("before", type=Path)
    both.add_argument("after", type=Path)
    args = parser.parse_args()
    if args.command == "record":
        record(args.out)
        return 0
    return compare(args.before, args.after)


if __name__ == "__main__":
    sys.exit(main())

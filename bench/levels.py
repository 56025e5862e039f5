"""CPU time of each solve call of the incremental formulation (docs/levels.md).

Usage: python bench/levels.py [--goals "MODEL:SCRIPT UNIT" ...] [--files F.lp ...]
       [--opt solver.opt_heuristic=sign ...] [--args CLINGO_ARG ...] [--nogap]
       [--trace] [--time-limit S] [--formulation auto|incremental|...]

For each goal: the makespan, the optimum costs, the CPU seconds of the
satisfiability calls that refute the horizons below the optimum and find the
first plan ("horizons"), of the one optimising call at the optimal horizon
("levels"), and of the whole solve, the conflicts of the optimising call
(deterministic, unlike the times on a shared machine) and the checker's verdict.

`--files` replaces asp/objectives.lp by the given files (variants to measure),
`--opt` sets clingo configuration keys for the optimising call only, `--args`
passes options to clingo for every call, `--trace` prints every model found.
"""

from __future__ import annotations

import argparse
import time
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import clingo
from clingo import Symbol

from rplanes import Goal, SolveOptions, check_plan, formulations, load_model, resolve_goals, session
from rplanes.search import solve as S

ROOT = Path(__file__).resolve().parent.parent
DEFAULT = [
    "laser-station:swap radar-power-cable",
    "laser-station:stow radar-receiver-transmitter",
    "laser-station:swap comm-antenna-cable",
    "laser-station:stow radar-antenna",
    "laser-station:swap radar-antenna",
    "laser-station:adjust-in comm-antenna",
    "simple-satellite:swap flight-computer",
]

# (opt mode, CPU seconds, conflicts) of each solve call
CALLS: list[tuple[str, float, int]] = []
MODELS: list[tuple[float, list[int]]] = []
OPT_ARGS: dict[str, str] = {}
_solve = session.Run.solve
_on_model = session.Run.on_model
_opt_mode = session.opt_mode


def _timed_solve(self: session.Run, assumptions: Sequence[Symbol] = ()) -> tuple[bool | None, bool]:
    mode = str(self.ctl.configuration.solve.opt_mode)  # type: ignore[union-attr]
    began = time.process_time()
    out = _solve(self, assumptions)
    conflicts = int(self.ctl.statistics["solving"]["solvers"]["conflicts"])
    CALLS.append((mode, time.process_time() - began, conflicts))
    return out


def _traced_model(self: session.Run, model: clingo.Model) -> None:
    MODELS.append((time.process_time(), list(model.cost)))
    _on_model(self, model)


def _configured_opt_mode(ctl: clingo.Control, mode: str) -> None:
    _opt_mode(ctl, mode)
    if mode != "opt":
        return
    for key, value in OPT_ARGS.items():
        conf: Any = ctl.configuration
        *path, last = key.split(".")
        for name in path:
            conf = getattr(conf, name)
        setattr(conf, last, value)


session.Run.solve = _timed_solve  # type: ignore[method-assign]
session.Run.on_model = _traced_model  # type: ignore[method-assign]
# the formulations call opt_mode by the name they imported from the session
formulations.opt_mode = _configured_opt_mode


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--goals", nargs="*", default=DEFAULT)
    parser.add_argument("--files", nargs="*", default=None)
    parser.add_argument("--opt", nargs="*", default=[])
    parser.add_argument("--args", nargs="*", default=[])
    parser.add_argument("--nogap", action="store_true")
    parser.add_argument("--trace", action="store_true")
    parser.add_argument("--time-limit", type=float, default=60)
    parser.add_argument("--formulation", default="auto", help="as rplanes solve's")
    ns = parser.parse_args()
    if ns.files is not None:
        kept = tuple(f for f in session.SCHEDULE_FILES if f != "objectives.lp")
        session.SCHEDULE_FILES = kept + tuple(str(Path(f).resolve()) for f in ns.files)
    for pair in ns.opt:
        key, value = pair.split("=", 1)
        OPT_ARGS[key] = value
    for spec in ns.goals:
        name, goal = spec.split(":")
        script, unit = goal.split(" ")
        model = load_model(ROOT / "facts" / f"{name}.yaml")
        goals = resolve_goals(model, [Goal(script, unit)])
        CALLS.clear()
        MODELS.clear()
        began = time.process_time()
        options = SolveOptions(
            time_limit=ns.time_limit,
            formulation=ns.formulation,
            clingo_args=tuple(ns.args),
            nogap=True if ns.nogap else None,
        )
        result = S.solve_goals(model, goals, options)
        total = time.process_time() - began
        horizons = sum(c for m, c, _ in CALLS if m != "opt")
        levels = sum(c for m, c, _ in CALLS if m == "opt")
        opt_conflicts = sum(c for m, _c, c in CALLS if m == "opt")
        problems = check_plan(model, result.plan) if result.plan else []
        makespan = result.plan.makespan if result.plan else None
        print(
            f"{spec:46s} makespan {makespan} cost {result.costs} {result.status.value:8s} "
            f"horizons {horizons:6.2f} s  levels {levels:6.2f} s  total {total:6.2f} s  "
            f"level conflicts {opt_conflicts}  {'INVALID' if problems else 'checked'}",
            flush=True,
        )
        if ns.trace:
            print("   models:", [(round(t - began, 2), c) for t, c in MODELS if c], flush=True)
            print("   calls:", [(m, round(c, 2), n) for m, c, n in CALLS], flush=True)


if __name__ == "__main__":
    main()

"""Three formulations side by side on the proof of optimality: time steps, difference logic, CP-SAT.

Usage: python -m bench.refute [--instances laser:swap radar-antenna gen:10/1 ...]
       [--time-limit S] [--markdown FILE]
(instance names as in bench/scale.py; needs `pip install '.[formulations]'`)

What costs rplanes its time on the deep goals is refuting the horizon one
below the optimum. For each instance this script proves the optimum with
`rplanes.search.solve`, then asks three models the horizon below it (refute) and
the optimum itself (satisfy), with the time limit each, one after the other:

- *steps*: rplanes' own schedule encoding (asp/), every tick up to the
  horizon grounded at once (the fixed formulation's grounding), satisfiability
  only;
- *dl*: bench/dl_relaxation.lp on clingo-dl, a start variable per job, the
  arm and the order of clashing pairs chosen. It is a relaxation (what it
  leaves out is in the file), so a refutation by it is a proof; an exact
  model of its kind would have a little more to propagate (the rack's
  tool changes), so these figures are for the relaxation, not that model;
- *cp-sat*: the same relaxation as an OR-Tools CP-SAT model
  (bench/cpsat_relaxation.py: optional intervals, a circuit per arm with the
  setups), one worker, as the other two have one thread.

Columns: seconds of grounding and of each question, `unsat` / `sat` / `-`
(unknown at the time limit); a `sat` below the optimum means the relaxation
is too weak to prove the optimum at all.
"""

from __future__ import annotations

import argparse
import functools
import time
from collections.abc import Iterator
from pathlib import Path

import clingo
from clingo import Function, Number, String, Symbol
from clingo.ast import ProgramBuilder, parse_files
from clingodl import ClingoDLTheory

from bench import cpsat_relaxation
from bench.relaxation import Ticks, shared_tools
from bench.run import machine
from bench.scale import instance
from rplanes import SolveOptions
from rplanes.bounds.compute import Bounds, compute_bounds
from rplanes.ground.facts import build_facts
from rplanes.ground.tasks import TaskGraph, build_task_graph
from rplanes.model import StartState, default_start
from rplanes.search.session import bound_facts, ceiling, control, opt_mode, query
from rplanes.search.solve import solve_goals
from rplanes.search.strategy import FIXED, Strategy

ENCODING = Path(__file__).resolve().parent / "dl_relaxation.lp"  # the difference-logic model
DEFAULT = [
    "laser:swap radar-rt-cable",
    "laser:stow radar-power-cable",
    "laser:swap radar-power-cable",
    "laser:stow radar-receiver-transmitter",
    "laser:swap comm-receiver-transmitter",
    "laser:swap radar-antenna",
    "gen:10/1",
]


def _f(name: str, *args: int | str) -> Symbol:
    return Function(name, [Number(a) if isinstance(a, int) else String(a) for a in args])


def dl_facts(graph: TaskGraph, bounds: Bounds, start: StartState, horizon: int) -> list[Symbol]:
    """Return the facts bench/dl_relaxation.lp reads, for one task and horizon."""
    ticks = Ticks.of(graph)
    number = {j: i for i, j in enumerate(graph.jobs)}
    shared = shared_tools(graph, start)
    out = [_f("horizon", horizon)]
    for j, job in graph.jobs.items():
        i = number[j]
        out += [_f("job", i), _f("dur", i, job.duration)]
        if bounds.earliest.get(j):
            out.append(_f("earliest", i, bounds.earliest[j]))
        if j in bounds.tail:
            out.append(_f("tail", i, bounds.tail[j]))
        for arm in job.ranks:
            out.append(_f("allowed", arm, i))
            before = ticks.between(
                start.arm_place[arm], start.arm_tool[arm], job.place, job.tools[arm]
            )
            out.append(_f("init", arm, i, before))
        if j in shared:
            out.append(_f("shared", i, shared[j]))
    out += [_f("prec", number[a], number[b]) for a, b in graph.prec]
    out += [_f("carry", number[t], number[p]) for t, p in graph.carry.items()]
    out += list(_pair_facts(graph, number, ticks, shared))
    return out


def _pair_facts(
    graph: TaskGraph, number: dict[Symbol, int], ticks: Ticks, shared: dict[Symbol, str]
) -> Iterator[Symbol]:
    jobs = [(number[j], j, job) for j, job in graph.jobs.items()]  # in number order
    for x, (i, ja, a) in enumerate(jobs):
        for k, jb, b in jobs[x + 1 :]:
            common = [arm for arm in a.ranks if arm in b.ranks]
            if common:
                yield _f("pair", i, k)
            for arm in common:
                ta, tb = a.tools[arm], b.tools[arm]
                yield _f("setup", arm, i, k, ticks.between(a.place, ta, b.place, tb))
                yield _f("setup", arm, k, i, ticks.between(b.place, tb, a.place, ta))
            if a.place == b.place or a.part == b.part:
                yield _f("near", i, k)
            if ja in shared and shared.get(jb) == shared[ja]:  # one tool for both
                yield _f("hand", i, k, ticks.hand(a.place, b.place))
                yield _f("hand", k, i, ticks.hand(b.place, a.place))


def _decide(ctl: clingo.Control, limit: float, on_model: object = None) -> tuple[str, float]:
    began = time.perf_counter()
    with ctl.solve(async_=True, on_model=on_model) as handle:  # type: ignore[arg-type]
        if not handle.wait(limit):
            handle.cancel()
        result = handle.get()
    seconds = time.perf_counter() - began
    return ("sat" if result.satisfiable else "unsat" if result.unsatisfiable else "-"), seconds


def steps_question(
    facts: list[Symbol], bounds: Bounds, horizon: int, limit: float
) -> tuple[float, str, float]:
    """Ground rplanes' schedule encoding to `horizon` and ask it; (ground s, answer, s)."""
    began = time.perf_counter()
    known = [*facts, *bound_facts(bounds), ceiling(horizon)]
    ctl = control(SolveOptions(formulation=FIXED), Strategy(FIXED), known)  # one horizon
    ctl.ground([("base", [])] + [("step", [Number(t)]) for t in range(horizon + 1)])
    ctl.assign_external(query(horizon), True)
    opt_mode(ctl, "ignore")
    ground = time.perf_counter() - began
    answer, seconds = _decide(ctl, limit)
    return ground, answer, seconds


def dl_control(facts: list[Symbol]) -> tuple[clingo.Control, ClingoDLTheory]:
    """Return the difference-logic relaxation grounded on `facts`, ready to solve."""
    theory = ClingoDLTheory()
    ctl = clingo.Control(["--warn=none"])
    theory.register(ctl)
    with ProgramBuilder(ctl) as builder:
        parse_files([str(ENCODING)], lambda stm: theory.rewrite_ast(stm, builder.add))
    with ctl.backend() as backend:
        for symbol in facts:
            backend.add_rule([backend.add_atom(symbol)])
    ctl.ground([("base", [])])
    theory.prepare(ctl)
    return ctl, theory


def dl_question(
    graph: TaskGraph, bounds: Bounds, start: StartState, horizon: int, limit: float
) -> tuple[float, str, float]:
    """Ground the difference-logic relaxation for `horizon` and ask it; (ground s, answer, s)."""
    began = time.perf_counter()
    ctl, theory = dl_control(dl_facts(graph, bounds, start, horizon))
    ground = time.perf_counter() - began
    answer, seconds = _decide(ctl, limit, theory.on_model)
    return ground, answer, seconds


def cpsat_question(
    graph: TaskGraph, bounds: Bounds, start: StartState, horizon: int, limit: float
) -> tuple[float, str, float]:
    """Build the CP-SAT relaxation for `horizon` and ask it; (build s, answer, s)."""
    began = time.perf_counter()
    model = cpsat_relaxation.build(graph, bounds, start, horizon)
    built = time.perf_counter()
    answer = cpsat_relaxation.decide(model, limit)
    return built - began, answer, time.perf_counter() - built


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--instances", nargs="*", default=DEFAULT)
    parser.add_argument("--time-limit", type=float, default=60)
    parser.add_argument("--markdown", metavar="FILE", help="also write the table here")
    args = parser.parse_args()
    lines = [
        machine() + f". Time limit {args.time_limit:g} s per question.",
        "",
        "| instance | jobs | bound | optimum | steps: ground s | refute opt-1 | s "
        "| find opt | s | dl: ground s | refute opt-1 | s | find opt | s "
        "| cp-sat: build s | refute opt-1 | s | find opt | s |",
        "| --- | ---: | ---: | ---: | ---: | :---: | ---: | :---: | ---: "
        "| ---: | :---: | ---: | :---: | ---: | ---: | :---: | ---: | :---: | ---: |",
    ]
    for line in lines:
        print(line, flush=True)
    for name in args.instances:
        model, goals, _units = instance(name)
        start = default_start(model)
        facts = build_facts(model, goals, start)
        graph = build_task_graph(facts)
        bounds = compute_bounds(graph, start, False)
        result = solve_goals(model, goals, SolveOptions(time_limit=args.time_limit * 5))
        if not result.plan.optimal:
            print(f"{name}: optimum not proven, skipped", flush=True)
            continue
        best = result.plan.makespan
        cells = [name, str(len(graph.jobs)), str(bounds.lower), str(best)]
        asks = (
            functools.partial(steps_question, facts, bounds),
            functools.partial(dl_question, graph, bounds, start),
            functools.partial(cpsat_question, graph, bounds, start),
        )
        for ask in asks:
            ground_refute, refuted, refute_s = ask(best - 1, args.time_limit)
            ground_find, found, find_s = ask(best, args.time_limit)
            ground = max(ground_refute, ground_find)
            cells += [f"{ground:.2f}", refuted, f"{refute_s:.2f}", found, f"{find_s:.2f}"]
        line = "| " + " | ".join(cells) + " |"
        lines.append(line)
        print(line, flush=True)
    if args.markdown:
        Path(args.markdown).write_text("\n".join(lines) + "\n")


if __name__ == "__main__":
    main()

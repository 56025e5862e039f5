"""The relaxation of bench/dl_relaxation.lp as a CP-SAT model (OR-Tools), for bench/refute.py.

The same rules and the same numbers (`Ticks`, the bounds' windows), in the
form a constraint-programming scheduler would take: each job has a start
variable and one presence literal per allowed arm; each arm's jobs form one
path (AddCircuit over its jobs and a depot, a job off the arm loops on itself)
with the setup between consecutive jobs; a carried take's put is the next
job on its arm (R7); a shared tool's jobs on two arms are apart by the hand-over
(R2); jobs at one place or on one part on two arms do not overlap (R4, R6).
Like the difference-logic one it leaves out rack crowding and the taking
arm's own release, so a horizon it refutes has no plan.
"""

from __future__ import annotations

from ortools.sat.python import cp_model

from bench.relaxation import Ticks, shared_tools
from rplanes.bounds.compute import Bounds
from rplanes.ground.tasks import TaskGraph
from rplanes.model import StartState


def build(
    graph: TaskGraph,
    bounds: Bounds,
    start: StartState,
    horizon: int,
) -> cp_model.CpModel:
    """Return the model whose solutions are the relaxation's schedules within `horizon`."""
    m = cp_model.CpModel()
    jobs = list(graph.jobs)
    job = graph.jobs
    ticks = Ticks.of(graph)
    between, hand = ticks.between, ticks.hand
    s = {
        j: m.NewIntVar(
            bounds.earliest.get(j, 0),
            horizon - max(bounds.tail.get(j, 0), job[j].duration),
            f"s{n}",
        )
        for n, j in enumerate(jobs)
    }
    on = {(a, j): m.NewBoolVar("") for j in jobs for a in job[j].ranks}
    for j in jobs:
        m.AddExactlyOne(on[a, j] for a in job[j].ranks)
    for i, j in graph.prec:
        m.Add(s[j] >= s[i] + job[i].duration)
    arms = sorted({a for a, _ in on})
    # redundant with the paths below, for propagation: an arm's jobs never overlap,
    # and the two arms together run at most two at a time
    for a in arms:
        m.AddNoOverlap(
            m.NewOptionalFixedSizeIntervalVar(s[j], job[j].duration, on[a, j], "")
            for j in jobs
            if (a, j) in on
        )
    m.AddCumulative(
        [m.NewFixedSizeIntervalVar(s[j], job[j].duration, "") for j in jobs],
        [1] * len(jobs),
        len(arms),
    )
    for a in arms:
        mine = [j for j in jobs if (a, j) in on]
        index = {j: n + 1 for n, j in enumerate(mine)}  # node 0 is the depot
        arcs: list[tuple[int, int, cp_model.IntVar]] = []
        arc: dict[tuple[object, object], cp_model.IntVar] = {}
        for j in mine:
            arcs.append((index[j], index[j], on[a, j].Not()))  # type: ignore[arg-type]
            first, last = m.NewBoolVar(""), m.NewBoolVar("")
            arcs += [(0, index[j], first), (index[j], 0, last)]
            lag = between(start.arm_place[a], start.arm_tool[a], job[j].place, job[j].tools[a])
            m.Add(s[j] >= lag).OnlyEnforceIf(first)
            for k in mine:
                if k == j:
                    continue
                lit = m.NewBoolVar("")
                arcs.append((index[j], index[k], lit))
                arc[j, k] = lit
                setup = between(job[j].place, job[j].tools[a], job[k].place, job[k].tools[a])
                m.Add(s[k] >= s[j] + job[j].duration + setup).OnlyEnforceIf(lit)
        # an arm with no job at all takes the depot's own loop
        empty = m.NewBoolVar("")
        arcs.append((0, 0, empty))
        m.AddCircuit(arcs)
        for take, put in graph.carry.items():
            if (a, take) in on and (a, put) in on:
                m.AddImplication(on[a, take], arc[take, put])
    for take, put in graph.carry.items():  # a put whose arm may not take: no such arm
        for a in job[take].ranks:
            if (a, put) not in on:
                m.Add(on[a, take] == 0)
    shared = shared_tools(graph, start)
    for x, i in enumerate(jobs):
        for j in jobs[x + 1 :]:
            near = job[i].place == job[j].place or job[i].part == job[j].part
            tool = i in shared and shared.get(j) == shared[i]
            if not (near or tool):
                continue
            gap_ij = hand(job[i].place, job[j].place) if tool else 0
            gap_ji = hand(job[j].place, job[i].place) if tool else 0
            order = m.NewBoolVar("")
            for a in job[i].ranks:
                for b in job[j].ranks:
                    if a == b:
                        continue
                    both = [on[a, i], on[b, j]]
                    m.Add(s[j] >= s[i] + job[i].duration + gap_ij).OnlyEnforceIf([*both, order])
                    m.Add(s[i] >= s[j] + job[j].duration + gap_ji).OnlyEnforceIf(
                        [*both, order.Not()]
                    )
    return m


def decide(model: cp_model.CpModel, seconds: float) -> str:
    """Return "sat", "unsat" or "-" (unknown within `seconds`), on one worker like the
    other two models' one thread."""
    solver = cp_model.CpSolver()
    solver.parameters.max_time_in_seconds = seconds
    solver.parameters.num_workers = 1
    status = solver.Solve(model)
    if status in (cp_model.OPTIMAL, cp_model.FEASIBLE):
        return "sat"
    return "unsat" if status == cp_model.INFEASIBLE else "-"

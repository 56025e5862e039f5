"""PDDL 2.1 export of a task, and a temporal planner's plan read back.

task = pddl_task(model, goals)            # the jobs, and a PDDL name for everything
write_pddl(task, "out/")                  # out/domain.pddl, out/problem.pddl
plan = read_timed_plan(task, planner_output)
check_plan(model, plan)                   # the independent checker judges it
"""

from __future__ import annotations

from rplanes.pddl.export import PddlTask, domain_text, pddl_task, problem_text, write_pddl
from rplanes.pddl.names import PddlError, decode, encode
from rplanes.pddl.readplan import read_timed_plan, tick_of

__all__ = [
    "PddlError",
    "PddlTask",
    "decode",
    "domain_text",
    "encode",
    "pddl_task",
    "problem_text",
    "read_timed_plan",
    "tick_of",
    "write_pddl",
]

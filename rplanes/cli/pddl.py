"""`rplanes pddl` and `rplanes pddl-plan`: the task as PDDL, and a planner's plan read back."""

from __future__ import annotations

import argparse
import sys

from rplanes.cli.args import (
    GOAL_HELP,
    count_arg,
    goal_arg,
)
from rplanes.cli.common import (
    EXIT_OK,
    add_command,
    add_modes,
    resolve,
    say,
)
from rplanes.errors import PlanFileError
from rplanes.load.loader import load_model
from rplanes.pddl import PddlTask, pddl_task, read_timed_plan, write_pddl
from rplanes.pddl.export import TIME_SCALE


def add_pddl_task(sub: argparse.ArgumentParser) -> None:
    """Add the modes and time scale that fix the PDDL of a task (export and read-back alike)."""
    add_modes(sub)
    sub.add_argument(
        "--time-scale",
        metavar="N",
        type=count_arg,
        default=TIME_SCALE,
        help="PDDL time units per tick (default: %(default)s; the same for pddl and pddl-plan)",
    )


def add_pddl(commands: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    """Add `rplanes pddl`."""
    sub = add_command(
        commands,
        "pddl",
        "Write the task as a PDDL 2.1 temporal domain and problem (durative actions).",
        "Each GOAL is one quoted string. Writes DIR/domain.pddl and DIR/problem.pddl;\n"
        "solve them with any temporal planner and read its plan back with pddl-plan.\n"
        "examples:\n"
        '  rplanes pddl facts/laser-station.yaml "stow radar-rt-cable" --out out/\n'
        '  rplanes pddl-plan facts/laser-station.yaml "stow radar-rt-cable" planner.txt \\\n'
        "    | rplanes check facts/laser-station.yaml -",
        _pddl,
    )
    sub.add_argument("model", metavar="MODEL", help="the model file")
    sub.add_argument(
        "goals", metavar="GOAL", nargs="+", type=goal_arg, help=f"a goal, as {GOAL_HELP}"
    )
    sub.add_argument("--out", metavar="DIR", required=True, help="the folder to write into")
    add_pddl_task(sub)


def add_pddl_plan(commands: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    """Add `rplanes pddl-plan`."""
    sub = add_command(
        commands,
        "pddl-plan",
        "Read a temporal planner's plan for `rplanes pddl`'s PDDL back into a plan file.",
        "Give the same MODEL, GOALs and modes as to `rplanes pddl`. PLANFILE holds lines\n"
        "`TIME: (ACTION ARGS...) [DURATION]` (`-`: read stdin). Nothing is repaired:\n"
        "`rplanes check` judges the plan file this prints.\n"
        "examples:\n"
        '  rplanes pddl-plan facts/laser-station.yaml "stow radar-rt-cable" lpg.plan \\\n'
        "    --out plan.json && rplanes check facts/laser-station.yaml plan.json",
        _pddl_plan,
    )
    sub.add_argument("model", metavar="MODEL", help="the model file")
    sub.add_argument(
        "goals", metavar="GOAL", nargs="+", type=goal_arg, help=f"a goal, as {GOAL_HELP}"
    )
    sub.add_argument("planfile", metavar="PLANFILE", help="the planner's plan (`-`: stdin)")
    sub.add_argument("--out", metavar="PLAN.json", help="write the plan file here, not stdout")
    add_pddl_task(sub)


def pddl_task_of(args: argparse.Namespace) -> PddlTask:
    model = load_model(args.model)
    goals = resolve(model, args.goals)
    return pddl_task(
        model,
        goals,
        serial=args.serial,
        first_choice=args.first_choice,
        time_scale=args.time_scale,
    )


def _pddl(args: argparse.Namespace) -> int:
    """Write the PDDL domain and problem of the goals."""
    domain, problem = write_pddl(pddl_task_of(args), args.out)
    say(f"wrote {domain} and {problem}")
    return EXIT_OK


def _pddl_plan(args: argparse.Namespace) -> int:
    """Read a planner's timed plan back into the plan file of docs/reference.md."""
    task = pddl_task_of(args)
    if args.planfile == "-":
        text, source = sys.stdin.read(), "<stdin>"
    else:
        try:
            with open(args.planfile, encoding="utf-8", errors="replace") as handle:
                text, source = handle.read(), args.planfile
        except OSError as exc:
            raise PlanFileError(f"{args.planfile}: cannot read: {exc.strerror}") from exc
    plan = read_timed_plan(task, text, source)
    if args.out is None:
        say(plan.dumps(), sys.stdout)
    else:
        with open(args.out, "w", encoding="utf-8") as handle:
            handle.write(plan.dumps() + "\n")
        say(f"wrote {args.out}: {len(plan.steps)} steps, makespan {plan.makespan}")
    return EXIT_OK

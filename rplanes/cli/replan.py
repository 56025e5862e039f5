"""`rplanes replan`: continue a plan from tick T, after a lost arm or a stuck unit."""

from __future__ import annotations

import argparse
import sys
import threading

from rplanes.cli.args import GOAL_HELP, goal_arg, picture_arg, seconds_arg, tick_arg
from rplanes.cli.common import (
    EXIT_OK,
    add_command,
    draw_gantt,
    read_plan,
    resolve,
    say,
    usage_error,
)
from rplanes.cli.signals import stop_on_signals
from rplanes.load.loader import load_model
from rplanes.load.state import load_state
from rplanes.model import Faults
from rplanes.plan import Plan
from rplanes.render.pictures import path_problem
from rplanes.render.text import makespan_line, render_plan
from rplanes.replan.core import replan
from rplanes.search.options import SolveOptions


def add_faults(sub: argparse.ArgumentParser) -> None:
    """Add PLAN.json, --at and the faults (replan, state)."""
    sub.add_argument("model", metavar="MODEL", help="the model file the plan is for")
    sub.add_argument("plan", metavar="PLAN.json", help="the plan under way (`-`: read stdin)")
    sub.add_argument(
        "--at", metavar="T", type=tick_arg, required=True, help="the tick to replan from"
    )
    sub.add_argument(
        "--lost-arm",
        metavar="ARM",
        action="append",
        default=[],
        help="from T on this arm does nothing; repeat for more",
    )
    sub.add_argument(
        "--stuck",
        metavar="UNIT",
        action="append",
        default=[],
        help="from T on no act on this unit succeeds; repeat for more",
    )
    sub.add_argument(
        "--start",
        metavar="STATE.yaml",
        help="where the plan began (a state file; default: the model's start)",
    )


def faults_of(args: argparse.Namespace) -> Faults:
    """Return the faults the command line names, each once, in the order given."""
    return Faults(tuple(dict.fromkeys(args.lost_arm)), tuple(dict.fromkeys(args.stuck)))


def add(commands: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    """Add `rplanes replan`."""
    sub = add_command(
        commands,
        "replan",
        "Continue a plan from tick T, after a lost arm or a stuck unit.",
        "examples:\n"
        "  rplanes solve facts/laser-station.yaml stow radar-rt-cable --json --quiet > plan.json\n"
        "  rplanes replan facts/laser-station.yaml plan.json --at 12\n"
        "  rplanes replan facts/laser-station.yaml plan.json --at 5 --lost-arm left-arm --json\n"
        "  rplanes replan facts/laser-station.yaml plan.json --at 5 --stuck door1\n\n"
        "The output is the whole timeline: the steps started before T, as they were,\n"
        "then the new steps; goals that can no longer be done are dropped, with their\n"
        "reason, and what they took out is put back (docs/replan.md).\n"
        "Ctrl-C or SIGTERM: the best timeline so far, as --time-limit. A timeline that\n"
        "was itself replanned is refused: replan the plan it continues, with every fault.\n"
        "exit codes: 0 a plan, 1 no plan or no safe end (the reason names the fault),\n"
        "2 bad input, 3 internal error (a timeline the checker rejects, never printed).",
        _replan,
    )
    add_faults(sub)
    sub.add_argument("--serial", action="store_true", help="one primitive at a time")
    sub.add_argument("--first-choice", action="store_true", help="only each unit's first arm")
    sub.add_argument(
        "--time-limit",
        metavar="S",
        type=seconds_arg,
        help="stop after S seconds with the best continuation so far (then not proven optimal)",
    )
    sub.add_argument(
        "--deadline",
        metavar="D",
        type=tick_arg,
        help="the timeline must end by tick D (exit 1, with what the shortest takes, if not)",
    )
    sub.add_argument(
        "--optional",
        metavar="GOAL",
        action="append",
        type=goal_arg,
        default=[],
        help=f"one more goal, done only if it fits by the deadline, as {GOAL_HELP}; repeat "
        "for more, first one first (docs/deadlines.md)",
    )
    sub.add_argument("--json", action="store_true", help="print the plan file (JSON)")
    sub.add_argument("--quiet", action="store_true", help="print no progress on stderr")
    sub.add_argument(
        "--gantt",
        metavar="OUT",
        type=picture_arg,
        help="also draw the timeline as a Gantt chart into OUT (.svg or .png)",
    )


def dropped_lines(plan: Plan) -> list[str]:
    """Return one line per dropped goal, with its reason."""
    return [f"dropped: {d.reason}" for d in plan.dropped]


def _replan(args: argparse.Namespace) -> int:
    """Replan from the tick and print the whole timeline."""
    if args.gantt is not None and (problem := path_problem(args.gantt)) is not None:
        return usage_error(args, f"--gantt {problem}")
    model = load_model(args.model)
    plan = read_plan(args.plan)
    start = load_state(args.start, model) if args.start else None
    if args.deadline is not None and args.deadline < args.at:
        return usage_error(args, f"--deadline {args.deadline} is before --at {args.at}")
    options = SolveOptions(
        serial=args.serial,
        first_choice=args.first_choice,
        time_limit=args.time_limit,
        start=start,
        deadline=args.deadline,
        optional=tuple(resolve(model, args.optional)) if args.optional else (),
    )
    stop = threading.Event()
    with stop_on_signals(stop):  # Ctrl-C or SIGTERM: the best timeline so far, as solve
        result = replan(
            model, plan, args.at, faults_of(args), options, None if args.quiet else say, stop
        )
    timeline = result.plan
    assert timeline is not None
    if result.stopped and not args.quiet:
        say("stopped by a signal: the best continuation found so far, not proven optimal")
    if args.json:
        say(timeline.dumps(), sys.stdout)
        if not args.quiet:
            for line in dropped_lines(timeline):
                say(line)
            say(makespan_line(timeline, result.lower_bound))
    else:
        say(render_plan(timeline, model.robot.arms, result.lower_bound), sys.stdout)
        say(f"replanned at tick {args.at}", sys.stdout)
        for line in dropped_lines(timeline):
            say(line, sys.stdout)
    if args.gantt is not None:
        draw_gantt(timeline, args.gantt, model.robot.arms, args.quiet)
    return EXIT_OK

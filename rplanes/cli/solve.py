"""`rplanes solve`: the plan of least makespan for one or more goals."""

from __future__ import annotations

import argparse
import sys
import threading

from rplanes.cli.args import (
    GOAL_HELP,
    goal_arg,
    ground_limit_arg,
    picture_arg,
    seconds_arg,
    seconds_or_off_arg,
    threads_arg,
    whole_arg,
)
from rplanes.cli.common import (
    EXIT_OK,
    add_command,
    add_goals,
    command_goals,
    draw_gantt,
    resolve,
    say,
    usage_error,
)
from rplanes.cli.signals import stop_on_signals
from rplanes.load.loader import load_model
from rplanes.load.state import load_state
from rplanes.render.pictures import path_problem
from rplanes.render.text import (
    makespan_line,
    render_plan,
)
from rplanes.search.optional import goal_text
from rplanes.search.robust import solve_robust
from rplanes.search.solve import FORMULATION_NAMES, SolveOptions, SolveResult, solve_goals
from rplanes.search.strategy import BIG_DIVISOR, LNS_SECONDS, TOP_DOWN_GAP


def add(commands: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    """Add `rplanes solve`."""
    sub = add_command(
        commands,
        "solve",
        "Find the plan of least makespan for one or more goals.",
        "examples:\n"
        "  rplanes solve facts/laser-station.yaml stow radar-rt-cable\n"
        "  rplanes solve facts/laser-station.yaml swap door1 --replacement new-door --json\n"
        "  rplanes solve facts/laser-station.yaml stow radar-rt-cable --gantt plan.svg\n"
        '  rplanes solve facts/laser-station.yaml --goal "adjust-in screw1" '
        '--goal "adjust-out screw2"\n'
        "  rplanes solve facts/laser-station.yaml stow radar-rt-cable --deadline 36 "
        '--optional "stow blanket"\n\n'
        "Progress (each better makespan found) goes to stderr, the plan alone to stdout.\n"
        "With --deadline D the plan ends by tick D, or the command says what the shortest\n"
        "plan takes and exits 1. Optional goals are done only if they fit by the deadline,\n"
        "the first given first: it outranks all later ones together, and all of them\n"
        "outrank the makespan. With no deadline every goal fits, so all are done.\n"
        "Every plan printed has passed the independent checker (rplanes check).\n"
        "exit codes: 0 a plan (optimal, or feasible after --time-limit, or stopped by a\n"
        "signal), 1 no plan (infeasible, or none within the limit), 2 bad input,\n"
        "3 internal error (a plan found that the checker rejects, never printed).\n"
        "The plan file's `outcome` says which plan outcome (docs/reference.md).",
        _solve,
    )
    add_goals(sub)
    sub.add_argument(
        "--time-limit",
        metavar="S",
        type=seconds_arg,
        help="stop after S seconds with the best plan so far (then not proven optimal)",
    )
    sub.add_argument(
        "--deadline",
        metavar="D",
        type=whole_arg,
        help="the plan must end by tick D (exit 1, with the shortest plan's makespan, if none can)",
    )
    sub.add_argument(
        "--optional",
        metavar="GOAL",
        action="append",
        type=goal_arg,
        default=[],
        help=f"a goal done only if it fits by the deadline, as {GOAL_HELP}; repeat for more, "
        "first one first (without --deadline every optional goal is done)",
    )
    sub.add_argument(
        "--formulation",
        choices=sorted(FORMULATION_NAMES),
        default=SolveOptions.formulation,
        help="how the makespan is searched: incremental grounds one tick at a time from "
        "the lower bound up and proves the first horizon that fits; fixed (branch and "
        "bound) and bisect (satisfiability calls, stepping down, then bisecting) ground "
        "every tick up to the quick plan's makespan and search down from it; auto picks "
        f"by the task (incremental within {TOP_DOWN_GAP - 1} ticks of the lower bound, "
        "fixed after a "
        "neighbourhood search farther from it, list scheduling then bisect after one on "
        f"groundings over 1/{BIG_DIVISOR} of --ground-limit, list scheduling only over "
        "it; the progress line "
        "says which; default: %(default)s; see docs/lns.md)",
    )
    sub.add_argument(
        "--threads",
        metavar="N",
        type=threads_arg,
        default=1,
        help="solver threads, 1 to 64 (default: 1)",
    )
    sub.add_argument(
        "--ground-limit",
        metavar="N",
        type=ground_limit_arg,
        default=SolveOptions.ground_limit,
        help="the most start atoms the schedule encoding may ground; a bigger task gets "
        "list-scheduled plans (or, with --lns, bands around them; default: %(default)s, "
        "about 400 MB; see docs/lns.md)",
    )
    sub.add_argument(
        "--lns",
        metavar="S",
        type=seconds_or_off_arg,
        help="seconds per neighbourhood of the large-neighbourhood search that shortens "
        "the quick plan before the fixed or bisecting search, and over the ground limit "
        "searches bands around the list-scheduled plan; 0: off; never with incremental "
        f"(default: {LNS_SECONDS:g} where auto picks fixed or bisect, off with "
        "--formulation fixed or "
        "bisect and over the limit; see docs/lns.md)",
    )
    sub.add_argument(
        "--json", action="store_true", help="print the plan file (JSON) instead of the table"
    )
    sub.add_argument("--quiet", action="store_true", help="print no progress on stderr")
    sub.add_argument(
        "--start",
        metavar="STATE.yaml",
        help="plan from this state (a state file, e.g. from `rplanes state`; docs/replan.md)",
    )
    sub.add_argument(
        "--gantt",
        metavar="OUT",
        type=picture_arg,
        help="also draw the plan as a Gantt chart into OUT (.svg or .png)",
    )
    sub.add_argument(
        "--robust",
        action="store_true",
        help="among the plans of least makespan, the one with the fewest ticks at which a "
        "lost arm would hold a carried part (no safe end then; docs/replan.md)",
    )
    sub.add_argument(
        "--slack",
        metavar="N",
        type=whole_arg,
        default=0,
        help="with --robust: the makespan may be up to N ticks over the least for fewer "
        "such ticks (default: 0)",
    )


def _solve(args: argparse.Namespace) -> int:
    """Solve the goals and print the plan on stdout, progress on stderr."""
    goals = command_goals(args)
    if isinstance(goals, str):
        return usage_error(args, goals)
    if args.gantt is not None and (problem := path_problem(args.gantt)) is not None:
        return usage_error(args, f"--gantt {problem}")  # before a solve that may be long
    if args.deadline is not None and args.deadline < 0:
        return usage_error(args, f"--deadline must be a tick, 0 or more, not {args.deadline}")
    if (args.slack and not args.robust) or args.slack < 0:
        return usage_error(args, f"--slack {args.slack}: give 0 or more ticks, with --robust")
    if args.robust and (args.deadline is not None or args.optional):
        return usage_error(args, "--robust takes no --deadline and no --optional")
    model = load_model(args.model)
    resolved = resolve(model, [*goals, *args.optional])  # goals[i] in the order given
    options = SolveOptions(
        serial=args.serial,
        first_choice=args.first_choice,
        time_limit=args.time_limit,
        formulation=args.formulation,
        threads=args.threads,
        ground_limit=args.ground_limit,
        lns=args.lns,
        start=load_state(args.start, model) if args.start else None,
        deadline=args.deadline,
        optional=tuple(resolved[len(goals) :]),
    )
    progress = None if args.quiet else say
    stop = threading.Event()
    with stop_on_signals(stop):  # Ctrl-C or SIGTERM: the best plan so far, as a time limit
        if args.robust:
            robust = solve_robust(model, resolved, options, args.slack, progress, stop)
            result = robust.result
            if not args.quiet:
                say(robust.words())
        else:
            result = solve_goals(model, resolved[: len(goals)], options, progress, stop)
    if not args.quiet and result.reason:
        say(result.reason)
    if result.stopped and not args.quiet:
        say("stopped by a signal: the best plan found so far, not proven optimal")
    if args.json:
        say(result.plan.dumps(), sys.stdout)
        if not args.quiet:
            say(makespan_line(result.plan, result.lower_bound))
    else:
        say(render_plan(result.plan, model.robot.arms, result.lower_bound), sys.stdout)
        for line in optional_lines(result):
            say(line, sys.stdout)
    if args.gantt is not None:
        draw_gantt(result.plan, args.gantt, model.robot.arms, args.quiet)
    return EXIT_OK


def optional_lines(result: SolveResult) -> list[str]:
    """Return one line per optional goal: done, or dropped and why (the plan file's
    `dropped`)."""
    lines = [f"optional goal done: {goal_text(goal)}" for goal in result.done]
    lines += [f"optional goal dropped: {goal_text(d.goal)}: {d.reason}" for d in result.dropped]
    return lines

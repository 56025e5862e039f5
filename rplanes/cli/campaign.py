"""`rplanes campaign`: every single fault at every tick of a plan, replanned and checked."""

from __future__ import annotations

import argparse
import os
import sys

from rplanes.cli.args import add_where, count_arg, picture_arg, seconds_arg
from rplanes.cli.common import EXIT_BAD, EXIT_NO, EXIT_OK, add_command, read_plan, say, usage_error
from rplanes.cli.signals import sigterm_interrupts
from rplanes.render.pictures import path_problem

FAULTS_HELP = "lost-arm, stuck, or both: lost-arm,stuck"


def faults_arg(text: str) -> tuple[str, ...]:
    """Parse a comma-separated list of fault kinds (an argparse type)."""
    from rplanes.campaign.cases import FAULT_KINDS

    kinds = tuple(dict.fromkeys(k.strip() for k in text.split(",") if k.strip()))
    bad = [k for k in kinds if k not in FAULT_KINDS]
    if bad or not kinds:
        raise argparse.ArgumentTypeError(
            f"unknown fault kind {', '.join(bad)!r}: give {FAULTS_HELP}"
        )
    return kinds


def add(commands: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    """Add `rplanes campaign`."""
    sub = add_command(
        commands,
        "campaign",
        "Replan every single fault (each arm lost, each unit stuck) at every tick of a plan.",
        "examples:\n"
        "  rplanes solve facts/laser-station.yaml swap door1 --json --quiet > plan.json\n"
        "  rplanes campaign facts/laser-station.yaml plan.json --gantt campaign.svg\n"
        "  rplanes campaign facts/laser-station.yaml plan.json --every 3 --faults lost-arm\n"
        "  rplanes campaign facts/laser-station.yaml plan.json --scheduler tcp://10.0.0.5:8786\n\n"
        "Each fault's outcome is one line of the results file (JSON Lines), written as\n"
        "it finishes; a rerun skips the faults already recorded. The summary on stdout\n"
        "says, per fault kind and tick: all goals kept (and the delay), a safe restore,\n"
        "or no safe end (and why) (docs/replan.md, The fault campaign).\n"
        "exit codes: 0 every fault has an outcome and every timeline passes the checker,\n"
        "1 a timeline the checker rejects or a worker that failed, 2 bad input.",
        _campaign,
    )
    sub.add_argument("model", metavar="MODEL", help="the model file the plan is for")
    sub.add_argument("plan", metavar="PLAN.json", help="the plan (`-`: read stdin)")
    sub.add_argument(
        "--every",
        metavar="K",
        type=count_arg,
        default=1,
        help="fault ticks 0, K, 2K, ... (default 1)",
    )
    sub.add_argument(
        "--faults",
        metavar="KINDS",
        type=faults_arg,
        default=("lost-arm", "stuck"),
        help=f"the kinds of fault: {FAULTS_HELP} (default both)",
    )
    sub.add_argument(
        "--out",
        metavar="RESULTS.jsonl",
        help="the results file, appended to (default: PLAN with the suffix .campaign.jsonl)",
    )
    add_where(sub)
    sub.add_argument(
        "--time-limit",
        metavar="S",
        type=seconds_arg,
        help="seconds per replan (default 30); a replan stopped by it is not proven, and its "
        "line may differ from run to run",
    )
    sub.add_argument("--serial", action="store_true", help="the plan is serial: replan serially")
    sub.add_argument("--first-choice", action="store_true", help="only each unit's first arm")
    sub.add_argument(
        "--gantt",
        metavar="OUT",
        type=picture_arg,
        help="draw the plan's Gantt chart with a strip of outcomes per arm lost and one for "
        "a unit stuck under it (.svg or .png)",
    )
    sub.add_argument("--quiet", action="store_true", help="no progress bar or counts on stderr")


def default_results_path(plan: str) -> str:
    """Return the results file of a plan file: the same name with .campaign.jsonl."""
    root, ext = os.path.splitext(plan)
    return (root if ext == ".json" else plan) + ".campaign.jsonl"


def _campaign(args: argparse.Namespace) -> int:
    """Replan every fault at every tick, write the lines, print the summary."""
    from rplanes.campaign.cases import TIME_LIMIT, CaseOptions, campaign_cases, campaign_ticks
    from rplanes.campaign.run import ERROR, run_campaign
    from rplanes.campaign.summary import Tally, legend
    from rplanes.check.checker import check_plan, format_violations
    from rplanes.load.loader import model_from_text, read_model_file

    if args.gantt is not None and (problem := path_problem(args.gantt)) is not None:
        return usage_error(args, f"--gantt {problem}")
    if args.plan == "-" and args.out is None:
        return usage_error(args, "a plan read from stdin needs --out RESULTS.jsonl")
    text, name = read_model_file(args.model)
    model = model_from_text(text, name)
    plan = read_plan(args.plan)
    if plan.replanned_at is not None:
        return usage_error(
            args, f"{args.plan} is a replanned timeline: run the campaign on the plan it came from"
        )
    violations = check_plan(model, plan, serial=args.serial, first_choice=args.first_choice)
    if violations:
        broken = format_violations(violations)
        say(f"rplanes: {args.plan} is no valid plan of {args.model}:\n{broken}")
        return EXIT_BAD
    options = CaseOptions(
        time_limit=TIME_LIMIT if args.time_limit is None else args.time_limit,
        serial=args.serial,
        first_choice=args.first_choice,
    )
    cases = campaign_cases(model, text, name, plan, args.every, args.faults, options)
    out = args.out or default_results_path(args.plan)
    with sigterm_interrupts():
        ran = run_campaign(
            cases, out, workers=args.workers, scheduler=args.scheduler, progress=not args.quiet
        )
    tally = Tally.of(ran.records.values(), args.faults, campaign_ticks(plan, args.every))
    goals = ", ".join(
        " ".join(w for w in (g.script, g.target, g.replacement) if w) for g in plan.goals
    )
    every = "every tick" if args.every == 1 else f"every {args.every} ticks"
    say(f"campaign of {goals} on {model.name} (makespan {plan.makespan}), {every}", sys.stdout)
    for line in tally.lines():
        say(line, sys.stdout)
    counts = tally.counts()
    invalid = sum(1 for r in ran.records.values() if r.get("valid") is False)
    if not args.quiet:
        parts = ", ".join(f"{n} {s}" for s, n in sorted(counts.items()))
        head = f"{len(cases)} faults ({ran.skipped} already done, {ran.ran} run)"
        parts += f", {invalid} invalid" if invalid else ""
        say(f"campaign: {head}: {parts}; results in {out}")
    if args.gantt is not None:
        from rplanes.render.gantt import write_gantt  # matplotlib: loaded only for a picture

        write_gantt(plan, args.gantt, model.robot.arms, tally.strips(model.robot.arms), legend())
        if not args.quiet:
            say(f"Gantt chart with the fault strips written to {args.gantt}")
    return EXIT_NO if invalid or counts[ERROR] else EXIT_OK

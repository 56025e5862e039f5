"""`rplanes check`: a plan file judged against rules R1-R10 by the independent checker."""

from __future__ import annotations

import argparse
import sys

from rplanes.check.checker import check_plan, format_violations
from rplanes.cli.common import (
    EXIT_NO,
    EXIT_OK,
    add_command,
    add_modes,
    read_plan,
    say,
)
from rplanes.load.loader import load_model


def add(commands: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    """Add `rplanes check`."""
    sub = add_command(
        commands,
        "check",
        "Check a plan file against the rules R1-R10, independently of the solver.",
        "examples:\n"
        "  rplanes check facts/laser-station.yaml plan.json\n"
        "  rplanes solve facts/laser-station.yaml stow radar-rt-cable --json --quiet \\\n"
        "    | rplanes check facts/laser-station.yaml -\n\n"
        "Prints every violation (rule, tick, arm, message) and exits 1 if there is any;\n"
        "else prints `valid: N steps, makespan M` and exits 0. Exit 2: bad input.",
        _check,
    )
    sub.add_argument("model", metavar="MODEL", help="the model file the plan is for")
    sub.add_argument("plan", metavar="PLAN.json", help="the plan file (`-`: read stdin)")
    add_modes(sub)


def _check(args: argparse.Namespace) -> int:
    """Check a plan file and print its violations, or that it is valid."""
    model = load_model(args.model)
    plan = read_plan(args.plan)
    violations = check_plan(model, plan, serial=args.serial, first_choice=args.first_choice)
    if violations:
        say(format_violations(violations), sys.stdout)
        say(f"invalid: {len(violations)} violation{'s' * (len(violations) != 1)}", sys.stdout)
        return EXIT_NO
    say(f"valid: {len(plan.steps)} steps, makespan {plan.makespan}", sys.stdout)
    return EXIT_OK

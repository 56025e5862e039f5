"""`rplanes check`: a plan file judged against rules R1-R10 by the independent checker."""

from __future__ import annotations

import argparse
import sys

from rplanes.check.bound import disprove_bound
from rplanes.check.checker import check_plan, format_violations
from rplanes.cli.common import (
    EXIT_NO,
    EXIT_OK,
    add_command,
    add_modes,
    read_plan,
    say,
)
from rplanes.errors import NoPlanError
from rplanes.load.loader import load_model
from rplanes.load.state import load_state
from rplanes.quick.whole import quick_plan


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
        "else prints `valid: N steps, makespan M` and exits 0. A plan file's claimed\n"
        "lower_bound is tested against the quick plan for the same goals in the modes\n"
        "given: if that plan is valid and ends before the bound, the bound is false\n"
        "(exit 1). Give the modes the plan was solved in: a serial bound says nothing\n"
        "of two-arm plans. Exit 2: bad input.",
        _check,
    )
    sub.add_argument("model", metavar="MODEL", help="the model file the plan is for")
    sub.add_argument("plan", metavar="PLAN.json", help="the plan file (`-`: read stdin)")
    add_modes(sub)
    sub.add_argument(
        "--start",
        metavar="STATE.yaml",
        help="the state the plan starts from (a state file; docs/replan.md)",
    )


def _check(args: argparse.Namespace) -> int:
    """Check a plan file and print its violations, or that it is valid."""
    model = load_model(args.model)
    plan = read_plan(args.plan)
    start = load_state(args.start, model) if args.start else None
    violations = check_plan(
        model, plan, serial=args.serial, first_choice=args.first_choice, start=start
    )
    if violations:
        say(format_violations(violations), sys.stdout)
        say(f"invalid: {len(violations)} violation{'s' * (len(violations) != 1)}", sys.stdout)
        return EXIT_NO
    say(f"valid: {len(plan.steps)} steps, makespan {plan.makespan}", sys.stdout)
    if plan.lower_bound is None or plan.lower_bound == 0:
        return EXIT_OK
    modes = {"serial": args.serial, "first_choice": args.first_choice}
    try:
        witness = quick_plan(model, plan.goals, **modes)
    except NoPlanError as error:  # a full slot can leave no quick plan (storage, R13)
        say(
            f"lower bound {plan.lower_bound}: no quick plan to test it against ({error})",
            sys.stdout,
        )
        return EXIT_OK
    disproof = disprove_bound(model, plan, witness, how="the quick plan for its goals", **modes)
    if disproof is not None:
        say(f"false bound: {disproof}", sys.stdout)
        return EXIT_NO
    say(
        f"lower bound {plan.lower_bound}: not disproved by the quick plan (makespan "
        f"{witness.makespan}); only a solve proves a bound",
        sys.stdout,
    )
    return EXIT_OK

"""`rplanes facts`: the ASP facts of a model and goals, or the encodings' paths."""

from __future__ import annotations

import argparse
import sys

from rplanes.cli.args import (
    GOAL_HELP,
    goal_arg,
)
from rplanes.cli.common import (
    EXIT_OK,
    add_command,
    resolve,
    say,
    usage_error,
)
from rplanes.ground.encodings import HORIZON_FILES, SCHEDULE_FILES, TASK_FILES, encoding_paths
from rplanes.ground.facts import build_facts, facts_text
from rplanes.load.loader import load_model


def add(commands: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    """Add `rplanes facts`; each goal is one quoted string, so goals need no option."""
    sub = add_command(
        commands,
        "facts",
        "Print the ASP facts of a model and goals, or the paths of the encodings.",
        "Each GOAL is one quoted string; with no GOAL only the model's facts are printed.\n"
        "examples:\n"
        '  rplanes facts facts/laser-station.yaml "stow radar-rt-cable" > facts.lp\n'
        '  rplanes facts facts/laser-station.yaml "swap door1 new-door" "adjust-in screw1"\n'
        "  rplanes facts --encodings\n"
        "  python -m clingo $(rplanes facts --encodings) facts.lp\n\n"
        "clingo alone grounds only the `base` part: it derives the jobs (step/1,\n"
        "prec/2, ...); the time-stepped schedule parts are grounded by `rplanes solve`.\n"
        "Modes are constants: -c serial=1, -c first_choice=1.",
        _facts,
    )
    sub.add_argument("model", metavar="MODEL", nargs="?", help="the model file")
    sub.add_argument(
        "goals", metavar="GOAL", nargs="*", type=goal_arg, help=f"a goal, as {GOAL_HELP}"
    )
    sub.add_argument(
        "--encodings",
        action="store_true",
        help="print the paths of the .lp encodings, in the order the solver loads them",
    )


def all_encodings() -> list[str]:
    """Return the paths of every encoding, in the order the solver loads them."""
    return encoding_paths(TASK_FILES + SCHEDULE_FILES + HORIZON_FILES)


def _facts(args: argparse.Namespace) -> int:
    """Print the facts of a model and goals, or the paths of the encodings."""
    if args.encodings:
        if args.model is not None:
            return usage_error(args, "--encodings takes no MODEL or GOAL")
        say("\n".join(all_encodings()), sys.stdout)
        return EXIT_OK
    if args.model is None:
        return usage_error(args, "give a MODEL (and goals), or --encodings")
    model = load_model(args.model)
    goals = resolve(model, args.goals)
    sys.stdout.write(facts_text(build_facts(model, goals)))
    return EXIT_OK

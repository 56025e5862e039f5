"""`rplanes explain`: why each part is in the plan, or which statements rule out every plan."""

from __future__ import annotations

import argparse
import sys

from rplanes.cli.args import (
    seconds_arg,
)
from rplanes.cli.common import (
    EXIT_NO,
    EXIT_OK,
    GoalError,
    add_command,
    add_goals,
    command_goals,
    say,
    usage_error,
)
from rplanes.errors import ModelError
from rplanes.explain.conflicts import UndecidedError, conflicts, reasons
from rplanes.explain.relaxed import load_relaxed, resolve_relaxed
from rplanes.explain.words import goal_words


def add(commands: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    """Add `rplanes explain`: its goals are written as those of `rplanes solve`."""
    sub = add_command(
        commands,
        "explain",
        "Say why each part is in the plan of the goals, or which statements of the model "
        "rule out every plan.",
        "examples:\n"
        "  rplanes explain facts/laser-station.yaml stow radar-rt-cable\n"
        "  rplanes explain facts/laser-station.yaml swap radar-antenna --first-choice\n\n"
        "With a plan, prints for each part its shortest comes-before chain to the target\n"
        "of a goal, in the model's names, and exits 0. With none, prints a minimal set of\n"
        "the model's statements that cannot hold together (found with clingo's\n"
        "unsatisfiable cores), each with the key it is written at, and exits 1.\n"
        "The model is read for its form only: problems of meaning that `solve` rejects\n"
        "(a cycle, a tool no permitted arm can hold, a missing action-table entry) are\n"
        "left to the cores. Exit 2: bad input (every problem is printed).",
        _explain,
    )
    add_goals(sub)
    sub.add_argument(
        "--time-limit",
        metavar="S",
        type=seconds_arg,
        help="give up after S seconds if it is still undecided whether a plan exists",
    )


def _explain(args: argparse.Namespace) -> int:
    """Print each part's chain to its goal's target, or the statements that conflict."""
    goals = command_goals(args)
    if isinstance(goals, str):
        return usage_error(args, goals)
    model = load_relaxed(args.model)
    try:
        resolved = resolve_relaxed(model, goals)
    except ModelError as error:
        raise GoalError(error.problems, goals) from error
    try:
        found = conflicts(
            model,
            resolved,
            args.time_limit,
            first_choice=args.first_choice,
            serial=args.serial,
        )
    except UndecidedError as error:
        say(f"no plan found within the time limit (not proven impossible): {error}")
        return EXIT_NO
    if found:
        if len(found) == 1:
            say(f"no plan: this statement of {model.name} cannot hold:", sys.stdout)
        else:
            say(
                f"no plan: these statements of {model.name} cannot all hold "
                "(without any one of them, the rest can):",
                sys.stdout,
            )
        for conflict in found:
            say(f"  {conflict.text}", sys.stdout)
        return EXIT_NO
    for reason in reasons(model, resolved):
        goal = resolved[reason.goal]
        line = f"{' -> '.join(reason.chain)} (target of {goal_words(goal)}"
        line += f", which {reason.part} replaces)" if reason.part == goal.replacement else ")"
        if reason.also:
            line += "; also needed by " + ", ".join(goal_words(resolved[i]) for i in reason.also)
        say(line, sys.stdout)
    return EXIT_OK

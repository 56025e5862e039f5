"""What every command shares: exit codes, messages on stderr, goals and modes."""

from __future__ import annotations

import argparse
import sys
from collections.abc import Callable, Sequence
from typing import TextIO

from rplanes.cli.args import GOAL_HELP, goal_arg
from rplanes.errors import DeadlineError, ModelError, NoPlanError, PlanFileError, Problem
from rplanes.inputs import MAX_BYTES, InputError, check_text, decode, load_json
from rplanes.load.loader import resolve_goals
from rplanes.model import Goal, Model
from rplanes.outcome import Outcome
from rplanes.plan import Plan, load_plan, plan_from_json

# The exit codes of the outcomes (rplanes.outcome), and two of the process's own.
EXIT_OK = Outcome.OPTIMAL.exit_code  # a plan (any plan outcome), or the command's job done
EXIT_NO = Outcome.NO_PLAN.exit_code  # no plan (infeasible too), or a plan that breaks a rule
EXIT_BAD = Outcome.BAD_INPUT.exit_code
EXIT_INTERNAL = Outcome.INTERNAL_ERROR.exit_code  # a defect: an answer failed our own checks
EXIT_INTERRUPTED = 130  # a second Ctrl-C, or a batch's first (128 + SIGINT, as a shell says)
EXIT_PIPE = 141  # stdout closed by the reader (128 + SIGPIPE, as a shell reports it)

Command = Callable[[argparse.Namespace], int]


def say(text: str, stream: TextIO | None = None) -> None:
    """Print `text` to `stream`, stderr by default (looked up at call time, for capture)."""
    print(text, file=stream or sys.stderr)


def print_problems(error: ModelError) -> None:
    """Print every problem of a ModelError, one per line, on stderr."""
    for problem in error.problems:
        say(str(problem))
    if isinstance(error, GoalError):
        for line in error.legend():
            say(line)


def no_plan_text(error: NoPlanError, time_limit: float | None) -> str:
    """Return why there is no plan, and whether that is proven."""
    if isinstance(error, DeadlineError):  # it says whether it is proven, and what is known
        return error.reason
    if error.proven:
        return f"no plan: proven impossible: {error.reason}"
    if time_limit is not None:
        return f"no plan found within the time limit of {time_limit:g} s: {error.reason}"
    return f"no plan found (not proven impossible): {error.reason}"


def usage_error(args: argparse.Namespace, message: str) -> int:
    """Report a usage error the parser cannot see, as argparse would, and return 2."""
    say(f"rplanes {args.command_name}: error: {message}")
    return EXIT_BAD


class GoalError(ModelError):
    """Problems with command-line goals, which are named goals[i] in the order given."""

    def __init__(self, problems: list[Problem], goals: Sequence[Goal]) -> None:
        """Keep the problems and the goals in the order given."""
        super().__init__(problems)
        self.goals = list(goals)

    def legend(self) -> list[str]:
        """Return one line per goal saying which one is goals[i]."""
        out = []
        for i, goal in enumerate(self.goals):
            words = " ".join(w for w in (goal.script, goal.target, goal.replacement) if w)
            out.append(f"(goals[{i}] is `{words}`)")
        return out


def resolve(model: Model, goals: Sequence[Goal]) -> list[Goal]:
    """Resolve command-line goals against `model`; raise GoalError on any problem."""
    try:
        return resolve_goals(model, goals, "command line")
    except ModelError as error:
        raise GoalError(error.problems, goals) from error


def command_goals(args: argparse.Namespace) -> list[Goal] | str:
    """Return the goals of `rplanes solve` in order given, or what is wrong with them."""
    goals: list[Goal] = []
    if args.script is not None and args.target is None:
        return f"SCRIPT {args.script} needs a TARGET"
    if args.spare is not None:  # `solve M swap door1 new-door`: the spare written third
        if args.replacement is not None and args.replacement != args.spare:
            return (
                f"two spares for the first goal: {args.spare} and --replacement {args.replacement}"
            )
        args.replacement = args.spare
    if args.script is not None:
        goals.append(Goal(args.script, args.target, args.replacement))
    elif args.replacement is not None:
        return '--replacement goes with SCRIPT TARGET; with --goal write "SCRIPT TARGET SPARE"'
    goals += args.goal
    if not goals:
        return 'give a goal: SCRIPT TARGET, or --goal "SCRIPT TARGET [SPARE]"'
    return goals


def add_command(
    commands: argparse._SubParsersAction[argparse.ArgumentParser],
    name: str,
    summary: str,
    epilog: str,
    run: Command,
) -> argparse.ArgumentParser:
    """Add subcommand `name` that runs `run`, with its summary and examples."""
    sub = commands.add_parser(
        name,
        help=summary,
        description=summary,
        epilog=epilog,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    sub.set_defaults(run=run, command_name=name, command_parser=sub)
    return sub


def add_goals(sub: argparse.ArgumentParser) -> None:
    """Add MODEL, the first goal, --replacement, --goal and the modes (solve, explain)."""
    sub.add_argument("model", metavar="MODEL", help="the model file (YAML, see facts/*.yaml)")
    sub.add_argument("script", metavar="SCRIPT", nargs="?", help="the first goal's script")
    sub.add_argument("target", metavar="TARGET", nargs="?", help="the first goal's target unit")
    sub.add_argument(
        "spare", metavar="SPARE", nargs="?", help="the first goal's spare, as --replacement"
    )
    sub.add_argument(
        "--replacement",
        metavar="SPARE",
        help="the spare for the first goal (a swap picks one of the target's family if omitted)",
    )
    sub.add_argument(
        "--goal",
        metavar="GOAL",
        action="append",
        type=goal_arg,
        default=[],
        help=f"one more goal, as {GOAL_HELP}; repeat for more",
    )
    add_modes(sub)


def add_modes(sub: argparse.ArgumentParser) -> None:
    """Add the --serial and --first-choice modes of docs/reference.md, Rules R1-R10."""
    sub.add_argument(
        "--serial",
        action="store_true",
        help="one primitive at a time in the whole robot, as in the seed's listing",
    )
    sub.add_argument(
        "--first-choice",
        action="store_true",
        help="only each unit's first arm may act on it",
    )


def draw_gantt(plan: Plan, path: str, arms: Sequence[str], quiet: bool) -> None:
    """Write the Gantt chart of `plan` to `path` and say so on stderr unless `quiet`."""
    from rplanes.render.gantt import write_gantt  # matplotlib: loaded only for a picture

    write_gantt(plan, path, arms)
    if not quiet:
        say(f"Gantt chart written to {path}")


def read_plan(path: str) -> Plan:
    """Read a plan file, or the plan on stdin for `-`."""
    if path != "-":
        return load_plan(path)
    try:
        stream = getattr(sys.stdin, "buffer", None)  # a text stream (a test's) has none
        text = (
            decode(stream.read(MAX_BYTES + 1), "<stdin>", "plan file")
            if stream is not None
            else check_text(sys.stdin.read(MAX_BYTES + 1), "<stdin>", "plan file")
        )
        data = load_json(text, "<stdin>", "plan file")
    except InputError as error:
        raise PlanFileError(str(error.problem)) from None
    return plan_from_json(data, "<stdin>")

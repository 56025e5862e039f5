"""The `rplanes` command and its subcommands, on top of the Python API.

Exit codes: 0 done (a plan, even one not proven optimal; a valid plan; a
listing); 1 no plan, or a plan that breaks a rule; 2 bad input (a model,
plan file, goal or option that cannot be used), with every problem on
stderr; 3 an internal error: a plan rplanes found that its own checker
rejects, which is never printed (rplanes.check.gate). Errors rplanes
reports on purpose (`RplanesError`) and unreadable files never print a
traceback. A reader that closes stdout early (`| head`)
stops the command quietly with 141, as a shell reports SIGPIPE.
"""

from __future__ import annotations

import argparse
import io
import os
import sys
import traceback
from importlib import metadata

from rplanes.cli import (
    batch,
    campaign,
    check,
    explain,
    facts,
    generate,
    pddl,
    render,
    replan,
    schema,
    show,
    solve,
    state,
    ui,
)
from rplanes.cli.common import (
    EXIT_BAD,
    EXIT_INTERNAL,
    EXIT_INTERRUPTED,
    EXIT_NO,
    EXIT_OK,
    EXIT_PIPE,
    Command,
    no_plan_text,
    print_problems,
    say,
)
from rplanes.errors import InternalError, ModelError, NoPlanError, RplanesError


def main(argv: list[str] | None = None) -> int:
    """Run the `rplanes` command on `argv` (default: sys.argv[1:]) and return its exit code."""
    parser = build_parser()
    try:
        args, extra = parser.parse_known_args(argv)
        if extra:  # with the command's own usage, not the top level's
            getattr(args, "command_parser", parser).error(
                f"unrecognized arguments: {' '.join(extra)}"
            )
    except SystemExit as stop:  # --help, --version or a usage error
        return _exit_code(stop)
    command: Command | None = getattr(args, "run", None)
    if command is None:
        parser.print_help(sys.stderr)
        return EXIT_BAD
    try:
        return command(args)
    except ModelError as error:
        print_problems(error)
        return EXIT_BAD
    except NoPlanError as error:
        say(no_plan_text(error, getattr(args, "time_limit", None)))
        return EXIT_NO
    except InternalError as error:  # a defect (InvalidPlanError: a plan the checker rejects)
        say(f"rplanes: {error}")
        return EXIT_INTERNAL
    except RplanesError as error:  # PlanFileError, and any other error rplanes reports
        say(f"rplanes: {error}")
        return EXIT_BAD
    except BrokenPipeError:  # stdout closed early, as by `| head`: quietly stop, like a shell
        _silence_stdout()
        return EXIT_PIPE
    except OSError as error:
        say(f"rplanes: {error}")
        return EXIT_BAD
    except KeyboardInterrupt:
        say("rplanes: interrupted")
        return EXIT_INTERRUPTED
    except Exception as error:  # a bug: its traceback is for the report, exit 3 says it is one
        traceback.print_exc(file=sys.stderr)
        say(f"rplanes: internal error (a defect of rplanes, please report it): {error!r}")
        return EXIT_INTERNAL


def _exit_code(stop: SystemExit) -> int:
    """Return the exit code argparse asked for: 0 after --help, 2 after a usage error."""
    if stop.code is None or isinstance(stop.code, int):
        return stop.code or EXIT_OK
    return EXIT_BAD


def _silence_stdout() -> None:
    """Point stdout at /dev/null, so that flushing it at exit raises no second BrokenPipeError."""
    try:
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
    except (OSError, ValueError, io.UnsupportedOperation):  # no real file behind stdout
        pass


def build_parser() -> argparse.ArgumentParser:
    """Return the parser of the `rplanes` command and its subcommands."""
    parser = argparse.ArgumentParser(
        prog="rplanes",
        description="Optimal two-arm robotic servicing plans with answer set programming "
        "(after NASA's RPLANES, 1988).",
        epilog="exit codes: 0 done, 1 no plan or an invalid plan, 2 bad input, 3 internal "
        "error (a plan found that the checker rejects). "
        "Run `rplanes COMMAND --help` for each command.",
    )
    parser.add_argument("--version", action="version", version=f"rplanes {_version()}")
    commands = parser.add_subparsers(title="commands", metavar="COMMAND")
    solve.add(commands)
    replan.add(commands)
    state.add(commands)
    check.add(commands)
    facts.add(commands)
    show.add(commands)
    render.add(commands)
    batch.add(commands)
    campaign.add(commands)
    explain.add(commands)
    schema.add(commands)
    ui.add(commands)
    generate.add(commands)
    pddl.add_pddl(commands)
    pddl.add_pddl_plan(commands)
    return parser


def _version() -> str:
    """Return the installed version, or say the package is not installed."""
    try:
        return metadata.version("rplanes")
    except metadata.PackageNotFoundError:  # a source checkout that was never installed
        return "(not installed)"

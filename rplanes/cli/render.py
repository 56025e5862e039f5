"""`rplanes render`: a plan file drawn as a Gantt chart."""

from __future__ import annotations

import argparse

from rplanes.cli.args import (
    picture_arg,
)
from rplanes.cli.common import (
    EXIT_OK,
    add_command,
    draw_gantt,
    read_plan,
    usage_error,
)
from rplanes.render.pictures import path_problem


def add(commands: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    """Add `rplanes render`."""
    sub = add_command(
        commands,
        "render",
        "Draw a plan file as a Gantt chart: one lane per arm, one box per primitive.",
        "examples:\n"
        "  rplanes render plan.json --gantt plan.svg\n"
        "  rplanes solve facts/laser-station.yaml stow radar-rt-cable --json --quiet \\\n"
        "    | rplanes render - --gantt plan.png\n\n"
        "exit codes: 0 drawn, 2 bad input (a plan file, a file name or folder).",
        _render,
    )
    sub.add_argument("plan", metavar="PLAN.json", help="the plan file (`-`: read stdin)")
    sub.add_argument(
        "--gantt",
        metavar="OUT",
        type=picture_arg,
        required=True,
        help="the picture to write (.svg or .png)",
    )


def _render(args: argparse.Namespace) -> int:
    """Draw a plan file as a Gantt chart."""
    if (problem := path_problem(args.gantt)) is not None:
        return usage_error(args, f"--gantt {problem}")
    plan = read_plan(args.plan)
    draw_gantt(plan, args.gantt, (), quiet=False)
    return EXIT_OK

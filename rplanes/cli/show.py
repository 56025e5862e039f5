"""`rplanes show`: a model's units, and what planning on one unit involves."""

from __future__ import annotations

import argparse
import sys

from rplanes.cli.args import (
    picture_arg,
)
from rplanes.cli.common import (
    EXIT_OK,
    add_command,
    say,
    usage_error,
)
from rplanes.errors import ModelError
from rplanes.load.loader import dismantle_set, load_model, resolve_goals
from rplanes.load.validate import suggest
from rplanes.model import Goal, Model
from rplanes.render.pictures import path_problem
from rplanes.render.text import (
    ScriptVerdict,
    model_listing,
    target_listing,
)


def add(commands: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    """Add `rplanes show`."""
    sub = add_command(
        commands,
        "show",
        "List a model's units, spares and scripts, or what planning on one unit involves.",
        "examples:\n"
        "  rplanes show facts/laser-station.yaml\n"
        "  rplanes show facts/laser-station.yaml --target radar-rt-cable\n"
        "  rplanes show facts/laser-station.yaml --target radar-rt-cable --graph graph.svg",
        _show,
    )
    sub.add_argument("model", metavar="MODEL", help="the model file")
    sub.add_argument(
        "--target",
        metavar="UNIT",
        help="also show the unit's dismantle set and which scripts can run on it",
    )
    sub.add_argument(
        "--graph",
        metavar="OUT",
        type=picture_arg,
        help="also draw the comes-before graph into OUT (.svg or .png), "
        "the --target's dismantle set highlighted",
    )


def script_verdicts(model: Model, target: str) -> list[ScriptVerdict]:
    """Return, for each script of `model`, whether goal `SCRIPT target` passes the goal checks.

    These are the checks `rplanes solve` runs before solving (the action table,
    the order of the actions, a spare for a swap); passing them does not prove
    that a plan exists.
    """
    verdicts = []
    for script in model.scripts:
        try:
            (goal,) = resolve_goals(model, [Goal(script, target)])
        except ModelError as error:
            messages = tuple(dict.fromkeys(p.message for p in error.problems))
            verdicts.append(ScriptVerdict(script, None, messages))
        else:
            verdicts.append(ScriptVerdict(script, goal.replacement, ()))
    return verdicts


def _show(args: argparse.Namespace) -> int:
    """List a model, and what planning on --target involves."""
    model = load_model(args.model)
    if args.target is not None and args.target not in model.units:
        what = "a spare, not a unit" if args.target in model.spares else "not a unit"
        hint = "" if args.target in model.spares else suggest(args.target, model.units)
        return usage_error(args, f"--target {args.target} is {what} of {model.name}{hint}")
    if args.graph is not None and (problem := path_problem(args.graph)) is not None:
        return usage_error(args, f"--graph {problem}")
    say(model_listing(model), sys.stdout)
    if args.graph is not None:
        from rplanes.render.graph import write_graph  # matplotlib: imported only for a picture

        write_graph(model, args.graph, [args.target] if args.target is not None else [])
        say(f"structure graph written to {args.graph}")
    if args.target is None:
        return EXIT_OK
    dismantle = dismantle_set(model, args.target)
    verdicts = script_verdicts(model, args.target)
    say("\n" + target_listing(model, args.target, dismantle, verdicts), sys.stdout)
    return EXIT_OK

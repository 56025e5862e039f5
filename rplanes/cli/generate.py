"""`rplanes generate`: an invented satellite of a given size, for benchmarks."""

from __future__ import annotations

import argparse
import sys

from rplanes.cli.args import (
    whole_arg,
)
from rplanes.cli.common import (
    EXIT_OK,
    add_command,
    say,
    usage_error,
)
from rplanes.generate.real import RealOptions, realize
from rplanes.generate.satellite import GenerateError, generate_model
from rplanes.generate.styles import STANDARD, STYLES


def add(commands: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    """Add `rplanes generate`."""
    sub = add_command(
        commands,
        "generate",
        "Write a generated satellite model whose deep target's dismantle set has N units.",
        "examples:\n"
        "  rplanes generate --units 25 --seed 1 --out sat25.yaml\n"
        "  rplanes generate --units 100 --seed 7 --depth 6 > sat100.yaml\n"
        "  rplanes generate --units 25 --seed 1 --style deep --out deep25.yaml\n\n"
        "The model (docs/reference.md) goes to FILE, or to stdout without --out; the\n"
        "deep target and its dismantle set's size go to stderr. The same arguments give\n"
        "the same file, byte for byte. Styles:\n"
        + "".join(f"  {s.name:<11} {s.summary}\n" for s in STYLES.values())
        + "See docs/generator.md.\n"
        "exit codes: 0 written, 2 bad arguments.",
        _generate,
    )
    sub.add_argument(
        "--units",
        metavar="N",
        type=whole_arg,
        required=True,
        help="units in the deep target's dismantle set (10 or more)",
    )
    sub.add_argument("--seed", metavar="S", type=whole_arg, required=True, help="0 or more")
    sub.add_argument(
        "--depth",
        metavar="D",
        type=whole_arg,
        help="layers in front of the deep target, 4 to 8, 4 to 12 in the deep style "
        "(default: from N and the style)",
    )
    sub.add_argument(
        "--style",
        choices=list(STYLES),
        default=STANDARD.name,
        help="what kind of satellite (default: standard; listed below)",
    )
    sub.add_argument("--out", metavar="FILE", help="write the model here instead of stdout")
    add_real_options(sub)


def add_real_options(sub: argparse.ArgumentParser) -> None:
    """Add the options of real jobs (docs/generator.md, Real jobs)."""
    real = sub.add_argument_group("real jobs (each off by default)")
    real.add_argument(
        "--sites", action="store_true", help="each bay, the core, the stores and the base a site"
    )
    real.add_argument(
        "--travel",
        metavar="T",
        type=whole_arg,
        default=3,
        help="ticks of a move between two sites, with --sites (default 3)",
    )
    real.add_argument(
        "--copies", metavar="K", type=whole_arg, default=1, help="copies of each tool (default 1)"
    )
    real.add_argument(
        "--action-tools",
        action="store_true",
        help="a door opens and closes with the box tool, its other actions by hand",
    )
    real.add_argument("--hand-over", action="store_true", help="the arms may pass a carried part")
    real.add_argument(
        "--stay-off",
        metavar="N",
        type=whole_arg,
        default=0,
        help="the first N thermal blankets are never put back (put-back: false)",
    )
    real.add_argument(
        "--storage",
        metavar="K",
        type=whole_arg,
        default=0,
        help="each stow place holds K parts at once besides its spares (R13); too few "
        "makes the swap infeasible, since the parts taken off wait there together",
    )
    real.add_argument(
        "--workaround",
        action="store_true",
        help="the same model written without the features asked for, for comparison",
    )


def _generate(args: argparse.Namespace) -> int:
    """Write a generated model, and say which unit is its deep target."""
    try:
        made = generate_model(args.units, args.seed, args.depth, args.style)
    except GenerateError as error:
        return usage_error(args, str(error))
    if args.travel < 1 or args.copies < 1:
        return usage_error(args, "--travel and --copies are 1 or more")
    if args.stay_off < 0 or args.storage < 0:
        return usage_error(args, "--stay-off and --storage are 0 or more")
    options = RealOptions(
        args.sites,
        args.travel,
        args.copies,
        args.action_tools,
        args.hand_over,
        args.workaround,
        args.stay_off,
        args.storage,
    )
    text = realize(made.text, options)
    if args.out is None:
        sys.stdout.write(text)
    else:
        with open(args.out, "w", encoding="utf-8") as out:
            out.write(text)
    say(
        f"deep target: {made.target} (dismantle set {made.dismantle_size} units, "
        f"depth {made.depth}, {len(made.model.units)} units in all"
        + ("" if made.style == STANDARD.name else f", style {made.style}")
        + ")"
    )
    return EXIT_OK

"""`rplanes ui`: the local web page."""

from __future__ import annotations

import argparse

from rplanes.cli.args import (
    port_arg,
)
from rplanes.cli.common import (
    EXIT_OK,
    add_command,
    say,
)


def add(commands: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    """Add `rplanes ui`."""
    sub = add_command(
        commands,
        "ui",
        "Serve a local web page to pick a model, a unit and an action, and plan.",
        "examples:\n"
        "  rplanes ui                      # the bundled models; open the address it prints\n"
        "  rplanes ui --port 8080 my-satellite.yaml\n\n"
        "Listens on 127.0.0.1 only, until Ctrl-C. The page lists the bundled models\n"
        "(facts/), each MODEL given, and any model uploaded from the page.",
        _ui,
    )
    sub.add_argument("models", metavar="MODEL", nargs="*", help="more model files to offer")
    sub.add_argument(
        "--port",
        metavar="P",
        type=port_arg,
        default=8765,
        help="the port on 127.0.0.1 (default: %(default)s; 0: any free port)",
    )
    sub.add_argument("--verbose", action="store_true", help="log every request on stderr")


def _ui(args: argparse.Namespace) -> int:
    """Serve the page until Ctrl-C."""
    from rplanes.ui import serve  # here, so that the other commands need not load it

    try:
        serve(args.models, args.port, verbose=args.verbose)
    except KeyboardInterrupt:  # the way to stop it
        say("rplanes ui: stopped")
    return EXIT_OK

"""`rplanes state`: the state of the world at tick T of a plan, as a state file (YAML)."""

from __future__ import annotations

import argparse
import sys

from rplanes.cli.common import EXIT_OK, add_command, read_plan, say
from rplanes.cli.replan import add_faults, faults_of
from rplanes.load.loader import load_model
from rplanes.load.state import load_state, state_text
from rplanes.replan.state import state_at


def add(commands: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    """Add `rplanes state`."""
    sub = add_command(
        commands,
        "state",
        "Write the state at tick T of a plan (arms, tools, parts, plugs, faults) as YAML.",
        "examples:\n"
        "  rplanes state facts/laser-station.yaml plan.json --at 12 > state.yaml\n"
        "  rplanes solve facts/laser-station.yaml stow radar-rt-cable --start state.yaml\n\n"
        "The form of the file is `rplanes schema --state` (docs/replan.md).\n"
        "exit codes: 0 written, 2 bad input.",
        _state,
    )
    add_faults(sub)


def _state(args: argparse.Namespace) -> int:
    """Print the state at the tick."""
    model = load_model(args.model)
    plan = read_plan(args.plan)
    start = load_state(args.start, model) if args.start else None
    state = state_at(model, plan, args.at, faults_of(args), start)
    say(state_text(model, state, args.at).rstrip("\n"), sys.stdout)
    return EXIT_OK

"""`rplanes schema`: the JSON Schema of model files, of state files or of tasks files."""

from __future__ import annotations

import argparse
import sys

from rplanes.batch.tasks import tasks_schema_text
from rplanes.cli.common import (
    EXIT_OK,
    add_command,
)
from rplanes.load.schema import schema_text, state_schema_text


def add(commands: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    """Add `rplanes schema`."""
    sub = add_command(
        commands,
        "schema",
        "Print the JSON Schema (draft 2020-12) of model files (or of state or tasks files): "
        "the form rplanes checks every such file against, for editors.",
        "examples:\n"
        "  rplanes schema > model.schema.json\n"
        "  then put `# yaml-language-server: $schema=model.schema.json` atop a model file\n"
        "  (see the README for VS Code's yaml.schemas setting).",
        _schema,
    )
    which = sub.add_mutually_exclusive_group()
    which.add_argument(
        "--state", action="store_true", help="the schema of state files instead (docs/replan.md)"
    )
    which.add_argument(
        "--tasks",
        action="store_true",
        help="the schema of the tasks files of `rplanes batch` instead (docs/batch.md)",
    )


def _schema(args: argparse.Namespace) -> int:
    """Print the schema of model files, state files or tasks files."""
    text = state_schema_text() if args.state else schema_text()
    sys.stdout.write(tasks_schema_text() if args.tasks else text)
    return EXIT_OK

"""Argument types of the commands: each parses one option value or says what is wrong."""

from __future__ import annotations

import argparse
from pathlib import Path

from rplanes.model import Goal
from rplanes.render.pictures import FORMATS

GOAL_HELP = '"SCRIPT TARGET [SPARE]", one quoted string, e.g. "swap door1 new-door"'


def goal_arg(text: str) -> Goal:
    """Parse a goal string `SCRIPT TARGET [SPARE]` (an argparse type)."""
    words = text.split()
    if len(words) not in (2, 3):
        raise argparse.ArgumentTypeError(f"bad goal {text!r}: expected {GOAL_HELP}")
    return Goal(words[0], words[1], words[2] if len(words) == 3 else None)


def seconds_arg(text: str) -> float:
    """Parse a positive number of seconds (an argparse type)."""
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"not a number of seconds: {text!r}") from None
    if not value > 0 or value == float("inf"):
        raise argparse.ArgumentTypeError(f"give a positive number of seconds, not {text!r}")
    return value


def seconds_or_off_arg(text: str) -> float:
    """Parse a positive number of seconds, or 0 for off (an argparse type)."""
    if text.strip() in ("0", "0.0"):
        return 0.0
    return seconds_arg(text)


def picture_arg(text: str) -> str:
    """Parse the path of a picture to write, which must end .svg or .png (an argparse type)."""
    if Path(text).suffix.lower() not in FORMATS:
        raise argparse.ArgumentTypeError(
            f"cannot tell the picture format of {text!r}: name the file .svg or .png"
        )
    return text


def count_arg(text: str) -> int:
    """Parse a positive whole number (an argparse type)."""
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"not a whole number: {text!r}") from None
    if value < 1:
        raise argparse.ArgumentTypeError(f"give a number of at least 1, not {text!r}")
    return value


def whole_arg(text: str) -> int:
    """Parse a whole number, of any sign (an argparse type; the command checks the range)."""
    try:
        return int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"not a whole number: {text!r}") from None


def port_arg(text: str) -> int:
    """Parse a TCP port, 0 for any free one (an argparse type)."""
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"not a port number: {text!r}") from None
    if not 0 <= value <= 65535:
        raise argparse.ArgumentTypeError(f"give a port from 0 to 65535, not {text!r}")
    return value

"""Argument types of the commands: each parses one option value or says what is wrong."""

from __future__ import annotations

import argparse
from pathlib import Path

from rplanes.load.goals import GoalSyntaxError, parse_goal
from rplanes.model import Goal
from rplanes.render.pictures import FORMATS

GOAL_HELP = '"SCRIPT TARGET [SPARE]", one quoted string, e.g. "swap door1 new-door"'


def goal_arg(text: str) -> Goal:
    """Parse a goal string `SCRIPT TARGET [SPARE]`, names shell-quoted (an argparse type)."""
    try:
        return parse_goal(text)
    except GoalSyntaxError as error:
        raise argparse.ArgumentTypeError(f"{error} (write {GOAL_HELP})") from None


# The longest time limit, in seconds: 30 days. No solve is worth a longer wait, and
# a wait of 1e10 s overflowed clingo's timer (the solve then returned at once).
MAX_SECONDS = 30 * 24 * 3600
# clingo runs at most 64 solver threads (its --parallel-mode); each takes a core.
MAX_THREADS = 64
# The most start atoms a grounding may hold: the default 30000 takes about 400 MB,
# so 10 million would take over 100 GB, more than any machine rplanes runs on.
MAX_GROUND_LIMIT = 10_000_000
# The most local worker processes of a batch: each takes about 130 MB and a core.
MAX_WORKERS = 256


def _number(value: float) -> str:
    """Return `value` as written in a message: 2592000, not 2.592e+06."""
    return str(int(value)) if float(value).is_integer() else f"{value:g}"


def _ranged(kind: type, text: str, low: float, high: float, what: str, why: str) -> float:
    """Parse `text` as a `kind` from `low` to `high`; say the range and why when it is not."""
    try:
        value = kind(text)
    except (ValueError, OverflowError):
        raise argparse.ArgumentTypeError(f"not {what}: {text!r}") from None
    if not low <= value <= high:  # also false for nan
        raise argparse.ArgumentTypeError(
            f"give {what} from {_number(low)} to {_number(high)}, not {text!r} ({why})"
        )
    return float(value)


def seconds_arg(text: str) -> float:
    """Parse a positive number of seconds, at most MAX_SECONDS (an argparse type)."""
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"not a number of seconds: {text!r}") from None
    if not 0 < value <= MAX_SECONDS:  # also false for nan
        raise argparse.ArgumentTypeError(
            f"give a positive number of seconds, at most {MAX_SECONDS} (30 days: no solve "
            f"needs longer, and longer waits overflowed clingo's timer), not {text!r}"
        )
    return value


def threads_arg(text: str) -> int:
    """Parse a number of solver threads, 1 to MAX_THREADS (an argparse type)."""
    why = f"clingo runs at most {MAX_THREADS} solver threads"
    return int(_ranged(int, text, 1, MAX_THREADS, "a number of threads", why))


def ground_limit_arg(text: str) -> int:
    """Parse a ground limit, 1 to MAX_GROUND_LIMIT start atoms (an argparse type)."""
    why = "30000 atoms take about 400 MB; more than 10 million fits no machine"
    return int(_ranged(int, text, 1, MAX_GROUND_LIMIT, "a number of start atoms", why))


def workers_arg(text: str) -> int:
    """Parse a number of local worker processes, 1 to MAX_WORKERS (an argparse type)."""
    why = "each worker takes a core and about 130 MB"
    return int(_ranged(int, text, 1, MAX_WORKERS, "a number of workers", why))


def seconds_or_off_arg(text: str) -> float:
    """Parse a positive number of seconds, or 0 for off (an argparse type)."""
    if text.strip() in ("0", "0.0"):
        return 0.0
    try:
        return seconds_arg(text)
    except argparse.ArgumentTypeError:
        raise argparse.ArgumentTypeError(
            f"give a number of seconds from 0 (off) to {MAX_SECONDS}, not {text!r}"
        ) from None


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


def tick_arg(text: str) -> int:
    """Parse a tick: a whole number, 0 or more (an argparse type)."""
    value = whole_arg(text)
    if value < 0:
        raise argparse.ArgumentTypeError(f"give a tick, 0 or more, not {text!r}")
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


def add_where(sub: argparse.ArgumentParser) -> None:
    """Add `--workers N` or `--scheduler ADDRESS`: where the commands that spread their
    tasks over processes (batch, campaign) run them."""
    where = sub.add_mutually_exclusive_group()
    where.add_argument(
        "--workers",
        metavar="N",
        type=workers_arg,
        help="local worker processes (default: the CPU count)",
    )
    where.add_argument(
        "--scheduler",
        metavar="ADDRESS",
        help="run on the Dask cluster of this scheduler, e.g. tcp://host:8786 "
        "(needs pip install 'rplanes[dask]')",
    )

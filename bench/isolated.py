"""Run one benchmark task in a fresh process with a memory cap and a hard timeout.

A script that measures solves runs each one through `run_capped`, which starts
`python -m SCRIPT --worker ARGS... LIMIT` from the repository root with an
address-space cap (so a run's peak memory is its own, and a run that would
need more fails as "out of memory" instead of taking the machine down) and
kills it if it outlives its time limit by `GRACE` seconds. The worker side,
`serve_worker`, runs the script's worker function on those arguments and
prints the dataclass it returns as one JSON line, which `run_capped` reads
back.
"""

from __future__ import annotations

import json
import resource
import subprocess
import sys
from collections.abc import Callable, Sequence
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parent.parent  # where `-m bench.NAME` finds the package
WORKER = "--worker"
GRACE = 120.0  # seconds past the time limit before a run counts as hung
# what a run that hit the cap says last, from Python and from clingo's C++
MEMORY_SIGNS = ("MemoryError", "std::bad_alloc", "cannot allocate memory")


@dataclass(frozen=True)
class Outcome:
    """What a capped run gave: the worker's result as a dict, or why there is none."""

    data: dict[str, Any] | None
    error: str = ""


def run_capped(module: str, args: Sequence[str], limit: float, memory_gib: float) -> Outcome:
    """Run `python -m module --worker *args limit` capped at `memory_gib` GiB."""
    cap = int(memory_gib * 2**30)

    def limit_memory() -> None:
        resource.setrlimit(resource.RLIMIT_AS, (cap, cap))

    command = [sys.executable, "-m", module, WORKER, *args, str(limit)]
    try:
        done = subprocess.run(
            command,
            capture_output=True,
            text=True,
            timeout=limit + GRACE,
            preexec_fn=limit_memory,
            cwd=ROOT,
            check=False,
        )
    except subprocess.TimeoutExpired:
        return Outcome(None, "hard timeout")
    if done.returncode != 0:
        if any(sign in done.stderr for sign in MEMORY_SIGNS):
            return Outcome(None, "out of memory")
        tail = (done.stderr.strip().splitlines() or ["?"])[-1]
        return Outcome(None, tail[:80])
    return Outcome(json.loads(done.stdout.strip().splitlines()[-1]))


def serve_worker(worker: Callable[..., Any]) -> bool:
    """Say whether this process is a worker `run_capped` started; if so, run
    `worker(*args, limit)` (the limit a float) and print its dataclass as JSON."""
    if len(sys.argv) < 3 or sys.argv[1] != WORKER:
        return False
    *words, limit = sys.argv[2:]
    print(json.dumps(asdict(worker(*words, float(limit)))))
    return True

"""Time reading the bundled models: this tree, and another revision side by side.

Usage: python bench/load_time.py [--runs N] [--rounds R] [--against REV] [MODEL...]

For each model (default: facts/laser-station.yaml), each tree is timed in fresh
processes, the rounds interleaved so that a busy machine weighs on both alike:
the first load in a process (what one `rplanes solve` pays, the schema's
validator built then), and the fastest and the median of N loads after it.
`--against REV` (e.g. `--against main~3`) also times that git revision,
unpacked into a scratch folder with `git archive`.
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent

# Run in each process: the first load, then `runs` loads; print the seconds as JSON.
PROBE = """
import json, sys, time
from rplanes.load.loader import load_model
path, runs = sys.argv[1], int(sys.argv[2])
start = time.perf_counter()
load_model(path)
first = time.perf_counter() - start
times = []
for _ in range(runs):
    start = time.perf_counter()
    load_model(path)
    times.append(time.perf_counter() - start)
print(json.dumps({"first": first, "times": times}))
"""


def _time(tree: Path, model: Path, runs: int) -> tuple[float, list[float]]:
    """Return the first load's seconds and those of `runs` loads after it, in a fresh process."""
    env = {**os.environ, "PYTHONPATH": str(tree)}
    out = subprocess.run(
        [sys.executable, "-c", PROBE, str(model), str(runs)],
        cwd=tree,
        env=env,
        capture_output=True,
        text=True,
        check=True,
    ).stdout
    result = json.loads(out)
    return float(result["first"]), [float(t) for t in result["times"]]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("models", nargs="*", default=[str(ROOT / "facts" / "laser-station.yaml")])
    parser.add_argument("--runs", type=int, default=100, help="loads per process (default 100)")
    parser.add_argument("--rounds", type=int, default=5, help="processes per tree (default 5)")
    parser.add_argument("--against", help="a git revision to time side by side")
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as scratch:
        trees = {"this tree": ROOT}
        if args.against:
            archive = subprocess.run(
                ["git", "-C", str(ROOT), "archive", args.against], capture_output=True, check=True
            ).stdout
            subprocess.run(["tar", "-x", "-C", scratch], input=archive, check=True)
            trees[args.against] = Path(scratch)
        print("| model | tree | first load (ms) | fastest (ms) | median (ms) |")
        print("| --- | --- | ---: | ---: | ---: |")
        for model in map(Path, args.models):
            rows: dict[str, list[tuple[float, list[float]]]] = {name: [] for name in trees}
            for _ in range(args.rounds):
                for name, tree in trees.items():
                    rows[name].append(_time(tree, model.resolve(), args.runs))
            for name, results in rows.items():
                first = min(first for first, _ in results)
                times = [t for _, some in results for t in some]
                print(
                    f"| {model.name} | {name} | {1000 * first:.1f} | {1000 * min(times):.1f} "
                    f"| {1000 * statistics.median(times):.1f} |"
                )


if __name__ == "__main__":
    main()

"""Run bench/run.py at two revisions side by side, one per core, and compare the rows.

Usage: python bench/revisions.py --base REV [--head REV] [--time-limit S]
       [--formulations auto] [--markdown FILE] [-- more bench/run.py options]

Each revision is checked out into a temporary git worktree and installed into a
virtual environment of its own (pip, from the revision's pyproject.toml), so each
side runs its own code, its own encodings and its own bench/run.py. The two runs
start together, each pinned to one core when the machine has two or more
(os.sched_setaffinity), so both see the same machine at the same time. The table
gives, per task, each side's makespan, whether it was proven, the lower bound and
the ground + solve seconds, and the ratio of the head's seconds to the base's;
the last lines count the tasks whose optimum differs (there should be none) and
sum the seconds.
"""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
import tempfile
import venv
from dataclasses import dataclass
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


@dataclass(frozen=True)
class Row:
    """What bench/run.py reports of one task for its first formulation."""

    lower: int
    seconds: float  # ground + solve
    makespan: int
    proven: str  # yes, no or INVALID


def checkout(rev: str, into: Path) -> Path:
    """Return a worktree of `rev` under `into`, with rplanes installed in a venv there."""
    tree = into / "tree"
    subprocess.run(
        ["git", "-C", str(ROOT), "worktree", "add", "--detach", str(tree), rev],
        check=True,
        capture_output=True,
    )
    env = into / "venv"
    venv.create(env, with_pip=True)
    python = env / "bin" / "python"
    subprocess.run([str(python), "-m", "pip", "install", "--quiet", str(tree)], check=True)
    return tree


def start(
    tree: Path, python: Path, out: Path, args: list[str], core: int | None
) -> subprocess.Popen[bytes]:
    """Start bench/run.py of `tree` with `python`, writing its table to `out`."""

    def pin() -> None:
        if core is not None:
            os.sched_setaffinity(0, {core})

    return subprocess.Popen(
        [str(python), str(tree / "bench" / "run.py"), "--markdown", str(out), *args],
        cwd=tree,
        preexec_fn=pin,
        stdout=subprocess.DEVNULL,
    )


def read_table(path: Path) -> dict[tuple[str, str], Row]:
    """Return bench/run.py's rows by (model, goal), for its first formulation."""
    rows: dict[tuple[str, str], Row] = {}
    for line in path.read_text(encoding="utf-8").splitlines():
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if len(cells) < 8 or not cells[2].isdigit():
            continue
        model, goal, lower, _quick, ground, solve, makespan, proven = cells[:8]
        rows[(model, goal)] = Row(int(lower), float(ground) + float(solve), int(makespan), proven)
    return rows


def compare(base: dict[tuple[str, str], Row], head: dict[tuple[str, str], Row]) -> list[str]:
    """Return the side-by-side table and its summary lines."""
    lines = [
        "| model | goal | base makespan | head makespan | base proven | head proven "
        "| base bound | head bound | base s | head s | head / base |",
        "| --- | --- | ---: | ---: | :---: | :---: | ---: | ---: | ---: | ---: | ---: |",
    ]
    differ = 0
    sums = [0.0, 0.0]
    for key in sorted(base.keys() & head.keys()):
        b, h = base[key], head[key]
        both_proven = b.proven == h.proven == "yes"
        if both_proven and b.makespan != h.makespan:
            differ += 1
        sums[0] += b.seconds
        sums[1] += h.seconds
        ratio = h.seconds / b.seconds if b.seconds > 0 else float("nan")
        lines.append(
            f"| {key[0]} | {key[1]} | {b.makespan} | {h.makespan} | {b.proven} | {h.proven} "
            f"| {b.lower} | {h.lower} | {b.seconds:.2f} | {h.seconds:.2f} | {ratio:.2f} |"
        )
    proven = [sum(r.proven == "yes" for r in side.values()) for side in (base, head)]
    lines += [
        "",
        f"Tasks: {len(base.keys() & head.keys())} in both; proven: base {proven[0]}, head "
        f"{proven[1]}; proven optima that differ: {differ}; INVALID plans: "
        f"{sum(r.proven == 'INVALID' for side in (base, head) for r in side.values())}.",
        f"Ground + solve seconds summed: base {sums[0]:.1f}, head {sums[1]:.1f} "
        f"(head / base {sums[1] / sums[0]:.2f}).",
    ]
    return lines


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--base", required=True, help="the earlier revision")
    parser.add_argument("--head", default="HEAD", help="the later revision (default HEAD)")
    parser.add_argument("--time-limit", default="30")
    parser.add_argument("--formulations", default="auto", help="bench/run.py's first is compared")
    parser.add_argument("--markdown", metavar="FILE", help="also write the table here")
    args, rest = parser.parse_known_args()
    rest = [a for a in rest if a != "--"]
    run_args = ["--time-limit", args.time_limit, "--formulations", args.formulations, *rest]
    cores = sorted(os.sched_getaffinity(0))
    with tempfile.TemporaryDirectory(prefix="rplanes-revisions-") as tmp:
        sides = {}
        for side, rev in (("base", args.base), ("head", args.head)):
            place = Path(tmp) / side
            place.mkdir()
            sides[side] = (checkout(rev, place), place / "venv" / "bin" / "python")
        try:
            procs = [
                start(
                    tree,
                    python,
                    Path(tmp) / f"{side}.md",
                    run_args,
                    cores[i] if len(cores) > 1 else None,
                )
                for i, (side, (tree, python)) in enumerate(sides.items())
            ]
            codes = [p.wait() for p in procs]
            if any(codes):
                print(f"bench/run.py exited {codes}", file=sys.stderr)
                return 1
            lines = [
                f"Base {args.base}, head {args.head}; bench/run.py {' '.join(run_args)}; "
                f"one core each of {len(cores)}.",
                "",
                *compare(read_table(Path(tmp) / "base.md"), read_table(Path(tmp) / "head.md")),
            ]
        finally:
            for tree, _ in sides.values():
                subprocess.run(
                    ["git", "-C", str(ROOT), "worktree", "remove", "--force", str(tree)],
                    check=False,
                    capture_output=True,
                )
    print("\n".join(lines))
    if args.markdown:
        Path(args.markdown).write_text("\n".join(lines) + "\n", encoding="utf-8")
    return 0


if __name__ == "__main__":
    sys.exit(main())

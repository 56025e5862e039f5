"""`rplanes batch`: many tasks in parallel, results as JSON Lines."""

from __future__ import annotations

import argparse
import os
import sys

from rplanes.cli.args import (
    add_where,
    seconds_arg,
)
from rplanes.cli.common import (
    EXIT_OK,
    add_command,
    say,
)
from rplanes.cli.signals import sigterm_interrupts


def add(commands: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    """Add `rplanes batch`."""
    sub = add_command(
        commands,
        "batch",
        "Plan a list of independent tasks in parallel; results go to a JSON Lines file.",
        "examples:\n"
        "  rplanes batch examples/contingency.yaml --out results.jsonl --time-limit 10\n"
        "  rplanes batch examples/contingency.yaml --workers 4\n"
        "  rplanes batch examples/contingency.yaml --scheduler tcp://10.0.0.5:8786\n\n"
        "Each line of the results file is one task as it finished; a rerun skips the\n"
        "tasks already recorded. The tasks file format is in docs/batch.md.\n"
        "Each line's `outcome` is one of docs/reference.md's outcomes.\n"
        "exit codes: 0 every task planned, 1 some task has no (valid) plan or bad input,\n"
        "2 a bad tasks file or option, 130 interrupted (Ctrl-C or SIGTERM).",
        _batch,
    )
    sub.add_argument("tasks", metavar="TASKS.yaml", help="the tasks file (see docs/batch.md)")
    sub.add_argument(
        "--out",
        metavar="RESULTS.jsonl",
        help="the results file, appended to (default: TASKS with the suffix .jsonl)",
    )
    add_where(sub)
    sub.add_argument(
        "--time-limit",
        metavar="S",
        type=seconds_arg,
        help="seconds per task, for the tasks that set no time-limit (default: none)",
    )
    sub.add_argument(
        "--list",
        action="store_true",
        help="print the tasks (id, done or to do, model, goals) and plan nothing",
    )
    sub.add_argument("--quiet", action="store_true", help="no progress bar, notes or summary")


def default_results_path(tasks: str) -> str:
    """Return the results file of a tasks file: the same name with the suffix .jsonl."""
    root, ext = os.path.splitext(tasks)
    return (root if ext in (".yaml", ".yml") else tasks) + ".jsonl"


def _batch(args: argparse.Namespace) -> int:
    """Plan the tasks of a tasks file and stream the results into a JSON Lines file."""
    from rplanes.batch.run import outcome_of, read_results, run_batch
    from rplanes.batch.tasks import load_tasks

    out = args.out or default_results_path(args.tasks)
    listing = load_tasks(args.tasks, args.time_limit)
    if not args.quiet:
        for note in listing.notes:
            say(note)
    if args.list:
        done = read_results(out).done()
        for task in listing.tasks:
            state = outcome_of(done[task.id]) if task.id in done else "to-do"
            goals = ", ".join(
                " ".join(w for w in (g.script, g.target, g.replacement) if w) for g in task.goals
            )
            what = goals or f"each {task.each}"
            say(f"{task.id}  {state:10}  {task.model}  {what}", sys.stdout)
        return EXIT_OK
    with sigterm_interrupts():
        summary = run_batch(
            listing.tasks,
            out,
            workers=args.workers,
            scheduler=args.scheduler,
            progress=not args.quiet,
        )
    if not args.quiet:
        if summary.duplicates:
            say(f"batch: {summary.duplicates} tasks written twice were planned once")
        for record in summary.failed():
            first = str(record.get("error") or "").split("\n")[0]
            say(f"{record['task']}: {outcome_of(record)}: {first}")
        say(summary.text())
    return summary.exit_code()

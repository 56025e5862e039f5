"""rplanes and temporal planners side by side, on the same instances and time limit.

    python bench/peers.py [--time-limit S] [--memory-mb M] [--engines rplanes,lpg,...]
                          [--model FILE --goal "swap X" [--goal ...]]... [--no-defaults]
                          [--markdown]

Each instance is exported with `rplanes pddl` (rplanes.pddl) and given to
every engine; each engine runs in a subprocess of its own with the same
solving time limit, a hard wall-clock limit (the time limit plus a start-up
allowance, then the whole process group is killed) and a memory limit
(RLIMIT_AS), so an engine that hangs or grows cannot hang the bench. Every plan
an engine reports is read back with `read_timed_plan` and the best one is
judged by the independent checker (`check_plan`); nothing is repaired.

Engines: `rplanes` (`rplanes.plan` with SolveOptions(time_limit=S)); `lpg`
(LPG-td, the binary of up-lpg, run on the PDDL files themselves in its anytime
mode); and through the unified-planning framework (`pip install '.[peers]'`)
`aries` (anytime), `tamer`, `tempest` and `fast-downward`. Per instance and
engine it prints: the makespan of the best plan (ticks), the seconds to the
first and to the best plan (from the start of solving, start-up not counted),
whether the engine proved it optimal, whether the checker passes it, and the
whole subprocess's wall-clock seconds. docs/peers.md has a measured table.
"""

from __future__ import annotations

import argparse
import contextlib
import json
import os
import platform
import resource
import signal
import subprocess
import sys
import tempfile
import time
from dataclasses import dataclass, field
from datetime import datetime, timezone
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from rplanes import Goal, SolveOptions, Status, check_plan, load_model, plan  # noqa: E402
from rplanes.load.loader import resolve_goals  # noqa: E402
from rplanes.pddl import PddlError, pddl_task, read_timed_plan, write_pddl  # noqa: E402
from rplanes.pddl.lpg import LPG_PERSIST, lpg_binary  # noqa: E402

LASER = str(ROOT / "facts" / "laser-station.yaml")
SATELLITE = str(ROOT / "facts" / "simple-satellite.yaml")
DEFAULTS = [
    (LASER, "stow radar-rt-cable"),
    (LASER, "swap door1"),
    (LASER, "swap radar-antenna"),
    (SATELLITE, "swap latch-a1"),
    (SATELLITE, "stow door-a"),
]
ENGINES = ("rplanes", "lpg", "aries", "tamer", "tempest", "fast-downward")
UP_ANYTIME = {"aries"}
STARTUP = 30.0  # seconds allowed for a worker to start (imports) beyond the time limit


def _goal(text: str) -> Goal:
    words = text.split()
    if len(words) not in (2, 3):
        raise argparse.ArgumentTypeError(f'a goal is "SCRIPT TARGET [SPARE]", not {text!r}')
    return Goal(*words)


# ---------------------------------------------------------------- workers (in the subprocess)


def _emit(record: dict[str, Any]) -> None:
    """Write one JSON line for the parent, at once, so a later kill loses nothing."""
    sys.stdout.write(json.dumps(record) + "\n")
    sys.stdout.flush()


def _work_rplanes(model_path: str, goal_text: str, limit: float) -> None:
    model = load_model(model_path)
    began = time.perf_counter()

    def progress(line: str) -> None:
        if line.startswith("quick plan:") or line.startswith("makespan "):
            _emit({"event": "progress", "t": time.perf_counter() - began, "line": line})

    result = plan(model, [_goal(goal_text)], SolveOptions(time_limit=limit), progress=progress)
    _emit(
        {
            "event": "final",
            "t": time.perf_counter() - began,
            "plan": result.plan.to_json(),
            "optimal": result.status is Status.OPTIMAL,
            "status": result.status.value,
        }
    )


def _work_lpg(domain: str, problem: str, limit: float) -> None:
    binary = lpg_binary()
    if binary is None:
        _emit({"event": "error", "why": "up-lpg not installed (no LPG binary)"})
        return
    with tempfile.TemporaryDirectory(prefix="peers-lpg-") as tmp:
        cmd = [str(binary), "-o", domain, "-f", problem, "-n", "1000", "-seed", "1"]
        cmd += [*LPG_PERSIST, "-cputime", str(max(1, int(limit)))]
        cmd += ["-out", str(Path(tmp) / "plan")]
        began = time.perf_counter()
        proc = subprocess.Popen(cmd, cwd=tmp, stdout=subprocess.PIPE, stderr=subprocess.STDOUT)
        seen: set[str] = set()

        def collect() -> None:
            for sol in sorted(Path(tmp).glob("plan_*.SOL"), key=lambda p: int(p.stem[5:])):
                if sol.name not in seen:
                    time.sleep(0.02)  # let LPG finish writing the file
                    seen.add(sol.name)
                    text = sol.read_text(encoding="utf-8", errors="replace")
                    _emit({"event": "plan", "t": time.perf_counter() - began, "text": text})

        while proc.poll() is None and time.perf_counter() - began < limit:
            collect()
            time.sleep(0.05)
        stopped = proc.poll() is None
        if stopped:
            proc.kill()
        out = proc.communicate()[0].decode(errors="replace")
        collect()
        lines = [ln.strip() for ln in out.splitlines() if ln.strip()]
        said = [ln for ln in lines if "exceeded" in ln or "arning" in ln or "rror" in ln]
        tail = (said or lines)[-1:] or [""]
        _emit(
            {
                "event": "final",
                "t": time.perf_counter() - began,
                "optimal": False,
                "status": "time limit" if stopped else f"exit {proc.returncode}: {tail[0][:70]}",
            }
        )


def _up_text(plan_obj: Any) -> str:
    lines = []
    for start, action, dur in plan_obj.timed_actions:
        args = " ".join(str(p) for p in action.actual_parameters)
        lines.append(f"{float(start):.4f}: ({action.action.name} {args}) [{float(dur):.4f}]")
    return "\n".join(lines) + "\n"


def _work_up(engine: str, domain: str, problem: str, limit: float) -> None:
    try:
        import unified_planning.model.metrics as metrics  # type: ignore[import-not-found]
        from unified_planning.engines import PlanGenerationResultStatus as S  # type: ignore
        from unified_planning.io import PDDLReader  # type: ignore[import-not-found]
        from unified_planning.shortcuts import (  # type: ignore[import-not-found]
            AnytimePlanner,
            OneshotPlanner,
            get_environment,
        )
    except ImportError as exc:
        _emit({"event": "error", "why": f"unified-planning not installed ({exc.name})"})
        return
    env = get_environment()
    env.credits_stream = None
    with contextlib.suppress(Exception):
        env.factory.add_engine("tempest", "tempest.engine", "TempestEngine")
    problem_obj = PDDLReader().parse_problem(domain, problem)
    problem_obj.clear_quality_metrics()  # (:metric minimize (total-time)): below, if supported
    began = time.perf_counter()
    optimal = {S.SOLVED_OPTIMALLY}
    try:
        kind = env.factory.engine(engine).supported_kind()
        missing = sorted(f for f in problem_obj.kind.features if f not in kind.features)
        if missing:  # e.g. a classical planner: no durative actions
            _emit({"event": "error", "why": "does not support " + ", ".join(missing).lower()})
            return
        if "MAKESPAN" in kind.features:  # ask for the least makespan where it can be asked
            problem_obj.add_quality_metric(metrics.MinimizeMakespan())
        if engine in UP_ANYTIME:
            with AnytimePlanner(name=engine) as planner:
                status = "no plan"
                for res in planner.get_solutions(problem_obj, timeout=limit):
                    status = res.status.name.lower()
                    if res.plan is not None:
                        _emit(
                            {
                                "event": "plan",
                                "t": time.perf_counter() - began,
                                "text": _up_text(res.plan),
                                "optimal": res.status in optimal,
                            }
                        )
        else:
            with OneshotPlanner(name=engine) as planner:
                res = planner.solve(problem_obj, timeout=limit)
                status = res.status.name.lower()
                if res.plan is not None:
                    _emit(
                        {
                            "event": "plan",
                            "t": time.perf_counter() - began,
                            "text": _up_text(res.plan),
                            "optimal": res.status in optimal,
                        }
                    )
    except Exception as exc:  # the framework refuses a problem kind, an engine crashes
        why = str(exc).strip().splitlines()[0] if str(exc).strip() else type(exc).__name__
        _emit({"event": "error", "why": f"{type(exc).__name__}: {why}"[:200]})
        return
    _emit({"event": "final", "t": time.perf_counter() - began, "status": status})


# ---------------------------------------------------------------- required concurrency

# The match-and-fuse domain: the fuse can be mended only while the match burns,
# so every plan needs two actions at once (required concurrency). rplanes' own
# PDDL needs none: any serial plan of it is valid.
PROBE_DOMAIN = """(define (domain probe)
  (:requirements :strips :typing :durative-actions)
  (:types thing)
  (:predicates (unused ?m - thing) (light ?m - thing) (mended ?f - thing))
  (:durative-action light-match
   :parameters (?m - thing)
   :duration (= ?duration 5)
   :condition (at start (unused ?m))
   :effect (and (at start (not (unused ?m))) (at start (light ?m)) (at end (not (light ?m)))))
  (:durative-action mend-fuse
   :parameters (?f - thing ?m - thing)
   :duration (= ?duration 2)
   :condition (over all (light ?m))
   :effect (at end (mended ?f))))
"""
PROBE_PROBLEM = """(define (problem probe-1) (:domain probe)
  (:objects match fuse - thing)
  (:init (unused match))
  (:goal (mended fuse)))
"""


def _probe_ok(text: str) -> bool:
    """Return whether a probe plan mends the fuse while the match burns (over all: open)."""
    light = mend = None
    for line in text.lower().splitlines():
        head, _, rest = line.partition(":")
        if "(" not in rest:
            continue
        with contextlib.suppress(ValueError):
            start = float(head)
            dur = float(rest.split("[")[1].split("]")[0]) if "[" in rest else 0.0
            if "light-match" in rest:
                light = (start, start + dur)
            elif "mend-fuse" in rest:
                mend = (start, start + dur)
    return bool(light and mend and light[0] <= mend[0] and mend[1] <= light[1])


def _probe(engine: str, limit: float, memory_mb: int, tmp: Path) -> str:
    if engine == "rplanes":
        return "n/a (not a PDDL planner)"
    folder = tmp / "probe"
    folder.mkdir(exist_ok=True)
    (folder / "domain.pddl").write_text(PROBE_DOMAIN, encoding="utf-8")
    (folder / "problem.pddl").write_text(PROBE_PROBLEM, encoding="utf-8")
    argv = [engine, str(folder / "domain.pddl"), str(folder / "problem.pddl")]
    records, ended = _run_worker(argv, limit, memory_mb)
    plans = [r["text"] for r in records if r["event"] == "plan"]
    errors = [r["why"] for r in records if r["event"] == "error"]
    finals = [r.get("status", "") for r in records if r["event"] == "final"]
    if any(_probe_ok(p) for p in plans):
        return "yes: solved"
    if plans:
        return "no: a plan without the needed overlap"
    return "no: " + (errors[0] if errors else ended or (finals[0] if finals else "no plan"))


# ---------------------------------------------------------------- the parent


@dataclass
class Row:
    """What one engine did on one instance."""

    instance: str
    engine: str
    status: str = ""
    makespan: int | None = None
    first: float | None = None
    best: float | None = None
    optimal: bool = False
    check: str = ""
    wall: float = 0.0
    plans: int = 0
    notes: list[str] = field(default_factory=list)


def _limit_memory(megabytes: int) -> None:
    cap = megabytes * 1024 * 1024
    resource.setrlimit(resource.RLIMIT_AS, (cap, cap))


def _run_worker(argv: list[str], limit: float, memory_mb: int) -> tuple[list[dict[str, Any]], str]:
    """Run one worker in its own process group; return its records and why it ended."""
    cmd = [sys.executable, str(Path(__file__).resolve()), "--worker", *argv, str(limit)]
    proc = subprocess.Popen(
        cmd,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        start_new_session=True,
        preexec_fn=lambda: _limit_memory(memory_mb),
    )
    ended = ""
    try:
        out, err = proc.communicate(timeout=limit + STARTUP)
    except subprocess.TimeoutExpired:
        with contextlib.suppress(ProcessLookupError):
            os.killpg(proc.pid, signal.SIGKILL)
        out, err = proc.communicate()
        ended = f"killed after {limit + STARTUP:.0f} s"
    with contextlib.suppress(ProcessLookupError):
        os.killpg(proc.pid, signal.SIGKILL)  # an engine's own server process, if left
    records = []
    for line in out.decode(errors="replace").splitlines():
        with contextlib.suppress(json.JSONDecodeError):
            records.append(json.loads(line))
    if not ended and proc.returncode != 0:
        lines = [ln for ln in err.decode(errors="replace").splitlines() if ln.strip()]
        ended = f"exit {proc.returncode}: {lines[-1][:120] if lines else 'no message'}"
    return records, ended


def _measure(
    name: str, model_path: str, goal_text: str, engine: str, limit: float, memory_mb: int, tmp: Path
) -> Row:
    from rplanes.plan import plan_from_json

    model = load_model(model_path)
    goals = resolve_goals(model, [_goal(goal_text)])
    task = pddl_task(model, goals)
    domain, problem = write_pddl(task, tmp / name.replace(" ", "_").replace("/", "_"))
    row = Row(name, engine)
    argv = (
        ["rplanes", model_path, goal_text]
        if engine == "rplanes"
        else [engine, str(domain), str(problem)]
    )
    began = time.perf_counter()
    records, ended = _run_worker(argv, limit, memory_mb)
    row.wall = time.perf_counter() - began
    best_plan = None
    for rec in records:
        if rec["event"] == "error":
            row.status = "cannot run: " + rec["why"]
        elif rec["event"] == "progress" and row.first is None:
            row.first = rec["t"]
        elif rec["event"] == "progress" and rec["line"].startswith("makespan "):
            row.best = rec["t"]
        elif rec["event"] == "plan":
            row.plans += 1
            try:
                got = read_timed_plan(task, rec["text"])
            except PddlError as exc:
                row.notes.append(f"plan {row.plans} unreadable: {exc}")
                continue
            if row.first is None:
                row.first = rec["t"]
            if best_plan is None or got.makespan < best_plan.makespan:
                best_plan, row.best = got, rec["t"]
                row.optimal = bool(rec.get("optimal"))
        elif rec["event"] == "final":
            row.status = row.status or rec.get("status", "")
            if "plan" in rec:
                best_plan = plan_from_json(rec["plan"])
                row.optimal = bool(rec.get("optimal"))
                row.plans += 1
                if row.best is None:
                    row.best = row.first
    if ended:
        row.status = f"{row.status}; {ended}" if row.status else ended
    if best_plan is not None:
        row.makespan = best_plan.makespan
        found = check_plan(model, best_plan)
        row.check = "valid" if not found else f"INVALID ({len(found)}: {found[0]})"
    return row


def _fmt(x: float | None) -> str:
    return "-" if x is None else f"{x:.2f}"


def _table(rows: list[Row], markdown: bool) -> str:
    head = ["instance", "engine", "makespan", "first s", "best s", "optimal", "check", "wall s"]
    head += ["status"]
    body = [
        [
            r.instance,
            r.engine,
            "-" if r.makespan is None else str(r.makespan),
            _fmt(r.first),
            _fmt(r.best),
            "proven" if r.optimal else "no",
            r.check or "-",
            f"{r.wall:.1f}",
            "; ".join([r.status, *r.notes]).strip("; ") or "-",
        ]
        for r in rows
    ]
    if markdown:
        esc = [[c.replace("|", "\\|") for c in row] for row in body]
        lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
        lines += ["| " + " | ".join(row) + " |" for row in esc]
        return "\n".join(lines)
    widths = [max([len(h), *(len(row[i]) for row in body)]) for i, h in enumerate(head)]
    fmt = "  ".join(f"{{:{w}}}" for w in widths)
    return "\n".join([fmt.format(*head), *(fmt.format(*row) for row in body)])


def main(argv: list[str] | None = None) -> int:
    """Run the bench, or (with --worker) one engine on one instance."""
    args_in = sys.argv[1:] if argv is None else argv
    if args_in[:1] == ["--worker"]:
        engine, *rest = args_in[1:]
        limit = float(rest[-1])
        if engine == "rplanes":
            _work_rplanes(rest[0], rest[1], limit)
        elif engine == "lpg":
            _work_lpg(rest[0], rest[1], limit)
        else:
            _work_up(engine, rest[0], rest[1], limit)
        return 0
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--time-limit", type=float, default=60.0, help="seconds (default 60)")
    parser.add_argument("--memory-mb", type=int, default=4096, help="per engine (default 4096)")
    parser.add_argument("--engines", default=",".join(ENGINES), help="comma-separated")
    parser.add_argument(
        "--model", action="append", default=[], help="a model file; its goals follow"
    )
    parser.add_argument(
        "--goal", action="append", default=[], help='"SCRIPT TARGET [SPARE]" on the last --model'
    )
    parser.add_argument("--no-defaults", action="store_true", help="only the --model instances")
    parser.add_argument("--markdown", action="store_true", help="print a Markdown table")
    parser.add_argument(
        "--no-probe", action="store_true", help="skip the required-concurrency probe"
    )
    args = parser.parse_args(args_in)
    instances = [] if args.no_defaults else list(DEFAULTS)
    # pair each --goal with the --model before it on the command line
    model: str | None = None
    raw = args_in
    for i, word in enumerate(raw):
        if word == "--model":
            model = raw[i + 1]
        elif word == "--goal":
            if model is None:
                parser.error("--goal needs a --model before it")
            instances.append((model, raw[i + 1]))
    engines = [e for e in args.engines.split(",") if e]
    rows: list[Row] = []
    with tempfile.TemporaryDirectory(prefix="peers-") as tmp:
        for model_path, goal_text in instances:
            name = f"{Path(model_path).stem}: {goal_text}"
            for engine in engines:
                row = _measure(
                    name, model_path, goal_text, engine, args.time_limit, args.memory_mb, Path(tmp)
                )
                rows.append(row)
                print(_table([row], False).splitlines()[1], file=sys.stderr, flush=True)
        probes = {}
        if not args.no_probe:
            for engine in engines:
                probes[engine] = _probe(
                    engine, min(args.time_limit, 20.0), args.memory_mb, Path(tmp)
                )
                print(f"probe {engine}: {probes[engine]}", file=sys.stderr, flush=True)
    stamp = datetime.now(timezone.utc).strftime("%Y-%m-%d %H:%M UTC")
    machine = f"{platform.machine()}, {os.cpu_count()} cores, Python {platform.python_version()}"
    print(
        f"time limit {args.time_limit:g} s, memory {args.memory_mb} MB per engine; {machine}; "
        f"{stamp}\n"
    )
    print(_table(rows, args.markdown))
    if probes:
        print("\nrequired concurrency (the match-and-fuse probe):\n")
        if args.markdown:
            print("| engine | solves it |\n|---|---|")
            print("\n".join(f"| {e} | {v.replace('|', '/')} |" for e, v in probes.items()))
        else:
            print("\n".join(f"{e:14} {v}" for e, v in probes.items()))
    return 0


if __name__ == "__main__":
    sys.exit(main())

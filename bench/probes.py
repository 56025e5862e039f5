"""Rerun the hardening probes of docs/hardening.md and print their table.

Usage: python bench/probes.py [--only NAME,...] [--timeout S]

Each probe runs in its own process (`python -m rplanes ...`, or a short Python
snippet for the web server and the stop event) with a timeout, in a scratch folder
with the hostile files it needs; the table gives the probe, the command, and what
happened: the exit status, the seconds taken, whether a traceback appeared, and the
first line of the message. The stop-event probe solves the 25-unit generated
satellite and reports the seconds from each stop to the return, phase by phase.
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import signal
import subprocess
import sys
import tempfile
import textwrap
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
LASER = str(ROOT / "facts" / "laser-station.yaml")
DEEP_YAML = "object: x\nunits: " + "[" * 1000 + "]" * 1000 + "\n"
SAT = "sat25.yaml"
TARGET = "core-propulsion-controller"


@dataclass
class Outcome:
    code: int | None  # None: killed at the timeout
    seconds: float
    out: str
    err: str


def _env() -> dict[str, str]:
    return {**os.environ, "PYTHONPATH": str(ROOT)}


def run(args: list[str], cwd: Path, timeout: float, stdin: str = "") -> Outcome:
    """Run `python ARGS` in `cwd`; None as the code when the timeout killed it."""
    began = time.perf_counter()
    try:
        done = subprocess.run(
            [sys.executable, *args],
            cwd=cwd,
            env=_env(),
            input=stdin,
            capture_output=True,
            text=True,
            timeout=timeout,
            check=False,
        )
    except subprocess.TimeoutExpired as expired:
        err = expired.stderr.decode() if isinstance(expired.stderr, bytes) else ""
        return Outcome(None, time.perf_counter() - began, "", err or "")
    return Outcome(done.returncode, time.perf_counter() - began, done.stdout, done.stderr)


def cli(*words: str) -> list[str]:
    return ["-m", "rplanes", *words]


def snippet(code: str) -> list[str]:
    return ["-c", textwrap.dedent(code)]


def answer(outcome: Outcome, show: str = "err") -> str:
    """Return the table cell of an outcome: exit, seconds, traceback or not, message."""
    if outcome.code is None:
        return f"killed at the timeout ({outcome.seconds:.0f} s)"
    text = outcome.out if show in ("out", "last") else outcome.err
    lines = [line for line in text.strip().splitlines() if line.strip()]
    if "Traceback" in outcome.err:
        first = "TRACEBACK: " + (outcome.err.strip().splitlines() or [""])[-1]
    elif show == "last":
        first = lines[-1] if lines else ""
    else:  # a usage error's own line, not the usage above it
        errors = [line for line in lines if " error: " in line]
        first = errors[0] if errors else lines[0] if lines else ""
    first = first.replace("|", "\\|")
    if len(first) > 110:
        first = first[:107] + "..."
    return f"exit {outcome.code}, {outcome.seconds:.1f} s: {first}"


# ---------------------------------------------------------------- the probes


def _far_plan(tick: int) -> str:
    step = {"start": tick, "end": tick + 1, "arm": "right-arm", "kind": "move"}
    step |= {"place": "toolbox", "text": "(MOVE RIGHT-ARM TO TOOLBOX)"}
    plan = {"object": "laser-station", "goals": [], "makespan": tick + 1, "optimal": False}
    return json.dumps(plan | {"steps": [step]})


def _render_far(tick: int) -> Callable[[Path, float], str]:
    def probe(work: Path, timeout: float) -> str:
        (work / f"far{tick}.json").write_text(_far_plan(tick))
        args = cli("render", f"far{tick}.json", "--gantt", f"far{tick}.png")
        return answer(run(args, work, timeout))

    return probe


def _cli_probe(*words: str, show: str = "err") -> Callable[[Path, float], str]:
    return lambda work, timeout: answer(run(cli(*words), work, timeout), show)


def _upload_deep(work: Path, timeout: float) -> str:
    code = f"""
        import json, urllib.request, urllib.error
        from rplanes.ui import make_server
        from threading import Thread
        srv = make_server([], port=0, bundled=False)
        Thread(target=srv.serve_forever, daemon=True).start()
        body = json.dumps({{"name": "deep.yaml", "text": {DEEP_YAML!r}}}).encode()
        req = urllib.request.Request(srv.url + "api/models", body,
                                     {{"Content-Type": "application/json"}})
        try:
            urllib.request.urlopen(req, timeout=30)
            print("status 201")
        except urllib.error.HTTPError as e:
            data = json.loads(e.read())
            print(f"status {{e.code}}:", data.get("problems", [{{}}])[0].get("message", data))
        """
    return answer(run(snippet(code), work, timeout), "out")


def _http(method: str, headers: dict[str, str]) -> Callable[[Path, float], str]:
    def probe(work: Path, timeout: float) -> str:
        code = f"""
            import http.client, json
            from rplanes.ui import make_server
            from threading import Thread
            srv = make_server([], port=0, bundled=False)
            Thread(target=srv.serve_forever, daemon=True).start()
            c = http.client.HTTPConnection(*srv.server_address[:2], timeout=30)
            headers = {headers!r}
            c.putrequest({method!r}, "/api/models" if {method!r} == "GET" else "/api/plan",
                         skip_host="Host" in headers)
            for k, v in headers.items():
                c.putheader(k, v)
            c.endheaders()
            r = c.getresponse()
            print(f"status {{r.status}}:", json.loads(r.read() or b"{{}}").get("error", "ok"))
            """
        return answer(run(snippet(code), work, timeout), "out")

    return probe


def _ui_start(work: Path, timeout: float) -> str:
    child = subprocess.Popen(
        [sys.executable, *cli("ui", "--port", "0", "deep.yaml")],
        cwd=work,
        env=_env(),
        stderr=subprocess.PIPE,
        text=True,
    )
    began = time.perf_counter()
    try:
        assert child.stderr is not None
        line = child.stderr.readline().strip()
        child.send_signal(signal.SIGINT)
        rest = child.communicate(timeout=timeout)[1]
    finally:
        child.kill()
    outcome = Outcome(child.returncode, time.perf_counter() - began, "", line + "\n" + rest)
    return answer(outcome)


def _batch_deep(work: Path, timeout: float) -> str:
    (work / "deep-tasks.yaml").write_text(
        "tasks:\n  - {model: deep.yaml, goals: [stow x]}\n"
        f"  - {{model: {LASER}, goals: [stow radar-rt-cable]}}\n"
    )
    (work / "deep-tasks.jsonl").unlink(missing_ok=True)
    outcome = run(cli("batch", "deep-tasks.yaml", "--workers", "1", "--quiet"), work, timeout)
    lines = (work / "deep-tasks.jsonl").read_text().splitlines() if outcome.code is not None else []
    statuses = ", ".join(json.loads(line)["status"] for line in lines)
    return answer(outcome) + f" (results: {statuses or 'none'})"


def _signal_solve(number: int, after_quick: bool) -> Callable[[Path, float], str]:
    def probe(work: Path, timeout: float) -> str:
        child = subprocess.Popen(
            [sys.executable, *cli("solve", SAT, "stow", TARGET)],
            cwd=work,
            env=_env(),
            stdout=subprocess.PIPE,
            stderr=subprocess.PIPE,
            text=True,
            preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL),
        )
        assert child.stderr is not None
        seen = []
        if after_quick:
            for line in child.stderr:
                seen.append(line)
                if line.startswith("quick plan:"):
                    break
            time.sleep(0.5)
        else:
            time.sleep(0.5)
            while not _catches(child.pid, signal.SIGTERM):  # the solve has begun
                time.sleep(0.05)
        sent = time.perf_counter()
        child.send_signal(number)
        try:
            out, err = child.communicate(timeout=timeout)
        finally:
            child.kill()
        tail = [line for line in out.splitlines() if line.startswith("makespan")]
        why = err.strip().splitlines()[-1] if err.strip() else ""
        took = time.perf_counter() - sent
        return f"exit {child.returncode} {took:.1f} s after the signal: {(tail or [why])[0]}"

    return probe


def _catches(pid: int, number: int) -> bool:
    for line in Path(f"/proc/{pid}/status").read_text().splitlines():
        if line.startswith("SigCgt:"):
            return bool(int(line.split()[1], 16) >> (number - 1) & 1)
    return False


def _batch_kill(work: Path, timeout: float) -> str:
    (work / "sat.yaml").write_text((work / SAT).read_text())
    (work / "kill-tasks.yaml").write_text(
        f"tasks:\n  - {{model: sat.yaml, goals: [stow {TARGET}], time-limit: 300}}\n"
        "  - {model: sat.yaml, goals: [stow battery-b5-1], time-limit: 300}\n"
    )
    child = subprocess.Popen(
        [sys.executable, *cli("batch", "kill-tasks.yaml", "--workers", "2", "--quiet")],
        cwd=work,
        env=_env(),
        stderr=subprocess.DEVNULL,
    )
    end = time.monotonic() + timeout
    workers: list[int] = []
    while time.monotonic() < end:
        workers = [p for p in _children(child.pid) if _threads(p) >= 2]
        if len(workers) >= 2:
            break
        time.sleep(0.2)
    child.kill()
    child.wait()
    killed = time.perf_counter()
    while any(_threads(p) for p in workers) and time.perf_counter() - killed < timeout:
        time.sleep(0.1)
    left = [p for p in workers if _threads(p)]
    gone = time.perf_counter() - killed
    return f"{len(workers)} workers; {len(left)} left {gone:.1f} s after the kill"


def _children(pid: int) -> list[int]:
    found = []
    for stat in Path("/proc").glob("[0-9]*/stat"):
        try:
            fields = stat.read_text().rsplit(")", 1)[1].split()
            cmdline = (stat.parent / "cmdline").read_bytes()
        except OSError:
            continue
        if int(fields[1]) == pid and b"spawn_main" in cmdline:
            found.append(int(stat.parent.name))
    return found


def _threads(pid: int) -> int:
    try:
        return len(list(Path(f"/proc/{pid}/task").iterdir()))
    except OSError:
        return 0


def _stop_latency(work: Path, timeout: float) -> str:
    code = f"""
        import threading, time
        from rplanes.load.loader import load_model
        from rplanes.model import Goal
        from rplanes.search.solve import solve_goals, SolveOptions
        from rplanes.errors import NoPlanError
        model = load_model({SAT!r})
        goals = [Goal("stow", {TARGET!r}, None)]
        cases = [("bounds", None, 1.5), ("list search", "quick plan:", 0.3),
                 ("search", "strategy:", 1.0), ("search", "strategy:", 4.0)]
        out = []
        for phase, prefix, delay in cases:
            stop, when = threading.Event(), []
            def fire():
                when.append(time.perf_counter()); stop.set()
            def say(message):
                if prefix and message.startswith(prefix) and not when:
                    threading.Timer(delay, fire).start()
            if prefix is None:
                threading.Timer(delay, fire).start()
            try:
                solve_goals(model, goals, SolveOptions(), say, stop)
            except NoPlanError:
                pass
            end = time.perf_counter()
            out.append(f"{{phase}} {{end - when[0]:.2f}} s" if when else f"{{phase}} not hit")
        print("; ".join(out))
        """
    return answer(run(snippet(code), work, timeout), "out")


def _interrupt_grounding(work: Path, timeout: float) -> str:
    code = """
        import threading, time, clingo
        from rplanes.stopping import Stopped, interruptible
        ctl = clingo.Control(["--warn=none"])
        ctl.add("base", [], "p(X,Y) :- X=1..1500, Y=1..1500.")
        stop = threading.Event(); sent = []
        def fire():
            sent.append(time.perf_counter()); stop.set()
        threading.Timer(0.3, fire).start()
        try:
            interruptible(lambda: ctl.ground([("base", [])]), stop)
            print("grounding ended before the stop")
        except Stopped:
            print(f"grounding: {time.perf_counter() - sent[0]:.2f} s from the stop")
        """
    return answer(run(snippet(code), work, timeout), "out")


def _checker_fields(work: Path, timeout: float) -> str:
    code = f"""
        from dataclasses import replace
        from rplanes import load_model, check_plan, plan, Goal
        model = load_model({LASER!r})
        good = plan(model, [Goal("stow", "radar-rt-cable")]).plan
        i = next(i for i, s in enumerate(good.steps) if s.kind == "act" and s.unit == "door1")
        steps = list(good.steps)
        steps[i] = replace(steps[i], kind="unplug", action=None, verb="yank")
        bad = type(good)(good.object, good.goals, steps)
        found = [str(v) for v in check_plan(model, bad)]
        print(next(v for v in found if "unplug verb" in v or "None" in v))
        steps[i] = replace(good.steps[i], end=good.steps[i].end + 1)
        found = check_plan(model, type(good)(good.object, good.goals, steps))
        print("rules:", sorted({{v.rule for v in found}}))
        """
    return answer(run(snippet(code), work, timeout), "out")


def _newline_table(work: Path, timeout: float) -> str:
    code = """
        from rplanes.plan import Plan, Step
        from rplanes.render.text import plan_table
        steps = [Step(0, 1, "right-arm", "move", "a\\nb", "(MOVE RIGHT-ARM TO A\\nB)")]
        table = plan_table(Plan("x", [], steps), ["right-arm"])
        print(f"{len(table.splitlines())} lines (header, rule, one row):", table.splitlines()[-1])
        """
    return answer(run(snippet(code), work, timeout), "out")


PROBES: list[tuple[str, str, Callable[[Path, float], str]]] = [
    (
        "1 render, one step at tick 1e5",
        "rplanes render far.json --gantt far.png",
        _render_far(10**5),
    ),
    (
        "1 render, one step at tick 1e9",
        "rplanes render far.json --gantt far.png",
        _render_far(10**9),
    ),
    ("2 deep YAML: show", "rplanes show deep.yaml", _cli_probe("show", "deep.yaml")),
    (
        "2 deep YAML: solve",
        "rplanes solve deep.yaml stow x",
        _cli_probe("solve", "deep.yaml", "stow", "x"),
    ),
    ("2 deep YAML: upload", "POST /api/models {text: deep}", _upload_deep),
    ("2 deep YAML: ui at start", "rplanes ui deep.yaml", _ui_start),
    ("2 deep YAML: one batch task", "rplanes batch deep-tasks.yaml", _batch_deep),
    (
        "3 SIGINT on solve, after the quick plan",
        "rplanes solve sat25.yaml stow ...; kill -INT",
        _signal_solve(signal.SIGINT, True),
    ),
    (
        "3 SIGTERM on solve, after the quick plan",
        "rplanes solve sat25.yaml stow ...; kill -TERM",
        _signal_solve(signal.SIGTERM, True),
    ),
    (
        "3 SIGINT on solve, before any plan",
        "rplanes solve sat25.yaml stow ...; kill -INT",
        _signal_solve(signal.SIGINT, False),
    ),
    (
        "4 batch killed with kill -9",
        "rplanes batch kill-tasks.yaml --workers 2; kill -9",
        _batch_kill,
    ),
    (
        "5 binary plan file: check",
        "rplanes check laser-station.yaml binary.json",
        _cli_probe("check", LASER, "binary.json"),
    ),
    (
        "5 binary plan file: render",
        "rplanes render binary.json --gantt b.svg",
        _cli_probe("render", "binary.json", "--gantt", "b.svg"),
    ),
    (
        "5 JSON 100000 deep: check",
        "rplanes check laser-station.yaml deep.json",
        _cli_probe("check", LASER, "deep.json"),
    ),
    (
        "5 JSON 100000 deep: render",
        "rplanes render deep.json --gantt d.svg",
        _cli_probe("render", "deep.json", "--gantt", "d.svg"),
    ),
    (
        "6 --time-limit 1e10",
        "rplanes solve laser-station.yaml stow radar-rt-cable --time-limit 1e10",
        _cli_probe("solve", LASER, "stow", "radar-rt-cable", "--time-limit", "1e10"),
    ),
    (
        "6 --time-limit -1",
        "rplanes solve ... --time-limit -1",
        _cli_probe("solve", LASER, "stow", "radar-rt-cable", "--time-limit", "-1"),
    ),
    (
        "6 --threads 65",
        "rplanes solve ... --threads 65",
        _cli_probe("solve", LASER, "stow", "radar-rt-cable", "--threads", "65"),
    ),
    (
        "7 stop event, 25 units, by phase",
        "solve_goals(..., stop=...) from another thread",
        _stop_latency,
    ),
    ("7 stop event while clingo grounds", "interruptible(ctl.ground, stop)", _interrupt_grounding),
    ("8 check: unplug of door1, a 2-tick act", "check_plan(model, edited plan)", _checker_fields),
    ("8 newline in a unit name", "plan_table(plan with 'a\\nb')", _newline_table),
    (
        "8 Content-Length: -5",
        "POST /api/plan, Content-Length: -5",
        _http("POST", {"Content-Type": "application/json", "Content-Length": "-5"}),
    ),
    ("8 Host: LOCALHOST", "GET /api/models, Host: LOCALHOST", _http("GET", {"Host": "LOCALHOST"})),
    ("8 binary model file", "rplanes show binary.yaml", _cli_probe("show", "binary.yaml")),
    (
        "8 spare written third",
        "rplanes solve laser-station.yaml swap door1 new-door",
        _cli_probe("solve", LASER, "swap", "door1", "new-door", "--quiet", show="last"),
    ),
]


def scratch(work: Path) -> None:
    """Write the hostile files and the 25-unit satellite the probes read."""
    (work / "deep.yaml").write_text(DEEP_YAML)
    (work / "binary.json").write_bytes(bytes(range(256)) * 4)
    (work / "binary.yaml").write_bytes(bytes(range(256)) * 4)
    (work / "deep.json").write_text("[" * 100_000 + "]" * 100_000)
    made = run(cli("generate", "--units", "25", "--seed", "1", "--out", SAT), work, 120)
    if made.code != 0:
        raise SystemExit(f"cannot generate the satellite: {made.err}")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--only", help="comma-separated prefixes of probe names")
    parser.add_argument("--timeout", type=float, default=120.0, help="seconds per probe")
    args = parser.parse_args()
    wanted = [w.strip() for w in (args.only or "").split(",") if w.strip()]
    print(
        f"machine: {platform.machine()}, {os.cpu_count()} cores, Python {platform.python_version()}"
    )
    print()
    print("| probe | command | answer now |")
    print("|---|---|---|")
    with tempfile.TemporaryDirectory(prefix="rplanes-probes-") as folder:
        work = Path(folder)
        scratch(work)
        for name, command, probe in PROBES:
            if wanted and not any(name.startswith(w) for w in wanted):
                continue
            try:
                found = probe(work, args.timeout)
            except Exception as error:  # a probe that cannot run is a row too
                found = f"probe failed: {type(error).__name__}: {error}"
            print(f"| {name} | `{command}` | {found} |", flush=True)


if __name__ == "__main__":
    main()

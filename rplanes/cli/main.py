"""The `rplanes` command and its subcommands, on top of the Python API.

Exit codes: 0 done (a plan, even one not proven optimal; a valid plan; a
listing); 1 no plan, or a plan that breaks a rule; 2 bad input (a model,
plan file, goal or option that cannot be used), with every problem on
stderr. Errors rplanes reports on purpose (`RplanesError`) and unreadable
files never print a traceback. A reader that closes stdout early (`| head`)
stops the command quietly with 141, as a shell reports SIGPIPE.
"""

from __future__ import annotations

import argparse
import io
import json
import os
import sys
from collections.abc import Callable, Sequence
from importlib import metadata
from pathlib import Path
from typing import TextIO

from rplanes.check.checker import check_plan, format_violations
from rplanes.errors import ModelError, NoPlanError, PlanFileError, Problem, RplanesError
from rplanes.explain.conflicts import UndecidedError, conflicts, reasons
from rplanes.explain.relaxed import load_relaxed, resolve_relaxed
from rplanes.explain.words import goal_words
from rplanes.ground.encodings import HORIZON_FILES, SCHEDULE_FILES, TASK_FILES, encoding_paths
from rplanes.ground.facts import build_facts, facts_text
from rplanes.load.generate import GenerateError, generate_model
from rplanes.load.loader import dismantle_set, load_model, resolve_goals
from rplanes.load.schema import schema_text
from rplanes.load.validate import suggest
from rplanes.model import Goal, Model
from rplanes.pddl import PddlTask, pddl_task, read_timed_plan, write_pddl
from rplanes.pddl.export import TIME_SCALE
from rplanes.plan import Plan, load_plan, plan_from_json
from rplanes.render.pictures import FORMATS, path_problem
from rplanes.render.text import (
    ScriptVerdict,
    makespan_line,
    model_listing,
    render_plan,
    target_listing,
)
from rplanes.search.solve import FORMULATION_NAMES, SolveOptions, solve_goals

EXIT_OK = 0
EXIT_NO = 1  # no plan, or a plan that breaks a rule
EXIT_BAD = 2  # bad input
EXIT_PIPE = 141  # stdout closed by the reader (128 + SIGPIPE, as a shell reports it)

GOAL_HELP = '"SCRIPT TARGET [SPARE]", one quoted string, e.g. "swap door1 new-door"'
Command = Callable[[argparse.Namespace], int]


def main(argv: list[str] | None = None) -> int:
    """Run the `rplanes` command on `argv` (default: sys.argv[1:]) and return its exit code."""
    parser = build_parser()
    try:
        args = parser.parse_args(argv)
    except SystemExit as stop:  # --help, --version or a usage error
        return _exit_code(stop)
    command: Command | None = getattr(args, "run", None)
    if command is None:
        parser.print_help(sys.stderr)
        return EXIT_BAD
    try:
        return command(args)
    except ModelError as error:
        _problems(error)
        return EXIT_BAD
    except NoPlanError as error:
        _say(_no_plan_text(error, getattr(args, "time_limit", None)))
        return EXIT_NO
    except RplanesError as error:  # PlanFileError, and any other error rplanes reports
        _say(f"rplanes: {error}")
        return EXIT_BAD
    except BrokenPipeError:  # stdout closed early, as by `| head`: quietly stop, like a shell
        _silence_stdout()
        return EXIT_PIPE
    except OSError as error:
        _say(f"rplanes: {error}")
        return EXIT_BAD
    except KeyboardInterrupt:
        _say("rplanes: interrupted")
        return 130


def _exit_code(stop: SystemExit) -> int:
    """Return the exit code argparse asked for: 0 after --help, 2 after a usage error."""
    if stop.code is None or isinstance(stop.code, int):
        return stop.code or EXIT_OK
    return EXIT_BAD


def _silence_stdout() -> None:
    """Point stdout at /dev/null, so that flushing it at exit raises no second BrokenPipeError."""
    try:
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
    except (OSError, ValueError, io.UnsupportedOperation):  # no real file behind stdout
        pass


def _say(text: str, stream: TextIO | None = None) -> None:
    """Print `text` to `stream`, stderr by default (looked up at call time, for capture)."""
    print(text, file=stream or sys.stderr)


def _problems(error: ModelError) -> None:
    """Print every problem of a ModelError, one per line, on stderr."""
    for problem in error.problems:
        _say(str(problem))
    if isinstance(error, GoalError):
        for line in error.legend():
            _say(line)


def _no_plan_text(error: NoPlanError, time_limit: float | None) -> str:
    """Return why there is no plan, and whether that is proven."""
    if error.proven:
        return f"no plan: proven impossible: {error.reason}"
    if time_limit is not None:
        return f"no plan found within the time limit of {time_limit:g} s: {error.reason}"
    return f"no plan found (not proven impossible): {error.reason}"


# ---------------------------------------------------------------- argument types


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


# ---------------------------------------------------------------- the parser


def build_parser() -> argparse.ArgumentParser:
    """Return the parser of the `rplanes` command and its subcommands."""
    parser = argparse.ArgumentParser(
        prog="rplanes",
        description="Optimal two-arm robotic servicing plans with answer set programming "
        "(after NASA's RPLANES, 1988).",
        epilog="exit codes: 0 done, 1 no plan or an invalid plan, 2 bad input. "
        "Run `rplanes COMMAND --help` for each command.",
    )
    parser.add_argument("--version", action="version", version=f"rplanes {_version()}")
    commands = parser.add_subparsers(title="commands", metavar="COMMAND")
    _add_solve(commands)
    _add_check(commands)
    _add_facts(commands)
    _add_show(commands)
    _add_render(commands)
    _add_batch(commands)
    _add_explain(commands)
    _add_schema(commands)
    _add_ui(commands)
    _add_generate(commands)
    _add_pddl(commands)
    _add_pddl_plan(commands)
    return parser


def _version() -> str:
    """Return the installed version, or say the package is not installed."""
    try:
        return metadata.version("rplanes")
    except metadata.PackageNotFoundError:  # a source checkout that was never installed
        return "(not installed)"


def _command(
    commands: argparse._SubParsersAction[argparse.ArgumentParser],
    name: str,
    summary: str,
    epilog: str,
    run: Command,
) -> argparse.ArgumentParser:
    """Add subcommand `name` that runs `run`, with its summary and examples."""
    sub = commands.add_parser(
        name,
        help=summary,
        description=summary,
        epilog=epilog,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    sub.set_defaults(run=run, command_name=name)
    return sub


def _add_goals(sub: argparse.ArgumentParser) -> None:
    """Add MODEL, the first goal, --replacement, --goal and the modes (solve, explain)."""
    sub.add_argument("model", metavar="MODEL", help="the model file (YAML, see facts/*.yaml)")
    sub.add_argument("script", metavar="SCRIPT", nargs="?", help="the first goal's script")
    sub.add_argument("target", metavar="TARGET", nargs="?", help="the first goal's target unit")
    sub.add_argument(
        "--replacement",
        metavar="SPARE",
        help="the spare for the first goal (a swap picks one of the target's family if omitted)",
    )
    sub.add_argument(
        "--goal",
        metavar="GOAL",
        action="append",
        type=goal_arg,
        default=[],
        help=f"one more goal, as {GOAL_HELP}; repeat for more",
    )
    _add_modes(sub)


def _add_modes(sub: argparse.ArgumentParser) -> None:
    """Add the --serial and --first-choice modes of domain.md section 6."""
    sub.add_argument(
        "--serial",
        action="store_true",
        help="one primitive at a time in the whole robot, as in the seed's listing",
    )
    sub.add_argument(
        "--first-choice",
        action="store_true",
        help="only each unit's first arm may act on it",
    )


def _add_solve(commands: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    """Add `rplanes solve`."""
    sub = _command(
        commands,
        "solve",
        "Find the plan of least makespan for one or more goals.",
        "examples:\n"
        "  rplanes solve facts/laser-station.yaml stow radar-rt-cable\n"
        "  rplanes solve facts/laser-station.yaml swap door1 --replacement new-door --json\n"
        "  rplanes solve facts/laser-station.yaml stow radar-rt-cable --gantt plan.svg\n"
        '  rplanes solve facts/laser-station.yaml --goal "adjust-in screw1" '
        '--goal "adjust-out screw2"\n\n'
        "Progress (each better makespan found) goes to stderr, the plan alone to stdout.\n"
        "exit codes: 0 a plan (also one not proven optimal, after --time-limit),\n"
        "1 no plan, 2 bad input.",
        _solve,
    )
    _add_goals(sub)
    sub.add_argument(
        "--time-limit",
        metavar="S",
        type=seconds_arg,
        help="stop after S seconds with the best plan so far (then not proven optimal)",
    )
    sub.add_argument(
        "--formulation",
        choices=sorted(FORMULATION_NAMES),
        default=SolveOptions.formulation,
        help="how the makespan is searched (default: %(default)s; see docs/benchmarks.md)",
    )
    sub.add_argument(
        "--threads", metavar="N", type=count_arg, default=1, help="solver threads (default: 1)"
    )
    sub.add_argument(
        "--ground-limit",
        metavar="N",
        type=count_arg,
        default=SolveOptions.ground_limit,
        help="the most start atoms the schedule encoding may ground; a bigger task gets "
        "list-scheduled plans (or, with --lns, bands around them; default: %(default)s, "
        "about 400 MB; see docs/lns.md)",
    )
    sub.add_argument(
        "--hint",
        choices=("sign", "level", "none"),
        default=SolveOptions.hint,
        help="how the bisecting search starts from the quick plan (default: %(default)s)",
    )
    sub.add_argument(
        "--lns",
        metavar="S",
        type=seconds_or_off_arg,
        help="seconds per neighbourhood of the large-neighbourhood search that shortens "
        "the quick plan before the bisecting search, and over the ground limit searches "
        "bands around it; 0: off (default: 1 on big groundings, off on small ones and "
        "over the limit; see docs/lns.md)",
    )
    sub.add_argument(
        "--json", action="store_true", help="print the plan file (JSON) instead of the table"
    )
    sub.add_argument("--quiet", action="store_true", help="print no progress on stderr")
    sub.add_argument(
        "--gantt",
        metavar="OUT",
        type=picture_arg,
        help="also draw the plan as a Gantt chart into OUT (.svg or .png)",
    )


def _add_check(commands: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    """Add `rplanes check`."""
    sub = _command(
        commands,
        "check",
        "Check a plan file against the rules R1-R10, independently of the solver.",
        "examples:\n"
        "  rplanes check facts/laser-station.yaml plan.json\n"
        "  rplanes solve facts/laser-station.yaml stow radar-rt-cable --json --quiet \\\n"
        "    | rplanes check facts/laser-station.yaml -\n\n"
        "Prints every violation (rule, tick, arm, message) and exits 1 if there is any;\n"
        "else prints `valid: N steps, makespan M` and exits 0. Exit 2: bad input.",
        _check,
    )
    sub.add_argument("model", metavar="MODEL", help="the model file the plan is for")
    sub.add_argument("plan", metavar="PLAN.json", help="the plan file (`-`: read stdin)")
    _add_modes(sub)


def _add_facts(commands: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    """Add `rplanes facts`; each goal is one quoted string, so goals need no option."""
    sub = _command(
        commands,
        "facts",
        "Print the ASP facts of a model and goals, or the paths of the encodings.",
        "Each GOAL is one quoted string; with no GOAL only the model's facts are printed.\n"
        "examples:\n"
        '  rplanes facts facts/laser-station.yaml "stow radar-rt-cable" > facts.lp\n'
        '  rplanes facts facts/laser-station.yaml "swap door1 new-door" "adjust-in screw1"\n'
        "  rplanes facts --encodings\n"
        "  python -m clingo $(rplanes facts --encodings) facts.lp\n\n"
        "clingo alone grounds only the `base` part: it derives the jobs (step/1,\n"
        "prec/2, ...); the time-stepped schedule parts are grounded by `rplanes solve`.\n"
        "Modes are constants: -c serial=1, -c first_choice=1.",
        _facts,
    )
    sub.add_argument("model", metavar="MODEL", nargs="?", help="the model file")
    sub.add_argument(
        "goals", metavar="GOAL", nargs="*", type=goal_arg, help=f"a goal, as {GOAL_HELP}"
    )
    sub.add_argument(
        "--encodings",
        action="store_true",
        help="print the paths of the .lp encodings, in the order the solver loads them",
    )


def _add_show(commands: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    """Add `rplanes show`."""
    sub = _command(
        commands,
        "show",
        "List a model's units, spares and scripts, or what planning on one unit involves.",
        "examples:\n"
        "  rplanes show facts/laser-station.yaml\n"
        "  rplanes show facts/laser-station.yaml --target radar-rt-cable\n"
        "  rplanes show facts/laser-station.yaml --target radar-rt-cable --graph graph.svg",
        _show,
    )
    sub.add_argument("model", metavar="MODEL", help="the model file")
    sub.add_argument(
        "--target",
        metavar="UNIT",
        help="also show the unit's dismantle set and which scripts can run on it",
    )
    sub.add_argument(
        "--graph",
        metavar="OUT",
        type=picture_arg,
        help="also draw the comes-before graph into OUT (.svg or .png), "
        "the --target's dismantle set highlighted",
    )


def _add_render(commands: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    """Add `rplanes render`."""
    sub = _command(
        commands,
        "render",
        "Draw a plan file as a Gantt chart: one lane per arm, one box per primitive.",
        "examples:\n"
        "  rplanes render plan.json --gantt plan.svg\n"
        "  rplanes solve facts/laser-station.yaml stow radar-rt-cable --json --quiet \\\n"
        "    | rplanes render - --gantt plan.png\n\n"
        "exit codes: 0 drawn, 2 bad input (a plan file, a file name or folder).",
        _render,
    )
    sub.add_argument("plan", metavar="PLAN.json", help="the plan file (`-`: read stdin)")
    sub.add_argument(
        "--gantt",
        metavar="OUT",
        type=picture_arg,
        required=True,
        help="the picture to write (.svg or .png)",
    )


def _add_pddl_task(sub: argparse.ArgumentParser) -> None:
    """Add the modes and time scale that fix the PDDL of a task (export and read-back alike)."""
    _add_modes(sub)
    sub.add_argument(
        "--time-scale",
        metavar="N",
        type=count_arg,
        default=TIME_SCALE,
        help="PDDL time units per tick (default: %(default)s; the same for pddl and pddl-plan)",
    )


def _add_pddl(commands: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    """Add `rplanes pddl`."""
    sub = _command(
        commands,
        "pddl",
        "Write the task as a PDDL 2.1 temporal domain and problem (durative actions).",
        "Each GOAL is one quoted string. Writes DIR/domain.pddl and DIR/problem.pddl;\n"
        "solve them with any temporal planner and read its plan back with pddl-plan.\n"
        "examples:\n"
        '  rplanes pddl facts/laser-station.yaml "stow radar-rt-cable" --out out/\n'
        '  rplanes pddl-plan facts/laser-station.yaml "stow radar-rt-cable" planner.txt \\\n'
        "    | rplanes check facts/laser-station.yaml -",
        _pddl,
    )
    sub.add_argument("model", metavar="MODEL", help="the model file")
    sub.add_argument(
        "goals", metavar="GOAL", nargs="+", type=goal_arg, help=f"a goal, as {GOAL_HELP}"
    )
    sub.add_argument("--out", metavar="DIR", required=True, help="the folder to write into")
    _add_pddl_task(sub)


def _add_pddl_plan(commands: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    """Add `rplanes pddl-plan`."""
    sub = _command(
        commands,
        "pddl-plan",
        "Read a temporal planner's plan for `rplanes pddl`'s PDDL back into a plan file.",
        "Give the same MODEL, GOALs and modes as to `rplanes pddl`. PLANFILE holds lines\n"
        "`TIME: (ACTION ARGS...) [DURATION]` (`-`: read stdin). Nothing is repaired:\n"
        "`rplanes check` judges the plan file this prints.\n"
        "examples:\n"
        '  rplanes pddl-plan facts/laser-station.yaml "stow radar-rt-cable" lpg.plan \\\n'
        "    --out plan.json && rplanes check facts/laser-station.yaml plan.json",
        _pddl_plan,
    )
    sub.add_argument("model", metavar="MODEL", help="the model file")
    sub.add_argument(
        "goals", metavar="GOAL", nargs="+", type=goal_arg, help=f"a goal, as {GOAL_HELP}"
    )
    sub.add_argument("planfile", metavar="PLANFILE", help="the planner's plan (`-`: stdin)")
    sub.add_argument("--out", metavar="PLAN.json", help="write the plan file here, not stdout")
    _add_pddl_task(sub)


# ---------------------------------------------------------------- solve


def whole_arg(text: str) -> int:
    """Parse a whole number, of any sign (an argparse type; the command checks the range)."""
    try:
        return int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"not a whole number: {text!r}") from None


def _add_generate(commands: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    """Add `rplanes generate`."""
    sub = _command(
        commands,
        "generate",
        "Write a generated satellite model whose deep target's dismantle set has N units.",
        "examples:\n"
        "  rplanes generate --units 25 --seed 1 --out sat25.yaml\n"
        "  rplanes generate --units 100 --seed 7 --depth 6 > sat100.yaml\n\n"
        "The model (domain.md section 7) goes to FILE, or to stdout without --out; the\n"
        "deep target and its dismantle set's size go to stderr. The same arguments give\n"
        "the same file, byte for byte. See docs/generator.md.\n"
        "exit codes: 0 written, 2 bad arguments.",
        _generate,
    )
    sub.add_argument(
        "--units",
        metavar="N",
        type=whole_arg,
        required=True,
        help="units in the deep target's dismantle set (10 or more)",
    )
    sub.add_argument("--seed", metavar="S", type=whole_arg, required=True, help="0 or more")
    sub.add_argument(
        "--depth",
        metavar="D",
        type=whole_arg,
        help="layers in front of the deep target, 4 to 8 (default: from N)",
    )
    sub.add_argument("--out", metavar="FILE", help="write the model here instead of stdout")


def _generate(args: argparse.Namespace) -> int:
    """Write a generated model, and say which unit is its deep target."""
    try:
        made = generate_model(args.units, args.seed, args.depth)
    except GenerateError as error:
        return _usage_error(args, str(error))
    if args.out is None:
        sys.stdout.write(made.text)
    else:
        with open(args.out, "w", encoding="utf-8") as out:
            out.write(made.text)
    _say(
        f"deep target: {made.target} (dismantle set {made.dismantle_size} units, "
        f"depth {made.depth}, {len(made.model.units)} units in all)"
    )
    return EXIT_OK


def _usage_error(args: argparse.Namespace, message: str) -> int:
    """Report a usage error the parser cannot see, as argparse would, and return 2."""
    _say(f"rplanes {args.command_name}: error: {message}")
    return EXIT_BAD


def command_goals(args: argparse.Namespace) -> list[Goal] | str:
    """Return the goals of `rplanes solve` in order given, or what is wrong with them."""
    goals: list[Goal] = []
    if args.script is not None and args.target is None:
        return f"SCRIPT {args.script} needs a TARGET"
    if args.script is not None:
        goals.append(Goal(args.script, args.target, args.replacement))
    elif args.replacement is not None:
        return '--replacement goes with SCRIPT TARGET; with --goal write "SCRIPT TARGET SPARE"'
    goals += args.goal
    if not goals:
        return 'give a goal: SCRIPT TARGET, or --goal "SCRIPT TARGET [SPARE]"'
    return goals


class GoalError(ModelError):
    """Problems with command-line goals, which are named goals[i] in the order given."""

    def __init__(self, problems: list[Problem], goals: Sequence[Goal]) -> None:
        """Keep the problems and the goals in the order given."""
        super().__init__(problems)
        self.goals = list(goals)

    def legend(self) -> list[str]:
        """Return one line per goal saying which one is goals[i]."""
        out = []
        for i, goal in enumerate(self.goals):
            words = " ".join(w for w in (goal.script, goal.target, goal.replacement) if w)
            out.append(f"(goals[{i}] is `{words}`)")
        return out


def resolve(model: Model, goals: Sequence[Goal]) -> list[Goal]:
    """Resolve command-line goals against `model`; raise GoalError on any problem."""
    try:
        return resolve_goals(model, goals, "command line")
    except ModelError as error:
        raise GoalError(error.problems, goals) from error


def _solve(args: argparse.Namespace) -> int:
    """Solve the goals and print the plan on stdout, progress on stderr."""
    goals = command_goals(args)
    if isinstance(goals, str):
        return _usage_error(args, goals)
    if args.gantt is not None and (problem := path_problem(args.gantt)) is not None:
        return _usage_error(args, f"--gantt {problem}")  # before a solve that may be long
    model = load_model(args.model)
    resolved = resolve(model, goals)
    options = SolveOptions(
        serial=args.serial,
        first_choice=args.first_choice,
        time_limit=args.time_limit,
        formulation=args.formulation,
        threads=args.threads,
        ground_limit=args.ground_limit,
        hint=args.hint,
        lns=args.lns,
    )
    progress = None if args.quiet else _say
    result = solve_goals(model, resolved, options, progress)
    if result.plan is None:
        raise NoPlanError(result.reason or result.status.value, proven=False)
    if not args.quiet and result.reason:
        _say(result.reason)
    if args.json:
        _say(result.plan.dumps(), sys.stdout)
        if not args.quiet:
            _say(makespan_line(result.plan, result.lower_bound))
    else:
        _say(render_plan(result.plan, model.robot.arms, result.lower_bound), sys.stdout)
    if args.gantt is not None:
        _gantt(result.plan, args.gantt, model.robot.arms, args.quiet)
    return EXIT_OK


def _gantt(plan: Plan, path: str, arms: Sequence[str], quiet: bool) -> None:
    """Write the Gantt chart of `plan` to `path` and say so on stderr unless `quiet`."""
    from rplanes.render.gantt import (
        write_gantt,
    )  # matplotlib: imported only when a picture is asked for

    write_gantt(plan, path, arms)
    if not quiet:
        _say(f"Gantt chart written to {path}")


# ---------------------------------------------------------------- check


def read_plan(path: str) -> Plan:
    """Read a plan file, or the plan on stdin for `-`."""
    if path != "-":
        return load_plan(path)
    try:
        data = json.load(sys.stdin)
    except json.JSONDecodeError as exc:
        raise PlanFileError(f"<stdin>:{exc.lineno}:{exc.colno}: not JSON: {exc.msg}") from exc
    return plan_from_json(data, "<stdin>")


def _check(args: argparse.Namespace) -> int:
    """Check a plan file and print its violations, or that it is valid."""
    model = load_model(args.model)
    plan = read_plan(args.plan)
    violations = check_plan(model, plan, serial=args.serial, first_choice=args.first_choice)
    if violations:
        _say(format_violations(violations), sys.stdout)
        _say(f"invalid: {len(violations)} violation{'s' * (len(violations) != 1)}", sys.stdout)
        return EXIT_NO
    _say(f"valid: {len(plan.steps)} steps, makespan {plan.makespan}", sys.stdout)
    return EXIT_OK


# ---------------------------------------------------------------- facts


def all_encodings() -> list[str]:
    """Return the paths of every encoding, in the order the solver loads them."""
    return encoding_paths(TASK_FILES + SCHEDULE_FILES + HORIZON_FILES)


def _facts(args: argparse.Namespace) -> int:
    """Print the facts of a model and goals, or the paths of the encodings."""
    if args.encodings:
        if args.model is not None:
            return _usage_error(args, "--encodings takes no MODEL or GOAL")
        _say("\n".join(all_encodings()), sys.stdout)
        return EXIT_OK
    if args.model is None:
        return _usage_error(args, "give a MODEL (and goals), or --encodings")
    model = load_model(args.model)
    goals = resolve(model, args.goals)
    sys.stdout.write(facts_text(build_facts(model, goals)))
    return EXIT_OK


# ---------------------------------------------------------------- pddl


def _pddl_task_of(args: argparse.Namespace) -> PddlTask:
    model = load_model(args.model)
    goals = resolve(model, args.goals)
    return pddl_task(
        model,
        goals,
        serial=args.serial,
        first_choice=args.first_choice,
        time_scale=args.time_scale,
    )


def _pddl(args: argparse.Namespace) -> int:
    """Write the PDDL domain and problem of the goals."""
    domain, problem = write_pddl(_pddl_task_of(args), args.out)
    _say(f"wrote {domain} and {problem}")
    return EXIT_OK


def _pddl_plan(args: argparse.Namespace) -> int:
    """Read a planner's timed plan back into the plan file of domain.md section 8."""
    task = _pddl_task_of(args)
    if args.planfile == "-":
        text, source = sys.stdin.read(), "<stdin>"
    else:
        try:
            with open(args.planfile, encoding="utf-8", errors="replace") as handle:
                text, source = handle.read(), args.planfile
        except OSError as exc:
            raise PlanFileError(f"{args.planfile}: cannot read: {exc.strerror}") from exc
    plan = read_timed_plan(task, text, source)
    if args.out is None:
        _say(plan.dumps(), sys.stdout)
    else:
        with open(args.out, "w", encoding="utf-8") as handle:
            handle.write(plan.dumps() + "\n")
        _say(f"wrote {args.out}: {len(plan.steps)} steps, makespan {plan.makespan}")
    return EXIT_OK


# ---------------------------------------------------------------- show


def script_verdicts(model: Model, target: str) -> list[ScriptVerdict]:
    """Return, for each script of `model`, whether goal `SCRIPT target` passes the goal checks.

    These are the checks `rplanes solve` runs before solving (the action table,
    the order of the actions, a spare for a swap); passing them does not prove
    that a plan exists.
    """
    verdicts = []
    for script in model.scripts:
        try:
            (goal,) = resolve_goals(model, [Goal(script, target)])
        except ModelError as error:
            messages = tuple(dict.fromkeys(p.message for p in error.problems))
            verdicts.append(ScriptVerdict(script, None, messages))
        else:
            verdicts.append(ScriptVerdict(script, goal.replacement, ()))
    return verdicts


def _show(args: argparse.Namespace) -> int:
    """List a model, and what planning on --target involves."""
    model = load_model(args.model)
    if args.target is not None and args.target not in model.units:
        what = "a spare, not a unit" if args.target in model.spares else "not a unit"
        hint = "" if args.target in model.spares else suggest(args.target, model.units)
        return _usage_error(args, f"--target {args.target} is {what} of {model.name}{hint}")
    if args.graph is not None and (problem := path_problem(args.graph)) is not None:
        return _usage_error(args, f"--graph {problem}")
    _say(model_listing(model), sys.stdout)
    if args.graph is not None:
        from rplanes.render.graph import write_graph  # matplotlib: imported only for a picture

        write_graph(model, args.graph, [args.target] if args.target is not None else [])
        _say(f"structure graph written to {args.graph}")
    if args.target is None:
        return EXIT_OK
    dismantle = dismantle_set(model, args.target)
    verdicts = script_verdicts(model, args.target)
    _say("\n" + target_listing(model, args.target, dismantle, verdicts), sys.stdout)
    return EXIT_OK


# ---------------------------------------------------------------- render


def _render(args: argparse.Namespace) -> int:
    """Draw a plan file as a Gantt chart."""
    if (problem := path_problem(args.gantt)) is not None:
        return _usage_error(args, f"--gantt {problem}")
    plan = read_plan(args.plan)
    _gantt(plan, args.gantt, (), quiet=False)
    return EXIT_OK


# ---------------------------------------------------------------- batch


def _add_batch(commands: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    """Add `rplanes batch`."""
    sub = _command(
        commands,
        "batch",
        "Plan a list of independent tasks in parallel; results go to a JSON Lines file.",
        "examples:\n"
        "  rplanes batch examples/contingency.yaml --out results.jsonl --time-limit 10\n"
        "  rplanes batch examples/contingency.yaml --workers 4\n"
        "  rplanes batch examples/contingency.yaml --scheduler tcp://10.0.0.5:8786\n\n"
        "Each line of the results file is one task as it finished; a rerun skips the\n"
        "tasks already recorded. The tasks file format is in docs/batch.md.\n"
        "exit codes: 0 every task planned, 1 some task has no (valid) plan or bad input,\n"
        "2 a bad tasks file or option.",
        _batch,
    )
    sub.add_argument("tasks", metavar="TASKS.yaml", help="the tasks file (see docs/batch.md)")
    sub.add_argument(
        "--out",
        metavar="RESULTS.jsonl",
        help="the results file, appended to (default: TASKS with the suffix .jsonl)",
    )
    where = sub.add_mutually_exclusive_group()
    where.add_argument(
        "--workers",
        metavar="N",
        type=count_arg,
        help="local worker processes (default: the CPU count)",
    )
    where.add_argument(
        "--scheduler",
        metavar="ADDRESS",
        help="run on the Dask cluster of this scheduler, e.g. tcp://host:8786 "
        "(needs pip install 'rplanes[dask]')",
    )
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
    from rplanes.batch.run import read_results, run_batch
    from rplanes.batch.tasks import load_tasks

    out = args.out or default_results_path(args.tasks)
    listing = load_tasks(args.tasks, args.time_limit)
    if not args.quiet:
        for note in listing.notes:
            _say(note)
    if args.list:
        done = read_results(out).done()
        for task in listing.tasks:
            state = done[task.id]["status"] if task.id in done else "to-do"
            goals = ", ".join(
                " ".join(w for w in (g.script, g.target, g.replacement) if w) for g in task.goals
            )
            what = goals or f"each {task.each}"
            _say(f"{task.id}  {state:9}  {task.model}  {what}", sys.stdout)
        return EXIT_OK
    summary = run_batch(
        listing.tasks,
        out,
        workers=args.workers,
        scheduler=args.scheduler,
        progress=not args.quiet,
    )
    if not args.quiet:
        if summary.duplicates:
            _say(f"batch: {summary.duplicates} tasks written twice were planned once")
        for record in summary.failed():
            first = str(record.get("error") or "").split("\n")[0]
            _say(f"{record['task']}: {record['status']}: {first}")
        _say(summary.text())
    return summary.exit_code()


# ---------------------------------------------------------------- ui


def port_arg(text: str) -> int:
    """Parse a TCP port, 0 for any free one (an argparse type)."""
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"not a port number: {text!r}") from None
    if not 0 <= value <= 65535:
        raise argparse.ArgumentTypeError(f"give a port from 0 to 65535, not {text!r}")
    return value


def _add_ui(commands: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    """Add `rplanes ui`."""
    sub = _command(
        commands,
        "ui",
        "Serve a local web page to pick a model, a unit and an action, and plan.",
        "examples:\n"
        "  rplanes ui                      # the bundled models; open the address it prints\n"
        "  rplanes ui --port 8080 my-satellite.yaml\n\n"
        "Listens on 127.0.0.1 only, until Ctrl-C. The page lists the bundled models\n"
        "(facts/), each MODEL given, and any model uploaded from the page.",
        _ui,
    )
    sub.add_argument("models", metavar="MODEL", nargs="*", help="more model files to offer")
    sub.add_argument(
        "--port",
        metavar="P",
        type=port_arg,
        default=8765,
        help="the port on 127.0.0.1 (default: %(default)s; 0: any free port)",
    )
    sub.add_argument("--verbose", action="store_true", help="log every request on stderr")


def _ui(args: argparse.Namespace) -> int:
    """Serve the page until Ctrl-C."""
    from rplanes.ui import serve  # here, so that the other commands need not load it

    try:
        serve(args.models, args.port, verbose=args.verbose)
    except KeyboardInterrupt:  # the way to stop it
        _say("rplanes ui: stopped")
    return EXIT_OK


# ---------------------------------------------------------------- explain


def _add_explain(commands: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    """Add `rplanes explain`: its goals are written as those of `rplanes solve`."""
    sub = _command(
        commands,
        "explain",
        "Say why each part is in the plan of the goals, or which statements of the model "
        "rule out every plan.",
        "examples:\n"
        "  rplanes explain facts/laser-station.yaml stow radar-rt-cable\n"
        "  rplanes explain facts/laser-station.yaml swap radar-antenna --first-choice\n\n"
        "With a plan, prints for each part its shortest comes-before chain to the target\n"
        "of a goal, in the model's names, and exits 0. With none, prints a minimal set of\n"
        "the model's statements that cannot hold together (found with clingo's\n"
        "unsatisfiable cores), each with the key it is written at, and exits 1.\n"
        "The model is read for its form only: problems of meaning that `solve` rejects\n"
        "(a cycle, a tool no permitted arm can hold, a missing action-table entry) are\n"
        "left to the cores. Exit 2: bad input (every problem is printed).",
        _explain,
    )
    _add_goals(sub)
    sub.add_argument(
        "--time-limit",
        metavar="S",
        type=seconds_arg,
        help="give up after S seconds if it is still undecided whether a plan exists",
    )


def _explain(args: argparse.Namespace) -> int:
    """Print each part's chain to its goal's target, or the statements that conflict."""
    goals = command_goals(args)
    if isinstance(goals, str):
        return _usage_error(args, goals)
    model = load_relaxed(args.model)
    try:
        resolved = resolve_relaxed(model, goals)
    except ModelError as error:
        raise GoalError(error.problems, goals) from error
    try:
        found = conflicts(
            model,
            resolved,
            args.time_limit,
            first_choice=args.first_choice,
            serial=args.serial,
        )
    except UndecidedError as error:
        _say(f"no plan found within the time limit (not proven impossible): {error}")
        return EXIT_NO
    if found:
        if len(found) == 1:
            _say(f"no plan: this statement of {model.name} cannot hold:", sys.stdout)
        else:
            _say(
                f"no plan: these statements of {model.name} cannot all hold "
                "(without any one of them, the rest can):",
                sys.stdout,
            )
        for conflict in found:
            _say(f"  {conflict.text}", sys.stdout)
        return EXIT_NO
    for reason in reasons(model, resolved):
        goal = resolved[reason.goal]
        line = f"{' -> '.join(reason.chain)} (target of {goal_words(goal)}"
        line += f", which {reason.part} replaces)" if reason.part == goal.replacement else ")"
        if reason.also:
            line += "; also needed by " + ", ".join(goal_words(resolved[i]) for i in reason.also)
        _say(line, sys.stdout)
    return EXIT_OK


# ---------------------------------------------------------------- schema


def _add_schema(commands: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    """Add `rplanes schema`."""
    _command(
        commands,
        "schema",
        "Print the JSON Schema (draft 2020-12) of model files, for editors.",
        "examples:\n"
        "  rplanes schema > model.schema.json\n"
        "  then put `# yaml-language-server: $schema=model.schema.json` atop a model file\n"
        "  (see the README for VS Code's yaml.schemas setting).",
        _schema,
    )


def _schema(args: argparse.Namespace) -> int:
    """Print the schema of model files."""
    sys.stdout.write(schema_text())
    return EXIT_OK

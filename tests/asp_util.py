"""Helpers to test the ASP encodings on tiny programs with literal expected atoms.

As in clingo's own `libpyclingo/clingo/tests/util.py`, a model is read as a
sorted list of strings, so that a test compares it with a literal. Facts are
either ASP text (hand-written, with constants such as `a` or `rack`) or clingo
symbols (from `rplanes.ground.facts.build_facts`, with string names such as `"screw1"`).

The task encodings are one `base` program each, so their tests state what they
expect as clintest tests (`expect_atoms`, `expect_unsat`): exactly one answer
set whose atoms of the named predicates are a literal set, or no answer set.
clintest's solver grounds `base` only, so the schedule encodings' tests, which
ground `step(t)` parts up to a horizon, use `solve_all` and `solve_one` instead.

The schedule helpers turn a hand-made `Plan` into fixed `start(A,J,T)` atoms
and ask the encodings whether exactly that schedule is one of their answers.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass

import clingo
from clingo import Function, Number, Symbol
from clintest.assertion import Equals, False_, True_
from clintest.quantifier import All, Exact
from clintest.solver import Clingo
from clintest.test import And, Assert, Context

from rplanes.ground.encodings import HORIZON_FILES, SCHEDULE_FILES, TASK_FILES, encoding_paths
from rplanes.ground.facts import build_facts
from rplanes.ground.tasks import TaskGraph, build_task_graph
from rplanes.model import Goal, Model, StartState, default_start

Facts = str | Sequence[Symbol]

# The test-only part that pins the schedule: an arm starts a job at tick t
# exactly when the plan says so.
FIX_STARTS = """
:- start(A,J,t), not fixed(A,J,t).
:- fixed(A,J,t), not start(A,J,t).
"""


@dataclass(frozen=True)
class Answer:
    """One answer set: its atoms as symbols, and its cost vector."""

    symbols: tuple[Symbol, ...]
    cost: tuple[int, ...] = ()

    def of(self, *names: str) -> list[str]:
        """Return the atoms whose predicate is one of `names`, as sorted strings."""
        return sorted(str(s) for s in self.symbols if s.name in names)

    def args(self, name: str) -> list[tuple[Symbol, ...]]:
        """Return the argument tuples of the atoms of predicate `name`."""
        return [tuple(s.arguments) for s in self.symbols if s.name == name]


def solve_all(
    files: Sequence[str],
    facts: Facts = "",
    *,
    step_program: str = "",
    consts: Mapping[str, int] | None = None,
    horizon: int | None = None,
) -> list[Answer]:
    """Ground the named encoding files with `facts` and return every answer set.

    `step_program` is extra text for a `step(t)` part. With a `horizon` h the
    program is grounded as `rplanes.search.solve` does it: base, then step(0..h) (and
    horizon(h) if a horizon file is loaded), with the external `query(h)` true.
    Every answer set is listed, whatever its cost, and carries its cost vector.
    """
    # enum with a bound no test reaches: every answer set, each with its cost
    args = ["--warn=none", "0", "--opt-mode=enum,1000000000"]
    args += [f"-c {name}={value}" for name, value in (consts or {}).items()]
    ctl = clingo.Control(args)
    for path in encoding_paths(tuple(files)):
        ctl.load(path)
    if isinstance(facts, str):
        ctl.add("base", [], facts)
    else:
        with ctl.backend() as backend:
            for symbol in facts:
                backend.add_rule([backend.add_atom(symbol)])
    ctl.add("step", ["t"], step_program)
    parts: list[tuple[str, Sequence[Symbol]]] = [("base", [])]
    if horizon is not None:
        parts += [("step", [Number(t)]) for t in range(horizon + 1)]
        if any(name in HORIZON_FILES for name in files):
            parts.append(("horizon", [Number(horizon)]))
    ctl.ground(parts)
    if horizon is not None:
        ctl.assign_external(Function("query", [Number(horizon)]), True)
    answers: list[Answer] = []

    def on_model(model: clingo.Model) -> None:
        answers.append(Answer(tuple(model.symbols(atoms=True)), tuple(model.cost)))

    ctl.solve(on_model=on_model)
    return answers


def solve_one(
    files: Sequence[str],
    facts: Facts = "",
    *,
    step_program: str = "",
    consts: Mapping[str, int] | None = None,
    horizon: int | None = None,
) -> Answer | None:
    """Return the only answer set of the program, or None when it is unsatisfiable.

    Takes the options of `solve_all`; fails if there are two answer sets
    (the task encodings are stratified, and fixed starts leave no choice).
    """
    answers = solve_all(files, facts, step_program=step_program, consts=consts, horizon=horizon)
    assert len(answers) <= 1, f"expected at most one answer set, got {len(answers)}"
    return answers[0] if answers else None


def task_atoms(
    facts: Facts,
    *names: str,
    files: Sequence[str] = TASK_FILES,
    consts: Mapping[str, int] | None = None,
) -> list[str] | None:
    """Return the atoms of `names` in the one model of `files` on `facts`, or None if UNSAT."""
    answer = solve_one(files, facts, consts=consts)
    return None if answer is None else answer.of(*names)


def _program(facts: Facts) -> str:
    return facts if isinstance(facts, str) else "".join(f"{symbol}.\n" for symbol in facts)


def _clingo(files: Sequence[str], program: str, consts: Mapping[str, int] | None) -> Clingo:
    args = ["--warn=none", "0", *(f"-c {name}={value}" for name, value in (consts or {}).items())]
    return Clingo(args, program, encoding_paths(tuple(files)))


# `#show` takes a signature; the tests' predicates have at most this many arguments
MOST_ARGUMENTS = 5


def expect_atoms(
    facts: Facts,
    *names: str,
    equal: Iterable[str],
    files: Sequence[str] = TASK_FILES,
    consts: Mapping[str, int] | None = None,
) -> None:
    """Assert with clintest: `files` on `facts` have one answer set, its `names` atoms `equal`.

    Only the predicates `names` are shown, so `Equals` compares exactly their atoms.
    """
    expected = sorted(equal)
    show = "".join(f"\n#show {n}/{k}." for n in names for k in range(MOST_ARGUMENTS + 1))
    test = Context(
        And(Assert(Exact(1), True_()), Assert(All(), Equals(set(expected)))),
        str_=lambda t: f"one answer set whose atoms of {', '.join(names)} are {expected}: {t}",
    )
    _clingo(files, _program(facts) + show, consts).solve(test)
    if not test.outcome().is_certainly_true():
        found = task_atoms(facts, *names, files=files, consts=consts)
        raise AssertionError(f"expected {test}\nfound {found} (None: no answer set)")


def expect_unsat(
    facts: Facts, files: Sequence[str] = TASK_FILES, consts: Mapping[str, int] | None = None
) -> None:
    """Assert with clintest that `files` on `facts` have no answer set."""
    test = Context(Assert(All(), False_()), str_=lambda t: f"no answer set: {t}")
    _clingo(files, _program(facts), consts).solve(test)
    test.assert_()


# Plans as fixed starts


def fixed_facts(starts: Iterable[Symbol]) -> list[Symbol]:
    """Return `fixed(A,J,T)` for each `start(A,J,T)`."""
    return [Function("fixed", s.arguments) for s in starts]


@dataclass(frozen=True)
class Schedule:
    """A model and goals with the task graph the encodings derive for them."""

    model: Model
    goals: tuple[Goal, ...]
    facts: list[Symbol]
    graph: TaskGraph
    start: StartState

    @classmethod
    def of(
        cls,
        model: Model,
        goals: Sequence[Goal],
        first_choice: bool = False,
        start: StartState | None = None,
    ) -> Schedule:
        """Build the facts and the task graph of `goals` on `model`."""
        begin = start or default_start(model)
        facts = build_facts(model, goals, begin)
        return cls(model, tuple(goals), facts, build_task_graph(facts, first_choice), begin)


def check_starts(
    schedule: Schedule,
    starts: Sequence[Symbol],
    horizon: int,
    *,
    serial: bool = False,
    first_choice: bool = False,
    drop: Sequence[str] = (),
    extra_facts: Sequence[Symbol] = (),
    horizon_files: bool = False,
) -> Answer | None:
    """Return the answer set in which exactly `starts` happen, or None if the encodings reject it.

    Grounds TASK_FILES + SCHEDULE_FILES (less the `drop` ones; plus
    HORIZON_FILES if `horizon_files`) as `rplanes.search.solve` does, up to `horizon`.
    """
    late = [s for s in starts if s.arguments[2].number > horizon]
    assert not late, f"starts after the horizon {horizon}: {late}"
    files = [f for f in TASK_FILES + SCHEDULE_FILES if f not in drop]
    if horizon_files:
        files += HORIZON_FILES
    return solve_one(
        files,
        [*schedule.facts, *extra_facts, *fixed_facts(starts)],
        step_program=FIX_STARTS,
        consts={"serial": int(serial), "first_choice": int(first_choice)},
        horizon=horizon,
    )


def starts_of(answer: Answer) -> list[str]:
    """Return the start atoms of an answer set, sorted."""
    return answer.of("start")


def texts(symbols: Iterable[Symbol]) -> list[str]:
    """Return symbols as sorted strings."""
    return sorted(str(s) for s in symbols)

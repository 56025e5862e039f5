"""Ground the task encodings once and read the jobs they derive.

The task encodings (`TASK_FILES`) are stratified, so grounding computes their
one model; the jobs, their precedences and their resources are read from it.
Bounds, the quick greedy plan and the decoder all work from this graph, so
they interpret exactly what the encodings derived.
"""

from __future__ import annotations

from collections import defaultdict
from collections.abc import Sequence
from dataclasses import dataclass, field

import clingo
from clingo import Symbol

from rplanes.errors import NoPlanError
from rplanes.ground.encodings import TASK_FILES, encoding_paths
from rplanes.ground.facts import action_name
from rplanes.model import HOME


@dataclass(frozen=True)
class Job:
    """One act, unplug or plug the plan must do, as the encodings derived it."""

    term: Symbol  # act(X,N), unplug(X,K) or plug(X,K)
    part: str
    kind: str  # "act", "unplug" or "plug"
    action: str | None  # the abstract action of an act
    verb: str
    where: str | None  # the table's location-or-state of an act
    place: str
    duration: int
    ranks: dict[str, int]  # allowed arm -> its rank in the part's arms list
    tools: dict[str, str]  # arm -> the tool it needs for this job
    own_tool: bool = False  # an act whose abstract action names its own tool (R2)


@dataclass
class TaskGraph:
    """Every job of a task with precedences, carried pairs and tool-change costs."""

    jobs: dict[Symbol, Job]
    prec: list[tuple[Symbol, Symbol]]
    carry: dict[Symbol, Symbol]  # take -> its put, by the same arm
    move_ticks: int
    release_ticks: int
    acquire_ticks: int
    rack: str
    needed: dict[int, list[str]] = field(default_factory=dict)  # goal number -> dismantle set
    sites: dict[str, str] = field(default_factory=dict)  # place -> its site, if not its own
    gaps: dict[tuple[str, str], int] = field(default_factory=dict)  # sites -> a move's ticks
    travel_ticks: int | None = None  # a move between sites given no gap; None: move_ticks
    shortest_move: int | None = None  # no move lasts less; None: move_ticks
    copies: dict[str, int] = field(default_factory=dict)  # tool -> copies, when not 1
    hand_over: bool = False  # an arm may pass a carried part to another (R12)
    hand_ticks: int = 1  # a hand-over lasts this long
    hand_places: frozenset[tuple[Symbol, str]] = frozenset()  # (put, place) a hand-over may be at
    places: frozenset[str] = frozenset()  # every place of the model an arm may move to

    def move_length(self, origin: str, place: str) -> int:
        """Return the ticks of a move from `origin` to `place` (R11; asp/travel.lp)."""
        a, b = self.sites.get(origin, origin), self.sites.get(place, place)
        if a == b:
            return self.move_ticks
        found = self.gaps.get((a, b))
        if found is not None:
            return found
        return self.move_ticks if self.travel_ticks is None else self.travel_ticks

    def preds(self) -> dict[Symbol, list[Symbol]]:
        """Return each job's direct predecessors."""
        out: dict[Symbol, list[Symbol]] = defaultdict(list)
        for a, b in self.prec:
            out[b].append(a)
        return out

    def succs(self) -> dict[Symbol, list[Symbol]]:
        """Return each job's direct successors."""
        out: dict[Symbol, list[Symbol]] = defaultdict(list)
        for a, b in self.prec:
            out[a].append(b)
        return out


def _text(symbol: Symbol) -> str:
    return symbol.string if symbol.type == clingo.SymbolType.String else str(symbol)


def build_task_graph(facts: Sequence[Symbol], first_choice: bool = False) -> TaskGraph:
    """Ground the task encodings on `facts` and return the jobs they derive."""
    ctl = clingo.Control(["--warn=none", f"-c first_choice={int(first_choice)}"])
    for path in encoding_paths(TASK_FILES):
        ctl.load(path)
    with ctl.backend() as backend:
        for symbol in facts:
            backend.add_rule([backend.add_atom(symbol)])
    ctl.ground([("base", [])])
    atoms: list[Symbol] = []
    result = ctl.solve(on_model=lambda m: atoms.extend(m.symbols(atoms=True)))
    if not result.satisfiable:
        raise NoPlanError(
            "the goals give work that no plan can do (a part's actions out of order, "
            "a guard that stays attached, or no arm able to do a step)",
            proven=True,
        )
    return read_task_graph(atoms)


def read_task_graph(atoms: list[Symbol]) -> TaskGraph:
    """Return the task graph the atoms of the task encodings' model describe."""
    by: dict[str, list[Sequence[Symbol]]] = defaultdict(list)
    for atom in atoms:
        by[atom.name].append(atom.arguments)
    one = {name: {a[0]: a[1] for a in by[name]} for name in ("step_kind", "step_verb", "where")}
    one["step_part"] = {a[0]: a[1] for a in by["step_part"]}
    dur = {a[0]: a[1].number for a in by["dur"]}
    seq = {(a[0], a[1].number): a[3] for a in by["seq"]}
    table = {(a[0], a[1]): a[3] for a in by["table"]}
    ranks: dict[Symbol, dict[str, int]] = defaultdict(dict)
    for a in by["rank"]:
        ranks[a[1]][_text(a[0])] = a[2].number
    allowed = {(a[1], _text(a[0])) for a in by["allowed"]}
    tools: dict[Symbol, dict[str, str]] = defaultdict(dict)
    for a in by["needs"]:
        tools[a[0]][_text(a[1])] = _text(a[2])
    own = {a[0] for a in by["own_tool"]}
    jobs: dict[Symbol, Job] = {}
    for (s,) in by["step"]:
        action: Symbol | None = None
        where: str | None = None
        if s.name == "act":
            action = seq[(s.arguments[0], s.arguments[1].number)]
            where = _text(table[(s.arguments[0], action)])
        jobs[s] = Job(
            term=s,
            part=_text(one["step_part"][s]),
            kind=one["step_kind"][s].name,
            action=action_name(action) if action is not None else None,
            verb=_text(one["step_verb"][s]),
            where=where,
            place=_text(one["where"][s]),
            duration=dur[s],
            ranks={a: r for a, r in ranks[s].items() if (s, a) in allowed},
            tools=tools[s],
            own_tool=s in own,
        )
    ticks = {a[0].name: a[1].number for a in by["ticks"]}
    rel = [d for s, d in dur.items() if s.name == "rel"]
    needed: dict[int, list[str]] = defaultdict(list)
    for g, u in by["needed"]:
        needed[g.number].append(_text(u))
    return TaskGraph(
        jobs=jobs,
        prec=sorted({(a[0], a[1]) for a in by["prec"]}),
        carry={a[0]: a[1] for a in by["carry"]},
        move_ticks=ticks["move"],
        release_ticks=rel[0] if rel else ticks["release"],
        acquire_ticks=ticks["acquire"],
        rack=_text(by["tool_rack"][0][0]),
        needed={g: sorted(us) for g, us in needed.items()},
        sites={_text(a[0]): _text(a[1]) for a in by["in_site"]},
        gaps={(_text(a[0]), _text(a[1])): a[2].number for a in by["gap"]},
        travel_ticks=by["travel_ticks"][0][0].number if by["travel_ticks"] else None,
        shortest_move=by["shortest_move"][0][0].number if by["shortest_move"] else None,
        copies={_text(a[0]): a[1].number for a in by["tool_copies"]},
        hand_over=bool(by["hand_over"]),
        hand_ticks=by["hand_ticks"][0][0].number if by["hand_ticks"] else 1,
        hand_places=frozenset((a[0], _text(a[1])) for a in by["hand_place"]),
        places=_places(by),
    )


def _places(by: dict[str, list[Sequence[Symbol]]]) -> frozenset[str]:
    """Return every place of the model: home, the tool rack, the units, where the
    parts are stored and stowed, the places in sites and where the arms start."""
    places = {HOME, *(_text(a[0]) for a in by["unit"]), *(_text(a[0]) for a in by["tool_rack"])}
    places |= {_text(a[1]) for a in by["init_stored"]} | {_text(a[1]) for a in by["init_at"]}
    places |= {_text(a[0]) for a in by["in_site"]} | {_text(a[1]) for a in by["where"]}
    places |= {_text(a[3]) for a in by["table"] if str(a[1]) == "stow"}
    return frozenset(places)

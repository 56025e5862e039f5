"""Turn a model, its goals and a start state into ASP facts.

Every name from a model becomes a clingo String symbol built through clingo's
own API, so no name can ever change the program: `"). #false.` is just a
string. Fixed vocabulary (abstract actions, roles, statuses, kinds) becomes
constants. Facts are sorted per predicate, each predicate under a comment with
its signature, so the facts of two models diff readably.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from dataclasses import dataclass

from clingo import Function, Number, String, Symbol

from rplanes.model import (
    BARE,
    DURATION_KINDS,
    PART_DURATION_KINDS,
    UNFIX,
    Goal,
    Model,
    Part,
    Spare,
    StartState,
    default_start,
)

# Each fact predicate with its meaning; the order is the order of `rplanes facts`.
SIGNATURES: dict[tuple[str, int], str] = {
    ("arm", 2): "arm(A,R): A is the R-th arm of the robot",
    ("bare_tool", 2): "bare_tool(A,K): K is arm A's bare tool (its empty gripper)",
    ("tool", 1): "tool(K): K is a shared tool kept in the tool rack",
    ("tool_rack", 1): "tool_rack(P): tools are exchanged at place P",
    ("init_at", 2): "init_at(A,P): at the start arm A is at place P",
    ("init_holds", 2): "init_holds(A,K): at the start arm A holds tool K",
    ("init_status", 2): "init_status(X,S): at the start part X is attached, loose or stowed",
    ("init_stored", 2): "init_stored(X,P): at the start stowed part X is stored at place P",
    ("init_plugged", 2): "init_plugged(X,K): at the start part X is plugged into K",
    ("init_after", 2): "init_after(X,C): at the start abstract action C is the last one done on X",
    ("init_carries", 2): "init_carries(A,X): at the start arm A carries part X (R7)",
    ("busy_until", 2): "busy_until(A,U): arm A finishes a primitive under way at tick U",
    ("place_until", 2): "place_until(P,U): an arm works at place P until tick U",
    ("part_until", 2): "part_until(X,U): a primitive under way works on part X until tick U",
    ("unfix_until", 2): "unfix_until(X,U): a take under way takes unit X off until tick U",
    ("tool_until", 2): "tool_until(K,U): tool K is back in the rack at tick U",
    ("lost", 1): "lost(A): arm A is lost: it does nothing any more",
    ("stuck", 1): "stuck(X): no act on unit X succeeds any more",
    ("unit", 1): "unit(U): U is a component unit of the object",
    ("spare", 1): "spare(X): X is a replacement unit in storage",
    ("family", 2): "family(X,F): part X belongs to family F",
    ("comes_before", 2): "comes_before(Y,X): Y must be out of the way before X can be reached",
    ("connects", 2): "connects(X,K): unit X is plugged into unit K at place K",
    ("may_act", 3): "may_act(X,A,R): arm A may act on part X, as its R-th choice",
    ("part_tool", 2): "part_tool(X,K): every action on part X needs tool K",
    ("part_bare", 1): "part_bare(X): every action on part X needs the acting arm's bare tool",
    ("table", 4): "table(X,C,V,W): part X does abstract action C with verb V, to location W",
    ("dismantle_step", 3): "dismantle_step(X,I,C): the I-th action taking X out of the way",
    ("reassemble_step", 3): "reassemble_step(X,I,C): the I-th action putting X back",
    ("unplug_verb", 2): "unplug_verb(X,V): part X is unplugged with verb V",
    ("plug_verb", 2): "plug_verb(X,V): part X is plugged in with verb V",
    ("goal", 2): "goal(G,S): goal number G runs script S",
    ("target", 2): "target(G,U): goal G acts on unit U",
    ("replacement", 2): "replacement(G,X): goal G puts spare X in its target's place",
    ("script_step", 4): "script_step(S,I,C,R): the I-th step of script S does C on role R",
    ("kind_duration", 2): "kind_duration(K,D): primitives of kind K last D ticks",
    ("verb_duration", 2): "verb_duration(V,D): primitives with verb V last D ticks",
    # real jobs (docs/reference.md, Real jobs); none of these is written for a model without them
    ("stays_off", 1): "stays_off(X): once dismantled, unit X is not put back (put-back: false)",
    ("part_kind_duration", 3): "part_kind_duration(X,K,D): part X's primitives of kind K last D",
    ("part_verb_duration", 3): "part_verb_duration(X,V,D): part X's primitives with verb V last D",
    ("holds_down", 2): "holds_down(Y,X): unit Y holds spare X down: out of the way for its unstow",
    ("capacity", 2): "capacity(P,N): storage place P holds at most N parts at once",
    ("action_tool", 3): "action_tool(X,C,K): abstract action C on part X needs tool K",
    ("action_bare", 2): "action_bare(X,C): abstract action C on part X needs the arm's bare tool",
    ("tool_copies", 2): "tool_copies(K,N): N copies of tool K are in the rack at the start",
    ("in_site", 2): "in_site(P,S): place P is in site S",
    ("travel", 3): "travel(S1,S2,D): a move between sites S1 and S2 lasts D ticks",
    ("hand_over", 0): "hand_over: an arm that carries a part may pass it to another arm",
}


def action_symbol(action: str) -> Symbol:
    """Return the constant for an abstract action (`adjust-in` becomes `adjust_in`)."""
    return Function(action.replace("-", "_"))


def action_name(symbol: Symbol) -> str:
    """Return the model spelling of an abstract action constant."""
    return symbol.name.replace("_", "-")


@dataclass(frozen=True)
class Fact:
    """One ground fact, kept as a clingo symbol."""

    symbol: Symbol

    @property
    def signature(self) -> tuple[str, int]:
        return (self.symbol.name, len(self.symbol.arguments))


def _f(name: str, *args: Symbol) -> Fact:
    return Fact(Function(name, list(args)))


def _s(text: str) -> Symbol:
    return String(text)


def _part_facts(part: Part, model: Model, lost: frozenset[str]) -> Iterable[Fact]:
    name = _s(part.name)
    yield _f("family", name, _s(part.family))
    for rank, arm in enumerate(part.arms, start=1):
        if arm not in lost:  # a lost arm acts on nothing (asp/faults.lp)
            yield _f("may_act", name, _s(arm), Number(rank))
    if part.tool == BARE:
        yield _f("part_bare", name)
    else:
        yield _f("part_tool", name, _s(part.tool))
    for action, entry in part.actions.items():
        yield _f("table", name, action_symbol(action), _s(entry.verb), _s(entry.where))
    for i, action in enumerate(part.dismantle, start=1):
        yield _f("dismantle_step", name, Number(i), action_symbol(action))
    for i, action in enumerate(part.reassemble, start=1):
        yield _f("reassemble_step", name, Number(i), action_symbol(action))
    yield from _action_tool_facts(part)
    if part.unplug is not None:
        yield _f("unplug_verb", name, _s(part.unplug))
    if part.plug is not None:
        yield _f("plug_verb", name, _s(part.plug))
    yield from _real_job_facts(part)


def _real_job_facts(part: Part) -> Iterable[Fact]:
    """Yield the facts of a part's real-job fields: only those it writes."""
    name = _s(part.name)
    if not part.put_back and not isinstance(part, Spare):
        yield _f("stays_off", name)
    for key, ticks in part.durations.items():
        if key in PART_DURATION_KINDS:
            yield _f("part_kind_duration", name, Function(key), Number(ticks))
        yield _f("part_verb_duration", name, _s(key), Number(ticks))


def _action_tool_facts(part: Part) -> Iterable[Fact]:
    """The tools of the actions that name their own (docs/reference.md, A tool per action)."""
    for action, entry in part.actions.items():
        if entry.tool == BARE:
            yield _f("action_bare", _s(part.name), action_symbol(action))
        elif entry.tool is not None:
            yield _f("action_tool", _s(part.name), action_symbol(action), _s(entry.tool))


def _place_facts(model: Model) -> Iterable[Fact]:
    """Tool copies, sites, travel and hand-over: none for a model without them."""
    for tool, copies in model.robot.copies.items():
        yield _f("tool_copies", _s(tool), Number(copies))
    for site, places in model.sites.items():
        for place in places:
            yield _f("in_site", _s(place), _s(site))
    for pair, ticks in model.travel.items():
        a, b = sorted(pair)
        yield _f("travel", _s(a), _s(b), Number(ticks))
    if model.robot.hand_over:
        yield _f("hand_over")


def _model_facts(
    model: Model, goals: Sequence[Goal], lost: frozenset[str] = frozenset()
) -> Iterable[Fact]:
    robot = model.robot
    for rank, arm in enumerate(robot.arms, start=1):
        yield _f("arm", _s(arm), Number(rank))
        yield _f("bare_tool", _s(arm), _s(robot.bare_of(arm)))
    for tool in robot.tools:
        yield _f("tool", _s(tool))
    yield _f("tool_rack", _s(robot.tool_rack))
    for unit in model.units.values():
        yield _f("unit", _s(unit.name))
        for after in unit.comes_before:
            yield _f("comes_before", _s(unit.name), _s(after))
        for k in unit.connects:
            yield _f("connects", _s(unit.name), _s(k))
        for held in unit.holds_down:
            yield _f("holds_down", _s(unit.name), _s(held))
        yield from _part_facts(unit, model, lost)
    for spare in model.spares.values():
        yield _f("spare", _s(spare.name))
        yield from _part_facts(spare, model, lost)
    used = {goal.script for goal in goals}
    for script, steps in model.scripts.items():
        if script not in used:
            continue
        for i, step in enumerate(steps, start=1):
            yield _f(
                "script_step",
                _s(script),
                Number(i),
                action_symbol(step.action),
                Function(step.role),
            )
    for place, capacity in model.storage.items():
        yield _f("capacity", _s(place), Number(capacity))
    yield from _place_facts(model)
    for key, ticks in model.durations.items():
        if key in DURATION_KINDS:
            yield _f("kind_duration", Function(key.replace("-", "_")), Number(ticks))
        # A key naming a kind may name a verb too (the verb wins for acts).
        yield _f("verb_duration", _s(key), Number(ticks))


def _goal_facts(goals: Sequence[Goal]) -> Iterable[Fact]:
    for number, goal in enumerate(goals, start=1):
        g = Number(number)
        yield _f("goal", g, _s(goal.script))
        yield _f("target", g, _s(goal.target))
        if goal.replacement is not None:
            yield _f("replacement", g, _s(goal.replacement))


def _start_facts(start: StartState) -> Iterable[Fact]:
    for arm, place in start.arm_place.items():
        yield _f("init_at", _s(arm), _s(place))
    for arm, tool in start.arm_tool.items():
        if tool is not None:
            yield _f("init_holds", _s(arm), _s(tool))
    for part, status in start.status.items():
        yield _f("init_status", _s(part), Function(status))
    for part, place in start.stored_at.items():
        if start.status.get(part) == "stowed":
            yield _f("init_stored", _s(part), _s(place))
    for part, k in start.plugged:
        yield _f("init_plugged", _s(part), _s(k))
    yield from _midwork_facts(start)


def _midwork_facts(start: StartState) -> Iterable[Fact]:
    for part, action in start.after.items():
        yield _f("init_after", _s(part), action_symbol(action))
    for arm, part in start.carrying.items():
        yield _f("init_carries", _s(arm), _s(part))
    for way in start.under_way:
        until = Number(way.ticks)
        yield _f("busy_until", _s(way.arm), until)
        if way.place is not None:
            yield _f("place_until", _s(way.place), until)
        if way.part is not None:
            yield _f("part_until", _s(way.part), until)
        if way.part is not None and way.action in UNFIX:
            yield _f("unfix_until", _s(way.part), until)
        if way.kind == "release" and way.tool is not None:
            yield _f("tool_until", _s(way.tool), until)
    for arm in start.lost:
        yield _f("lost", _s(arm))
    for unit in start.stuck:
        yield _f("stuck", _s(unit))


def build_facts(
    model: Model, goals: Sequence[Goal], start: StartState | None = None
) -> list[Symbol]:
    """Return the facts of `model`, `goals` and `start`, sorted.

    `start` defaults to the start state of docs/reference.md.
    """
    start = start if start is not None else default_start(model)
    facts = [*_model_facts(model, goals, start.lost), *_goal_facts(goals), *_start_facts(start)]
    order = {sig: i for i, sig in enumerate(SIGNATURES)}
    unique = {f.symbol: f for f in facts}
    return [f.symbol for f in sorted(unique.values(), key=lambda f: (order[f.signature], f.symbol))]


def facts_text(symbols: Sequence[Symbol]) -> str:
    """Return facts as ASP text, each predicate under a comment with its signature."""
    lines: list[str] = []
    current: tuple[str, int] | None = None
    for symbol in symbols:
        sig = (symbol.name, len(symbol.arguments))
        if sig != current:
            if lines:
                lines.append("")
            lines.append(f"% {SIGNATURES.get(sig, f'{sig[0]}/{sig[1]}')}")
            current = sig
        lines.append(f"{symbol}.")
    return "\n".join(lines) + "\n"

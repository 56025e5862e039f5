"""The serviceable object, the robot and the goals as typed, merged, immutable data.

A `Model` is what a YAML file under `facts/` says once family fields are merged
with unit and spare overrides and every comes-after is folded into comes-before.
Loading and validation live in `rplanes.load.loader`; nothing here reads files.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field

# The abstract actions of docs/reference.md, in the spelling of model files.
ABSTRACT_ACTIONS = (
    "detach",
    "remove",
    "stow",
    "unstow",
    "attach",
    "replace",
    "adjust-in",
    "adjust-out",
    "inspect",
)
TAKES = frozenset({"detach", "remove", "unstow"})  # pick the part up (R7)
PUTS = frozenset({"stow", "attach", "replace"})  # set the part down (R7)
UNFIX = frozenset({"detach", "remove"})  # attached -> loose (R5, R8)
FIX = frozenset({"attach", "replace"})  # loose -> attached (R5, R8)
ADJUSTS = frozenset({"adjust-in", "adjust-out"})
# Acts at the part's place that leave it attached as it was: the adjusts and inspect.
IN_PLACE = ADJUSTS | {"inspect"}
# The status each abstract action leaves its part in (docs/reference.md, Abstract actions
# and status).
LEAVES_STATUS = {
    "detach": "loose",
    "remove": "loose",
    "stow": "stowed",
    "unstow": "loose",
    "attach": "attached",
    "replace": "attached",
    "adjust-in": "attached",
    "adjust-out": "attached",
    "inspect": "attached",
}
ROLES = ("target", "replacement")
BARE = "bare"  # a tool field naming the acting arm's own bare tool
HOME = "home"  # the place where the arms start
PRIMITIVE_KINDS = ("move", "release", "acquire", "act", "unplug", "plug")
# The kinds a part's own `durations` may name (the others are not a part's primitives).
PART_DURATION_KINDS = ("act", "unplug", "plug")
HAND_OVER = "hand-over"  # the primitive that passes a carried part to the other arm (R12)
TRAVEL = "travel"  # the durations key of a move between two sites (R11)
# Every kind a plan step may have; hand-over only where the robot allows it.
STEP_KINDS = (*PRIMITIVE_KINDS, HAND_OVER)
# Every kind a `durations` key may name: a verb spelled like these is an error.
DURATION_KINDS = (*PRIMITIVE_KINDS, TRAVEL, HAND_OVER)

DEFAULT_DISMANTLE = ("detach", "stow")
DEFAULT_REASSEMBLE = ("unstow", "attach")


@dataclass(frozen=True)
class ActionEntry:
    """How a part does one abstract action: the verb and the location or state after it."""

    verb: str
    where: str
    tool: str | None = None  # the action's own tool, over the part's (R2); BARE allowed


@dataclass(frozen=True)
class Part:
    """A unit or a spare, with its family's fields merged under its own overrides."""

    name: str
    family: str
    tool: str  # BARE or a tool name (a named bare tool binds the part to that arm)
    arms: tuple[str, ...]  # permitted arms, first choice first
    actions: Mapping[str, ActionEntry]
    dismantle: tuple[str, ...] = DEFAULT_DISMANTLE
    reassemble: tuple[str, ...] = DEFAULT_REASSEMBLE
    unplug: str | None = None
    plug: str | None = None
    connects: tuple[str, ...] = ()
    put_back: bool = True  # False: once dismantled, never reassembled (it stays off)
    durations: Mapping[str, int] = field(default_factory=dict)  # this part's verb or kind -> ticks

    def tool_for(self, action: str | None) -> str:
        """Return the tool `action` needs (None: an unplug or plug): its own, else the part's."""
        entry = self.actions.get(action) if action is not None else None
        return entry.tool if entry is not None and entry.tool is not None else self.tool


@dataclass(frozen=True)
class Unit(Part):
    """A component unit of the serviceable object."""

    comes_before: tuple[str, ...] = ()  # units this one must be out of the way for
    holds_down: tuple[str, ...] = ()  # spares it restrains: out of the way before their unstow


@dataclass(frozen=True)
class Spare(Part):
    """A replacement unit waiting in storage for a swap."""

    location: str = ""


@dataclass(frozen=True)
class Robot:
    """The arms, their bare tools, the shared tools and the tool rack."""

    arms: tuple[str, ...]
    bare: Mapping[str, str]  # arm -> its bare tool
    tools: tuple[str, ...]  # tools kept in the rack at the start
    tool_rack: str
    copies: Mapping[str, int] = field(default_factory=dict)  # tool -> copies, when not 1
    hand_over: bool = False  # an arm may pass a carried part to another (R12)

    def copies_of(self, tool: str) -> int:
        """Return how many arms may hold `tool` at once (R2): its copies, else 1."""
        return self.copies.get(tool, 1)

    def bare_of(self, arm: str) -> str:
        """Return the bare tool of `arm`."""
        return self.bare[arm]

    def owner_of_bare(self, tool: str) -> str | None:
        """Return the arm whose bare tool `tool` is, or None for a shared tool."""
        for arm, bare in self.bare.items():
            if bare == tool:
                return arm
        return None


@dataclass(frozen=True)
class ScriptStep:
    """One step of an action script: an abstract action on the target or the replacement."""

    action: str
    role: str  # "target" or "replacement"


@dataclass(frozen=True)
class Model:
    """A whole serviceable object with its robot, spares, scripts and durations."""

    name: str  # the `object` key
    path: str  # the file it came from, for messages
    robot: Robot
    units: Mapping[str, Unit]  # in file order
    spares: Mapping[str, Spare] = field(default_factory=dict)
    scripts: Mapping[str, tuple[ScriptStep, ...]] = field(default_factory=dict)
    durations: Mapping[str, int] = field(default_factory=dict)  # kind or verb -> ticks
    storage: Mapping[str, int] = field(default_factory=dict)  # place -> parts it holds at once
    sites: Mapping[str, tuple[str, ...]] = field(default_factory=dict)  # site -> its places
    travel: Mapping[frozenset[str], int] = field(default_factory=dict)  # two sites -> ticks

    def site_of(self, place: str) -> str:
        """Return the site `place` is in; a place in no site is a site of its own (R11)."""
        for site, places in self.sites.items():
            if place in places:
                return site
        return place

    def move_ticks(self, origin: str, place: str) -> int:
        """Return the ticks of a move from `origin` to `place` (R11)."""
        move = self.durations.get("move", 1)
        a, b = self.site_of(origin), self.site_of(place)
        if a == b:
            return move
        return self.travel.get(frozenset((a, b)), self.durations.get(TRAVEL, move))

    def part(self, name: str) -> Part:
        """Return the unit or spare called `name`."""
        if name in self.units:
            return self.units[name]
        return self.spares[name]

    def edges(self) -> list[tuple[str, str]]:
        """Return every direct comes-before pair (before, after), in file order."""
        return [(u.name, v) for u in self.units.values() for v in u.comes_before]

    def holders(self, spare: str) -> frozenset[str]:
        """Return the units that hold `spare` down, and every unit that comes before one (R14)."""
        direct = {u.name for u in self.units.values() if spare in u.holds_down}
        found, todo = set(direct), list(direct)
        while todo:
            name = todo.pop()
            for first, then in self.edges():
                if then == name and first not in found:
                    found.add(first)
                    todo.append(first)
        return frozenset(found)

    def duration(self, kind: str, verb: str | None = None, part: str | None = None) -> int:
        """Return the ticks of a primitive: the part's own verb, then its kind, then the
        model's verb, then the model's kind, else 1."""
        own = self.part(part).durations if part is not None else {}
        for table, key in ((own, verb), (own, kind), (self.durations, verb)):
            if key is not None and key in table:
                return table[key]
        return self.durations.get(kind, 1)


@dataclass(frozen=True)
class Goal:
    """A high-level goal: run `script` on `target`, with `replacement` for a swap."""

    script: str
    target: str
    replacement: str | None = None


@dataclass(frozen=True)
class UnderWay:
    """A primitive still running when the state is taken: its effects are already in
    the state, but its arm, its place, its part and (a release) its tool stay busy
    for `ticks` more ticks (docs/replan.md, "The state at a tick")."""

    arm: str
    ticks: int
    kind: str
    place: str | None = None  # None for a move: the arm is on its way, at no place
    part: str | None = None  # the part of an act, unplug or plug
    action: str | None = None  # the abstract action of an act
    tool: str | None = None  # the tool a release is putting back in the rack


@dataclass(frozen=True)
class StartState:
    """Where everything is when the plan begins (docs/reference.md, The start state).

    The fields after `plugged` describe a start in mid-work (docs/replan.md):
    what was last done to each part, what each arm carries, primitives still
    under way, and the faults: arms lost and units stuck.
    """

    arm_place: Mapping[str, str]  # arm -> place
    arm_tool: Mapping[str, str | None]  # arm -> tool held (None: between release and acquire)
    status: Mapping[str, str]  # unit or spare -> "attached" | "loose" | "stowed"
    stored_at: Mapping[str, str]  # stowed unit or spare -> its storage place
    plugged: frozenset[tuple[str, str]]  # (cable, connection) pairs plugged in
    after: Mapping[str, str] = field(default_factory=dict)  # part -> last abstract action done
    carrying: Mapping[str, str] = field(default_factory=dict)  # arm -> part in its hand (R7)
    under_way: tuple[UnderWay, ...] = ()
    lost: frozenset[str] = frozenset()  # arms that do nothing any more
    stuck: frozenset[str] = frozenset()  # units no act succeeds on any more

    def settle_ticks(self) -> int:
        """Return the ticks until every primitive under way has ended."""
        return max((u.ticks for u in self.under_way), default=0)


@dataclass(frozen=True)
class Faults:
    """What went wrong at the tick of a replan: arms lost and units stuck (docs/replan.md)."""

    lost_arms: tuple[str, ...] = ()  # from the tick on, these arms do nothing
    stuck: tuple[str, ...] = ()  # from the tick on, no act on these units succeeds

    def __bool__(self) -> bool:
        return bool(self.lost_arms or self.stuck)


SEED_SCRIPTS: Mapping[str, tuple[ScriptStep, ...]] = {
    "swap": (
        ScriptStep("remove", "target"),
        ScriptStep("stow", "target"),
        ScriptStep("unstow", "replacement"),
        ScriptStep("replace", "replacement"),
    ),
    "stow": (ScriptStep("remove", "target"), ScriptStep("stow", "target")),
    "adjust-in": (ScriptStep("adjust-in", "target"),),
    "adjust-out": (ScriptStep("adjust-out", "target"),),
}


def default_start(model: Model) -> StartState:
    """Return the default start state (docs/reference.md) for `model`."""
    status: dict[str, str] = {name: "attached" for name in model.units}
    status.update({name: "stowed" for name in model.spares})
    return StartState(
        arm_place={arm: HOME for arm in model.robot.arms},
        arm_tool={arm: model.robot.bare_of(arm) for arm in model.robot.arms},
        status=status,
        stored_at={name: spare.location for name, spare in model.spares.items()},
        plugged=frozenset((unit.name, k) for unit in model.units.values() for k in unit.connects),
    )


def shortest_walks(
    vertices: Sequence[str], step: Callable[[str, str], int]
) -> tuple[dict[tuple[str, str], int], dict[tuple[str, str], str]]:
    """Return the shortest walk between every two of `vertices`, one move between two
    lasting `step(a, b)` (Floyd-Warshall), and the vertex each walk passes through where
    it is shorter than the move itself."""
    dist = {(a, b): 0 if a == b else step(a, b) for a in vertices for b in vertices}
    via: dict[tuple[str, str], str] = {}
    for k in vertices:
        for a in vertices:
            through = dist[(a, k)]
            for b in vertices:
                if through + dist[(k, b)] < dist[(a, b)]:
                    dist[(a, b)] = through + dist[(k, b)]
                    via[(a, b)] = k
    return dist, via

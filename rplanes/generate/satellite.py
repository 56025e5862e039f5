"""Generate a plausible satellite model of a given size, for benchmarks (`rplanes generate`).

The satellite is INVENTED, in the spirit of `facts/simple-satellite.yaml`: a few
bays, each behind an access door held by two to four screws, with a thermal
blanket behind the door and, behind the blanket, *inner layers* that alternate
cables and boxes (a cable comes before, and plugs into, the boxes of the next
layer; a box comes before the cables behind it). At the core sits the **deep
target**, a box behind the last inner layer of every bay, so that its dismantle
set is every unit of every bay's path to it: `units` of them, exactly (a bay's
side box, antenna feed cable and antenna are off that path and not counted).
Some units of a layer also come after a unit of the neighbouring bay, so the
bays' dismantle sets overlap, and each unit has one to three blockers in the
layer in front, so the structure branches and two arms can work in parallel.

Layers are counted from the outside: the screws are layer 1, the doors 2, the
blankets 3, the inner layers 4 .. `depth`, and the deep target lies behind them.
The same arguments give the same text, byte for byte: every choice comes from
one `random.Random(seed)` and every iteration is over lists in a fixed order.
A style (rplanes.generate.styles) changes the depth, the bays, the tools or the
durations; the tools a style draws per unit come from a second generator, so
that the structure stays the standard one.
"""

from __future__ import annotations

import random
from dataclasses import dataclass, field
from typing import Any

import yaml

from rplanes.errors import RplanesError
from rplanes.generate.styles import (
    MAX_DEPTH,
    MIN_DEPTH,
    STANDARD,
    STYLES,
    TOOLS,
    Style,
    default_depth,
    style_bays,
    style_depth,
)
from rplanes.load.loader import dismantle_set, model_from_text
from rplanes.model import Goal, Model

__all__ = [
    "MAX_DEPTH",
    "MIN_DEPTH",
    "STYLES",
    "GenerateError",
    "GeneratedModel",
    "check_arguments",
    "default_depth",
    "generate_model",
    "generate_yaml",
    "min_units",
]

MIN_UNITS = 10  # two bays of two screws, a door, a blanket and one cable each
MAX_UNITS = 2000

RIGHT, LEFT = "right-arm", "left-arm"
BOX_WORDS = (
    "battery",
    "gyro",
    "transponder",
    "star-tracker",
    "reaction-wheel",
    "power-unit",
    "data-recorder",
    "heater-controller",
    "magnetometer",
    "payload-processor",
    "sun-sensor",
    "valve-driver",
)
CORE_WORDS = ("flight-computer", "propulsion-controller", "attitude-computer", "power-core")
SIDE_WORDS = ("thermostat", "beacon", "radio", "camera-electronics")

# The families, in file order. Each has the whole action table, so any unit can be
# the target of a swap or a stow. First-choice arms differ: the screws and the boxes
# are the right arm's, the doors, blankets and cables the left arm's.
FAMILIES: dict[str, dict[str, Any]] = {
    "screw": {  # a captive screw: unscrewed, it stays in its door, so it is not carried
        "tool": "screwdriver",
        "arms": [RIGHT, LEFT],
        "actions": {
            "detach": ["unscrew", "outset"],
            "remove": ["unscrew", "outset"],
            "stow": ["slide-in", "parts-bin"],
            "unstow": ["slide-out", "freespace"],
            "attach": ["screw", "inset"],
            "replace": ["screw", "inset"],
            "adjust-in": ["screw", "inset"],
            "adjust-out": ["unscrew", "outset"],
        },
        "dismantle": ["detach"],
        "reassemble": ["attach"],
    },
    "door": {  # an access door on hinges: it swings open, it is not carried
        "tool": "bare",
        "arms": [LEFT, RIGHT],
        "actions": {
            "detach": ["open", "opened"],
            "attach": ["close", "closed"],
            "remove": ["unhinge", "freespace"],
            "replace": ["hinge", "closed"],
            "stow": ["stow", "storage-bin"],
            "unstow": ["unstow", "freespace"],
            "adjust-in": ["close", "closed"],
            "adjust-out": ["open", "opened"],
        },
        "dismantle": ["detach"],
        "reassemble": ["attach"],
    },
    "blanket": {  # thermal: folded back at its velcro to open a bay, taken off for a swap
        "tool": "bare",
        "arms": [LEFT, RIGHT],
        "actions": {
            "detach": ["fold-back", "folded"],
            "attach": ["smooth-on", "satellite"],
            "remove": ["peel-off", "freespace"],
            "stow": ["roll-up", "storage-bin"],
            "unstow": ["unroll", "freespace"],
            "replace": ["smooth-on", "satellite"],
        },
        "dismantle": ["detach"],
        "reassemble": ["attach"],
    },
    "cable": {
        "tool": "bare",
        "arms": [LEFT, RIGHT],
        "unplug": "disconnect",
        "plug": "connect",
        "actions": {
            "detach": ["unclip", "freespace"],
            "remove": ["unclip", "freespace"],
            "stow": ["coil", "parts-bin"],
            "unstow": ["uncoil", "freespace"],
            "attach": ["clip", "satellite"],
            "replace": ["clip", "satellite"],
        },
    },
    "box": {  # bolted on: the second tool, and slow (styles.DURATIONS)
        "tool": "hex-key",
        "arms": [RIGHT, LEFT],
        "actions": {
            "detach": ["unbolt", "freespace"],
            "remove": ["unbolt", "freespace"],
            "stow": ["slide-in", "storage-bin"],
            "unstow": ["slide-out", "freespace"],
            "attach": ["bolt", "satellite"],
            "replace": ["bolt", "satellite"],
            "adjust-in": ["torque", "tight"],
            "adjust-out": ["back-off", "loose-fit"],
        },
    },
}
ROBOT: dict[str, Any] = {
    "arms": [RIGHT, LEFT],
    "bare": {RIGHT: "right-gripper", LEFT: "left-gripper"},
    "tools": list(TOOLS),
    "tool-rack": "tool-caddy",
}
SPARES: dict[str, dict[str, str]] = {
    "new-screw": {"family": "screw", "location": "parts-bin"},
    "new-door": {"family": "door", "location": "storage-bin"},
    "new-blanket": {"family": "blanket", "location": "storage-bin"},
    "new-cable-1": {"family": "cable", "location": "parts-bin"},
    "new-cable-2": {"family": "cable", "location": "parts-bin"},
    "new-box-1": {"family": "box", "location": "storage-bin"},
    "new-box-2": {"family": "box", "location": "storage-bin"},
}


class GenerateError(RplanesError):
    """Arguments the generator cannot use (too few units, a depth outside 4-8, ...)."""


@dataclass(frozen=True)
class GeneratedModel:
    """A generated model: its text, the loaded Model, and the goals it was built for."""

    text: str  # the YAML file, header comment included
    model: Model
    target: str  # the deep target
    dismantle_size: int  # len(dismantle_set(model, target))
    units: int  # the --units asked for
    seed: int
    depth: int  # the inner layers end at this layer; the target lies behind it
    others: tuple[str, ...] = ()  # a unit of each bay right in front of the target
    style: str = STANDARD.name  # a name of rplanes.generate.styles.STYLES

    def goals(self) -> list[Goal]:
        """Return goals a benchmark may plan: swap and stow the deep target (one at a time)."""
        return [Goal("swap", self.target), Goal("stow", self.target)]


@dataclass
class _Unit:
    name: str
    family: str
    layer: int
    bay: int
    before: list[str] = field(default_factory=list)  # comes-before, in file order
    connects: list[str] = field(default_factory=list)
    arms: list[str] | None = None  # an override of the family's arms
    tool: str | None = None  # an override of the family's tool (the many-tools style)
    comment: str = ""


def min_units(depth: int) -> int:
    """Return the fewest units a model of `depth` can have: two bays, each a path to the core."""
    return 2 * (depth + 1)


def _style(name: str) -> Style:
    if name not in STYLES:
        raise GenerateError(f"no style {name!r}: the styles are {', '.join(STYLES)}")
    return STYLES[name]


def check_arguments(units: int, seed: int, depth: int | None, style: str = STANDARD.name) -> int:
    """Return the depth to use, or raise GenerateError saying what is wrong."""
    drawn = _style(style)
    if seed < 0:
        raise GenerateError(f"the seed must be 0 or more, not {seed}")
    deepest = drawn.max_depth()
    if depth is not None and not MIN_DEPTH <= depth <= deepest:
        styled = "" if drawn is STANDARD else f" in style {style}"
        raise GenerateError(f"the depth must be {MIN_DEPTH} to {deepest}{styled}, not {depth}")
    if not MIN_UNITS <= units <= MAX_UNITS:
        raise GenerateError(f"the units must be {MIN_UNITS} to {MAX_UNITS}, not {units}")
    chosen = style_depth(drawn, units) if depth is None else depth
    if units < min_units(chosen):
        raise GenerateError(
            f"{units} units are too few for depth {chosen}: "
            f"give at least {min_units(chosen)} units or a smaller depth"
        )
    return chosen


def generate_yaml(
    units: int, seed: int, depth: int | None = None, style: str = STANDARD.name
) -> str:
    """Return the YAML text of the model `generate_model(units, seed, depth, style)` loads."""
    chosen = check_arguments(units, seed, depth, style)
    return _Builder(units, seed, chosen, STYLES[style]).text()


def generate_model(
    units: int, seed: int, depth: int | None = None, style: str = STANDARD.name
) -> GeneratedModel:
    """Generate a model whose deep target's dismantle set has `units` units.

    Raises GenerateError for arguments it cannot use: `units` below MIN_UNITS (or
    below `min_units(depth)`), a depth outside 4-8 (4-12 in the deep style), a
    negative seed, a style not in STYLES.
    """
    chosen = check_arguments(units, seed, depth, style)
    builder = _Builder(units, seed, chosen, STYLES[style])
    text = builder.text()
    styled = "" if style == STANDARD.name else f" --style {style}"
    model = model_from_text(text, f"<generated --units {units} --seed {seed}{styled}>")
    size = len(dismantle_set(model, builder.target))
    return GeneratedModel(
        text, model, builder.target, size, units, seed, chosen, tuple(builder.others), style
    )


class _Builder:
    """Draws one model; `text()` writes it."""

    def __init__(self, units: int, seed: int, depth: int, style: Style = STANDARD) -> None:
        self.size = units
        self.seed = seed
        self.depth = depth
        self.style = style
        self.rng = random.Random(seed)
        self.bays = style_bays(style, units, depth)
        self.units: dict[str, _Unit] = {}
        self.layers: list[list[list[_Unit]]] = [
            [[] for _ in range(depth + 1)] for _ in range(self.bays)
        ]
        self.sides: list[list[_Unit]] = [[] for _ in range(self.bays)]
        self.target = f"core-{self.rng.choice(CORE_WORDS)}"
        self.others: list[str] = []
        self._build()

    # ------------------------------------------------------------ drawing

    def _add(self, unit: _Unit) -> _Unit:
        self.units[unit.name] = unit
        self.layers[unit.bay][unit.layer].append(unit)
        return unit

    @staticmethod
    def _link(first: _Unit, then: _Unit) -> None:
        if then.name not in first.before:
            first.before.append(then.name)

    def _sizes(self) -> tuple[list[int], list[list[int]]]:
        """Return each bay's screws and each bay's inner layer widths, summing to `size`."""
        inner = self.depth - 3
        screws = [2] * self.bays
        widths = [[1] * inner for _ in range(self.bays)]
        left = self.size - self.bays * (self.depth + 1)
        for bay in range(self.bays):
            extra = min(left, self.rng.randint(0, 2))
            screws[bay] += extra
            left -= extra
        slots = [(bay, j) for bay in range(self.bays) for j in range(inner)]
        # The last layer stays narrow: it is what the deep target sits behind.
        weights = [0.25 if j == inner - 1 and inner > 1 else 1.0 for _, j in slots]
        for _ in range(left):
            bay, j = self.rng.choices(slots, weights)[0]
            widths[bay][j] += 1
        return screws, widths

    def _build(self) -> None:
        screws, widths = self._sizes()
        letters = [chr(ord("a") + bay) for bay in range(self.bays)]
        for bay, letter in enumerate(letters):
            door = _Unit(f"door-{letter}", "door", 2, bay)
            for i in range(screws[bay]):
                self._link(self._add(_Unit(f"screw-{letter}{i + 1}", "screw", 1, bay)), door)
            self._add(door)
            blanket = self._add(_Unit(f"blanket-{letter}", "blanket", 3, bay))
            self._link(door, blanket)
            for j, width in enumerate(widths[bay]):
                layer = 4 + j
                for i in range(width):
                    self._add(self._inner_unit(letter, bay, layer, i + 1))
        core = _Unit(self.target, "box", self.depth + 1, 0, comment="the deep target")
        for bay in range(self.bays):
            for layer in range(4, self.depth + 1):
                self._wire(bay, layer)
            for unit in self.layers[bay][self.depth]:
                self._link(unit, core)
        self.units[core.name] = core
        for unit in self.units.values():  # a harness plugs into everything right behind it
            if unit.family == "cable":
                unit.connects = list(unit.before)
        for bay, letter in enumerate(letters):
            self.others.append(self.layers[bay][self.depth][-1].name)
            self._side(bay, letter)
        self._draw_tools()

    def _draw_tools(self) -> None:
        """Give each unit of the style's `unit_tools` families one of their tools.

        From a generator of its own, so that the structure is the one the seed
        gives in every style.
        """
        if not self.style.unit_tools:
            return
        rng = random.Random(f"{self.seed}:{self.style.name}:tools")
        for unit in self._order():
            choices = self.style.unit_tools.get(unit.family)
            if choices:
                unit.tool = rng.choice(choices)

    def _inner_unit(self, letter: str, bay: int, layer: int, index: int) -> _Unit:
        """Return unit `index` of an inner layer: cables on even layers, boxes on odd."""
        if layer % 2 == 0:
            return _Unit(f"harness-{letter}{layer}-{index}", "cable", layer, bay)
        word = self.rng.choice(BOX_WORDS)
        unit = _Unit(f"{word}-{letter}{layer}-{index}", "box", layer, bay)
        if self.rng.random() < 0.2:
            unit.arms = [LEFT, RIGHT]
            unit.comment = "on the bay's left wall"
        return unit

    def _wire(self, bay: int, layer: int) -> None:
        """Give each unit of `layer` blockers in the layer in front, each of those a unit behind.

        Every unit of the layer in front comes before one of this layer (so it is on
        a path to the core) and every unit here comes after one in front (so it is
        as deep as its layer says); some get a second blocker in the same bay and
        some a third in the neighbouring bay's layer in front: shared blockers.
        """
        front = list(self.layers[bay][layer - 1])
        here = list(self.layers[bay][layer])
        self.rng.shuffle(front)
        for i, unit in enumerate(front):
            self._link(unit, here[i % len(here)])
        for i, unit in enumerate(here[len(front) :]):
            self._link(front[i % len(front)], unit)
        neighbour = self.layers[(bay + 1) % self.bays][layer - 1]
        for unit in here:
            if len(front) > 1 and self.rng.random() < 0.3:
                self._link(self.rng.choice(front), unit)
            if self.rng.random() < 0.2:
                self._link(self.rng.choice(neighbour), unit)

    def _side(self, bay: int, letter: str) -> None:
        """Add the bay's side box behind the blanket and, in most bays, an antenna on it.

        As in the seed's laser station, the antenna sits behind the box it is fed
        from, and its feed cable comes before both. None of these is on a path to
        the core, so none is in the deep target's dismantle set.
        """
        blanket = self.layers[bay][3][0]
        box = _Unit(f"{self.rng.choice(SIDE_WORDS)}-{letter}", "box", 4, bay)
        self._link(blanket, box)
        self.sides[bay].append(box)
        self.units[box.name] = box
        if bay > 0 and self.rng.random() < 0.4:
            return
        feed = _Unit(f"feed-{letter}", "cable", 4, bay)
        antenna = _Unit(f"antenna-{letter}", "box", 5, bay, arms=[LEFT, RIGHT])
        antenna.comment = "bolted on its mast, reached from the left"
        self._link(blanket, feed)
        self._link(feed, box)
        self._link(feed, antenna)
        self._link(box, antenna)
        feed.connects = [box.name, antenna.name]
        self.sides[bay] += [feed, antenna]
        self.units.update({feed.name: feed, antenna.name: antenna})

    # ------------------------------------------------------------ writing

    def _order(self) -> list[_Unit]:
        """Return the units in file order: bay by bay, layer by layer, then the core."""
        order = []
        for bay, layers in enumerate(self.layers):
            order += [u for layer in layers for u in layer] + self.sides[bay]
        return [*order, self.units[self.target]]

    def text(self) -> str:
        """Return the model file."""
        order = self._order()
        place = {u.name: i for i, u in enumerate(order)}
        lines = self._header()
        styled = "" if self.style is STANDARD else f"{self.style.name}-"
        lines.append(f"object: generated-satellite-{styled}{self.size}-{self.seed}\n")
        lines.append(_dump({"robot": {**ROBOT, "tools": list(self.style.tools)}}))
        families = {
            name: {**family, "tool": self.style.family_tools.get(name, family["tool"])}
            for name, family in FAMILIES.items()
        }
        lines.append(_dump({"families": families}))
        lines.append("units:")
        bay = -1
        for unit in order:
            if unit.bay != bay and unit.name != self.target:
                bay = unit.bay
                lines.append(f"  # bay {chr(ord('a') + bay)}")
            elif unit.name == self.target:
                lines.append("  # the core")
            fields: dict[str, Any] = {"family": unit.family}
            if unit.tool is not None:
                fields["tool"] = unit.tool
            if unit.arms is not None:
                fields["arms"] = unit.arms
            if unit.connects:
                fields["connects"] = sorted(unit.connects, key=place.__getitem__)
            if unit.before:
                fields["comes-before"] = sorted(unit.before, key=place.__getitem__)
            flow = yaml.safe_dump(fields, default_flow_style=True, sort_keys=False, width=10**6)
            comment = f"  # {unit.comment}" if unit.comment else ""
            lines.append(f"  {unit.name}: {flow.strip()}{comment}")
        lines.append("")
        lines.append(_dump({"spares": SPARES}))
        lines.append(_dump({"durations": dict(self.style.durations)}))
        return "\n".join(lines)

    def _header(self) -> list[str]:
        size = len(self._ancestors())
        bays = ", ".join(chr(ord("a") + b) for b in range(self.bays))
        styled = "" if self.style is STANDARD else f" --style {self.style.name}"
        lines = [
            f"# Generated by `rplanes generate --units {self.size} --seed {self.seed}"
            f" --depth {self.depth}{styled}`",
            "# (rplanes.generate.satellite, see docs/generator.md): an INVENTED satellite;",
            "# the same arguments give the same file.",
            f"# {self.bays} bays ({bays}), each an access door held by 2-4 screws with a thermal",
            f"# blanket behind it and inner layers 4-{self.depth} of cables (even layers) and",
            "# boxes (odd layers); off the core's path, a side box and most often an antenna.",
            f"# Deep target: {self.target}, behind layer {self.depth} of every bay;"
            f" dismantle set {size} units.",
            f"# Each bay's deepest unit on that path: {', '.join(self.others)}.",
        ]
        if self.style is not STANDARD:
            lines.append(f"# Style {self.style.name}: {self.style.summary}.")
        return [*lines, ""]

    def _ancestors(self) -> set[str]:
        """Return every unit that comes before the deep target, transitively."""
        behind: dict[str, list[str]] = {name: [] for name in self.units}
        for unit in self.units.values():
            for then in unit.before:
                behind[then].append(unit.name)
        found: set[str] = set()
        todo = list(behind[self.target])
        while todo:
            name = todo.pop()
            if name not in found:
                found.add(name)
                todo.extend(behind[name])
        return found


def _dump(section: dict[str, Any]) -> str:
    """Return one top-level section in block style, with lists of names in flow style."""
    return yaml.safe_dump(section, default_flow_style=None, sort_keys=False, width=100)

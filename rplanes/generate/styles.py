"""The styles of generated satellite (`rplanes generate --style`): one frozen record each.

A style changes one thing of the standard satellite at a time, so that a
benchmark can tell which one makes a model hard: how deep its comes-before
chains run, how many bays share the units, how many tools the robot changes
between, and how long the primitives last. The registry `STYLES` is what the
command line offers as `choices=`; docs/generator.md describes each.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field

MIN_DEPTH = 4  # a screw, a door, a blanket and one inner layer before the core
MAX_DEPTH = 8  # the deepest a standard satellite grows (at 140 units and more)
DEEP_MAX_DEPTH = 12  # the deepest a `deep` satellite, or any `--depth`, may be
MAX_BAYS = 12
# The standard satellite's tools and durations (rplanes.generate.satellite writes them).
TOOLS = ("screwdriver", "hex-key")
DURATIONS: Mapping[str, int] = {"unbolt": 2, "bolt": 2}  # bolts take longer than the rest


@dataclass(frozen=True)
class Style:
    """How a style draws its satellite; every field but `name` and `summary` has
    the standard satellite's value by default."""

    name: str
    summary: str  # one line, for --help and the file's header
    # "size": grow with the units (default_depth); "shallow": MIN_DEPTH;
    # "deep": a third of the units, at most DEEP_MAX_DEPTH
    depth: str = "size"
    # "size": round(sqrt(N) / 1.6); "few": two bays; "many": as many as the depth allows
    bays: str = "size"
    tools: tuple[str, ...] = TOOLS  # the robot's tools besides the bare grippers
    family_tools: Mapping[str, str] = field(default_factory=dict)  # over the family's own
    # family -> tools: each unit of the family draws one of them (a unit override)
    unit_tools: Mapping[str, tuple[str, ...]] = field(default_factory=dict)
    durations: Mapping[str, int] = field(default_factory=lambda: dict(DURATIONS))

    def max_depth(self) -> int:
        """Return the deepest `--depth` this style takes."""
        return DEEP_MAX_DEPTH if self.depth == "deep" else MAX_DEPTH


def default_depth(units: int) -> int:
    """Return the depth of a standard satellite of `units` when none is given."""
    for depth, most in ((4, 14), (5, 34), (6, 69), (7, 139)):
        if units <= most:
            return depth
    return MAX_DEPTH


def style_depth(style: Style, units: int) -> int:
    """Return the depth `style` draws for `units` when no `--depth` is given."""
    if style.depth == "shallow":
        return MIN_DEPTH
    if style.depth == "deep":  # two bays of single-file chains need 2 * (depth + 1) units
        return max(MIN_DEPTH, min(DEEP_MAX_DEPTH, units // 3, units // 2 - 1))
    return default_depth(units)


def style_bays(style: Style, units: int, depth: int) -> int:
    """Return how many bays `style` draws: each needs a path of depth + 1 units to the core."""
    most = units // (depth + 1)
    if style.bays == "few":
        return 2
    if style.bays == "many":
        return max(2, min(MAX_BAYS, most))
    return max(2, min(MAX_BAYS, round(math.sqrt(units) / 1.6), most))


STANDARD = Style("standard", "the bundled generator's satellite")
STYLES: dict[str, Style] = {
    style.name: style
    for style in (
        STANDARD,
        Style(
            "shallow",
            "depth 4 and as many bays as the units allow: short chains, much parallel work",
            depth="shallow",
            bays="many",
        ),
        Style(
            "deep",
            "two bays with long chains, a third of the units deep: the critical path rules",
            depth="deep",
            bays="few",
        ),
        Style(
            "wide",
            "two bays whose inner layers hold every unit left: wide layers side by side",
            bays="few",
        ),
        Style(
            "few-tools",
            "one tool, the screwdriver, for the screws and the boxes: few tool changes",
            tools=("screwdriver",),
            family_tools={"box": "screwdriver"},
        ),
        Style(
            "many-tools",
            "five tools: torx or slotted screws, hex or spanner bolts, pliers for cables",
            tools=("screwdriver", "torx-driver", "hex-key", "spanner", "connector-pliers"),
            family_tools={"cable": "connector-pliers"},
            unit_tools={"screw": ("screwdriver", "torx-driver"), "box": ("hex-key", "spanner")},
        ),
        Style(
            "long",
            "slower primitives: moves, screws and plugs 2 ticks, clips 3, bolts 4",
            durations={
                "move": 2,
                "unscrew": 2,
                "screw": 2,
                "disconnect": 2,
                "connect": 2,
                "unclip": 3,
                "clip": 3,
                "unbolt": 4,
                "bolt": 4,
            },
        ),
    )
}

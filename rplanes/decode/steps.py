"""The robot's primitive commands as the seed's Figure 9 prints them."""

from __future__ import annotations

from rplanes.model import FIX, TAKES

TO_ACTIONS = FIX | {"adjust-in", "adjust-out"}


def _up(name: str) -> str:
    return name.upper()


def move_text(arm: str, place: str) -> str:
    """Return `(MOVE ARM TO PLACE)`."""
    return f"(MOVE {_up(arm)} TO {_up(place)})"


def release_text(tool: str) -> str:
    """Return the seed's `(REPLACE TOOL)`: putting a tool back in the rack."""
    return f"(REPLACE {_up(tool)})"


def acquire_text(tool: str) -> str:
    """Return `(ACQUIRE TOOL)`."""
    return f"(ACQUIRE {_up(tool)})"


def act_text(verb: str, part: str, action: str, where: str) -> str:
    """Return an act: `(VERB PART)` for takes, `... IN WHERE` for stow, `... TO WHERE` for fixes."""
    if action == "stow":
        return f"({_up(verb)} {_up(part)} IN {_up(where)})"
    if action in TO_ACTIONS and action not in TAKES:
        return f"({_up(verb)} {_up(part)} TO {_up(where)})"
    return f"({_up(verb)} {_up(part)})"


def wire_text(verb: str, part: str) -> str:
    """Return an unplug or plug: `(UNPLUG CABLE)`."""
    return f"({_up(verb)} {_up(part)})"

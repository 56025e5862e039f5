"""Facts shared by the task encodings' tests (tests/test_encoding_{dismantle,lists,...}.py).

Hand-written names are constants (`a`, `rack`); verbs and script names are
strings, as `rplanes.ground.facts` writes them.
"""

from __future__ import annotations

# Each encoding with the files it reads from, in the order they stack.
DISMANTLE = ("dismantle.lp",)
LISTS = (*DISMANTLE, "lists.lp")
SITES = (*LISTS, "sites.lp")
ACCESS = (*SITES, "access.lp")
RESOURCES = ("resources.lp",)

SCRIPTS = """
script_step("stow",1,remove,target). script_step("stow",2,stow,target).
script_step("swap",1,remove,target). script_step("swap",2,stow,target).
script_step("swap",3,unstow,replacement). script_step("swap",4,replace,replacement).
script_step("adjust-in",1,adjust_in,target).
"""


def unit(
    name: str,
    dismantle: tuple[str, ...] = ("detach", "stow"),
    reassemble: tuple[str, ...] = ("unstow", "attach"),
    status: str = "attached",
) -> str:
    """Return the facts of a unit with its dismantle and reassemble lists and start status."""
    lines = [f"unit({name}). init_status({name},{status})."]
    lines += [f"dismantle_step({name},{i},{c})." for i, c in enumerate(dismantle, 1)]
    lines += [f"reassemble_step({name},{i},{c})." for i, c in enumerate(reassemble, 1)]
    return "\n".join(lines) + "\n"


def spare(name: str, status: str = "stowed", stored: str = "rack") -> str:
    """Return the facts of a spare, stored at `stored` when its status is stowed."""
    text = f"spare({name}). init_status({name},{status}).\n"
    return text + (f"init_stored({name},{stored}).\n" if status == "stowed" else "")


def table(name: str, **entries: tuple[str, str]) -> str:
    """Return the table/4 facts of a part: abstract action = (verb, location or state)."""
    return "".join(f'table({name},{c},"{v}",{w}).\n' for c, (v, w) in entries.items())


GOAL_BEHIND_A = """
unit(c). init_status(c,attached). comes_before(a,c). goal(1,"adjust-in"). target(1,c).
"""


PLAIN = table(
    "x",
    detach=("undo", "outset"),
    remove=("undo", "outset"),
    stow=("slide-in", "bin"),
    unstow=("slide-out", "freespace"),
    attach=("do", "inset"),
    replace=("do", "inset"),
    adjust_in=("tighten", "inset"),
)


def plain(*names: str) -> str:
    """Return the table of a plain part (every abstract action) for each name."""
    return "".join(PLAIN.replace("table(x,", f"table({n},") for n in names)

"""Check that no move lasts longer than a walk by other sites (R11).

An arm may stop at any place on its way, so where the `travel` table makes a
walk through other sites shorter than the move it gives for a pair (or a way
out of a site and back shorter than `durations.move` within it), the rules
allow a faster plan than one that moves straight. The solver moves an arm
straight to where it works next, so on such a table it would call a plan
optimal that is not: the model is refused instead, naming the shorter walk.
"""

from __future__ import annotations

from rplanes.load.reader import Draft
from rplanes.load.validate import Report
from rplanes.model import TRAVEL, shortest_walks

__all__ = ["check_walks"]

_PLAIN = "\0plain"  # stands for every site that no travel entry names: all alike


def check_walks(report: Report, draft: Draft, all_sites: set[str]) -> None:
    """Report each travel entry, and each site's own moves, that a walk beats.

    `all_sites` is every site of the model (a place in no site is its own);
    the travel entries have already been checked to name two of them.
    """
    move = draft.durations.get("move", 1)
    far = draft.durations.get(TRAVEL, move)
    given = {frozenset((e.first, e.second)): e.ticks for e in draft.places.travel}
    named = {s for pair in given for s in pair}
    plain = sorted(all_sites - named)
    vertices = sorted(named) + ([_PLAIN] if plain else [])
    dist, via = shortest_walks(vertices, lambda a, b: given.get(frozenset((a, b)), far))

    def walk(a: str, b: str) -> list[str]:
        middle = via.get((a, b))
        if middle is None:
            return [a, b]
        return walk(a, middle) + walk(middle, b)[1:]

    def shown(path: list[str], avoid: set[str]) -> str:
        stand_in = next((s for s in plain if s not in avoid), plain[0] if plain else "")
        return " -> ".join(stand_in if s == _PLAIN else s for s in path)

    for entry in draft.places.travel:
        a, b = entry.first, entry.second
        if dist[(a, b)] < entry.ticks:
            report.add(
                entry.key,
                f"a move between {a} and {b} lasts {entry.ticks} ticks, but the walk "
                f"{shown(walk(a, b), {a, b})} lasts {dist[(a, b)]}",
                f"give {a} and {b} at most {dist[(a, b)]} ticks, or lengthen that walk's "
                "moves: the planner moves an arm straight to where it works next",
            )
    for site, members in draft.places.sites.items():
        if len(members) < 2 or site not in all_sites:
            continue
        home = site if site in named else _PLAIN
        loops = [(dist[(home, x)] + dist[(x, home)], x) for x in vertices if x != home]
        if home == _PLAIN and len(plain) > 1:  # out to another plain site and back
            loops.append((2 * far, _PLAIN))
        if not loops:
            continue
        ticks, out = min(loops)
        if move > ticks:
            other = out if out != _PLAIN else next(s for s in plain if s != site)
            report.add(
                ("sites", site),
                f"a move within site {site} lasts durations.move, {move} ticks, but going "
                f"out to {other} and back lasts {ticks}",
                f"make durations.move at most {ticks}, or lengthen the moves out of {site}",
            )

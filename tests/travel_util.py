"""Travel tables for random models: closed under walks, as the loader requires."""

from __future__ import annotations


def walk_closed(
    table: dict[tuple[str, str], int], sites: list[str], far: int
) -> dict[tuple[str, str], int]:
    """Return `table` with each entry cut to the shortest walk between its two sites
    (a pair given no entry lasts `far`), so that no walk by other sites beats a move."""
    dist = {
        (a, b): 0 if a == b else table.get((a, b), table.get((b, a), far))
        for a in sites
        for b in sites
    }
    for k in sites:
        for a in sites:
            for b in sites:
                dist[(a, b)] = min(dist[(a, b)], dist[(a, k)] + dist[(k, b)])
    return {pair: dist[pair] for pair in table}

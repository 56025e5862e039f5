"""Travel tables for random models: closed under walks, as the loader requires."""

from __future__ import annotations

from rplanes.model import shortest_walks


def walk_closed(
    table: dict[tuple[str, str], int], sites: list[str], far: int
) -> dict[tuple[str, str], int]:
    """Return `table` with each entry cut to the shortest walk between its two sites
    (a pair given no entry lasts `far`), so that no walk by other sites beats a move."""
    dist, _ = shortest_walks(sites, lambda a, b: table.get((a, b), table.get((b, a), far)))
    return {pair: dist[pair] for pair in table}

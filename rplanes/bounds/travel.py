"""The travel no plan avoids, on models whose moves last by site (R11).

The other parts of the bound read every move as the shortest any move may last
(`rplanes.bounds.graph.number_jobs`). Here the places keep their sites: the
*distance* between two places is the shortest walk of moves between them
(`SiteMap`), and three things must cover it whatever the plan:

- an arm, from where it starts to its first job (and by the rack when it
  needs another tool);
- a carried part, from its take to its put (with or without a hand-over);
- a tool of one copy that every allowed arm needs, from one of its jobs to
  the next.

`travel_bounds` raises the heads and tails by these lags and returns the
largest of the critical path, each such tool's tour through its places, each
arm's own jobs with its tour through them, the arms' work with the carried
travel and the arrivals, and who does a chain's jobs. Every term is a lower
bound (docs/bounds.md, "Travel between sites", parts 11-15).
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from dataclasses import dataclass

from clingo import Symbol

from rplanes.bounds.graph import JobGraph
from rplanes.ground.tasks import Job, TaskGraph
from rplanes.model import StartState, shortest_walks

_PLAIN = "\x00plain"  # every site that no `travel` entry names: all alike


class SiteMap:
    """The least ticks of moves between two places, over the sites of the task.

    A move lasts by the sites of its ends (`TaskGraph.move_length`), and a walk
    may stop at any place of the model on the way, so the distance between sites
    is the shortest path over those lengths (the `travel` table need not obey the
    triangle inequality). Between two places of one site it is a move, or a way
    out and back if that is shorter; at one place nothing.

    A site that no `travel` entry names (a *plain* site) is the travel ticks from
    every other site, so a walk from or to it lasts at least those: the shortest
    paths are taken over the named sites and one vertex that stands for all plain
    ones (if the model has any), which keeps the search small when every place is
    a site of its own.
    """

    def __init__(self, task: TaskGraph, places: Iterable[str]) -> None:
        self.task = task
        self.site = {p: task.sites.get(p, p) for p in {*places, *task.places}}
        named = {s for pair in task.gaps for s in pair}
        plain = {s for s in [*self.site.values(), *task.sites.values()] if s not in named}
        # without every place of the model, any other place may be a plain site
        self.plains = len(plain) if task.places else len(plain) + 2
        self.travel = task.move_ticks if task.travel_ticks is None else task.travel_ticks
        vertices = sorted(named | ({_PLAIN} if self.plains else set()))
        dist, _ = shortest_walks(vertices, self._step)
        self.dist = dist
        self.vertices = vertices
        self.named = named
        self.farthest = max([task.move_ticks, self.travel, *dist.values()])  # no walk is longer
        crowded: dict[str, int] = {}
        for place in {*self.site, *task.sites}:
            site = self.site_of(place)
            crowded[site] = crowded.get(site, 0) + 1
        self.crowded = {site for site, n in crowded.items() if n > 1}  # two places or more
        self._entry: dict[str, int] = {}
        self._loop: dict[str, int] = {}

    def _step(self, a: str, b: str) -> int:
        """Return the ticks of one move from vertex `a` to another vertex `b`."""
        found = self.task.gaps.get((a, b))
        return self.travel if found is None else found

    def _vertex(self, site: str) -> str:
        return site if site in self.named else _PLAIN

    def _sites(self, a: str, b: str) -> int:
        """Return the shortest walk from site `a` to another site `b`."""
        va, vb = self._vertex(a), self._vertex(b)
        if va == vb:  # two plain sites
            return self.travel
        return self.dist[(va, vb)]

    def _others(self, site: str) -> list[str]:
        """Return the vertices a walk out of `site` may reach: the named sites but it,
        and the plain stand-in if some plain site other than it exists."""
        mine = self._vertex(site)
        out = [v for v in self.vertices if v not in (mine, _PLAIN)]
        if self.plains > (1 if mine == _PLAIN else 0):
            out.append(_PLAIN)
        return out

    def loop(self, site: str) -> int:
        """Return the shortest walk out of `site` and back (the move ticks if none)."""
        if site not in self._loop:
            walks = [self._to(site, v) + self._from(v, site) for v in self._others(site)]
            self._loop[site] = min(walks, default=self.task.move_ticks)
        return self._loop[site]

    def _to(self, site: str, vertex: str) -> int:
        mine = self._vertex(site)
        return self.travel if mine == vertex == _PLAIN else self.dist[(mine, vertex)]

    def _from(self, vertex: str, site: str) -> int:
        mine = self._vertex(site)
        return self.travel if mine == vertex == _PLAIN else self.dist[(vertex, mine)]

    def between(self, origin: str, place: str) -> int:
        """Return the least ticks of moves that take an arm from `origin` to `place`."""
        if origin == place:
            return 0
        a, b = self.site_of(origin), self.site_of(place)
        if a == b:
            return min(self.task.move_ticks, self.loop(a))
        return self._sites(a, b)

    def entry(self, site: str) -> int:
        """Return the fewest ticks of a walk into `site` from any other (the move ticks
        if there is no other: then no walk comes in)."""
        if site not in self._entry:
            walks = [self._from(v, site) for v in self._others(site)]
            self._entry[site] = min(walks, default=self.task.move_ticks)
        return self._entry[site]

    def arrival(self, place: str) -> int:
        """Return the fewest ticks of a walk into `place` from any other place."""
        site = self.site_of(place)
        if site in self.crowded:
            return min(self.entry(site), self.task.move_ticks, self.loop(site))
        return self.entry(site)

    def site_of(self, place: str) -> str:
        """Return the site of `place`."""
        return self.site.get(place, self.task.sites.get(place, place))


def travel_varies(task: TaskGraph) -> bool:
    """Return whether some move may last other than the move ticks (else nothing here
    adds to the other parts of the bound)."""
    move = task.move_ticks
    if task.travel_ticks is not None and task.travel_ticks != move:
        return True
    return any(ticks != move for ticks in task.gaps.values())


@dataclass(frozen=True)
class TravelBounds:
    """Heads and tails raised by the travel no plan avoids, and a makespan bound."""

    earliest: dict[int, int]
    tail: dict[int, int]
    lower: int


def travel_bounds(
    task: TaskGraph,
    graph: JobGraph,
    names: Sequence[Symbol],
    order: list[int],
    start: StartState,
    earliest: dict[int, int],
    tail: dict[int, int],
    serial: bool,
) -> TravelBounds:
    """Return `earliest` and `tail` raised by the travel lags, and the largest
    makespan bound of the travel terms.

    `graph` is the numbered job graph the other parts read (`names[n]` the job
    of number `n`), `order` a topological order of it, `earliest` and `tail`
    valid heads and tails of it.
    """
    jobs = graph.jobs
    places = {job.place for job in jobs.values()} | set(start.arm_place.values()) | {graph.rack}
    sites = SiteMap(task, places)
    number = {name: n for n, name in enumerate(names)}
    carry = {number[t]: number[p] for t, p in task.carry.items() if t in number and p in number}
    lag = {(t, p): sites.between(jobs[t].place, jobs[p].place) for t, p in carry.items()}
    tool_of = _one_tool(graph, task)
    heads = _heads(graph, order, start, sites, earliest, lag, tool_of)
    tails = _tails(graph, order, sites, tail, lag, tool_of)
    critical = max((heads[j] + tails[j] for j in jobs), default=0)
    walks = _tool_walks(graph, order, sites, tool_of)
    tours = max(
        (_tool_tour(graph, sites, heads, tails, js, walks[t]) for t, js in _by_tool(tool_of)),
        default=0,
    )
    own = _own_tours(graph, sites, start)
    served = max(
        (
            _served_chain(graph, sites, start, chain, heads, tails, lag)
            for chain in _chains_of(graph, heads, tails)
        ),
        default=0,
    )
    k = 1 if serial else max(1, len({a for job in jobs.values() for a in job.ranks}))
    work = _arms_work(graph, sites, start, carry, lag, _forced(task, start), k)
    return TravelBounds(heads, tails, max(critical, tours, own, work, served))


def _one_tool(graph: JobGraph, task: TaskGraph) -> dict[int, str]:
    """Return the tool of each job that every allowed arm needs for it, if it is a
    tool of one copy: that one object is at the job's place while the job runs."""
    out: dict[int, str] = {}
    for j, job in graph.jobs.items():
        tools = {job.tools.get(a) for a in job.ranks}
        if len(tools) != 1:
            continue
        tool = tools.pop()
        if tool is not None and tool not in task.copies and "\x00" not in tool:
            out[j] = tool
    return out


def _forced(task: TaskGraph, start: StartState) -> list[str]:
    """Return the tools some job needs whichever allowed arm does it and no arm holds
    at the start (a copy of it counts): someone acquires each at the rack. The task's
    own tool names, not the bounds' copy per arm (`relaxed_job`)."""
    held = {t.split("\x00")[0] for t in start.arm_tool.values() if t is not None}
    needed = set()
    for job in task.jobs.values():
        tools = {job.tools.get(a) for a in job.ranks}
        if len(tools) == 1 and None not in tools:
            needed |= {t for t in tools if t is not None}
    return sorted(needed - held)


def _by_tool(tool_of: dict[int, str]) -> list[tuple[str, list[int]]]:
    grouped: dict[str, list[int]] = {}
    for j, tool in tool_of.items():
        grouped.setdefault(tool, []).append(j)
    return sorted(grouped.items())


def _setup(
    job_place: str,
    tools: dict[str, str],
    ranks: Iterable[str],
    graph: JobGraph,
    start: StartState,
    sites: SiteMap,
) -> int:
    """Return the fewest ticks any allowed arm needs to reach `job_place` with its tool:
    straight there if it holds it, else by the rack, giving back what it holds."""
    best: int | None = None
    for arm in ranks:
        place, held = start.arm_place[arm], start.arm_tool[arm]
        if held == tools.get(arm):
            ticks = sites.between(place, job_place)
        else:
            ticks = sites.between(place, graph.rack) + graph.acquire_ticks
            ticks += graph.release_ticks if held is not None else 0
            ticks += sites.between(graph.rack, job_place)
        best = ticks if best is None else min(best, ticks)
    return best or 0


def _heads(
    graph: JobGraph,
    order: list[int],
    start: StartState,
    sites: SiteMap,
    earliest: dict[int, int],
    lag: dict[tuple[int, int], int],
    tool_of: dict[int, str],
) -> dict[int, int]:
    """Return each job's earliest start, in topological order: no earlier than given,
    than an arm can get there, than each predecessor's end (plus the carried part's
    travel from its take), and than the end of every job above it with the same tool
    plus that tool's travel."""
    jobs, preds = graph.jobs, graph.preds()
    heads: dict[int, int] = {}
    seen: dict[int, dict[tuple[str, str], int]] = {}  # (tool, place) -> latest end above
    after = graph.succs()
    readers = {j: len(after.get(j, [])) for j in jobs}
    for j in order:
        job = jobs[j]
        e = max(earliest[j], _setup(job.place, job.tools, job.ranks, graph, start, sites))
        for p in preds.get(j, []):
            e = max(e, heads[p] + jobs[p].duration + lag.get((p, j), 0))
        merged = _merged(preds.get(j, []), seen, readers, sites.farthest)
        tool = tool_of.get(j)
        if tool is not None:
            for (t, place), end in merged.items():
                if t == tool:
                    e = max(e, end + sites.between(place, job.place))
            key = (tool, job.place)
            merged[key] = max(merged.get(key, -1), e + job.duration)
        heads[j] = e
        if readers[j]:
            seen[j] = merged
    return heads


def _tails(
    graph: JobGraph,
    order: list[int],
    sites: SiteMap,
    tail: dict[int, int],
    lag: dict[tuple[int, int], int],
    tool_of: dict[int, str],
) -> dict[int, int]:
    """Return each job's tail, the mirror of `_heads` (no arm need end anywhere)."""
    jobs, succs = graph.jobs, graph.succs()
    tails: dict[int, int] = {}
    seen: dict[int, dict[tuple[str, str], int]] = {}  # (tool, place) -> longest tail below
    before = graph.preds()
    readers = {j: len(before.get(j, [])) for j in jobs}
    for j in reversed(order):
        job = jobs[j]
        rest = 0
        for s in succs.get(j, []):
            rest = max(rest, lag.get((j, s), 0) + tails[s])
        merged = _merged(succs.get(j, []), seen, readers, sites.farthest)
        tool = tool_of.get(j)
        if tool is not None:
            for (t, place), value in merged.items():
                if t == tool:
                    rest = max(rest, sites.between(job.place, place) + value)
        tails[j] = max(tail[j], job.duration + rest)
        if tool is not None:
            key = (tool, job.place)
            merged[key] = max(merged.get(key, -1), tails[j])
        if readers[j]:
            seen[j] = merged
    return tails


def _merged(
    sources: list[int],
    seen: dict[int, dict[tuple[str, str], int]],
    readers: dict[int, int],
    farthest: int,
) -> dict[tuple[str, str], int]:
    """Return the largest value per key over the `seen` tables of `sources`, and let go
    of each table its last reader has read (on big tasks they would fill the memory).

    An entry whose value is `farthest` (no distance is more) or more below its
    tool's largest can never bind: it is left out."""
    merged: dict[tuple[str, str], int] = {}
    for n in sources:
        for key, value in seen[n].items():
            if value > merged.get(key, -1):
                merged[key] = value
        readers[n] -= 1
        if readers[n] == 0:
            del seen[n]
    if len(sources) > 1:
        top: dict[str, int] = {}
        for (tool, _), value in merged.items():
            top[tool] = max(top.get(tool, value), value)
        merged = {k: v for k, v in merged.items() if v + farthest > top[k[0]]}
    return merged


def _spanning(sites: SiteMap, places: list[str], root: dict[str, int] | None = None) -> int:
    """Return the weight of a minimum spanning tree of `places` under the distance
    (with `root`: of the places and one more vertex, that far from each)."""
    if not places:
        return 0
    best = dict(root) if root is not None else {places[0]: 0}
    if root is None:
        best.update({p: sites.between(places[0], p) for p in places[1:]})
        left = set(places[1:])
    else:
        left = set(places)
    total = 0
    while left:
        p = min(left, key=lambda x: (best[x], x))
        total += best[p]
        left.discard(p)
        for q in left:
            d = sites.between(p, q)
            if d < best[q]:
                best[q] = d
    return total


def _tool_tour(
    graph: JobGraph,
    sites: SiteMap,
    heads: dict[int, int],
    tails: dict[int, int],
    js: list[int],
    chain: int,
) -> int:
    """Return a makespan no plan beats by one tool's jobs: they run one at a time (one
    object, held by one arm), the first no earlier than the least head, and between
    them the tool walks through all their places; after the last, the least tail
    beyond a job's end. The walk is at least a spanning tree of their places, and at
    least the longest walk along a chain of them (`_tool_walks`)."""
    jobs = graph.jobs
    first = min(heads[j] for j in js)
    after = min(tails[j] - jobs[j].duration for j in js)
    places = sorted({jobs[j].place for j in js})
    walk = max(_spanning(sites, places), chain)
    return first + sum(jobs[j].duration for j in js) + walk + after


def _tool_walks(
    graph: JobGraph, order: list[int], sites: SiteMap, tool_of: dict[int, str]
) -> dict[str, int]:
    """Return, per tool, the longest walk along a chain of its jobs, each above the
    next: the tool visits them in that order, so it walks at least that far."""
    preds = graph.preds()
    longest: dict[str, int] = {}
    seen: dict[int, dict[tuple[str, str], int]] = {}  # (tool, place) -> longest walk to it
    after = graph.succs()
    readers = {j: len(after.get(j, [])) for j in graph.jobs}
    for j in order:
        merged = _merged(preds.get(j, []), seen, readers, sites.farthest)
        tool = tool_of.get(j)
        if tool is not None:
            place = graph.jobs[j].place
            walk = max(
                (w + sites.between(q, place) for (t, q), w in merged.items() if t == tool),
                default=0,
            )
            merged[(tool, place)] = max(merged.get((tool, place), -1), walk)
            longest[tool] = max(longest.get(tool, 0), walk)
        if readers[j]:
            seen[j] = merged
    return longest


CHAINS = 32  # the chains whose arms are followed (`_served_chain`): the likeliest to bind
CHAIN_JOBS = 400  # a longer chain is left out (its states grow with its square)


def _chains_of(graph: JobGraph, heads: dict[int, int], tails: dict[int, int]) -> list[list[int]]:
    """Return up to CHAINS precedence chains: from each of the jobs of the longest
    head and tail, back along the predecessor that ends last."""
    jobs, preds = graph.jobs, graph.preds()
    ends = sorted(jobs, key=lambda j: (-(heads[j] + tails[j]), j))[:CHAINS]
    chains = []
    for end in ends:
        chain = [end]
        while preds.get(chain[-1]) and len(chain) <= CHAIN_JOBS:
            chain.append(max(preds[chain[-1]], key=lambda p: (heads[p] + jobs[p].duration, -p)))
        if len(chain) <= CHAIN_JOBS:
            chains.append(chain[::-1])
    return chains


def _change_walk(sites: SiteMap, graph: JobGraph, arm: str, a: Job, b: Job) -> int:
    """Return the fewest ticks `arm` needs from the end of job `a` to the start of job
    `b`: a walk, by the rack for a tool change if they need different tools."""
    if a.tools.get(arm) == b.tools.get(arm):
        return sites.between(a.place, b.place)
    change = graph.release_ticks + graph.acquire_ticks
    return sites.between(a.place, graph.rack) + change + sites.between(graph.rack, b.place)


def _served_chain(
    graph: JobGraph,
    sites: SiteMap,
    start: StartState,
    chain: list[int],
    heads: dict[int, int],
    tails: dict[int, int],
    lag: dict[tuple[int, int], int],
) -> int:
    """Return a makespan no plan beats by who does a chain's jobs (one or two arms).

    A state after job i of the chain is the arm `s` that did it and the job `k`
    the other arm did last in the chain (-1: none); its value is the least start
    of job i under it. The next job starts after job i ends (and its carried
    travel), no earlier than its head, and: done by `s`, after `s`'s walk from
    job i (`_change_walk`); done by the other arm, after that arm's walk from job
    k, from the least start of k done by it (or from its start state).
    """
    arms = sorted({a for j in chain for a in graph.jobs[j].ranks})
    if not chain or len(arms) > 2 or len({a for job in graph.jobs.values() for a in job.ranks}) > 2:
        return 0
    jobs = graph.jobs
    first = jobs[chain[0]]
    states = {
        (arm, -1): max(
            heads[chain[0]], _setup(first.place, first.tools, [arm], graph, start, sites)
        )
        for arm in first.ranks
    }
    least: list[dict[str, int]] = []  # per chain job, the least start done by each arm
    for i in range(len(chain)):
        done: dict[str, int] = {}
        for (arm, _), value in states.items():
            done[arm] = min(done.get(arm, value), value)
        least.append(done)
        if i + 1 == len(chain):
            break
        a, b = jobs[chain[i]], jobs[chain[i + 1]]
        after = heads[chain[i + 1]]
        nxt: dict[tuple[str, int], int] = {}
        for (arm, k), value in states.items():
            ended = value + a.duration + lag.get((chain[i], chain[i + 1]), 0)
            if arm in b.ranks:
                w = max(after, ended, value + a.duration + _change_walk(sites, graph, arm, a, b))
                nxt[(arm, k)] = min(nxt.get((arm, k), w), w)
            for other in (o for o in arms if o != arm and o in b.ranks):
                if k < 0:
                    ready = _setup(b.place, b.tools, [other], graph, start, sites)
                elif other in least[k]:
                    last = jobs[chain[k]]
                    ready = least[k][other] + last.duration
                    ready += _change_walk(sites, graph, other, last, b)
                else:
                    continue
                w = max(after, ended, ready)
                nxt[(other, i)] = min(nxt.get((other, i), w), w)
        states = nxt
        if not states:
            return 0
    return min(states.values()) + tails[chain[-1]]


def _own_tours(graph: JobGraph, sites: SiteMap, start: StartState) -> int:
    """Return a makespan no plan beats by one arm's own jobs (that no other arm may do):
    their durations and the walk from the arm's start through all their places."""
    mine: dict[str, list[int]] = {}
    for j, job in graph.jobs.items():
        if len(job.ranks) == 1:
            mine.setdefault(next(iter(job.ranks)), []).append(j)
    best = 0
    for arm, js in mine.items():
        places = sorted({graph.jobs[j].place for j in js})
        here = start.arm_place[arm]
        walk = _spanning(sites, places, {p: sites.between(here, p) for p in places})
        best = max(best, sum(graph.jobs[j].duration for j in js) + walk)
    return best


def _arms_work(
    graph: JobGraph,
    sites: SiteMap,
    start: StartState,
    carry: dict[int, int],
    lag: dict[tuple[int, int], int],
    forced: list[str],
    k: int,
) -> int:
    """Return the makespan bound of the arms' work: every duration, the tool changes
    no plan avoids, and the larger of the carried parts' travel, the arms' walk
    through every place of a job, and the arrivals into places and sites
    (`_arrivals`), shared by the arms."""
    jobs = graph.jobs
    places = sorted({job.place for job in jobs.values()})
    homes = set(start.arm_place.values())
    root = {p: min(sites.between(h, p) for h in homes) for p in places} if homes else None
    walk = _spanning(sites, places, root)
    empty_handed = None in start.arm_tool.values()
    each = graph.acquire_ticks + (0 if empty_handed else graph.release_ticks)
    total = sum(job.duration for job in jobs.values()) + each * len(forced)
    moves = max(sum(lag.values()), walk, _arrivals(graph, sites, start, carry, bool(forced)))
    return -(-(total + moves) // k)


def _arrivals(
    graph: JobGraph, sites: SiteMap, start: StartState, carry: dict[int, int], tools: bool
) -> int:
    """Return the least move ticks of the arrivals every plan makes into places and sites.

    An arrival into a place (a site) is an arm's move from the place (the site) of
    its last primitive into that of its next one. A place needs one per part
    carried in from another place, and one more if a job there must end before
    each of those puts starts, or if it has no such put, but where an arm starts
    (then the carried ones only); the tool rack one if a tool must be taken and
    no arm starts there. A site likewise, for parts carried in from another site.
    Each arrival into a place lasts at least the shortest move into it; each into
    a site the shortest travel into it, the rest beyond what its place counts.
    """
    jobs = graph.jobs
    below = _below_masks(graph)
    homes = set(start.arm_place.values())
    home_sites = {sites.site_of(h) for h in homes}
    at: dict[str, list[int]] = {}
    for j, job in jobs.items():
        at.setdefault(job.place, []).append(j)
    if tools and graph.rack not in at and graph.rack not in homes:
        at[graph.rack] = []
    by_site: dict[str, list[int]] = {}
    for place, js in at.items():
        by_site.setdefault(sites.site_of(place), []).extend(js)
    into = {s: sites.entry(s) for s in by_site}
    shortest = {p: sites.arrival(p) for p in at}
    total = 0
    for place, js in at.items():
        if not js:  # the tool rack, for a tool change
            total += shortest[place]
            continue
        puts = [p for t, p in carry.items() if jobs[p].place == place and jobs[t].place != place]
        total += shortest[place] * _needed(js, puts, below, place in homes)
    for site, js in by_site.items():
        extra = into[site] - max(shortest[p] for p in at if sites.site_of(p) == site)
        if extra <= 0 or not js:
            continue
        puts = [
            p
            for t, p in carry.items()
            if sites.site_of(jobs[p].place) == site and sites.site_of(jobs[t].place) != site
        ]
        total += extra * _needed(js, puts, below, site in home_sites)
    return total


def _needed(js: list[int], puts: list[int], below: dict[int, int], home: bool) -> int:
    """Return the arrivals a place (site) with jobs `js`, `puts` of them carried in,
    needs: one per such put, and one more unless an arm starts there, when some
    other job there must end before every such put starts (or none is carried in)."""
    if home:
        return len(puts)
    need = 0
    for p in puts:
        need |= 1 << p
    alone = any((below[j] & need) == need for j in js if j not in puts)
    return max(1, len(puts) + int(alone))


def _below_masks(graph: JobGraph) -> dict[int, int]:
    """Return the jobs below each job (transitively), as bits by job number."""
    succs = graph.succs()
    preds = graph.preds()
    left = {j: len(succs.get(j, [])) for j in graph.jobs}
    ready = [j for j, n in left.items() if n == 0]
    below: dict[int, int] = {}
    while ready:
        j = ready.pop()
        mask = 0
        for s in succs.get(j, []):
            mask |= below[s] | (1 << s)
        below[j] = mask
        for p in preds.get(j, []):
            left[p] -= 1
            if left[p] == 0:
                ready.append(p)
    return below

"""Stage 3, bounds: a lower bound on the makespan and each job's earliest start and tail.

`compute` combines the parts: `graph` (jobs as bit sets), `edges` and `changes`
(idle time between jobs), `moves` (moves no plan saves), `tools` (tool changes).
`shaving` narrows the windows under a proposed makespan by propagation, and
`destructive` bisects on it for a bound and narrows the windows for a search.
"""

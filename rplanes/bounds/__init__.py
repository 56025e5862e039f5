"""Stage 3, bounds: a lower bound on the makespan and each job's earliest start and tail.

`compute` combines the parts: `graph` (jobs as bit sets), `moves` (moves no plan
saves), `tools` (a tool's jobs one after another), `changes` (tool changes or
waits in a tool's windows) and `edges` (idle arms at the start and the end of a
plan). `shaving` narrows the windows under a proposed makespan by propagation,
`arms` splits that on which arm does what, and `destructive` bisects on it for a
bound and narrows the windows for a search.
"""

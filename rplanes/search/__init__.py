"""Stage 5, the search: the time-stepped encodings solved for the least makespan.

`strategy` decides how a task is searched (a pure function to a `Strategy`),
`task` holds what one solve works on (built once, never changed), `solve`
runs a task end to end by that strategy, `session` owns the clingo
control, `formulations` the ways to search the horizon, `lns` and `banded` the
large-neighbourhood searches, `options` the knobs a caller sets, `deadline` a
deadline's bound and what the shortest plan takes, `optional` the choice of
optional goals.
"""

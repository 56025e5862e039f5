"""Stage 6, decode: an answer's job starts turned into plan steps.

`replay` replays each arm's starts, putting in the moves and tool changes;
`steps` prints each primitive as the seed's Figure 9 does.
"""

"""Stage 2, the facts and the task graph: a model and its goals as ASP facts, and their jobs.

`facts` writes the facts, `encodings` names the `.lp` files of `asp/` by role,
`tasks` grounds the task encodings once and reads back the jobs and their precedences.
"""

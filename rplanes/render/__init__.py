"""Stage 7, output: the plan as text (`text`) and as a Gantt chart (`gantt`).

Also the comes-before graph (`graph`); `pictures` holds what the two drawings share.
"""

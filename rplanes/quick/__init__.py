"""Stage 4, a quick plan: the greedy serial plan and the two-arm list schedule with its search.

Their makespan is the upper bound the search starts from and the answer when time runs out.
"""

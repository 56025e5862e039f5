"""Why a task has no plan: the model's statements as assumptions, the smallest conflicting set.

`conflicts` finds the cores, `relaxed` reads a model that breaks the rules, `words` says it.
"""

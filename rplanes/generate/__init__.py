"""A tool, not a stage: invents satellite models of any size for tests and benchmarks.

`satellite` writes the YAML of a generated model (`rplanes generate`) and loads it
through the loading stage like any file; `styles` holds the named variants
(`--style`) and their tools and durations; `real` adds the features of real jobs
(sites and travel, tool copies, a tool per action, hand-over) or writes their
workaround.
"""

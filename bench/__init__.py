"""The benchmark scripts, a package so that they share code and tests import it.

Run each from the repository root as a module, e.g. `python -m bench.scale`;
`python bench/run.py` and the other scripts that import no neighbour run by
path too.
"""

"""Stage 7, the independent plan checker: a simulation of the world that judges rules R1-R10.

It derives the jobs itself and shares nothing with the encodings or the search.
"""

from rplanes.check.checker import Violation, check_plan, format_violations

__all__ = ["Violation", "check_plan", "format_violations"]

"""Replanning from a mid-plan state: the state at a tick, faults, and the continuation."""

from rplanes.replan.core import replan
from rplanes.replan.state import Cut, cut_plan, state_at

__all__ = ["Cut", "cut_plan", "replan", "state_at"]

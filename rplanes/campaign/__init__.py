"""The fault campaign: every single fault at every tick of a plan, replanned and checked."""

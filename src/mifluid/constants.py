"""Codes and names shared by the engine, the file format and the analysis (imports nothing).

Motion codes of a mass (the ``motion`` variable of a result): FREE (Newton's law), FIXED,
DRIVEN (follows a path); DORMANT exists only inside the engine (a source's reserve not yet
emitted, or a removed mass) and is never stored.
"""

FREE, FIXED, DRIVEN, DORMANT = 0, 1, 2, 3
MOTIONS = ("free", "fixed", "driven")          # stored flag meanings, by code
MOTION_CODES = {name: code for code, name in enumerate(MOTIONS)}

# Where the free masses' momentum comes from (the ``exchange`` coordinate, in this order).
EXCHANGES = ("held", "gravity", "sources", "outflow", "forcing")

AXES = "xyz"

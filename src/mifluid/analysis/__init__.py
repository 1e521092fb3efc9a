"""The analysis layer: gridded fields, vortices, shared signals, the phenomenon criteria and the
viscosity of a stored run. It reads results through :mod:`mifluid.io` and never loads the engine."""

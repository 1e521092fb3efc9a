"""The engine: the model's arrays, neighbour lists, numba kernels, stability, motions of
driven groups, sources and the simulation loop (the only layer that loads numba)."""

from .simulation import BlowUp, Simulation, UnstableScene

__all__ = ["BlowUp", "Simulation", "UnstableScene"]

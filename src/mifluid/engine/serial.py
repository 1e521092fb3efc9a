"""Array helpers compiled without ``parallel=True``, for the parallel kernels.

numba turns ``np.zeros``, ``np.full``, an array assignment and a reduction (``a.max()``)
inside a ``parallel=True`` function into parallel loops of their own: each launches the
threads, however small the array. The street's step had about fifteen of them beside its
eight real parallel loops, and its forcing ran no faster on two threads than on one. Called
from a parallel kernel, these helpers stay serial loops.
"""

import numpy as np

from ..jit import cached


@cached()
def zeros(n):
    """A float64 array of ``n`` zeros."""
    return np.zeros(n)


@cached()
def zeros2(rows, columns):
    """A (rows, columns) float64 array of zeros."""
    return np.zeros((rows, columns))


@cached()
def int_zeros(n):
    """An int64 array of ``n`` zeros."""
    return np.zeros(n, np.int64)


@cached()
def filled2(rows, columns, value):
    """A (rows, columns) float64 array of ``value``."""
    return np.full((rows, columns), value)


@cached()
def largest(values):
    """``values.max()`` (a non-empty array)."""
    return values.max()


@cached()
def fill(values, value):
    """values[:] = value (a 1D array)."""
    for k in range(values.size):
        values[k] = value


@cached()
def fill_from(values, start, value):
    """values[start:] = value (a 1D array)."""
    for k in range(start, values.size):
        values[k] = value


@cached()
def copied(values):
    """A copy of ``values`` (a 1D array)."""
    return values.copy()

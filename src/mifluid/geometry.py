"""The box: its corners, periodic axes, the nearest periodic image and wrapping into it.

One owner for the domain's geometry. The engine compiles :func:`minimum_image` and
:func:`into_box` with numba (they are written for scalars and numpy arrays alike); the
result files store a box as the attributes ``box_lower``, ``box_upper`` (m) and
``box_periodic`` (0/1), read and written here.
"""

from dataclasses import dataclass

import numpy as np


@dataclass
class Box:
    """The domain: ``lower``/``upper`` corners (m) and periodic flags per axis."""
    lower: np.ndarray
    upper: np.ndarray
    periodic: np.ndarray

    @property
    def length(self):
        return self.upper - self.lower

    @property
    def wrap(self):
        """Period per axis (m), 0 on open axes."""
        return np.where(self.periodic, self.length, 0.0)

    @property
    def inv_wrap(self):
        return np.where(self.periodic, 1.0 / self.length, 0.0)

    @property
    def plane(self):
        """The box's x-y plane (its first two axes)."""
        return Box(self.lower[:2], self.upper[:2], self.periodic[:2])

    def attributes(self):
        """The box as result-file attributes."""
        return {"box_lower": self.lower, "box_upper": self.upper,
                "box_periodic": self.periodic.astype(np.int8)}

    @classmethod
    def from_attributes(cls, attrs):
        """The box stored in a result's attributes (``ds.attrs``)."""
        return cls(np.asarray(attrs["box_lower"], float), np.asarray(attrs["box_upper"], float),
                   np.asarray(attrs["box_periodic"], bool))


def minimum_image(d, wrap, inv_wrap):
    """Nearest periodic image of a separation: d − L rint(d / L) (m); identity where L = 0.

    ``inv_wrap`` is 1/L (0 on open axes)."""
    return d - wrap * np.rint(d * inv_wrap)


def nearest_image(d, period):
    """Separation ``d`` (m) wrapped into [−L/2, L/2] for one period L (unchanged if L is 0)."""
    return minimum_image(d, period, 1.0 / period) if period > 0 else d


def into_box(x, wrap, lower, upper):
    """Coordinate x wrapped back into [lower, upper) on a periodic axis (wrap > 0); a mass moves
    less than one period per step, so one shift is enough (scalars, for the kernels)."""
    if wrap != 0.0:
        if x < lower:
            return x + wrap
        if x >= upper:
            return x - wrap
    return x


def wrap_positions(positions, box):
    """Positions (N, D) m moved into the box along periodic axes."""
    wrapped = positions.copy()
    for a in np.flatnonzero(box.periodic):
        wrapped[:, a] = box.lower[a] + np.mod(wrapped[:, a] - box.lower[a], box.length[a])
    return wrapped

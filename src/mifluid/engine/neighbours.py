"""Neighbour search: cell lists, Verlet lists with a skin, and the all-pairs reference.

Cells are at least the search radius wide, so a mass's neighbours are in the 3^D
cells around its own; the list build is parallel over masses and gathers into the
mass it owns (no races). ``all_pairs_within`` is the O(N²) reference the tests
compare against.
"""

import functools
import math

import numpy as np

from .. import geometry
from ..jit import cached, numba
from .kernels import minimum_image


@cached()
def cell_coordinate(x, lower, width, count, periodic):
    """Cell index of a coordinate on one axis; wrapped if periodic, clamped if open."""
    c = int(math.floor((x - lower) / width))
    if periodic:
        c %= count
    elif c < 0:
        c = 0
    elif c >= count:
        c = count - 1
    return c


@cached()
def bin_into_cells(X, active, lower, width, counts, periodic):
    """Counting sort of the active masses into cells: (cell_of, cell_start, members).

    ``members[cell_start[c]:cell_start[c + 1]]`` are the masses of cell ``c``
    in increasing index order; cells are numbered ``(cz * ny + cy) * nx + cx``;
    inactive masses are in no cell (``cell_of`` −1).
    """
    n, dim = X.shape
    ncell = 1
    for a in range(dim):
        ncell *= counts[a]
    cell_of = np.full(n, -1, np.int64)
    cell_start = np.zeros(ncell + 1, np.int64)
    for i in range(n):
        if not active[i]:
            continue
        c = 0
        for a in range(dim - 1, -1, -1):
            c = c * counts[a] + cell_coordinate(X[i, a], lower[a], width[a], counts[a], periodic[a])
        cell_of[i] = c
        cell_start[c + 1] += 1
    for c in range(ncell):
        cell_start[c + 1] += cell_start[c]
    fill = cell_start[:-1].copy()
    members = np.empty(cell_start[ncell], np.int64)
    for i in range(n):
        if cell_of[i] < 0:
            continue
        members[fill[cell_of[i]]] = i
        fill[cell_of[i]] += 1
    return cell_of, cell_start, members


@cached()
def _offset_range(count, periodic):
    """First and last neighbouring cell offset on one axis, never visiting a cell twice."""
    if count >= 3 or not periodic:
        return -1, 1
    if count == 2:
        return 0, 1
    return 0, 0


def build_neighbour_list(X, active, lower, width, counts, periodic, wrap, inv_wrap, radius, nbr,
                         nnbr):
    """Fill ``nbr[i, :nnbr[i]]`` with every active j ≠ i closer than ``radius`` (cell lists);
    an inactive mass has no neighbours and is nobody's.

    Cells are at least ``radius`` wide, so the candidates are the 3^D cells
    around a mass's own. Returns the largest count. A row is complete only if
    its count is below ``nbr.shape[1]`` (the last slot is scratch for the
    branch-free append): the caller must rebuild with more capacity when the
    largest count reaches it.
    """
    kernel = _neighbour_kernel(X.shape[1])
    return kernel(X, active, lower, width, counts, periodic, wrap, inv_wrap, radius, nbr, nnbr)


@functools.lru_cache(maxsize=None)
def _neighbour_kernel(dim):
    @cached((dim,), parallel=True)
    def build(X, active, lower, width, counts, periodic, wrap, inv_wrap, radius, nbr, nnbr):
        n = X.shape[0]
        cell_of, cell_start, members = bin_into_cells(X, active, lower, width, counts, periodic)
        sorted_X = np.empty((members.size, 3))   # positions in cell order: contiguous candidates
        for m in range(members.size):
            for a in range(dim):
                sorted_X[m, a] = X[members[m], a]
        capacity = nbr.shape[1]
        r2max = radius * radius
        x0, x1 = _offset_range(counts[0], periodic[0])
        y0, y1 = _offset_range(counts[1], periodic[1]) if dim > 1 else (0, 0)
        z0, z1 = _offset_range(counts[2], periodic[2]) if dim > 2 else (0, 0)
        nx = counts[0]
        ny = counts[1] if dim > 1 else 1
        nz = counts[2] if dim > 2 else 1
        for i in numba.prange(n):
            c = cell_of[i]
            if c < 0:
                nnbr[i] = 0
                continue
            cx, cy, cz = c % nx, (c // nx) % ny, c // (nx * ny)
            xi = X[i, 0]
            yi = X[i, 1] if dim > 1 else 0.0
            zi = X[i, 2] if dim > 2 else 0.0
            found = 0
            for dz in range(z0, z1 + 1):
                z = _neighbour_cell(cz + dz, nz, periodic[2] if dim > 2 else False)
                if z < 0:
                    continue
                for dy in range(y0, y1 + 1):
                    y = _neighbour_cell(cy + dy, ny, periodic[1] if dim > 1 else False)
                    if y < 0:
                        continue
                    for dx in range(x0, x1 + 1):
                        x = _neighbour_cell(cx + dx, nx, periodic[0])
                        if x < 0:
                            continue
                        cell = (z * ny + y) * nx + x
                        for m in range(cell_start[cell], cell_start[cell + 1]):
                            d = minimum_image(xi - sorted_X[m, 0], wrap[0], inv_wrap[0])
                            r2 = d * d
                            if dim > 1:
                                d = minimum_image(yi - sorted_X[m, 1], wrap[1], inv_wrap[1])
                                r2 += d * d
                            if dim > 2:
                                d = minimum_image(zi - sorted_X[m, 2], wrap[2], inv_wrap[2])
                                r2 += d * d
                            j = members[m]
                            # branch-free append: the slot is overwritten unless the pair is kept
                            nbr[i, min(found, capacity - 1)] = j
                            found += (r2 < r2max) & (j != i)
            nnbr[i] = found
        return nnbr.max() if n > 0 else 0

    return build


@cached(inline="always")
def _neighbour_cell(c, count, periodic):
    """Cell index c on an axis of ``count`` cells: wrapped if periodic, −1 if outside."""
    if c < 0:
        return c + count if periodic else -1
    if c >= count:
        return c - count if periodic else -1
    return c


@cached()
def all_pairs_within(X, wrap, inv_wrap, radius):
    """Reference neighbour search: every pair i < j closer than ``radius`` (O(N²))."""
    n, dim = X.shape
    pairs = []
    for i in range(n):
        for j in range(i + 1, n):
            r2 = 0.0
            for a in range(dim):
                d = minimum_image(X[i, a] - X[j, a], wrap[a], inv_wrap[a])
                r2 += d * d
            if r2 < radius * radius:
                pairs.append((i, j))
    return pairs


def pairs_within(X, box, radius, active=None):
    """All pairs i < j of the (active) masses at ``X`` closer than ``radius`` (cell lists);
    returns i, j, r."""
    active = np.ones(len(X), bool) if active is None else active
    grid = CellGrid(box, X[active], radius)
    capacity = 16
    while True:
        nbr = np.empty((len(X), capacity), np.int32)
        nnbr = np.empty(len(X), np.int64)
        longest = grid.neighbours(X, active, radius, nbr, nnbr)
        if longest < capacity:                 # one spare slot (see build_neighbour_list)
            break
        capacity = longest + 1
    rows = np.repeat(np.arange(len(X)), nnbr)
    cols = nbr[np.arange(capacity)[None, :] < nnbr[:, None]]
    upper = rows < cols
    i, j = rows[upper], cols[upper]
    d = geometry.minimum_image(X[i] - X[j], box.wrap, box.inv_wrap)
    return i, j, np.sqrt(np.sum(d * d, axis=1))


class CellGrid:
    """Cells of at least ``radius`` per side over the box (open axes: extended to the masses
    ``X``, the active ones)."""

    def __init__(self, box, X, radius):
        self.box = box
        lower = np.where(box.periodic, box.lower, np.minimum(box.lower, X.min(axis=0, initial=0)))
        upper = np.where(box.periodic, box.upper, np.maximum(box.upper, X.max(axis=0, initial=0)))
        length = upper - lower
        self.lower = lower
        self.counts = np.clip(np.floor(length / max(radius, 1e-300)), 1, 2 ** 40).astype(np.int64)
        # cap the number of cells so that very small radii stay affordable
        while np.prod(self.counts.astype(float)) > 8 * max(len(X), 1) and np.any(self.counts > 1):
            self.counts = np.maximum(1, self.counts // 2)
        self.width = length / self.counts
        self.wrap, self.inv_wrap = box.wrap, box.inv_wrap

    def neighbours(self, X, active, radius, nbr, nnbr):
        """Verlet list of every active mass within ``radius`` (``active``: (N,) bool); returns
        the longest row."""
        return build_neighbour_list(X, active, self.lower, self.width, self.counts,
                                    self.box.periodic, self.wrap, self.inv_wrap, radius, nbr, nnbr)

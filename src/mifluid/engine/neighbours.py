"""Neighbour search: cell lists, Verlet lists with a skin, and the all-pairs reference.

Cells are at least the search radius wide, so a mass's neighbours are in the 3^D
cells around its own; the list build is parallel over cells: the candidates of a cell's
masses are gathered once per cell into contiguous scratch, and each mass writes only its
own rows (no races). Each pair is listed once, under the mass that owns it
(half lists, for Newton's third law). ``all_pairs_within`` is the O(N²) reference the
tests compare against.
"""

import functools
import math
from collections import namedtuple

import numpy as np

from .. import geometry
from ..jit import cached, numba
from . import serial

NeighbourList = namedtuple("NeighbourList",
                           "nbr nnbr nbulk vnbr nvnbr nvbulk order slab_start cell_at cells")
NeighbourList.__doc__ = ("Half Verlet lists (:func:`build_half_lists`) "
                         "over places in the slab order (unsigned: an index then needs no "
                         "wraparound test): place q is mass ``order[q]``, the "
                         "places of slab s are ``slab_start[s]:slab_start[s + 1]``; "
                         "``nbr[q, :nnbr[q]]`` the places within the elastic radius whose pair "
                         "place q owns, ``vnbr[q, :nvnbr[q]]`` those within the viscous radius; "
                         "the first ``nbulk[q]`` and ``nvbulk[q]`` of them are bulk pairs "
                         "(:class:`~mifluid.engine.kernels.Pairs`), the rest have a mass of "
                         "another group; ``cell_at[q]`` the cell of place q in the grid of "
                         "``cells`` cells per axis the lists were built on (:func:`still_listed`).")
minimum_image = cached(inline="always")(geometry.minimum_image)


@cached(inline="always")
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


@cached(parallel=True)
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
    cell_of = np.empty(n, np.int64)
    for i in numba.prange(n):                   # the cells in parallel, the sort in order
        c = -1
        if active[i]:
            c = 0
            for a in range(dim - 1, -1, -1):
                c = c * counts[a] + cell_coordinate(X[i, a], lower[a], width[a], counts[a],
                                                    periodic[a])
        cell_of[i] = c
    cell_start = serial.int_zeros(ncell + 1)   # (serial: see mifluid.engine.serial)
    for i in range(n):
        if cell_of[i] >= 0:
            cell_start[cell_of[i] + 1] += 1
    for c in range(ncell):
        cell_start[c + 1] += cell_start[c]
    fill = serial.copied(cell_start[:-1])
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


def build_half_lists(X, active, grid, radii, lists, minor):
    """Fill the half lists ``lists`` (:class:`~mifluid.engine.kernels.NeighbourList`) of the
    active masses at ``X``: the masses in slab order (``order``, ``slab_start``; within a
    slab, cell by cell), every pair closer than ``radii[0]`` once in ``nbr``/``nnbr``, every
    pair closer than ``radii[1]`` once in ``vnbr``/``nvnbr`` (a radius of 0: none), the
    bulk pairs only within ``radii[2]`` and ``radii[3]`` (their own thresholds). Rows and
    entries are places in the slab order, not mass indices: the q-th row is mass
    ``order[q]``'s, so that the force kernels read neighbouring masses from neighbouring
    memory (a cell's masses are consecutive). An inactive mass has no place.

    Each row lists its bulk pairs first (``nbulk``, ``nvbulk`` of them): those of two masses
    that are not ``minor`` (the masses of the most numerous class of the pair table), whose
    parameters the force kernels read once; then the pairs with a minor mass (an obstacle's,
    a wall's), which look theirs up per pair.

    A pair is listed under its *owner*: the mass of lower index within one slab, else the
    mass whose slab comes first along the slab axis (``grid.slab_axis``; across a periodic
    boundary the last slab comes before the first). Forces summed pair by pair then write
    only into a slab and the next one, so the even slabs, and then the odd ones, can be
    summed in parallel without races, in an order that does not depend on the thread count
    (:func:`~mifluid.engine.kernels.engine_kernels`). Returns the longest row of each list; a
    row is complete only if its count is below its list's width (the last slot is scratch
    for the branch-free append): the caller must rebuild with more capacity when a longest
    row reaches it.
    """
    kernel = _neighbour_kernel(X.shape[1])
    return kernel(X, active, minor, grid.lower, grid.width, grid.counts, grid.box.periodic,
                  grid.wrap, grid.inv_wrap, grid.slab_axis, *radii, *lists)


# The lists' entries (places): unsigned, so numba indexes with them without its
# negative-index test.
PLACE = np.uint32

@functools.lru_cache(maxsize=None)
def _neighbour_kernel(dim):
    @cached((dim,), inline="always")
    def gather_candidates(c, cx, cy, cz, nx, ny, nz, x0, x1, y0, y1, z0, z1, periodic, stride,
                          nslab, wraps, cell_start, members, place, along, minor, n, near,
                          near_place, near_rank, near_minor):
        """The masses cell c's masses may own pairs with, in the order the rows list them:
        the cells around it (z, then y, then x offsets), each cell's masses in index order;
        positions into ``near`` (D, ·), places into ``near_place``, whether each is minor
        into ``near_minor``, and each one's rank: its mass index in the same slab (owned by
        a mass of lower index), ``n`` in the next slab (owned by every mass of c); the
        previous slab's masses own their pairs with c's and are left out. Returns how
        many, and whether any is minor."""
        si = (c // stride) % nslab
        count = 0
        any_minor = False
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
                    sj = (cell // stride) % nslab
                    if sj == si:
                        same_slab = True
                    elif sj == si + 1 or (wraps and si == nslab - 1 and sj == 0):
                        same_slab = False
                    else:
                        continue
                    for m in range(cell_start[cell], cell_start[cell + 1]):
                        for a in range(dim):
                            near[a, count] = along[a, m]
                        near_place[count] = place[m]
                        near_rank[count] = members[m] if same_slab else n
                        near_minor[count] = minor[members[m]]
                        any_minor |= minor[members[m]]
                        count += 1
        return count, any_minor

    @cached((dim,), inline="always")
    def append(q, i, minor_i, with_minor, count, near_place, near_rank, near_minor, r2, r2max,
               rv2max, nbr, vnbr, found, viscous_found, keep, viscous_keep):
        """Append to row q (mass i) the candidates it owns within each radius whose pair has a
        minor mass (``with_minor``) or has none, after the ``found`` and ``viscous_found``
        already there; returns the new lengths. Which to keep is decided first, in a loop
        that vectorises (into the scratch ``keep`` and ``viscous_keep``); the appends then
        only store and count (the build of the street's lists: 3.6 -> 3.1 ms)."""
        capacity = nbr.shape[1]
        viscous_capacity = vnbr.shape[1]
        for k in range(count):
            owned = (near_rank[k] > i) & ((minor_i | near_minor[k]) == with_minor)
            keep[k] = (r2[k] < r2max) & owned
            viscous_keep[k] = (r2[k] < rv2max) & owned
        for k in range(count):
            nbr[q, min(found, capacity - 1)] = near_place[k]
            found += keep[k]
            vnbr[q, min(viscous_found, viscous_capacity - 1)] = near_place[k]
            viscous_found += viscous_keep[k]
        return found, viscous_found

    @cached((dim,), inline="always")
    def fill_row(q, i, xi, yi, zi, minor_i, count, near, near_place, near_rank, near_minor,
                 mixed, wrap, inv_wrap, r2, r2max, rv2max, bulk_r2max, bulk_rv2max, nbr, vnbr,
                 keep, viscous_keep):
        """Row q (mass i at xi, yi, zi; ``minor_i`` whether it is minor) of both lists from the
        ``count`` candidates: those closer than the radii whose rank is above i, the bulk
        pairs first (within the bulk radii), then (if any candidate is minor: ``mixed``)
        those with a minor mass;
        returns the rows' lengths and their bulk parts' (elastic, viscous, elastic bulk,
        viscous bulk). The distances first, over contiguous positions (this loop vectorises),
        then the appends, branch-free: each slot is written and kept only if the pair is (the
        last slot is scratch)."""
        for k in range(count):
            d = minimum_image(xi - near[0, k], wrap[0], inv_wrap[0])
            s2 = d * d
            if dim > 1:
                d = minimum_image(yi - near[1, k], wrap[1], inv_wrap[1])
                s2 += d * d
            if dim > 2:
                d = minimum_image(zi - near[2, k], wrap[2], inv_wrap[2])
                s2 += d * d
            r2[k] = s2
        found = 0
        viscous_found = 0
        if not minor_i:
            found, viscous_found = append(q, i, False, False, count, near_place, near_rank,
                                          near_minor, r2, bulk_r2max, bulk_rv2max, nbr, vnbr,
                                          found, viscous_found, keep, viscous_keep)
        bulk, viscous_bulk = found, viscous_found
        if mixed:
            found, viscous_found = append(q, i, minor_i, True, count, near_place, near_rank,
                                          near_minor, r2, r2max, rv2max, nbr, vnbr, found,
                                          viscous_found, keep, viscous_keep)
        return found, viscous_found, bulk, viscous_bulk

    @cached((dim,), parallel=True)
    def build(X, active, minor, lower, width, counts, periodic, wrap, inv_wrap, slab_axis,
              radius, viscous_radius, bulk_radius, bulk_viscous_radius, nbr, nnbr, nbulk, vnbr,
              nvnbr, nvbulk, order, slab_start, cell_at, cells):
        n = X.shape[0]
        cell_of, cell_start, members = bin_into_cells(X, active, lower, width, counts, periodic)
        nx = counts[0]
        ny = counts[1] if dim > 1 else 1
        nz = counts[2] if dim > 2 else 1
        nslab = counts[slab_axis]
        stride = 1 if slab_axis == 0 else (nx if slab_axis == 1 else nx * ny)
        ncell = cell_start.size - 1
        # the masses slab by slab, within a slab cell by cell (a cell's masses together, in
        # index order), and each one's place in that order
        serial.fill(slab_start, 0)
        for c in range(ncell):
            slab_start[(c // stride) % nslab + 1] += cell_start[c + 1] - cell_start[c]
        for s in range(nslab):
            slab_start[s + 1] += slab_start[s]
        fill = serial.copied(slab_start[:-1])
        first = np.empty(ncell, np.int64)            # the place of cell c's first mass
        for c in range(ncell):
            s = (c // stride) % nslab
            first[c] = fill[s]
            fill[s] += cell_start[c + 1] - cell_start[c]
        for a in range(dim):
            cells[a] = counts[a]
        place = np.empty(members.size, np.int64)     # of the cell order's m-th mass
        along = np.empty((dim, members.size))        # positions in cell order, axis by axis
        for c in numba.prange(ncell):
            for m in range(cell_start[c], cell_start[c + 1]):
                q = first[c] + m - cell_start[c]
                order[q] = members[m]
                cell_at[q] = c
                place[m] = q
                for a in range(dim):
                    along[a, m] = X[members[m], a]
        widest = 0
        for c in range(ncell):
            widest = max(widest, cell_start[c + 1] - cell_start[c])
        r2max = radius * radius
        rv2max = viscous_radius * viscous_radius
        bulk_r2max = bulk_radius * bulk_radius
        bulk_rv2max = bulk_viscous_radius * bulk_viscous_radius
        x0, x1 = _offset_range(counts[0], periodic[0])
        y0, y1 = _offset_range(counts[1], periodic[1]) if dim > 1 else (0, 0)
        z0, z1 = _offset_range(counts[2], periodic[2]) if dim > 2 else (0, 0)
        wraps = periodic[slab_axis] and nslab > 2    # the last slab owns pairs with the first
        most = widest * 3 ** dim                     # candidates of one cell, at most
        # slab by slab, as the force kernels read the rows (a thread writes the rows it will
        # read), a slab's cells in order
        outer = ncell // (stride * nslab)
        for slab in numba.prange(nslab):
            near = np.empty((dim, most))
            near_place = np.empty(most, np.int64)
            near_rank = np.empty(most, np.int64)
            near_minor = np.empty(most, np.bool_)
            r2 = np.empty(most)
            keep = np.empty(most, np.int64)
            viscous_keep = np.empty(most, np.int64)
            for k in range(outer * stride):
                c = k % stride + stride * (slab + nslab * (k // stride))
                if cell_start[c + 1] == cell_start[c]:
                    continue
                cx, cy, cz = c % nx, (c // nx) % ny, c // (nx * ny)
                count, mixed = gather_candidates(
                    c, cx, cy, cz, nx, ny, nz, x0, x1, y0, y1, z0, z1, periodic, stride, nslab,
                    wraps, cell_start, members, place, along, minor, n, near, near_place,
                    near_rank, near_minor)
                for m in range(cell_start[c], cell_start[c + 1]):
                    i = members[m]
                    q = place[m]
                    xi = X[i, 0]
                    yi = X[i, 1] if dim > 1 else 0.0
                    zi = X[i, 2] if dim > 2 else 0.0
                    nnbr[q], nvnbr[q], nbulk[q], nvbulk[q] = fill_row(
                        q, i, xi, yi, zi, minor[i], count, near, near_place, near_rank,
                        near_minor, mixed, wrap, inv_wrap, r2, r2max, rv2max, bulk_r2max,
                        bulk_rv2max, nbr, vnbr, keep, viscous_keep)
        serial.fill_from(nnbr, members.size, 0)
        serial.fill_from(nvnbr, members.size, 0)
        serial.fill_from(nbulk, members.size, 0)
        serial.fill_from(nvbulk, members.size, 0)
        if n == 0:
            return 0, 0
        return serial.largest(nnbr), serial.largest(nvnbr)

    return build


def still_listed(X, X_built, wrap, inv_wrap, lists, skin, reach):
    """Whether the half lists built at ``X_built`` (with ``skin``, m) still hold every pair
    within its threshold at ``X`` (:func:`watch_kernel`'s rule)."""
    return watch_kernel(X.shape[1])(X, X_built, wrap, inv_wrap, lists.order, lists.slab_start,
                                    lists.cell_at, lists.cells, skin, reach)


@functools.lru_cache(maxsize=None)
def watch_kernel(dim):
    """The kernel of :func:`still_listed` for dimension ``dim``."""
    @cached((dim,), parallel=True)
    def watch(X, X_built, wrap, inv_wrap, order, slab_start, cell_at, cells, skin, reach):
        """Whether lists built at ``X_built`` still hold every pair within its threshold r at
        ``X``, judged from the masses' displacements Δ since the build (nearest image, m):

        - every |Δ_i| ≤ skin / 2 (the classic rule): then every |Δ_i − Δ_j| ≤ skin; or
        - every |Δ_i| ≤ ``reach`` = r_max / 2 + skin, and in each cell's neighbourhood (the
          3^D cells around it in the grid of the build) the box bounding the displacements
          has a diagonal of at most ``skin``.

        A pair left out was at least r + skin apart (listed radius) at the build. In cells
        at most two apart both masses lie in one cell's neighbourhood, so they have come
        closer by at most the skin; cells three or more apart were 2 R ≥ 2 r_max + 2 skin
        apart and have come closer by at most 2 ``reach``. A flow carried along or sheared
        gently keeps its lists however far it has moved. Exact: min and max only, the same
        for any thread count."""
        ncell = 1
        for a in range(dim):
            ncell *= cells[a]
        low = serial.filled2(ncell, dim, np.inf)     # (serial: see mifluid.engine.serial)
        high = serial.filled2(ncell, dim, -np.inf)
        nslab = slab_start.size - 1
        farthest = serial.zeros(max(nslab, 1))
        for s in numba.prange(nslab):          # a cell's places lie in one slab
            for q in range(slab_start[s], slab_start[s + 1]):
                i = order[q]
                c = cell_at[q]
                d2 = 0.0
                for a in range(dim):
                    d = minimum_image(X[i, a] - X_built[i, a], wrap[a], inv_wrap[a])
                    low[c, a] = min(low[c, a], d)
                    high[c, a] = max(high[c, a], d)
                    d2 += d * d
                farthest[s] = max(farthest[s], d2)
        most = serial.largest(farthest)
        if most <= 0.25 * skin * skin:
            return True
        if most > reach * reach:
            return False
        nx = cells[0]
        ny = cells[1] if dim > 1 else 1
        nz = cells[2] if dim > 2 else 1
        periodic_x = wrap[0] > 0.0
        periodic_y = wrap[1] > 0.0 if dim > 1 else False
        periodic_z = wrap[2] > 0.0 if dim > 2 else False
        x0, x1 = _offset_range(nx, periodic_x)
        y0, y1 = _offset_range(ny, periodic_y)
        z0, z1 = _offset_range(nz, periodic_z)
        spread = np.empty(ncell)
        for c in numba.prange(ncell):
            cx, cy, cz = c % nx, (c // nx) % ny, c // (nx * ny)
            lo0 = lo1 = lo2 = np.inf
            hi0 = hi1 = hi2 = -np.inf
            for dz in range(z0, z1 + 1):
                z = _neighbour_cell(cz + dz, nz, periodic_z)
                if z < 0:
                    continue
                for dy in range(y0, y1 + 1):
                    y = _neighbour_cell(cy + dy, ny, periodic_y)
                    if y < 0:
                        continue
                    for dx in range(x0, x1 + 1):
                        x = _neighbour_cell(cx + dx, nx, periodic_x)
                        if x < 0:
                            continue
                        other = (z * ny + y) * nx + x
                        lo0 = min(lo0, low[other, 0])
                        hi0 = max(hi0, high[other, 0])
                        if dim > 1:
                            lo1 = min(lo1, low[other, 1])
                            hi1 = max(hi1, high[other, 1])
                        if dim > 2:
                            lo2 = min(lo2, low[other, 2])
                            hi2 = max(hi2, high[other, 2])
            spread[c] = 0.0
            if hi0 >= lo0:                       # an empty neighbourhood spreads nothing
                spread[c] = (hi0 - lo0) ** 2
                if dim > 1:
                    spread[c] += (hi1 - lo1) ** 2
                if dim > 2:
                    spread[c] += (hi2 - lo2) ** 2
        return serial.largest(spread) <= skin * skin

    return watch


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
    grid = CellGrid(box, X, radius, active)
    lists = grid.half_lists(X, active, (radius, 0.0))
    rows = lists.order[np.repeat(np.arange(len(X)), lists.nnbr)]
    cols = lists.order[lists.nbr[np.arange(lists.nbr.shape[1])[None, :] < lists.nnbr[:, None]]]
    i, j = np.minimum(rows, cols), np.maximum(rows, cols)
    ordered = np.lexsort((j, i))
    i, j = i[ordered], j[ordered]
    d = geometry.minimum_image(X[i] - X[j], box.wrap, box.inv_wrap)
    return i, j, np.sqrt(np.sum(d * d, axis=1))


def empty_lists(n, dim):
    """Half lists of ``n`` masses in ``dim`` dimensions with no pairs and no slabs."""
    return NeighbourList(np.zeros((n, 1), PLACE), np.zeros(n, np.int64), np.zeros(n, np.int64),
                         np.zeros((n, 1), PLACE), np.zeros(n, np.int64), np.zeros(n, np.int64),
                         np.zeros(n, np.int64), np.zeros(1, np.int64), np.zeros(n, np.int64),
                         np.ones(dim, np.int64))


class CellGrid:
    """Cells of at least ``radius`` per side over the box (open axes: extended to the masses
    ``X``, the ``active`` ones if given). The axis with the most cells is the slab axis of the
    half lists; a periodic one gets an even number of cells (or fewer than three), so that
    the even slabs never write into each other (:func:`build_half_lists`)."""

    def __init__(self, box, X, radius, active=None):
        self.box = box
        lower = np.array(box.lower, float)
        upper = np.array(box.upper, float)
        for a in np.flatnonzero(~np.asarray(box.periodic, bool)):  # column by column: fast
            along = X[:, a] if active is None else X[active, a]
            lower[a] = min(lower[a], along.min(initial=0))
            upper[a] = max(upper[a], along.max(initial=0))
        length = upper - lower
        self.lower = lower
        self.counts = np.clip(np.floor(length / max(radius, 1e-300)), 1, 2 ** 40).astype(np.int64)
        # cap the number of cells so that very small radii stay affordable
        while np.prod(self.counts.astype(float)) > 8 * max(len(X), 1) and np.any(self.counts > 1):
            self.counts = np.maximum(1, self.counts // 2)
        self.slab_axis = int(len(self.counts) - 1 - np.argmax(self.counts[::-1]))
        if box.periodic[self.slab_axis] and self.counts[self.slab_axis] >= 3:
            self.counts[self.slab_axis] -= self.counts[self.slab_axis] % 2
        self.width = length / self.counts
        self.wrap, self.inv_wrap = box.wrap, box.inv_wrap

    def half_lists(self, X, active, radii, lists=None, minor=None):
        """The half lists (:func:`build_half_lists`) of the active masses within ``radii``
        (elastic, viscous, then those of the bulk pairs if they differ; m), the pairs of
        ``minor`` masses (a bool per mass; default none) after the bulk's in each row, in
        ``lists`` (a NeighbourList) or new arrays, widened until every row fits; returns
        them."""
        n = len(X)
        radii = tuple(radii) * 2 if len(radii) == 2 else tuple(radii)
        minor = np.zeros(n, np.bool_) if minor is None else minor
        if lists is None or len(lists.nnbr) != n:
            lists = empty_lists(n, X.shape[1])
        if len(lists.slab_start) != self.counts[self.slab_axis] + 1:
            lists = lists._replace(slab_start=np.zeros(self.counts[self.slab_axis] + 1, np.int64))
        while True:
            longest, viscous_longest = build_half_lists(X, active, self, radii, lists, minor)
            if longest < lists.nbr.shape[1] and viscous_longest < lists.vnbr.shape[1]:
                return lists              # one spare slot in each (see build_half_lists)
            if longest >= lists.nbr.shape[1]:
                lists = lists._replace(nbr=np.zeros((n, int(longest * 1.2) + 4), PLACE))
            if viscous_longest >= lists.vnbr.shape[1]:
                lists = lists._replace(vnbr=np.zeros((n, int(viscous_longest * 1.2) + 4),
                                                     PLACE))

"""Numba kernels of the gridded fields: the particles' kernel average on the grid
(:func:`~mifluid.analysis.fields.velocity_field`) and Graftieaux's Γ functions
(:func:`~mifluid.analysis.vortices.gamma_functions`). Their modules import this one on
first use, so that the criteria load without numba."""

import math

import numpy as np

from .. import geometry
from ..jit import cached

minimum_image = cached(inline="always")(geometry.minimum_image)


@cached(inline="always")
def _nodes_near(p, nodes, period, reach, index, offset):
    """The nodes of one axis (evenly spaced ``nodes``, m) that may lie within ``reach`` of the
    coordinate p: their indices into ``index`` and p − their coordinate into ``offset`` (m),
    at the periodic image nearest p on an axis with a ``period`` (m; 0: open); returns how
    many."""
    count = nodes.size
    spacing = nodes[1] - nodes[0]
    first = int(math.floor((p - reach - nodes[0]) / spacing))
    last = int(math.ceil((p + reach - nodes[0]) / spacing))
    if period == 0.0:
        first, last = max(first, 0), min(last, count - 1)
    elif last - first + 1 >= count:           # the span wraps onto itself: each node once
        for k in range(count):
            index[k] = k
            offset[k] = minimum_image(p - nodes[k], period, 1.0 / period)
        return count
    found = 0
    for k in range(first, last + 1):
        image = k // count if period != 0.0 else 0
        index[found] = k - image * count
        offset[found] = p - (nodes[index[found]] + period * image)
        found += 1
    return found


@cached()
def kernel_average(px, py, values, gx, gy, period, h):
    """The Shepard kernel average Σ W u_i / Σ W of ``values`` (N, C) at the nodes of the grid
    ``gx`` × ``gy`` (m, evenly spaced), as (ny, nx, C); NaN where no particle is within 2h.
    W = (1 − q/2)⁴ (1 + 2q), q = r / h < 2, r to the nearest image on an axis with a
    ``period`` (m; 0: open). Particles (x ``px``, y ``py``) with a non-finite position or
    value are skipped; each node's sums run over the particles in index order."""
    channels = values.shape[1]
    total = np.zeros((gy.size, gx.size))
    summed = np.zeros((gy.size, gx.size, channels))
    reach = 2.0 * h
    columns, dxs = np.empty(gx.size + 2, np.int64), np.empty(gx.size + 2)
    rows, dys = np.empty(gy.size + 2, np.int64), np.empty(gy.size + 2)
    for i in range(px.size):
        usable = math.isfinite(px[i]) and math.isfinite(py[i])
        for c in range(channels):
            usable = usable and math.isfinite(values[i, c])
        if not usable:
            continue
        nx = _nodes_near(px[i], gx, period[0], reach, columns, dxs)
        ny = _nodes_near(py[i], gy, period[1], reach, rows, dys)
        for b in range(ny):
            row = rows[b]
            for a in range(nx):
                r2 = dxs[a] * dxs[a] + dys[b] * dys[b]
                if not r2 < reach * reach:
                    continue
                q = math.sqrt(r2) / h
                fall = 1.0 - 0.5 * q
                weight = fall * fall * fall * fall * (1.0 + 2.0 * q)
                column = columns[a]
                total[row, column] += weight
                for c in range(channels):
                    summed[row, column, c] += weight * values[i, c]
    for row in range(gy.size):
        for column in range(gx.size):
            for c in range(channels):
                summed[row, column, c] = (summed[row, column, c] / total[row, column]
                                          if total[row, column] > 0.0 else np.nan)
    return summed


@cached(inline="always")
def _window_value(grid, row, column, periodic_x, periodic_y):
    """grid[row, column] of a (y, x) grid, wrapped on a periodic axis; NaN off an open one."""
    ny, nx = grid.shape
    if periodic_y:
        row %= ny
    elif not 0 <= row < ny:
        return np.nan
    if periodic_x:
        column %= nx
    elif not 0 <= column < nx:
        return np.nan
    return grid[row, column]


@cached()
def gamma_kernel(u, v, dx, dy, window, periodic_x, periodic_y):
    """Γ1, Γ2 (:func:`~mifluid.analysis.vortices.gamma_functions`) node by node: the window's
    offsets in the order x, then y; the window mean Ũ_P summed over them, then P itself."""
    ny, nx = u.shape
    offsets = (2 * window + 1) ** 2 - 1
    g1 = np.empty((ny, nx))
    g2 = np.empty((ny, nx))
    for j in range(ny):
        for i in range(nx):
            mean_u = 0.0
            mean_v = 0.0
            for a in range(-window, window + 1):
                for b in range(-window, window + 1):
                    if a != 0 or b != 0:
                        mean_u += _window_value(u, j + b, i + a, periodic_x, periodic_y)
                        mean_v += _window_value(v, j + b, i + a, periodic_x, periodic_y)
            mean_u = (mean_u + u[j, i]) / (offsets + 1)
            mean_v = (mean_v + v[j, i]) / (offsets + 1)
            sum1 = 0.0
            sum2 = 0.0
            for a in range(-window, window + 1):
                for b in range(-window, window + 1):
                    if a == 0 and b == 0:
                        continue
                    us = _window_value(u, j + b, i + a, periodic_x, periodic_y)
                    vs = _window_value(v, j + b, i + a, periodic_x, periodic_y)
                    px, py = a * dx, b * dy
                    distance = math.sqrt(px * px + py * py)
                    sum1 += (px * vs - py * us) / (distance * math.sqrt(us * us + vs * vs))
                    ru, rv = us - mean_u, vs - mean_v
                    sum2 += (px * rv - py * ru) / (distance * math.sqrt(ru * ru + rv * rv))
            g1[j, i] = sum1 / offsets
            g2[j, i] = sum2 / offsets
    return g1, g2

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


@cached()
def _padded(grid, width, periodic_x, periodic_y):
    """A (y, x) grid with ``width`` nodes more on each side: wrapped on a periodic axis, NaN
    off an open one (a node off both is NaN if either is open)."""
    ny, nx = grid.shape
    out = np.empty((ny + 2 * width, nx + 2 * width))
    for row in range(-width, ny + width):
        for column in range(-width, nx + width):
            inside_y = periodic_y or 0 <= row < ny
            inside_x = periodic_x or 0 <= column < nx
            out[row + width, column + width] = (grid[row % ny, column % nx]
                                                if inside_y and inside_x else np.nan)
    return out


@cached()
def gamma_kernel(u, v, dx, dy, window, periodic_x, periodic_y):
    """Γ1, Γ2 (:func:`~mifluid.analysis.vortices.gamma_functions`) of every node at once, one
    window offset after the other (the offsets in the order x, then y; the window mean Ũ_P
    summed over them, then P itself), so that the loops over a row's nodes vectorise:
    Γ1 = Σ (X_PM × U_M) / (|X_PM| |U_M|) / n, Γ2 the same with U_M − Ũ_P."""
    ny, nx = u.shape
    offsets = (2 * window + 1) ** 2 - 1
    up = _padded(u, window, periodic_x, periodic_y)
    vp = _padded(v, window, periodic_x, periodic_y)
    speed = np.sqrt(up * up + vp * vp)
    mean_u = np.zeros((ny, nx))
    mean_v = np.zeros((ny, nx))
    for a in range(-window, window + 1):
        for b in range(-window, window + 1):
            if a != 0 or b != 0:
                for j in range(ny):
                    row = j + window + b
                    for i in range(nx):
                        mean_u[j, i] += up[row, i + window + a]
                        mean_v[j, i] += vp[row, i + window + a]
    for j in range(ny):
        for i in range(nx):
            mean_u[j, i] = (mean_u[j, i] + u[j, i]) / (offsets + 1)
            mean_v[j, i] = (mean_v[j, i] + v[j, i]) / (offsets + 1)
    sum1 = np.zeros((ny, nx))
    sum2 = np.zeros((ny, nx))
    for a in range(-window, window + 1):
        for b in range(-window, window + 1):
            if a == 0 and b == 0:
                continue
            px, py = a * dx, b * dy
            distance = math.sqrt(px * px + py * py)
            for j in range(ny):
                row = j + window + b
                for i in range(nx):
                    us = up[row, i + window + a]
                    vs = vp[row, i + window + a]
                    sum1[j, i] += (px * vs - py * us) / (distance * speed[row, i + window + a])
                    ru, rv = us - mean_u[j, i], vs - mean_v[j, i]
                    sum2[j, i] += (px * rv - py * ru) / (distance * math.sqrt(ru * ru + rv * rv))
    return sum1 / offsets, sum2 / offsets

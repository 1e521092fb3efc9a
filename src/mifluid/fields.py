"""Gridded fields from particles: velocity by kernel interpolation, and its vorticity.

Velocity at a grid node x is the Shepard-normalised kernel average

    u(x) = Σ_i W(|x − x_i|, h) u_i / Σ_i W(|x − x_i|, h)

with the 2D Wendland C2 kernel W(q) ∝ (1 − q/2)⁴ (1 + 2q), q = r/h ≤ 2 (support
2h). The default smoothing length h is 1.3 × the mean particle spacing
sqrt(area / N); the default grid spacing is h/2. Nodes with no particle within
2h are NaN; particles that do not exist (NaN) are ignored. Vorticity
ω = ∂v/∂x − ∂u/∂y by second-order central differences (s⁻¹).
"""

import numpy as np
import xarray as xr
from scipy.spatial import cKDTree

SMOOTHING_PER_SPACING = 1.3


def wendland(q):
    """Unnormalised 2D Wendland C2 kernel of q = r/h (zero beyond q = 2)."""
    q = np.clip(q, 0.0, 2.0)
    return (1.0 - 0.5 * q) ** 4 * (1.0 + 2.0 * q)


def default_smoothing(positions, lower, upper):
    """1.3 × the mean spacing sqrt(area / N) of the existing particles (m)."""
    count = np.count_nonzero(np.all(np.isfinite(positions), axis=1))
    area = float(np.prod(np.asarray(upper) - np.asarray(lower)))
    return SMOOTHING_PER_SPACING * np.sqrt(area / max(count, 1))


def interpolate(positions, values, node_tree, h, periodic_box=None):
    """Kernel average of ``values`` (N, C) at the nodes (a ``cKDTree``); NaN where none is near.

    ``periodic_box``: box lengths (2,) when both axes are periodic and the
    coordinates start at 0 (the node tree must then be built with that boxsize).
    """
    valid = np.all(np.isfinite(positions), axis=1) & np.all(np.isfinite(values), axis=1)
    points, values = positions[valid], values[valid]
    out = np.full((node_tree.n, values.shape[1]), np.nan)
    if len(points) == 0:
        return out
    boxsize = None if periodic_box is None else np.asarray(periodic_box, float)
    if boxsize is not None:
        points = np.mod(points, boxsize)
    particle_tree = cKDTree(points, boxsize=boxsize)
    count = node_tree.n
    distances = node_tree.sparse_distance_matrix(particle_tree, 2.0 * h, output_type="coo_matrix")
    weights = wendland(distances.data / h)
    total = np.bincount(distances.row, weights, minlength=count)
    near = total > 0
    for c in range(values.shape[1]):
        summed = np.bincount(distances.row, weights * values[distances.col, c], minlength=count)
        out[near, c] = summed[near] / total[near]
    return out


def vorticity(u, v, dx, dy):
    """ω = ∂v/∂x − ∂u/∂y on a (…, y, x) grid (s⁻¹), central differences."""
    return np.gradient(v, dx, axis=-1) - np.gradient(u, dy, axis=-2)


def velocity_field(dataset, spacing=None, smoothing=None, groups=None):
    """Gridded velocity and vorticity ``(time, y, x)`` of a 2D trajectory Dataset.

    ``dataset``: the engine's output (``x, y, vx, vy`` over ``(trajectory,
    time)``, box attributes); ``groups``: group names to use (default all).
    Returns a CF Dataset with ``u, v`` (m/s), ``vorticity`` (1/s) and the
    smoothing length and kernel in the attributes.
    """
    lower = np.asarray(dataset.attrs["box_lower"], float)[:2]
    upper = np.asarray(dataset.attrs["box_upper"], float)[:2]
    periodic = np.asarray(dataset.attrs["box_periodic"], bool)[:2]
    select = np.ones(dataset.sizes["trajectory"], bool)
    if groups is not None:
        names = dataset["group"].attrs["flag_meanings"].split()
        select = np.isin(dataset["group"].values, [names.index(g) for g in groups])
    x = dataset["x"].values[select]
    y = dataset["y"].values[select]
    vx = dataset["vx"].values[select]
    vy = dataset["vy"].values[select]
    if smoothing is None:
        smoothing = default_smoothing(np.stack([x[:, 0], y[:, 0]], axis=1), lower, upper)
    spacing = 0.5 * smoothing if spacing is None else spacing
    counts = np.maximum(2, np.round((upper - lower) / spacing).astype(int))
    gx = lower[0] + (np.arange(counts[0]) + 0.5) * (upper[0] - lower[0]) / counts[0]
    gy = lower[1] + (np.arange(counts[1]) + 0.5) * (upper[1] - lower[1]) / counts[1]
    nodes = np.stack(np.meshgrid(gx, gy, indexing="xy"), axis=-1).reshape(-1, 2)
    box = (upper - lower) if periodic.all() else None
    shift = lower if box is not None else 0.0
    node_tree = cKDTree(np.mod(nodes - shift, box) if box is not None else nodes, boxsize=box)
    frames = []
    for t in range(dataset.sizes["time"]):
        positions = np.stack([x[:, t], y[:, t]], axis=1) - shift
        frames.append(interpolate(positions, np.stack([vx[:, t], vy[:, t]], axis=1),
                                  node_tree, smoothing, box).reshape(len(gy), len(gx), 2))
    grid = np.array(frames)
    u, v = grid[..., 0], grid[..., 1]
    omega = vorticity(u, v, gx[1] - gx[0], gy[1] - gy[0])
    coords = {"time": ("time", dataset["time"].values, dict(dataset["time"].attrs)),
              "y": ("y", gy, {"units": "m", "axis": "Y", "long_name": "y position"}),
              "x": ("x", gx, {"units": "m", "axis": "X", "long_name": "x position"})}
    dims = ("time", "y", "x")
    return xr.Dataset(
        {"u": (dims, u, {"units": "m s-1", "long_name": "x velocity, kernel interpolated"}),
         "v": (dims, v, {"units": "m s-1", "long_name": "y velocity, kernel interpolated"}),
         "vorticity": (dims, omega, {"units": "s-1", "long_name": "vorticity dv/dx - du/dy"})},
        coords=coords,
        attrs={"Conventions": "CF-1.11", "title": "velocity field from particles",
               "kernel": "Wendland C2 (2D), Shepard-normalised, support 2h",
               "smoothing_length": smoothing, "smoothing_length_units": "m",
               "source": dataset.attrs.get("source", "")})

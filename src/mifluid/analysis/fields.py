"""Gridded fields from particles: velocity by kernel interpolation, and its vorticity.

Velocity at a grid node x is the Shepard-normalised kernel average

    u(x) = Σ_i W(|x − x_i|, h) u_i / Σ_i W(|x − x_i|, h)

with the 2D Wendland C2 kernel W(q) ∝ (1 − q/2)⁴ (1 + 2q), q = r/h ≤ 2 (support
2h). The default smoothing length h is 1.3 × the mean particle spacing
sqrt(A / N), A the area the particles occupy (:func:`occupied_area`); the default grid
spacing is h/2. Nodes with no particle within
2h are NaN; particles that do not exist (NaN) are ignored; periodic axes of
the box wrap. Vorticity ω = ∂v/∂x − ∂u/∂y by second-order central differences
(s⁻¹).

Thermal noise: particle velocities that scatter independently by a variance T_g per
component (m²/s², the granular temperature) about the flow, at n particles per m², give the
vorticity on the default grid a noise of standard deviation

    σ_ω² = T_g (∫K_x² dA + ∫K_y² dA) / (n (∫W dA)²) = c² T_g / (n h⁴),   c = 0.794,

K_x(r) = [W(r + Δ x̂) − W(r − Δ x̂)] / 2Δ the central difference of the kernel at the grid
spacing Δ = h/2 (the Shepard sum's denominator taken as its mean n ∫W dA; the exact
derivative would give c = 0.964; tests/test_vortices.py): doubling h divides it by four
(:func:`thermal_vorticity_noise`).
"""

import numpy as np
import xarray as xr
from scipy import ndimage

from ..errors import ResultError
from ..io import conventions, trajectory
from ..memory import check_fits

SMOOTHING_PER_SPACING = 1.3
OCCUPANCY_CELL = 3.0
VORTICITY_NOISE_CONSTANT = 0.794


def occupied_area(positions, lower, upper):
    """The area (m²) the particles occupy: the box's area times the share of its cells of
    about ``OCCUPANCY_CELL`` mean spacings that hold a particle (a uniform fill occupies
    the whole box: a cell of 3 × 3 spacings is empty with probability e⁻⁹)."""
    lower, upper = np.asarray(lower, float), np.asarray(upper, float)
    finite = positions[np.all(np.isfinite(positions), axis=1)]
    box_area = float(np.prod(upper - lower))
    if len(finite) == 0:
        return box_area
    side = OCCUPANCY_CELL * np.sqrt(box_area / len(finite))
    counts = np.maximum(1, np.floor((upper - lower) / side)).astype(int)
    cells = np.floor((finite - lower) / (upper - lower) * counts).astype(int)
    cells = np.clip(cells, 0, counts - 1)
    occupied = len(np.unique(cells[:, 1] * counts[0] + cells[:, 0]))
    return box_area * occupied / int(np.prod(counts))


def default_smoothing(positions, lower, upper):
    """1.3 × the mean spacing sqrt(occupied area / N) of the existing particles (m): empty
    parts of the box (walls' far side, holes, a vacuum) do not widen the kernel."""
    count = np.count_nonzero(np.all(np.isfinite(positions), axis=1))
    return SMOOTHING_PER_SPACING * np.sqrt(occupied_area(positions, lower, upper) / max(count, 1))


def thermal_vorticity_noise(temperature, density, smoothing):
    """σ_ω = c √(T_g / n) / h² (1/s): the vorticity noise of the field at smoothing length h
    (m) on its default grid (spacing h/2) of particles whose velocities scatter by T_g (m²/s²
    per component) at n per m²."""
    return VORTICITY_NOISE_CONSTANT * np.sqrt(temperature / density) / smoothing ** 2


def smoothing_for_noise(temperature, density, vorticity):
    """The smoothing length h = √(c √(T_g / n) / ω) (m) at which the thermal vorticity noise
    (:func:`thermal_vorticity_noise`) is ``vorticity`` (1/s): the noise at h = 1 m scales as
    1 / h²."""
    return float(np.sqrt(thermal_vorticity_noise(temperature, density, 1.0) / vorticity))


def derivative(values, spacing, axis, periodic=False):
    """Central-difference derivative along ``axis`` (wrapping around if periodic)."""
    if periodic:
        return (np.roll(values, -1, axis) - np.roll(values, 1, axis)) / (2.0 * spacing)
    return np.gradient(values, spacing, axis=axis)


def vorticity(u, v, dx, dy, periodic=(False, False)):
    """ω = ∂v/∂x − ∂u/∂y on a (…, y, x) grid (s⁻¹), central differences; ``periodic`` (x, y)."""
    return derivative(v, dx, -1, periodic[0]) - derivative(u, dy, -2, periodic[1])


def sample(values, x, y, px, py, periodic=(False, False)):
    """Bilinear value of a (y, x) grid at the points (px, py); NaN outside an open axis."""
    fx = (np.atleast_1d(px) - x[0]) / (x[1] - x[0])
    fy = (np.atleast_1d(py) - y[0]) / (y[1] - y[0])
    if periodic[0]:
        fx = np.mod(fx, len(x))
        values = np.concatenate([values, values[:, :1]], axis=1)
    if periodic[1]:
        fy = np.mod(fy, len(y))
        values = np.concatenate([values, values[:1, :]], axis=0)
    return ndimage.map_coordinates(values, np.array([fy, fx]), order=1, mode="constant",
                                   cval=np.nan)


def fluid_field(dataset, spacing=None, smoothing=None, colour=None):
    """The velocity field of a complete 2D result's fluid (its free groups), the one the
    criteria judge; ``colour``: a group whose local fraction is gridded too."""
    if trajectory.status(dataset) not in ("complete", "unknown"):
        raise ResultError(f"the run did not complete ({trajectory.status(dataset)}): no field")
    if trajectory.dimension(dataset) != 2:
        raise ResultError("fields are gridded for 2D results only")
    return velocity_field(dataset, spacing=spacing, smoothing=smoothing,
                          groups=trajectory.fluid_groups(dataset), colour=colour)


def velocity_field(dataset, spacing=None, smoothing=None, groups=None, colour=None):
    """Gridded velocity and vorticity ``(time, y, x)`` of a 2D trajectory Dataset.

    ``dataset``: the engine's output (``x, y, vx, vy`` over ``(trajectory,
    time)``, box attributes); ``groups``: group names to use (default all);
    ``colour``: a group name whose local fraction c (the kernel average of
    1 for its particles, 0 for the others) is added as ``colour``.
    Returns a CF Dataset with ``u, v`` (m/s), ``vorticity`` (1/s) and the
    smoothing length and kernel in the attributes.
    """
    box = trajectory.box(dataset)
    lower, upper, periodic = box.lower[:2], box.upper[:2], box.periodic[:2]
    select = np.ones(dataset.sizes["trajectory"], bool)
    if groups is not None:
        select = trajectory.group_mask(dataset, groups)
    channels = 2
    if colour is not None:
        indicator = trajectory.group_mask(dataset, [colour])[select].astype(float)
        channels = 3
    x = dataset["x"].values[select]
    y = dataset["y"].values[select]
    vx = dataset["vx"].values[select]
    vy = dataset["vy"].values[select]
    if smoothing is None:
        smoothing = default_smoothing(np.stack([x[:, 0], y[:, 0]], axis=1), lower, upper)
    spacing = 0.5 * smoothing if spacing is None else spacing
    cells = (upper - lower) / spacing
    needed = float(np.prod(np.maximum(2, cells))) * dataset.sizes["time"] * (channels + 2) * 8
    check_fits(needed, f"a grid of {cells[0]:.3g} × {cells[1]:.3g} nodes × "
               f"{dataset.sizes['time']} frames", "choose a coarser spacing or a longer "
               "smoothing length")
    counts = np.maximum(2, np.round(cells).astype(int))
    gx = lower[0] + (np.arange(counts[0]) + 0.5) * (upper[0] - lower[0]) / counts[0]
    gy = lower[1] + (np.arange(counts[1]) + 0.5) * (upper[1] - lower[1]) / counts[1]
    from .grid_kernels import kernel_average     # numba loads here, not with the criteria
    period = np.where(periodic, upper - lower, 0.0)
    frames = []
    for t in range(dataset.sizes["time"]):
        values = [vx[:, t], vy[:, t]] + ([indicator] if colour is not None else [])
        frames.append(kernel_average(np.ascontiguousarray(x[:, t]), np.ascontiguousarray(y[:, t]),
                                     np.stack(values, axis=1), gx, gy, period, smoothing))
    grid = np.array(frames)
    u, v = grid[..., 0], grid[..., 1]
    omega = vorticity(u, v, gx[1] - gx[0], gy[1] - gy[0], periodic)
    coords = {"time": ("time", dataset["time"].values, dict(dataset["time"].attrs)),
              "y": conventions.grid_coordinate("y", gy), "x": conventions.grid_coordinate("x", gx)}
    dims = ("time", "y", "x")
    variables = {
        "u": (dims, u, {"units": "m s-1", "long_name": "x velocity, kernel interpolated"}),
        "v": (dims, v, {"units": "m s-1", "long_name": "y velocity, kernel interpolated"}),
        "vorticity": (dims, omega, {"units": "s-1", "long_name": "vorticity dv/dx - du/dy"})}
    if colour is not None:
        variables["colour"] = (dims, grid[..., 2], {
            "units": "1", "long_name": f"local fraction of particles of group {colour}"})
    return xr.Dataset(
        variables, coords=coords,
        attrs={**conventions.global_attributes("velocity field from particles",
                                               dataset.attrs.get("source", "")),
               "periodic": periodic.astype(np.int8),
               "kernel": "Wendland C2 (2D), Shepard-normalised, support 2h",
               "smoothing_length": smoothing, "smoothing_length_units": "m",
               "groups": " ".join(trajectory.group_names(dataset) if groups is None else groups),
               "colour": colour or ""})


def granular_temperature(positions, velocities, lower, upper, cell):
    """Granular temperature T_g = ⟨|v − ⟨v⟩_cell|²⟩ / D (m²/s², kT/m per degree of freedom):
    the velocity fluctuation about the local mean, the mean taken over square cells of side
    ``cell`` (m) in each frame, each cell's fluctuation scaled by n / (n − 1) for the mean it
    removed (cells with fewer than two masses are left out). ``positions``/``velocities``:
    (frames, N, D) or (N, D), NaN where a mass does not exist; ``lower``/``upper``: the
    region binned (m). Returns one value per frame (NaN where no cell holds two masses)."""
    positions = np.asarray(positions, float)
    velocities = np.asarray(velocities, float)
    single = positions.ndim == 2
    if single:
        positions, velocities = positions[None], velocities[None]
    lower, upper = np.asarray(lower, float), np.asarray(upper, float)
    counts = np.maximum(1, np.floor((upper - lower) / cell).astype(int))
    dim = positions.shape[-1]
    out = np.full(len(positions), np.nan)
    for f, (x, v) in enumerate(zip(positions, velocities)):
        ok = np.all(np.isfinite(x), axis=1) & np.all(np.isfinite(v), axis=1)
        ok &= np.all((x >= lower) & (x < upper), axis=1)
        index = np.clip(((x[ok] - lower) / (upper - lower) * counts).astype(int), 0, counts - 1)
        flat = np.ravel_multi_index(index.T, counts)
        n = np.bincount(flat, minlength=np.prod(counts))
        mean = np.stack([np.bincount(flat, v[ok][:, a], minlength=n.size) for a in range(dim)],
                        axis=1) / np.maximum(n, 1)[:, None]
        fluctuation = np.sum((v[ok] - mean[flat]) ** 2, axis=1)
        per_cell = np.bincount(flat, fluctuation, minlength=n.size)
        used = n >= 2
        if used.any():
            out[f] = np.sum(per_cell[used] * (n[used] / (n[used] - 1))) / np.sum(n[used]) / dim
    return out[0] if single else out

"""The state of a medium from its particles: crystal, glass, liquid or gas.

Three measurements, each a standard one of 2D particle systems:

- the local bond order |ψ6| of each particle, ψ6 = (1/6) Σ_k exp(6 i θ_k) over its six
  nearest neighbours (θ_k the bond angles): 1 on a perfect triangular lattice, about
  0.3-0.4 in a random arrangement;
- the dynamic Lindemann parameter γ_L = ⟨|Δu_i − Δu_j|²⟩ / (2 a²) over the nearest-neighbour
  pairs (i, j) of the first frame, Δu the displacement between two frames and a the mean
  neighbour distance (Zahn & Maret, PRL 85 3656, 2000), here of the non-affine part of the
  displacements (the local strain and rotation a flow imposes removed, Falk & Langer, PRE 57
  7192, 1998): it stays bounded in a solid, where neighbours vibrate about shared sites,
  deformed or not, and grows without bound in a fluid, where they part;
- the kinetic energy of the velocity fluctuations against the elastic energy, per mass: a
  fluid whose fluctuations carry more energy than its contacts store moves by collisions
  (a gas), one held by its contact network is a liquid.

The thresholds and their reasons are in :mod:`mifluid.analysis.thresholds` (``HEX_ORDER``,
``CRYSTAL_FRACTION``, ``LINDEMANN``, ``GAS_ENERGY_RATIO``). 2D only: in 3D the functions
return NaN (and the state "unknown").
"""

import numpy as np
from scipy.spatial import cKDTree

from ..io import trajectory
from . import thresholds
from .fields import granular_temperature

STATES = ("crystal", "glass", "liquid", "gas", "unknown")


def _tree(positions, lower, upper, periodic):
    """A k-d tree of ``positions`` (N, 2) m wrapping the periodic axes, and its periods (an
    open axis gets three times the particles' extent, so that nothing wraps across it)."""
    periodic = np.asarray(periodic, bool)
    origin = np.where(periodic, np.asarray(lower, float), positions.min(axis=0))
    size = np.where(periodic, np.asarray(upper, float) - np.asarray(lower, float),
                    3.0 * np.ptp(positions, axis=0) + 1.0)
    return cKDTree(np.mod(positions - origin, size), boxsize=size), size


def _neighbours(positions, lower, upper, periodic, count=6):
    """The ``count`` nearest neighbours of each particle: (distances, indices, tree, box)."""
    tree, boxsize = _tree(positions, lower, upper, periodic)
    distances, indices = tree.query(tree.data, k=count + 1)
    return distances[:, 1:], indices[:, 1:], tree, boxsize


def bond_order(positions, lower, upper, periodic):
    """|ψ6| of each particle (N,) over its six nearest neighbours; ``positions`` (N, D) m
    with no NaN, the box ``lower``/``upper`` (m) and its ``periodic`` axes (D,)."""
    positions = np.asarray(positions, float)
    if positions.shape[1] != 2 or len(positions) < 7:
        return np.full(len(positions), np.nan)
    _, indices, tree, boxsize = _neighbours(positions, lower, upper, periodic)
    bonds = tree.data[indices] - tree.data[:, None, :]
    bonds -= boxsize * np.rint(bonds / boxsize)
    angles = np.arctan2(bonds[..., 1], bonds[..., 0])
    return np.abs(np.mean(np.exp(6j * angles), axis=1))


def lindemann(first, last, lower, upper, periodic):
    """γ_L between two frames of the same particles (N, 2) m: the mean over the six-nearest-
    neighbour bonds of ``first`` of their non-affine change, |Δr_ij − A_i r_ij|² / (2 a²),
    with A_i the linear map that best carries particle i's bonds from ``first`` to ``last``
    (Falk & Langer's D²_min per bond) and a the mean bond length. Without A_i this is Zahn
    & Maret's ⟨|Δu_i − Δu_j|²⟩ / (2 a²); removing the local strain and rotation keeps a
    solid that a flow deforms, or turns, a solid. Bonds to the nearest periodic image."""
    first, last = np.asarray(first, float), np.asarray(last, float)
    if first.shape[1] != 2 or len(first) < 7:
        return np.nan
    distances, indices, _, _ = _neighbours(first, lower, upper, periodic)
    period = np.where(periodic, np.asarray(upper, float) - np.asarray(lower, float), np.inf)

    def bonds(x):
        d = x[indices] - x[:, None, :]
        return d - np.where(np.isfinite(period), period, 0.0) * np.rint(d / period)

    before, after = bonds(first), bonds(last)                      # (N, 6, 2)
    fit = np.einsum("nka,nkb->nab", after, before) @ np.linalg.pinv(
        np.einsum("nka,nkb->nab", before, before))                 # A_i, (N, 2, 2)
    residual = after - np.einsum("nab,nkb->nka", fit, before)
    return float(np.mean(np.sum(residual ** 2, axis=-1)) / (2.0 * np.mean(distances) ** 2))


def state_word(crystalline_fraction, lindemann_parameter, kinetic, elastic):
    """crystal, glass, liquid or gas (``unknown`` where a measurement is missing):
    a solid when γ_L is at most ``LINDEMANN`` (a crystal if at least ``CRYSTAL_FRACTION``
    of its particles have |ψ6| above ``HEX_ORDER``, else a glass), a fluid otherwise (a gas
    when the fluctuations' kinetic energy per mass is above ``GAS_ENERGY_RATIO`` times the
    elastic energy per mass, else a liquid)."""
    if not np.isfinite(lindemann_parameter) or not np.isfinite(crystalline_fraction):
        return "unknown"
    if lindemann_parameter <= thresholds.LINDEMANN:
        return "crystal" if crystalline_fraction >= thresholds.CRYSTAL_FRACTION else "glass"
    if not (np.isfinite(kinetic) and np.isfinite(elastic)):
        return "unknown"
    return "gas" if kinetic > thresholds.GAS_ENERGY_RATIO * elastic else "liquid"


def medium_state(first, last, lower, upper, periodic, kinetic, elastic):
    """The state of a medium between two frames ``first`` and ``last`` (N, 2) m of its
    particles, with its fluctuations' kinetic energy and its elastic energy per mass (J):
    a dict of the mean |ψ6| and its crystalline fraction (on ``last``), γ_L, the energy
    ratio and the state word."""
    order = bond_order(last, lower, upper, periodic)
    crystalline = float(np.mean(order > thresholds.HEX_ORDER)) if np.all(
        np.isfinite(order)) and len(order) else np.nan
    gamma = lindemann(first, last, lower, upper, periodic)
    return {"bond_order": float(np.mean(order)) if len(order) else np.nan,
            "crystalline_fraction": crystalline, "lindemann": gamma,
            "kinetic_to_elastic": kinetic / elastic if elastic > 0 else np.inf,
            "state": state_word(crystalline, gamma, kinetic, elastic)}


def _window(ds, groups, start):
    """The records of the masses of ``groups`` from the frame nearest ``start`` (s; default:
    halfway through the record) to the last: the times, that frame's index, the window and
    its positions and velocities (N, time, D) m, m/s."""
    groups = trajectory.fluid_groups(ds) if groups is None else groups
    members = trajectory.group_mask(ds, groups)
    times = ds.time.values.astype(float) if ds.time.dtype.kind == "f" else (
        (ds.time.values - ds.time.values[0]) / np.timedelta64(1, "s"))
    first = int(np.argmin(np.abs(times - (0.5 * times[-1] if start is None else start))))
    axes = "xyz"[:trajectory.dimension(ds)]
    window = ds.isel(time=slice(first, None), trajectory=np.flatnonzero(members))
    positions = np.stack([window[a].values for a in axes], axis=-1)        # (N, time, D)
    velocities = np.stack([window[f"v{a}"].values for a in axes], axis=-1)
    return times, first, window, positions, velocities


def _window_temperature(ds, positions, velocities, count):
    """T_g (m²/s²) of a window: the mean over its frames of :func:`granular_temperature` over
    cells of three mean spacings (the box's area or volume per mass, ``count`` masses)."""
    box = trajectory.box(ds)
    spacing = (np.prod(box.upper - box.lower) / max(count, 1)) ** (1.0 / positions.shape[-1])
    return float(np.nanmean(granular_temperature(positions.transpose(1, 0, 2),
                                                 velocities.transpose(1, 0, 2), box.lower,
                                                 box.upper, 3 * spacing)))


def fluid_temperature(ds, groups=None, start=None):
    """The granular temperature T_g (m²/s²) of the fluid ``groups`` from the frame nearest
    ``start`` on, as :func:`result_state` measures it."""
    _, _, _, positions, velocities = _window(ds, groups, start)
    present = np.all(np.isfinite(positions[:, [0, -1]]), axis=(1, 2))
    return _window_temperature(ds, positions, velocities, present.sum())


def result_state(ds, groups=None, start=None):
    """The state of the fluid ``groups`` (default: the free groups) of a result between the
    frame nearest ``start`` (s; default: halfway through the record, once the flow has formed)
    and the last frame: :func:`medium_state` of the masses present in both, with the
    fluctuations' kinetic energy ½ m D T_g per mass (:func:`fluid_temperature`) and the
    elastic energy per existing mass (the window's mean of ``potential_energy``), and the
    window (``start``, ``end``, s)."""
    times, first, window, positions, velocities = _window(ds, groups, start)
    axes = "xyz"[:trajectory.dimension(ds)]
    present = np.all(np.isfinite(positions[:, [0, -1]]), axis=(1, 2))
    box = trajectory.box(ds)
    lower, upper, periodic = box.lower, box.upper, box.periodic
    temperature = _window_temperature(ds, positions, velocities, present.sum())
    mass = float(np.mean(window["mass"].values))
    existing = np.sum(np.all(np.isfinite(ds[axes[0]].isel(time=slice(first, None)).values),
                             axis=1))
    elastic = float(np.mean(window["potential_energy"].values)) / max(existing, 1)
    state = medium_state(positions[present, 0], positions[present, -1], lower, upper,
                         periodic, 0.5 * mass * len(axes) * temperature, elastic)
    return {**state, "granular_temperature": float(temperature), "start": float(times[first]),
            "end": float(times[-1])}

"""Vortex cores on gridded velocity: Γ1, Γ2 (Graftieaux et al. 2001) and the Q-criterion.

For a node P and the nodes M of a square window around it (not P itself):

    Γ1(P) = mean_M  (PM × U_M) · ẑ / (|PM| |U_M|)
    Γ2(P) = mean_M  (PM × (U_M − Ũ_P)) · ẑ / (|PM| |U_M − Ũ_P|),  Ũ_P the window mean.

|Γ1| peaks (≈ 0.9–1) at a vortex centre; |Γ2| > 2/π marks the core, where the
flow is dominated by rotation, and is Galilean invariant. A core is a
connected region of |Γ2| > 2/π of one sign whose equivalent radius is at least
``min_radius``.

Thresholds, stated once:
- ``CORE_THRESHOLD = 2/π``: Graftieaux's bound between rotation- and
  strain-dominated flow (their section 3), not a tuned value.
- ``min_radius``: a core must be at least as wide as the kernel support 2h of
  the particle interpolation (``SUPPORTS_PER_CORE`` × 2h): smaller rotating
  patches are what smoothing makes of particle noise. On a plain grid the
  default is ``MIN_RADIUS_NODES`` = 3 grid spacings.
- ``WINDOW = 2``: half-width in nodes of the Γ window (5 × 5 nodes), the
  smallest that gives Γ2 its averaging without merging neighbouring cores.
- ``ROTATION_DOMINANCE = 2``: a core is a vortex, not shear: over its region
  the mean squared rotation rate ⟨|Ω|²⟩ must be at least twice the mean
  squared strain rate ⟨|S|²⟩ (the kinematic vorticity number, squared and
  area-averaged). Plain shear has exactly 1 everywhere, and pure shear gives
  |Γ2| ≈ 0.626 on the 5 × 5 window, 1.7 % under 2/π, so sampling noise alone
  makes Γ2 regions of it: on tanh layers from 4,000 scattered particles, with
  and without 0.5 % velocity noise, such regions measure 0.95-1.15. A
  Lamb-Oseen core measures 4.6-5.7 from 4,000 scattered particles (10 seeds)
  and 8.7 on an exact grid. The threshold sits between, with margin on both
  sides (tests/test_vortices.py).
"""

from dataclasses import dataclass

import numpy as np
from scipy import ndimage

from ..geometry import nearest_image
from .fields import sample

CORE_THRESHOLD = 2.0 / np.pi
SUPPORTS_PER_CORE = 1.0
MIN_RADIUS_NODES = 3
WINDOW = 2
ROTATION_DOMINANCE = 2.0


def gamma_functions(u, v, dx, dy, window=WINDOW, periodic=(False, False)):
    """Γ1 and Γ2 on a (y, x) grid; NaN where the window leaves an open axis or data is missing."""
    from .grid_kernels import gamma_kernel       # numba loads here, not with the criteria
    return gamma_kernel(np.ascontiguousarray(u, float), np.ascontiguousarray(v, float),
                         float(dx), float(dy), int(window), bool(periodic[0]), bool(periodic[1]))


def periodic_labels(mask, periodic):
    """Connected regions of ``mask`` (ndimage.label), joined across periodic edges."""
    labels, count = ndimage.label(mask)
    parent = np.arange(count + 1)

    def root(a):
        while parent[a] != a:
            a = parent[a]
        return a

    edges = []
    if periodic[0]:
        edges.append((labels[:, 0], labels[:, -1]))
    if periodic[1]:
        edges.append((labels[0, :], labels[-1, :]))
    for first, last in edges:
        for a, b in zip(first, last):
            if a and b:
                parent[max(root(a), root(b))] = min(root(a), root(b))
    roots = np.array([root(a) for a in range(count + 1)])
    unique = np.unique(roots[1:])
    relabel = np.zeros(count + 1, int)
    relabel[unique] = np.arange(1, len(unique) + 1)
    return relabel[roots][labels], len(unique)


def _centroid(weight, axis, coordinate, periodic):
    """Weighted mean position along ``axis`` of a (y, x) weight grid (circular if periodic)."""
    index = np.arange(weight.shape[axis])
    shape = [1, 1]
    shape[axis] = -1
    index = index.reshape(shape)
    spacing = coordinate[1] - coordinate[0]
    if not periodic:
        return coordinate[0] + spacing * float((weight * index).sum() / weight.sum())
    angle = 2 * np.pi * index / weight.shape[axis]
    mean = np.arctan2((weight * np.sin(angle)).sum(), (weight * np.cos(angle)).sum())
    return coordinate[0] + spacing * float(np.mod(mean, 2 * np.pi) * weight.shape[axis] / (2 * np.pi))


def rotation_and_strain(u, v, dx, dy):
    """|Ω|² = ½ (∂v/∂x − ∂u/∂y)² and |S|² = (∂u/∂x)² + (∂v/∂y)² + ½ (∂u/∂y + ∂v/∂x)² on a
    (y, x) grid (s⁻²): the squared rotation and strain rates of the velocity gradient."""
    ux, uy = np.gradient(u, dx, axis=-1), np.gradient(u, dy, axis=-2)
    vx, vy = np.gradient(v, dx, axis=-1), np.gradient(v, dy, axis=-2)
    return 0.5 * (vx - uy) ** 2, ux * ux + vy * vy + 0.5 * (uy + vx) ** 2


def q_criterion(u, v, dx, dy):
    """Q = ½ (|Ω|² − |S|²) on a (y, x) grid (s⁻²); Q > 0 where rotation dominates strain."""
    rotation, strain = rotation_and_strain(u, v, dx, dy)
    return 0.5 * (rotation - strain)


@dataclass
class Core:
    """One vortex core: centre (m), sign (+1 counter-clockwise), radius (m), circulation (m²/s),
    peak |Γ1| and its rotation dominance ⟨|Ω|²⟩ / ⟨|S|²⟩ (see ``ROTATION_DOMINANCE``)."""
    x: float
    y: float
    sign: int
    radius: float
    circulation: float
    peak_gamma1: float
    rotation_dominance: float


def find_cores(u, v, x, y, min_radius=None, window=WINDOW, periodic=(False, False),
               dominance=ROTATION_DOMINANCE):
    """Vortex cores of one velocity frame on the grid ``x`` (nx,), ``y`` (ny,).

    Centre: |Γ2|-weighted centroid of the core region; radius: that of the disc
    of the region's area (for a Lamb-Oseen vortex, the radius of maximum
    tangential velocity, 1.12 r_c); circulation: line integral of the
    velocity around a circle of twice that radius (bilinear interpolation).
    A region whose rotation does not dominate its strain (``dominance``, by default
    ``ROTATION_DOMINANCE``) is shear, not a core. ``periodic`` (x, y): axes on which the grid wraps (a core may
    straddle the edge).
    """
    dx, dy = x[1] - x[0], y[1] - y[0]
    min_radius = MIN_RADIUS_NODES * max(dx, dy) if min_radius is None else min_radius
    g1, g2 = gamma_functions(u, v, dx, dy, window, periodic)
    rotation, strain = rotation_and_strain(u, v, dx, dy)
    cores = []
    for sign in (1, -1):
        labels, count = periodic_labels(np.nan_to_num(sign * g2) > CORE_THRESHOLD, periodic)
        areas = np.bincount(labels.ravel(), minlength=count + 1)
        for label in range(1, count + 1):
            radius = float(np.sqrt(areas[label] * dx * dy / np.pi))
            if radius < min_radius:
                continue
            region = labels == label
            with np.errstate(invalid="ignore", divide="ignore"):
                ratio = float(np.nanmean(rotation[region]) / np.nanmean(strain[region]))
            if not ratio >= dominance:
                continue
            weight = np.where(region, np.abs(g2), 0.0)
            cx = _centroid(weight, 1, x, periodic[0])
            cy = _centroid(weight, 0, y, periodic[1])
            cores.append(Core(cx, cy, sign, radius,
                              circulation(u, v, x, y, cx, cy, 2 * radius, periodic=periodic),
                              float(np.nanmax(np.abs(g1[region]))), ratio))
    return cores


def field_cores(field, time_index, dominance=ROTATION_DOMINANCE, min_radius=0.0):
    """Cores of one frame of a :func:`mifluid.analysis.fields.velocity_field` Dataset (radius
    at least the kernel support 2h and ``min_radius``, m; ``dominance`` as for
    :func:`find_cores`)."""
    frame = field.isel(time=time_index)
    support = 2.0 * field.attrs["smoothing_length"]
    periodic = tuple(bool(p) for p in field.attrs.get("periodic", (0, 0)))
    return find_cores(frame.u.values, frame.v.values, field.x.values, field.y.values,
                      min_radius=max(SUPPORTS_PER_CORE * support, min_radius),
                      periodic=periodic, dominance=dominance)


def circulation(u, v, x, y, cx, cy, radius, samples=256, periodic=(False, False)):
    """∮ u · dl counter-clockwise around a circle (m²/s); NaN if it leaves an open axis."""
    angle = 2 * np.pi * np.arange(samples) / samples
    px, py = cx + radius * np.cos(angle), cy + radius * np.sin(angle)
    uu = sample(u, x, y, px, py, periodic)
    vv = sample(v, x, y, px, py, periodic)
    tangent_x, tangent_y = -np.sin(angle), np.cos(angle)
    return float(np.sum(uu * tangent_x + vv * tangent_y) * 2 * np.pi * radius / samples)


def track_cores(cores_per_frame, max_jump=None, periods=(0.0, 0.0)):
    """Link cores of consecutive frames into tracks (greedy nearest neighbour, same sign).

    A core continues a track if it lies within ``max_jump`` (m; default the
    track's last core radius) of the track's last centre, nearest periodic
    image for an axis of period ``periods`` (m, 0 if open). Returns a list of
    tracks, each a list of ``(frame, Core)``.
    """
    tracks, open_tracks = [], []
    for frame, cores in enumerate(cores_per_frame):
        unused = list(cores)
        continued = []
        for track in open_tracks:
            last = track[-1][1]
            limit = last.radius if max_jump is None else max_jump
            jump = lambda c: np.hypot(nearest_image(c.x - last.x, periods[0]),
                                      nearest_image(c.y - last.y, periods[1]))
            candidates = [c for c in unused if c.sign == last.sign and jump(c) <= limit]
            if candidates:
                best = min(candidates, key=jump)
                unused.remove(best)
                track.append((frame, best))
                continued.append(track)
        for core in unused:
            track = [(frame, core)]
            tracks.append(track)
            continued.append(track)
        open_tracks = continued
    return tracks


def winding_turns(x, y, cx, cy, periods=(0.0, 0.0)):
    """Turns of particles around a moving centre: Σ Δθ / 2π over the frames.

    ``x, y`` (particles, frames) in m, ``cx, cy`` (frames,) the centre;
    ``periods`` (Lx, Ly) of periodic axes (0 for an open axis) to take
    separations as nearest images. Angles between frames are taken in (−π, π],
    so a particle must turn less than half a turn between two frames. NaN
    positions contribute nothing.
    """
    dx = x - np.asarray(cx)[None, :]
    dy = y - np.asarray(cy)[None, :]
    dx = nearest_image(dx, periods[0])
    dy = nearest_image(dy, periods[1])
    cross = dx[:, :-1] * dy[:, 1:] - dy[:, :-1] * dx[:, 1:]
    dot = dx[:, :-1] * dx[:, 1:] + dy[:, :-1] * dy[:, 1:]
    return np.nansum(np.arctan2(cross, dot), axis=1) / (2 * np.pi)


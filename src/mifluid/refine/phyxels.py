"""Phyxel refinement (paper §4): a fine surface of 1D masses that the particles deform.

A square grid of ny × nx phyxels of spacing h covers the box. Each is a mass
m moving perpendicular to the plane; its displacement u (m) from rest is the
presence field. Forces on phyxel (j, i):

    F = −k_s u − z_s u̇                                  link to the rigid substratum
        + Σ_4 neighbours [−k_n (u − u') − z_n (u̇ − u̇')]  links to the neighbours (free edges)
        + Σ_particles [k_b (d_b − u) − z_b u̇]            buffer, for every particle within
                                                          the footprint ρ (in the plane)
                                                          while u < d_b

integrated at the surface's own step T with the CORDIS-ANIMA scheme
u(n+1) = 2 u(n) − u(n−1) + T² F(n) / m, u̇ the backward difference. The
coupling is one way: the buffer's reaction is perpendicular to the plane, so
it has no component the 2D particles could feel.

Modes (free edges): shapes cos(π p (i + ½) / nx) cos(π q (j + ½) / ny) with
λ = 4 − 2 cos(π p / nx) − 2 cos(π q / ny), stiffness K = k_s + k_n λ and
damping Z = z_s + z_n λ; continuous frequency ω0 = √(K/m) and damping ratio
ζ = Z / (2 √(K m)) (ζ < 1: oscillating, ζ ≥ 1: damped); the scheme's own
mode is the root μ of μ² − (2 − K' − Z') μ + (1 − Z') = 0 (K' = K T²/m,
Z' = Z T/m): frequency arg μ / T, decay rate −ln |μ| / T. Stable iff Z' < 2
and K' + 2 Z' < 4 for every mode (with the buffers of the particles that may
press one phyxel at once).

The surface runs on stored results (:func:`refine`, particles interpolated
linearly between output frames) or alongside a simulation
(:func:`refine_alongside`, interpolated between its steps).
"""

import math
from dataclasses import dataclass, replace

import numpy as np

from ..constants import FREE
from ..errors import AnalysisError, ResultError, UsageError
from ..geometry import minimum_image, wrap_positions
from ..io import conventions, trajectory
from ..io.provenance import code_version
from ..jit import cached, numba
from ..memory import check_fits


@dataclass(frozen=True)
class SurfaceParameters:
    """The surface's masses and links (SI units); ``step`` T (s), ``footprint`` ρ (m)."""
    mass: float          # m, kg
    k_s: float           # substratum stiffness, N/m
    z_s: float           # substratum damping, N s/m
    k_n: float           # neighbour stiffness, N/m
    z_n: float           # neighbour damping, N s/m
    k_b: float           # particle buffer stiffness, N/m
    d_b: float           # particle buffer threshold (the deformation a particle pushes to), m
    z_b: float           # particle buffer damping, N s/m
    footprint: float     # in-plane radius within which a particle presses a phyxel, m
    step: float = 0.01   # T, s (100 Hz, the paper's rate)


# Parameter sets (the footprint is set from the grid spacing by `surface_for`). Masses of 1 g at
# 100 Hz: K' = 0.1 k, Z' = 10 z. Their mode types are checked in tests/test_phyxels.py.
PRESETS = {
    # smoke: every mode over-damped (ζ 1.1 to 1.4), strong neighbour coupling: a soft blur
    "smoke": SurfaceParameters(mass=1e-3, k_s=0.2, z_s=0.04, k_n=0.3, z_n=0.012,
                               k_b=1.0, d_b=1e-3, z_b=0.0, footprint=0.0),
    # sand: over-damped (ζ 3.5 to 4), weak neighbour coupling: sharp marks that stay put
    "sand": SurfaceParameters(mass=1e-3, k_s=0.1, z_s=0.08, k_n=0.05, z_n=0.01,
                              k_b=1.0, d_b=1e-3, z_b=0.0, footprint=0.0),
    # rain: lightly damped (ζ 0.007 to 0.035), stiff neighbours: rings of ripples
    "rain": SurfaceParameters(mass=1e-3, k_s=0.05, z_s=0.0005, k_n=2.0, z_n=0.0002,
                              k_b=0.5, d_b=1e-3, z_b=0.0, footprint=0.0),
    # liquid: very lightly damped (ζ 0.001 to 0.016) waves that travel far
    "liquid": SurfaceParameters(mass=1e-3, k_s=0.01, z_s=0.0001, k_n=4.0, z_n=0.00005,
                                k_b=0.5, d_b=1e-3, z_b=0.0, footprint=0.0),
}
FOOTPRINT_SPACINGS = 2.0         # default ρ = 2 h: a particle presses about 12 phyxels
MAX_PRESSING = 4                 # particles the stability check lets press one phyxel at once


@dataclass
class Surface:
    """A phyxel grid over ``lower``..``upper`` (m) with its state: u(n) and S = u(n) − u(n−1)."""
    parameters: SurfaceParameters
    lower: np.ndarray
    spacing: float
    shape: tuple                 # (ny, nx)

    def __post_init__(self):
        self.u = np.zeros(self.shape)
        self.s = np.zeros(self.shape)
        self._un = np.zeros(self.shape)
        self._sn = np.zeros(self.shape)
        self._force = np.zeros(self.shape)
        self.step_index = 0

    @property
    def x(self):
        """Phyxel centres along x (m)."""
        return self.lower[0] + self.spacing * (np.arange(self.shape[1]) + 0.5)

    @property
    def y(self):
        return self.lower[1] + self.spacing * (np.arange(self.shape[0]) + 0.5)

    @property
    def time(self):
        return self.step_index * self.parameters.step

    def advance(self, particles):
        """One step T with the particles at ``particles`` (n, 2) m (NaN rows: absent)."""
        p = self.parameters
        self._force[:] = 0.0
        points = np.ascontiguousarray(particles[np.all(np.isfinite(particles), axis=1), :2])
        press(points, self.u, self.s, self._force, self.lower, self.spacing, p.footprint,
              p.k_b, p.d_b, p.z_b / p.step)
        surface_step(self.u, self.s, self._un, self._sn, self._force, p.step ** 2 / p.mass,
                     p.k_s, p.z_s, p.k_n, p.z_n, 1.0 / p.step)
        self.u, self._un = self._un, self.u
        self.s, self._sn = self._sn, self.s
        self.step_index += 1


def surface_for(lower, upper, resolution=240, preset="smoke", **changes):
    """A surface over the box, ``resolution`` phyxels along its longer side, square cells.

    ``changes`` override preset parameters (e.g. ``step=0.005``); the footprint
    defaults to ``FOOTPRINT_SPACINGS`` spacings.
    """
    if preset not in PRESETS:
        raise UsageError(f"unknown surface preset {preset!r}; presets are {', '.join(PRESETS)}")
    lower, upper = np.asarray(lower, float)[:2], np.asarray(upper, float)[:2]
    if resolution < 2:
        raise UsageError(f"resolution must be at least 2 phyxels, got {resolution}")
    spacing = float(np.max(upper - lower)) / resolution
    shape = tuple(int(v) for v in np.maximum(np.round((upper - lower) / spacing), 1)[::-1])
    parameters = replace(PRESETS[preset], footprint=FOOTPRINT_SPACINGS * spacing)
    parameters = replace(parameters, **changes)
    problems = stability_problems(parameters)
    if problems:
        raise UsageError("the surface cannot be stable: " + "; ".join(problems))
    return Surface(parameters, lower, spacing, shape)


def stability_problems(p, pressing=MAX_PRESSING):
    """Why the scheme would be unstable (empty if it is not): the stiffest mode, λ = 8, with
    ``pressing`` particle buffers on one phyxel."""
    K = p.k_s + 8 * p.k_n + pressing * p.k_b
    Z = p.z_s + 8 * p.z_n + pressing * p.z_b
    k_prime, z_prime = K * p.step ** 2 / p.mass, Z * p.step / p.mass
    problems = []
    if z_prime >= 2:
        problems.append(f"Z' = {z_prime:.3g} of the stiffest mode must be below 2")
    if k_prime + 2 * z_prime >= 4:
        problems.append(f"K' + 2 Z' = {k_prime + 2 * z_prime:.3g} of the stiffest mode "
                        f"(with {pressing} particles pressing) must be below 4")
    return problems


def modes(p, nx, ny):
    """Every mode (q, p) of an ny × nx grid: dict of arrays (ny, nx) of λ, K (N/m), Z (N s/m),
    ω0 (rad/s), ζ, and the scheme's frequency (rad/s) and decay rate (1/s)."""
    lam = ((2 - 2 * np.cos(np.pi * np.arange(nx) / nx))[None, :] +
           (2 - 2 * np.cos(np.pi * np.arange(ny) / ny))[:, None])
    K, Z = p.k_s + p.k_n * lam, p.z_s + p.z_n * lam
    k_prime, z_prime = K * p.step ** 2 / p.mass, Z * p.step / p.mass
    roots = np.stack([np.roots([1.0, -(2 - a - b), 1 - b]) for a, b in
                      zip(k_prime.ravel(), z_prime.ravel())])
    root = roots[np.arange(len(roots)), np.argmax(np.abs(roots), axis=1)]   # the slowest
    root = np.where(root.imag < 0, np.conj(root), root).reshape(lam.shape)
    return {"lambda": lam, "K": K, "Z": Z, "omega0": np.sqrt(K / p.mass),
            "zeta": Z / (2 * np.sqrt(K * p.mass)),
            "frequency": np.angle(root) / p.step, "decay": -np.log(np.abs(root)) / p.step}


def mode_shape(nx, ny, p, q):
    """The (q, p) mode's shape (ny, nx), unit maximum."""
    return (np.cos(np.pi * p * (np.arange(nx) + 0.5) / nx)[None, :] *
            np.cos(np.pi * q * (np.arange(ny) + 0.5) / ny)[:, None])


@cached()
def press(points, u, s, force, lower, spacing, footprint, k_b, d_b, z_b_over_T):
    """Add the particles' buffer forces k_b (d_b − u) − z_b u̇ on every phyxel within
    ``footprint`` of a particle while u < d_b (serial: particles may share phyxels)."""
    ny, nx = u.shape
    reach = int(math.ceil(footprint / spacing))
    r2 = footprint * footprint
    for n in range(points.shape[0]):
        ci = int(math.floor((points[n, 0] - lower[0]) / spacing))
        cj = int(math.floor((points[n, 1] - lower[1]) / spacing))
        for j in range(max(cj - reach, 0), min(cj + reach + 1, ny)):
            dy = lower[1] + (j + 0.5) * spacing - points[n, 1]
            for i in range(max(ci - reach, 0), min(ci + reach + 1, nx)):
                dx = lower[0] + (i + 0.5) * spacing - points[n, 0]
                if dx * dx + dy * dy < r2 and u[j, i] < d_b:
                    force[j, i] += k_b * (d_b - u[j, i]) - z_b_over_T * s[j, i]


@cached(parallel=True)
def surface_step(u, s, un, sn, force, t2_over_m, k_s, z_s, k_n, z_n, inv_T):
    """One CORDIS-ANIMA step of every phyxel (rows in parallel; each writes only its own)."""
    ny, nx = u.shape
    for j in numba.prange(ny):
        for i in range(nx):
            ui, si = u[j, i], s[j, i]
            f = force[j, i] - k_s * ui - z_s * si * inv_T
            if i > 0:
                f -= k_n * (ui - u[j, i - 1]) + z_n * (si - s[j, i - 1]) * inv_T
            if i < nx - 1:
                f -= k_n * (ui - u[j, i + 1]) + z_n * (si - s[j, i + 1]) * inv_T
            if j > 0:
                f -= k_n * (ui - u[j - 1, i]) + z_n * (si - s[j - 1, i]) * inv_T
            if j < ny - 1:
                f -= k_n * (ui - u[j + 1, i]) + z_n * (si - s[j + 1, i]) * inv_T
            step = si + t2_over_m * f
            sn[j, i] = step
            un[j, i] = ui + step


def particle_track(ds, groups=None):
    """Positions (trajectory, time, 2) of the chosen groups' masses (default: the free ones),
    the output times (s), and the box's x-y plane (:class:`~mifluid.geometry.Box`)."""
    chosen = trajectory.group_mask(ds, trajectory.fluid_groups(ds) if groups is None else groups)
    xy = np.stack([ds["x"].values[chosen], ds["y"].values[chosen]], axis=-1)
    return xy, ds["time"].values, trajectory.box(ds).plane


def smoke_wire(xy, box, x, y_range):
    """The track ``xy`` (trajectory, time, 2) as a smoke wire marks it: a mass is smoke (its
    positions kept, else NaN) from the first frame after it crosses the wire, the segment
    x = ``x`` (m) with y in ``y_range`` (m), until it leaves the box across an edge along x
    (a periodic one: it wraps; the smoke leaves the tunnel), so that the smoke is a streakline
    released at the wire at every recorded frame. Crossing and leaving are read between
    consecutive frames along the shorter way across a periodic edge of the plane ``box``;
    no mass is smoke at the first frame."""
    low, high = y_range
    marked = np.zeros(xy.shape[0], dtype=bool)
    smoke = np.full_like(xy, np.nan)
    for k in range(xy.shape[1] - 1):
        start = xy[:, k]
        end = start + minimum_image(xy[:, k + 1] - start, box.wrap, box.inv_wrap)
        before, after = start[:, 0] - x, end[:, 0] - x
        with np.errstate(invalid="ignore", divide="ignore"):
            share = np.where(after != before, before / (before - after), 0.0)
            at = start[:, 1] + share * (end[:, 1] - start[:, 1])
            crossed = (np.sign(before) != np.sign(after)) & (at >= low) & (at <= high)
            left = (end[:, 0] < box.lower[0]) | (end[:, 0] >= box.upper[0])
        gone = ~np.all(np.isfinite(xy[:, k + 1]), axis=1)
        marked = ((marked & ~left) | crossed) & ~gone
        smoke[marked, k + 1] = xy[marked, k + 1]
    return smoke


def interpolated(xy, times, t, box):
    """Positions (n, 2) at time ``t`` (s), linear between the output frames, the shorter way
    across a periodic edge of the plane ``box`` (NaN where a mass is missing at either end)."""
    k = int(np.clip(np.searchsorted(times, t, side="right") - 1, 0, len(times) - 2))
    alpha = (t - times[k]) / (times[k + 1] - times[k])
    start, end = xy[:, k], xy[:, k + 1]
    step = minimum_image(end - start, box.wrap, box.inv_wrap)
    return wrap_positions(start + alpha * step, box)


def refine(ds, preset="smoke", resolution=240, rate=100.0, output_interval=None, groups=None,
           progress=None, wire=None, **changes):
    """The presence field of a stored result: a surface run under its particles.

    The surface steps at ``rate`` (Hz) with the particles interpolated between
    output frames; its deformation is stored every ``output_interval`` s
    (default: the result's own) as a CF (time, y, x) Dataset. ``wire`` (x, (y0, y1)) in m:
    only the masses a smoke wire there has marked press it (:func:`smoke_wire`).
    """
    from tqdm import tqdm
    if trajectory.dimension(ds) != 2:
        raise ResultError("the phyxel refinement renders 2D results")
    xy, times, box = particle_track(ds, groups)
    if wire is not None:
        x, (low, high) = wire
        if not (box.lower[0] <= x < box.upper[0] and low < high):
            raise UsageError(f"the smoke wire x = {x:g} m, y {low:g} to {high:g} m: x must lie "
                             f"in the box ({box.lower[0]:g} to {box.upper[0]:g} m) and y0 < y1")
        xy = smoke_wire(xy, box, x, (low, high))
    interval = float(np.median(np.diff(times))) if output_interval is None else output_interval
    longest = float(np.max(box.upper - box.lower))
    phyxels = resolution * resolution * float(np.min(box.upper - box.lower)) / longest
    stored = (times[-1] - times[0]) / interval + 1
    check_fits(phyxels * (stored * 4 + 64), f"a surface of {phyxels:.3g} phyxels with {stored:.0f} "
               f"stored frames", "choose a lower resolution or a longer interval")
    surface = surface_for(box.lower, box.upper, resolution, preset, step=1.0 / rate, **changes)
    crowd = most_pressing(surface, xy)
    problems = stability_problems(surface.parameters, crowd)
    if problems:
        raise AnalysisError(f"up to {crowd} particles press one phyxel, and then the surface cannot "
                         f"be stable: {'; '.join(problems)}; refine at a higher rate or with a "
                         "smaller footprint")
    T = surface.parameters.step
    every = max(1, int(round(interval / T)))
    total = int(np.floor((times[-1] - times[0]) / T + 1e-9))
    frames, stamps = [surface.u.astype(np.float32)], [times[0]]
    with tqdm(total=total, disable=not (progress or False), unit="step", desc="phyxels") as bar:
        for n in range(1, total + 1):
            surface.advance(interpolated(xy, times, times[0] + (n - 1) * T, box))
            if n % every == 0:
                frames.append(surface.u.astype(np.float32))
                stamps.append(times[0] + n * T)
            bar.update(1)
    field = presence_dataset(surface, np.array(stamps), np.stack(frames), preset, ds)
    if wire is not None:
        field.attrs.update(smoke_wire_x=wire[0], smoke_wire_y=list(wire[1]),
                           smoke_wire_units="m")
    return field


def refine_alongside(sim, surface, duration, groups=None, every=1):
    """Advance a :class:`~mifluid.engine.simulation.Simulation` and a surface together for
    ``duration`` s: at each surface step the particles of ``groups`` (default: the free
    groups) are interpolated between the simulation's own steps around it. Returns the
    times (s) and deformation frames (every ``every`` surface steps), starting with the
    current ones."""
    names = sim.system.group_names
    chosen = (sim.system.motion == FREE) if groups is None else np.isin(
        sim.system.group, [names.index(g) for g in groups])
    box = sim.system.box.plane
    T, Ts = sim.T, surface.parameters.step
    start = sim.time
    times, frames = [surface.time], [surface.u.copy()]
    before, t_before = sim.positions[chosen, :2], sim.time
    for n in range(1, int(np.floor(duration / Ts + 1e-9)) + 1):
        t = start + (n - 1) * Ts                     # the particles the step n − 1 → n sees
        while sim.time < t - 1e-12:
            before, t_before = sim.positions[chosen, :2], sim.time
            sim.step(max(1, int(np.floor((t - sim.time) / T + 1e-9))))
        after = sim.positions[chosen, :2]
        track = np.stack([before, after], axis=1)
        here = after if sim.time == t_before else interpolated(
            track, np.array([t_before, sim.time]), t, box)
        surface.advance(here)
        if n % every == 0:
            times.append(surface.time)
            frames.append(surface.u.copy())
    return np.array(times), np.array(frames)


def presence_dataset(surface, times, frames, preset, source=None):
    """The deformation frames (time, y, x) as a CF Dataset with the surface's parameters."""
    from dataclasses import asdict

    import xarray as xr
    p = surface.parameters
    attrs = {**conventions.global_attributes("mifluid phyxel presence field",
                                             f"mifluid {code_version()} phyxel refinement"),
             "preset": preset,
             "phyxel_spacing": surface.spacing, "phyxel_spacing_units": "m",
             **{f"surface_{key}": value for key, value in asdict(p).items()}}
    if source is not None:
        attrs["particles_from"] = source.attrs.get("title", "")
        attrs["scene"] = source.attrs.get("scene", "")
    return xr.Dataset(
        {"presence": (("time", "y", "x"), frames, {
            "units": "m", "long_name": "phyxel deformation (presence field)"})},
        coords={"time": conventions.time_coordinate(times),
                "y": conventions.grid_coordinate("y", surface.y),
                "x": conventions.grid_coordinate("x", surface.x)},
        attrs=attrs)


def most_pressing(surface, xy, frames=10):
    """The most particles within the footprint of one phyxel, over ``frames`` evenly spaced
    output frames of the track ``xy`` (trajectory, time, 2)."""
    from scipy import ndimage
    ny, nx = surface.shape
    reach = int(np.ceil(surface.parameters.footprint / surface.spacing))
    offsets = np.arange(-reach, reach + 1) * surface.spacing
    disc = (offsets[None, :] ** 2 + offsets[:, None] ** 2 < surface.parameters.footprint ** 2)
    most = 0
    for k in np.unique(np.linspace(0, xy.shape[1] - 1, frames).round().astype(int)):
        points = xy[:, k][np.all(np.isfinite(xy[:, k]), axis=1)]
        i = np.floor((points[:, 0] - surface.lower[0]) / surface.spacing).astype(int)
        j = np.floor((points[:, 1] - surface.lower[1]) / surface.spacing).astype(int)
        inside = (i >= 0) & (i < nx) & (j >= 0) & (j < ny)
        counts = np.zeros((ny, nx))
        np.add.at(counts, (j[inside], i[inside]), 1.0)
        most = max(most, int(ndimage.convolve(counts, disc.astype(float), mode="constant").max()))
    return most


def zone_of_influence(u, spacing, epsilon):
    """Area (m²) where the deformation exceeds ``epsilon`` (m), and the peak deformation (m)."""
    return float(np.count_nonzero(u > epsilon)) * spacing ** 2, float(u.max())


def tail_length(u, surface, position, direction, epsilon):
    """Length (m) of the zone of influence behind a particle at ``position`` moving along
    ``direction``: the farthest phyxel behind it, on the line through it, above ``epsilon``."""
    direction = np.asarray(direction, float) / np.linalg.norm(direction)
    diagonal = surface.spacing * float(np.hypot(*surface.shape))
    distances = np.arange(0.0, diagonal, 0.5 * surface.spacing)
    points = np.asarray(position, float)[None] - distances[:, None] * direction[None]
    i = np.floor((points[:, 0] - surface.lower[0]) / surface.spacing).astype(int)
    j = np.floor((points[:, 1] - surface.lower[1]) / surface.spacing).astype(int)
    inside = (i >= 0) & (i < surface.shape[1]) & (j >= 0) & (j < surface.shape[0])
    above = np.zeros(len(distances), bool)
    above[inside] = u[j[inside], i[inside]] > epsilon
    if not above[0]:
        return 0.0
    gaps = np.flatnonzero(~above)
    return float(distances[gaps[0] - 1] if len(gaps) else distances[-1])


# ---- measurements (paper §4.3; tests and analysis/phyxel_study.py) ---------------------------
def impulse_modes(preset, nx=8, ny=6, steps=60, chosen=((0, 0), (1, 0), (3, 2), (7, 5))):
    """Kick one phyxel of a free ny × nx surface and measure the frequency (rad/s) and decay
    rate (1/s) of the chosen modes (p, q) from its response, beside the computed ones.

    Each mode's amplitude (the response projected on its shape) is fitted by the
    two-term recurrence a(n+1) = c1 a(n) + c2 a(n−1); its root is the mode.
    """
    surface = surface_for([0, 0], [nx * 0.01, ny * 0.01], resolution=max(nx, ny), preset=preset)
    surface.u[ny // 3, nx // 3] = surface.s[ny // 3, nx // 3] = 1e-3      # an impulse
    record = [surface.u.copy()]
    for _ in range(steps):
        surface.advance(np.zeros((0, 2)))
        record.append(surface.u.copy())
    record = np.array(record)
    computed = modes(surface.parameters, nx, ny)
    T = surface.parameters.step
    rows = []
    for p, q in chosen:
        shape = mode_shape(nx, ny, p, q)
        amplitude = np.tensordot(record, shape, axes=([1, 2], [0, 1])) / np.sum(shape ** 2)
        design = np.c_[amplitude[1:-1], amplitude[:-2]]
        (c1, c2), *_ = np.linalg.lstsq(design, amplitude[2:], rcond=None)
        roots = np.roots([1.0, -c1, -c2])
        root = roots[np.argmax(np.abs(roots))]
        root = np.conj(root) if root.imag < 0 else root
        rows.append({"preset": preset, "p": p, "q": q,
                     "frequency_measured": float(np.angle(root) / T),
                     "frequency_computed": float(computed["frequency"][q, p]),
                     "decay_measured": float(-np.log(abs(root)) / T),
                     "decay_computed": float(computed["decay"][q, p]),
                     "omega0": float(computed["omega0"][q, p]),
                     "zeta": float(computed["zeta"][q, p])})
    return rows


def resting_zone(preset, steps=200, resolution=100, epsilon_share=0.02, stay=None):
    """A particle at rest at the centre of a 1 m surface (for the first ``stay`` steps, default
    all): times (s), ZI area (m²) and peak deformation (m) each step; ε = ``epsilon_share`` d_b."""
    surface = surface_for([0, 0], [1, 1], resolution=resolution, preset=preset)
    epsilon = epsilon_share * surface.parameters.d_b
    rows = []
    for n in range(steps):
        here = stay is None or n < stay
        surface.advance(np.array([[0.5, 0.5]]) if here else np.zeros((0, 2)))
        area, peak = zone_of_influence(surface.u, surface.spacing, epsilon)
        rows.append((surface.time, area, peak))
    return np.array(rows).T, surface


def comet_tail(preset, speed, steps=120, epsilon_share=0.02):
    """Length (m) of the zone of influence behind a particle that has moved at ``speed`` (m/s)
    along x for ``steps`` steps, on a 2 m × 1 m surface of 1 cm phyxels."""
    surface = surface_for([0, 0], [2, 1], resolution=200, preset=preset)
    position = np.array([0.2, 0.5])
    for _ in range(steps):
        position = position + [speed * surface.parameters.step, 0]
        surface.advance(position[None])
    return tail_length(surface.u, surface, position, [1, 0], epsilon_share * surface.parameters.d_b)

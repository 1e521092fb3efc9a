"""Phenomenon criteria on stored results: each returns a :class:`Verdict`.

A verdict is one row of a pass/fail table: the phenomenon, whether it was
found, the headline value with its unit, the reason in words and the other
measurements (``details``). Every function takes an engine Dataset (the
trajectory layout of :mod:`mifluid.output`); the vortex criteria also take a
gridded field from :func:`mifluid.fields.velocity_field` so that it is
computed once.

Thresholds, stated once with their reasons (none is tuned per case):

- ``CROSSING_BAND = (1/4, 3/4)``: the colour c (local fraction of one layer)
  counts as one layer below 1/4 and as the other above 3/4; a crossing of the
  interface goes from one to the other, so mixing noise around 1/2 is not a
  crossing.
- An interface *overturns* where a column crosses it more often than a
  column typically did at the first frame (the median over the columns that
  crossed it at all: 1 for two layers, 2 for a jet), over a width of at least
  the kernel support 2h (the same resolution limit as a vortex core,
  :mod:`mifluid.vortices`).
- ``ROW_CORES = 2``: a *row* has at least two cores.
- ``GROWTH_WINDOW = 5``: a mode's growth rate is the log-linear slope over
  the longest stretch of at least five consecutive frames before its peak
  that one exponential fits within the noise (χ² below its 95 % quantile):
  the exponential phase, ending where saturation bends the curve. The noise
  is the amplitude of the other modes; only frames where the mode stands out
  of it (``PEAK_SIGNIFICANCE``) count.
- ``PEAK_SIGNIFICANCE = 10``: a spectral peak is a frequency if its power is
  10 times the mean power of the rest of the spectrum (for Gaussian noise a
  bin exceeds that with probability e^−10 ≈ 5·10^−5).
- ``MIN_CYCLES = 3``: fewer than three periods in the record is not a
  frequency.
- ``WAKE_HALF_WIDTH = 2``: the wake is the region behind the obstacle within
  two diameters of its centreline (a Kármán street's rows lie near ±0.3 of
  the vortex spacing, about ±0.6 D).
- ``WAKE_FORMATION = 5``: shedding frequencies are measured once the fluid
  has travelled five diameters past the obstacle (t ≥ 5 D / U): before, the
  wake is still forming and its start-up transient dominates the spectrum.
- ``FRONT_SIGMAS = 5``: a density front is a slab 5 standard deviations
  (Poisson or measured, whichever is larger) above the initial median.
- ``MOMENTUM_TOLERANCE = 1e-6``: the free masses' momentum balances what was
  given to them when the residual is below a millionth of the momentum
  exchanged (round-off over 10^5 steps is about 10^−10 of it).
- ``FEEDBACK_SHARE = 0.1``: an object's motion changed with the fluid when
  its centre moved at least a tenth of its own size away from where it went
  in the reference fluid (a change a figure shows).
- ``DISSIPATION_FRACTION = 0.05``: dissipation is present when at least 5 %
  of the energy put in (initial plus work of driven masses) is lost. A run
  without viscosity loses less than 1 % (measured in tests/test_phenomena.py).
"""

import csv
import io
import json
import warnings
from dataclasses import dataclass, field as dataclass_field

import numpy as np
import yaml
from scipy import optimize, signal, stats

from .fields import default_smoothing, sample, velocity_field
from .kernels import FREE
from .output import write_text
from .vortices import field_cores, nearest_image, track_cores, winding_turns

CROSSING_BAND = (0.25, 0.75)
ROW_CORES = 2
GROWTH_WINDOW = 5
PEAK_SIGNIFICANCE = 10.0
MIN_CYCLES = 3
WAKE_HALF_WIDTH = 2.0
WAKE_FORMATION = 5.0
FRONT_SIGMAS = 5.0
DISSIPATION_FRACTION = 0.05
MOMENTUM_TOLERANCE = 1e-6
FEEDBACK_SHARE = 0.1
# Michalke (1964), tanh layer: most unstable k δω and its temporal growth rate ω_i δω / ΔU
KH_WAVENUMBER, KH_GROWTH = 0.889, 0.190


@dataclass
class Verdict:
    """One criterion's result: a row of the pass/fail table."""
    phenomenon: str
    passed: bool
    value: float
    unit: str
    reason: str
    details: dict = dataclass_field(default_factory=dict)

    def row(self):
        """A flat dict (``details`` as JSON) for CSV and table rows."""
        return {"phenomenon": self.phenomenon, "passed": bool(self.passed),
                "value": _plain(self.value), "unit": self.unit, "reason": self.reason,
                "details": json.dumps(_plain(self.details), sort_keys=True)}

    def to_json(self):
        return {**self.row(), "details": _plain(self.details)}


def _plain(value):
    """Numbers and containers as plain JSON values (NaN and inf as None)."""
    if isinstance(value, dict):
        return {k: _plain(v) for k, v in value.items()}
    if isinstance(value, (list, tuple, np.ndarray)):
        return [_plain(v) for v in value]
    if isinstance(value, (bool, np.bool_)):
        return bool(value)
    if isinstance(value, (int, np.integer)):
        return int(value)
    if isinstance(value, (float, np.floating)):
        return float(value) if np.isfinite(value) else None
    return value


# ---- dataset helpers ---------------------------------------------------------------------
def group_names(ds):
    return ds["group"].attrs["flag_meanings"].split()


def group_mask(ds, groups):
    """Boolean mask over trajectories of the masses in ``groups`` (names)."""
    names = group_names(ds)
    unknown = [g for g in groups if g not in names]
    if unknown:
        raise ValueError(f"unknown group(s) {', '.join(unknown)}; the result has {', '.join(names)}")
    return np.isin(ds["group"].values, [names.index(g) for g in groups])


def nanmean(values, axis=None, keepdims=False):
    """Mean of the finite entries (NaN, without a warning, where there are none)."""
    values = np.asarray(values, float)
    finite = np.isfinite(values)
    total = np.where(finite, values, 0.0).sum(axis, keepdims=keepdims)
    with np.errstate(invalid="ignore", divide="ignore"):
        return total / finite.sum(axis, keepdims=keepdims)


def fluid_groups(ds):
    """Names of the groups whose masses are all free (the fluid, as opposed to objects)."""
    names = group_names(ds)
    group = ds["group"].values
    motion = ds["motion"].values if "motion" in ds else np.full(len(group), FREE)
    return [name for index, name in enumerate(names)
            if np.any(group == index) and np.all(motion[group == index] == FREE)]


def box_periods(ds):
    """Period of each of the first two axes (0 for an open axis), m."""
    lower = np.asarray(ds.attrs["box_lower"], float)[:2]
    upper = np.asarray(ds.attrs["box_upper"], float)[:2]
    periodic = np.asarray(ds.attrs["box_periodic"], bool)[:2]
    return np.where(periodic, upper - lower, 0.0)


def _scene(ds):
    return yaml.safe_load(ds.attrs["scene"]) if "scene" in ds.attrs else {"interactions": {}}


def _fluid_field(ds, field):
    return velocity_field(ds, groups=fluid_groups(ds)) if field is None else field


def _cores(field, cores):
    """The field's vortex cores per frame (computed unless given)."""
    return [field_cores(field, t) for t in range(field.sizes["time"])] if cores is None else cores


def _support(field):
    return 2.0 * field.attrs["smoothing_length"]


def _periodic(field):
    return tuple(bool(p) for p in field.attrs.get("periodic", (0, 0)))


# ---- curls -------------------------------------------------------------------------------
def curls(ds, field=None, cores=None):
    """Curls: a vortex core that persists while the particles inside it turn at least once.

    Cores are tracked through the frames (:func:`mifluid.vortices.track_cores`);
    for each track, the free particles within the core's radius at its first
    frame are followed and their median winding (in the core's sense of
    rotation) around the moving centre is measured. Value: the largest
    median number of turns. Needs frames close enough that a particle turns
    less than half a turn between two of them.
    """
    field = _fluid_field(ds, field)
    cores = _cores(field, cores)
    fluid = group_mask(ds, fluid_groups(ds))
    x, y = ds["x"].values[fluid], ds["y"].values[fluid]
    periods = box_periods(ds)
    best_turns, best_track = 0.0, None
    for track in track_cores(cores, periods=periods):
        if len(track) < 2:
            continue
        frames = [frame for frame, _ in track]
        first = track[0][1]
        px, py = x[:, frames], y[:, frames]
        distance = np.hypot(nearest_image(px[:, 0] - first.x, periods[0]),
                            nearest_image(py[:, 0] - first.y, periods[1]))
        inside = distance < first.radius
        if not inside.any():
            continue
        turns = first.sign * float(np.median(winding_turns(
            px[inside], py[inside], [c.x for _, c in track], [c.y for _, c in track], periods)))
        if turns > best_turns:
            best_turns, best_track = turns, track
    count = sum(len(c) for c in cores)
    details = {"cores_total": count, "frames": len(cores),
               "frames_with_cores": sum(1 for c in cores if c)}
    if best_track is not None:
        t = ds["time"].values
        details.update(track_duration_s=float(t[best_track[-1][0]] - t[best_track[0][0]]),
                       track_x_m=best_track[0][1].x, track_y_m=best_track[0][1].y,
                       track_radius_m=best_track[0][1].radius, track_sign=best_track[0][1].sign)
    passed = best_turns >= 1.0
    if count == 0:
        reason = "no vortex core in any frame"
    elif passed:
        reason = (f"a core persists {details['track_duration_s']:.3g} s while its particles "
                  f"turn {best_turns:.2f} times around it")
    else:
        reason = (f"{count} core detections, but no core's particles turn a full time around it "
                  f"(best {best_turns:.2f} turns)")
    return Verdict("curls", passed, best_turns, "turns", reason, details)


def laminar(ds, until=None, field=None, cores=None):
    """Laminar: no vortex core in the frames before ``until`` (s; default: all frames)."""
    field = _fluid_field(ds, field)
    times = field["time"].values
    frames = np.flatnonzero(times < until) if until is not None else np.arange(len(times))
    cores = _cores(field, cores)
    counts = [len(cores[t]) for t in frames]
    total = int(sum(counts))
    span = f"before t = {until:g} s" if until is not None else "in the whole run"
    reason = (f"no vortex core {span} ({len(frames)} frames)" if total == 0 else
              f"{total} core detections {span}, first at t = "
              f"{times[frames[np.flatnonzero(counts)[0]]]:.3g} s")
    return Verdict("laminar", total == 0 and len(frames) > 0, total, "cores", reason,
                   {"frames": len(frames), "until_s": until})


# ---- Kelvin-Helmholtz --------------------------------------------------------------------
def interface_crossings(colour):
    """Crossings of the interface along y in each column of a (y, x) colour grid.

    A crossing goes from c < 1/4 to c > 3/4 or back (NaN and in-between nodes skipped).
    """
    low, high = CROSSING_BAND
    state = np.where(colour > high, 1, np.where(colour < low, -1, 0))
    rows = np.arange(state.shape[0])[:, None]
    last = np.maximum.accumulate(np.where(state != 0, rows, 0), axis=0)
    filled = np.take_along_axis(state, last, axis=0)
    changes = (filled[1:] != filled[:-1]) & (filled[1:] != 0) & (filled[:-1] != 0)
    return changes.sum(axis=0)


def longest_run(mask, periodic):
    """Length of the longest run of True in a 1D mask (wrapping around if periodic)."""
    if mask.all():
        return len(mask)
    values = np.concatenate([mask, mask]) if periodic else mask
    best = run = 0
    for value in values:
        run = run + 1 if value else 0
        best = max(best, run)
    return min(best, len(mask))


def kelvin_helmholtz(ds, layers=None, field=None, cores=None):
    """Kelvin-Helmholtz roll-up between two layers stacked in y, flowing along x.

    Passes when the interface overturns (a column crosses it more often than
    the columns typically did at the first frame, over at least the kernel
    support) and a row of at
    least two cores lies on the interface (mean colour over the core within
    1/4..3/4) with the
    sense of rotation of the initial shear at their height. Measured beside
    the tanh-layer theory: ΔU and δω = ΔU / max |dū/dy| at the first frame;
    the dominant mode of the transverse velocity along the interface, its
    wavelength (theory 2π δω / 0.889) and growth rate (theory 0.190 ΔU / δω);
    the spreading rate dδω/dt / ΔU over the second half of the run
    (self-similar layers: 0.08–0.09).
    """
    layers = _two_layers(ds, layers)
    if field is None or "colour" not in field:
        field, cores = velocity_field(ds, groups=list(layers), colour=layers[0]), None
    cores = _cores(field, cores)
    x, y = field["x"].values, field["y"].values
    dx, dy = x[1] - x[0], y[1] - y[0]
    times = field["time"].values
    colour, u, v, omega = (field[n].values for n in ("colour", "u", "v", "vorticity"))
    support = _support(field)
    periods = box_periods(ds)
    periodic_x = periods[0] > 0

    crossings = np.array([interface_crossings(c) for c in colour])        # (time, x)
    crossed = crossings[0][crossings[0] > 0]
    baseline = np.median(crossed) if len(crossed) else 0.0
    widths = np.array([longest_run(row > baseline, periodic_x) for row in crossings]) * dx
    overturned = widths >= support

    initial_shear = nanmean(omega[0], axis=1)                          # (y,)
    row_counts = np.zeros(len(times), int)
    for t in range(len(times)):
        for core in cores[t]:
            local = _disc_mean(colour[t], x, y, core, periods)
            near = np.abs(nearest_image(y - core.y, periods[1])) <= core.radius
            expected = np.sign(nanmean(initial_shear[near])) if near.any() else 0
            if CROSSING_BAND[0] <= local <= CROSSING_BAND[1] and core.sign == expected:
                row_counts[t] += 1
    rows = row_counts >= ROW_CORES

    mean_u = nanmean(u, axis=2)                                        # (time, y)
    delta_u = float(np.nanmax(mean_u[0]) - np.nanmin(mean_u[0]))
    with np.errstate(divide="ignore", invalid="ignore"):
        thickness = delta_u / np.nanmax(np.abs(np.gradient(mean_u, dy, axis=1)), axis=1)
    mode = _dominant_mode(v, colour[0], times, nx=len(x), periodic=periodic_x)
    wavelength = len(x) * dx / mode["index"] if mode["index"] else np.nan
    half = slice(len(times) // 2, None)
    spreading = (stats.linregress(times[half], thickness[half]).slope / delta_u
                 if len(times[half]) >= 3 and delta_u > 0 else np.nan)
    d0 = float(thickness[0])
    details = {
        "overturn_width_m": float(widths.max()), "kernel_support_m": support,
        "first_overturn_s": float(times[np.argmax(overturned)]) if overturned.any() else None,
        "interface_cores_max": int(row_counts.max()),
        "first_row_s": float(times[np.argmax(rows)]) if rows.any() else None,
        "delta_u_m_s": delta_u, "vorticity_thickness_m": d0,
        "wavelength_m": wavelength, "wavelength_theory_m": 2 * np.pi * d0 / KH_WAVENUMBER,
        "k_delta": 2 * np.pi / wavelength * d0 if wavelength > 0 else np.nan,
        "growth_rate_s-1": mode["growth"], "growth_rate_stderr_s-1": mode["stderr"],
        "growth_rate_theory_s-1": KH_GROWTH * delta_u / d0 if d0 > 0 else np.nan,
        "growth_fit_start_s": mode["fit_start_s"], "growth_fit_end_s": mode["fit_end_s"],
        "spreading_rate": spreading, "spreading_rate_reference": "0.08-0.09"}
    passed = bool(overturned.any() and rows.any())
    parts = [f"interface overturns over {widths.max():.3g} m (support {support:.3g} m)"
             if overturned.any() else
             f"interface never overturns (widest multi-valued stretch {widths.max():.3g} m, "
             f"needs {support:.3g} m)",
             f"a row of {row_counts.max()} same-sign cores on the interface" if rows.any() else
             f"at most {row_counts.max()} same-sign core(s) on the interface (a row needs "
             f"{ROW_CORES})"]
    if np.isfinite(mode["growth"]):
        parts.append(f"dominant wavelength {wavelength:.3g} m grows at {mode['growth']:.3g}/s "
                     f"(tanh theory {details['growth_rate_theory_s-1']:.3g}/s)")
    return Verdict("kelvin_helmholtz", passed, float(widths.max()), "m", "; ".join(parts), details)


def _disc_mean(values, x, y, core, periods):
    """Mean of a (y, x) grid over the nodes within a core's radius of its centre."""
    X, Y = np.meshgrid(x, y)
    inside = np.hypot(nearest_image(X - core.x, periods[0]),
                      nearest_image(Y - core.y, periods[1])) <= core.radius
    return float(nanmean(values[inside])) if inside.any() else np.nan


def _two_layers(ds, layers):
    if layers is None:
        free = fluid_groups(ds)
        if len(free) != 2:
            raise ValueError(f"name the two layers (the result has free groups {', '.join(free)})")
        layers = free
    layers = tuple(layers)
    group_mask(ds, layers)
    return layers


def _dominant_mode(v, colour0, times, nx, periodic):
    """The Fourier mode along x of v on the interface rows with the largest amplitude.

    Interface rows: x-mean colour within the crossing band at the first frame
    (else the row nearest 1/2). Growth rate: :func:`exponential_stretch` up
    to the peak, the noise being the rms amplitude of the other modes.
    """
    profile = nanmean(colour0, axis=1)
    rows = np.flatnonzero((profile >= CROSSING_BAND[0]) & (profile <= CROSSING_BAND[1]))
    if len(rows) == 0:
        rows = [int(np.nanargmin(np.abs(profile - 0.5)))]
    line = v[:, rows, :]
    line = np.nan_to_num(line - nanmean(line, axis=2, keepdims=True))
    if not periodic:
        line = line * np.hanning(nx)
    amplitude = np.abs(np.fft.rfft(line, axis=2)).mean(axis=1)[:, 1:]    # (time, modes ≥ 1)
    none = {"index": 0, "growth": np.nan, "stderr": np.nan, "fit_start_s": np.nan,
            "fit_end_s": np.nan}
    if amplitude.size == 0 or not np.any(amplitude > 0):
        return none
    index = int(np.argmax(amplitude.max(axis=0)))
    series = amplitude[:, index]
    peak = int(np.argmax(series))
    others = np.delete(amplitude, index, axis=1)
    background = np.sqrt(np.mean(others ** 2, axis=1)) if others.size else np.zeros(len(series))
    slope, stderr, start, stop = exponential_stretch(times[:peak + 1], series[:peak + 1],
                                                     background[:peak + 1])
    if not np.isfinite(slope):
        return {**none, "index": index + 1}
    return {"index": index + 1, "growth": slope, "stderr": stderr,
            "fit_start_s": float(times[start]), "fit_end_s": float(times[stop])}


def exponential_stretch(times, amplitude, noise, window=GROWTH_WINDOW):
    """Growth rate of ``amplitude`` over its clean exponential stretch (see GROWTH_WINDOW).

    ``noise``: the amplitude's noise level per frame, so that ln A has the
    standard deviation noise / A. Every run of at least ``window``
    consecutive resolved frames (A² ≥ PEAK_SIGNIFICANCE noise²) is fitted
    with ln A = a + σ t by weighted least squares; the longest run whose χ²
    is below the 95 % quantile for its degrees of freedom (one exponential
    within the noise) is kept. Returns (σ, its standard error, first frame,
    last frame), or NaNs if no run qualifies.
    """
    times, amplitude = np.asarray(times, float), np.asarray(amplitude, float)
    noise = np.maximum(np.asarray(noise, float), 1e-12 * np.abs(amplitude))
    resolved = (amplitude > 0) & (amplitude ** 2 >= PEAK_SIGNIFICANCE * noise ** 2)
    log = np.log(np.where(resolved, amplitude, 1.0))
    weight = np.where(resolved, (amplitude / np.where(resolved, noise, 1.0)) ** 2, 0.0)
    best, best_key = (np.nan, np.nan, 0, 0), None
    for start in range(len(times)):
        for stop in range(start + window - 1, len(times)):
            if not resolved[start:stop + 1].all():
                break
            w, t, y = weight[start:stop + 1], times[start:stop + 1], log[start:stop + 1]
            t_mean, y_mean = np.average(t, weights=w), np.average(y, weights=w)
            spread = np.sum(w * (t - t_mean) ** 2)
            slope = np.sum(w * (t - t_mean) * (y - y_mean)) / spread
            chi2 = np.sum(w * (y - y_mean - slope * (t - t_mean)) ** 2)
            if chi2 > stats.chi2.ppf(0.95, len(t) - 2):
                continue
            key = (len(t), -1.0 / np.sqrt(spread))
            if best_key is None or key > best_key:
                best_key, best = key, (slope, 1.0 / np.sqrt(spread), start, stop)
    return best


# ---- Von Kármán street and Strouhal number -----------------------------------------------
@dataclass
class Frequency:
    """A dominant frequency: ``frequency`` ± ``stderr`` (Hz), peak ``significance``, ``cycles``."""
    frequency: float
    stderr: float
    significance: float
    cycles: float

    @property
    def valid(self):
        return self.significance >= PEAK_SIGNIFICANCE and self.cycles >= MIN_CYCLES


def dominant_frequency(times, values):
    """The dominant frequency of a uniformly sampled signal, with its standard error.

    The periodogram (linear trend removed, Hann window) gives the peak and
    its significance (power over the mean power of the other bins, ±2 bins
    around the peak excluded); a least-squares fit of a sinusoid plus a
    linear trend, started at the peak, gives the frequency and its standard
    error. NaN samples are interpolated; None if fewer than 8 are finite.
    """
    times, values = np.asarray(times, float), np.asarray(values, float)
    finite = np.isfinite(values)
    if finite.sum() < 8:
        return None
    values = np.interp(times, times[finite], values[finite])
    if np.ptp(signal.detrend(values)) <= 1e-12 * max(np.abs(values).max(), 1e-300):
        return Frequency(np.nan, np.nan, 0.0, 0.0)       # no variation: no frequency
    dt = float(np.median(np.diff(times)))
    power = np.abs(np.fft.rfft(signal.detrend(values) * np.hanning(len(values)))) ** 2
    freqs = np.fft.rfftfreq(len(values), dt)
    peak = 1 + int(np.argmax(power[1:]))
    others = np.ones(len(power), bool)
    others[0] = False
    others[max(peak - 2, 0):peak + 3] = False
    significance = power[peak] / power[others].mean() if others.any() else np.inf
    guess = freqs[peak]
    if 1 <= peak < len(power) - 1:                       # parabolic refinement on ln P
        a, b, c = np.log(power[peak - 1:peak + 2] + 1e-300)
        if a - 2 * b + c < 0:
            guess += 0.5 * (a - c) / (a - 2 * b + c) * (freqs[1] - freqs[0])
    centred = times - times.mean()

    def model(t, sine, cosine, frequency, offset, slope):
        phase = 2 * np.pi * frequency * t
        return sine * np.sin(phase) + cosine * np.cos(phase) + offset + slope * t

    basis = np.stack([np.sin(2 * np.pi * guess * centred), np.cos(2 * np.pi * guess * centred),
                      np.ones_like(centred), centred], axis=1)
    start = np.linalg.lstsq(basis, values, rcond=None)[0]
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("error", optimize.OptimizeWarning)
            popt, pcov = optimize.curve_fit(model, centred, values,
                                            p0=[start[0], start[1], guess, start[2], start[3]])
        frequency, stderr = abs(popt[2]), float(np.sqrt(pcov[2, 2]))
    except (RuntimeError, optimize.OptimizeWarning):
        frequency, stderr = guess, float(freqs[1] - freqs[0])
    return Frequency(float(frequency), stderr, float(significance),
                     float(frequency * (times[-1] - times[0])))


@dataclass
class Wake:
    """Where an obstacle's wake is: centre (time, 2) m, flow direction ``along`` and its
    normal ``across`` (unit vectors), free-stream speed U (m/s), diameter D (m)."""
    centre: np.ndarray
    along: np.ndarray
    across: np.ndarray
    speed: float
    diameter: float
    fluid: list


def wake(ds, obstacle, diameter=None, flow_speed=None):
    """The :class:`Wake` of group ``obstacle`` (see :func:`von_karman` for the definitions)."""
    fluid = [g for g in fluid_groups(ds) if g != obstacle]
    body = group_mask(ds, [obstacle])
    liquid = group_mask(ds, fluid)
    bx, by = ds["x"].values[body], ds["y"].values[body]
    centre = np.stack([nanmean(bx, axis=0), nanmean(by, axis=0)], axis=1)   # (time, 2)
    body_velocity = np.stack([nanmean(ds["vx"].values[body], axis=0),
                              nanmean(ds["vy"].values[body], axis=0)], axis=1)   # (time, 2)
    fx, fy = ds["x"].values[liquid], ds["y"].values[liquid]
    rx = ds["vx"].values[liquid] - body_velocity[:, 0]
    ry = ds["vy"].values[liquid] - body_velocity[:, 1]
    relative = np.array([nanmean(rx), nanmean(ry)])
    if not np.hypot(*relative) > 0:
        raise ValueError("the fluid does not move relative to the obstacle")
    along = relative / np.hypot(*relative)
    across = np.array([-along[1], along[0]])
    if diameter is None:
        span = (bx[:, 0] - centre[0, 0]) * across[0] + (by[:, 0] - centre[0, 1]) * across[1]
        diameter = float(np.ptp(span) + 2 * _contact_distance(_scene(ds), obstacle, fluid))
    if flow_speed is not None:
        speed = float(flow_speed)
    elif box_periods(ds)[int(np.argmax(np.abs(along)))] > 0:
        # periodic along the flow: what lies ahead is the wake of the last pass; the bulk speed
        speed = float(np.hypot(*relative))
    else:                        # mean relative speed of the fluid more than D ahead
        ahead = ((fx - centre[:, 0]) * along[0] + (fy - centre[:, 1]) * along[1]) < -diameter
        speed = float(nanmean((rx * along[0] + ry * along[1])[ahead])) if ahead.any() \
            else float(np.hypot(*relative))
    return Wake(centre, along, across, speed, float(diameter), fluid)


def probe_signal(field, geometry, distance=2.0):
    """Transverse velocity (m/s) per frame at ``distance`` D behind the obstacle, on its centreline."""
    x, y = field["x"].values, field["y"].values
    probe = geometry.centre + distance * geometry.diameter * geometry.along
    periodic = _periodic(field)
    return np.array([sample(field.u.values[t], x, y, *probe[t], periodic)[0] * geometry.across[0] +
                     sample(field.v.values[t], x, y, *probe[t], periodic)[0] * geometry.across[1]
                     for t in range(field.sizes["time"])])


def von_karman(ds, obstacle, diameter=None, flow_speed=None, probe_distance=2.0, field=None,
               cores=None):
    """Von Kármán street behind the group ``obstacle``, and its Strouhal number.

    Flow direction e: the mean fluid velocity relative to the obstacle over
    the run; speed U: the mean relative speed along e of the fluid more than D
    ahead of the obstacle, or of all the fluid if the box is periodic along
    the flow (ahead is then the wake of the previous pass); ``flow_speed``
    overrides it. D (``diameter``, m):
    by default the obstacle's extent across the flow plus twice the largest
    threshold between it and the fluid (the band fluid particles are kept
    out of). Passes when some frame has at least two cores on each side of
    the wake centreline (behind the obstacle, within two diameters of the
    line), one sign per side and opposite signs, and a transverse-velocity
    probe ``probe_distance`` D behind the obstacle on the centreline has a
    dominant frequency f (measured after t = 5 D / U, once the wake has
    formed). St = f D / U with the standard error of f; the
    lift (the obstacle's total force across the flow, ``group_force_*``)
    gives a second frequency. ``cores``: the field's cores per frame, if known.
    """
    geometry = wake(ds, obstacle, diameter, flow_speed)
    diameter, speed = geometry.diameter, geometry.speed
    along, across = geometry.along, geometry.across
    field = velocity_field(ds, groups=geometry.fluid) if field is None else field
    cores = _cores(field, cores)
    times = ds["time"].values

    street_frames = []
    arrangement = None
    for t in range(len(times)):
        upper, lower = [], []
        for core in cores[t]:
            offset = np.array([core.x, core.y]) - geometry.centre[t]
            s, q = offset @ along, offset @ across
            if s > 0.5 * diameter and abs(q) < WAKE_HALF_WIDTH * diameter:
                (upper if q > 0 else lower).append(core.sign)
        if (len(upper) >= ROW_CORES and len(lower) >= ROW_CORES and len(set(upper)) == 1
                and len(set(lower)) == 1 and upper[0] != lower[0]):
            street_frames.append(t)
            arrangement = "classical (clockwise row on the left of the flow)" if upper[0] < 0 \
                else "reversed (counter-clockwise row on the left of the flow)"
    formed = times >= times[0] + WAKE_FORMATION * diameter / speed
    shedding = dominant_frequency(times[formed],
                                  probe_signal(field, geometry, probe_distance)[formed])
    details = {"diameter_m": diameter, "flow_speed_m_s": speed, "flow_direction": along,
               "street_frames": len(street_frames), "arrangement": arrangement,
               "probe_distance_D": probe_distance,
               "spectrum_from_s": float(times[formed][0]) if formed.any() else None}
    _frequency_details(details, "probe", shedding, diameter, speed)
    if "group_force_x" in ds:
        names = [str(g) for g in ds["groups"].values]
        lift = (ds["group_force_x"].values[:, names.index(obstacle)] * across[0] +
                ds["group_force_y"].values[:, names.index(obstacle)] * across[1])
        _frequency_details(details, "lift", dominant_frequency(times[formed], lift[formed]),
                           diameter, speed)
    found = shedding is not None and shedding.valid
    passed = bool(street_frames) and found
    parts = [f"two rows of opposite-sign cores in {len(street_frames)} frames, {arrangement}"
             if street_frames else "no frame with two rows of opposite-sign cores behind the obstacle"]
    if found:
        parts.append(f"shedding at {shedding.frequency:.3g} ± {shedding.stderr:.2g} Hz, "
                     f"St = {details['probe_strouhal']:.3g} ± {details['probe_strouhal_stderr']:.2g}")
    elif shedding is None:
        parts.append("too few probe samples after the wake formed (t >= 5 D/U): no frequency")
    elif shedding.significance == 0:
        parts.append("the probe's transverse velocity does not vary: no shedding")
    else:
        parts.append(f"no shedding frequency at the probe (peak {shedding.significance:.1f}× the "
                     f"background, {shedding.cycles:.1f} cycles; needs {PEAK_SIGNIFICANCE:g}× "
                     f"and {MIN_CYCLES})")
    strouhal = details.get("probe_strouhal", np.nan) if found else np.nan
    return Verdict("von_karman", passed, strouhal, "1", "; ".join(parts), details)


def two_way_force(ds, obstacle, diameter=None, blocks=5):
    """Two-way forces: the fluid pushes back on ``obstacle`` (the paper's feedback, §3.1).

    Drag: the mean of the obstacle's total force (``group_force_*``) along
    the relative flow of :func:`wake`, over the second half of the run, with
    its standard error from ``blocks`` block means (the force is correlated
    in time); passes when the drag is positive and at least 3 standard errors.
    Also the lift (mean and rms across the flow), the mean torque and the
    drag coefficient C_d = F / (½ ρ U² D), ρ the fluid's mass per area.
    """
    if "group_force_x" not in ds:
        raise ValueError("the result has no group forces (it was written before mifluid stored "
                         "them): run the scene again")
    geometry = wake(ds, obstacle, diameter)
    index = [str(g) for g in ds["groups"].values].index(obstacle)
    force = np.stack([ds["group_force_x"].values[:, index], ds["group_force_y"].values[:, index]], 1)
    half = slice(len(force) // 2, None)
    drag_series = force[half] @ geometry.along
    lift_series = force[half] @ geometry.across
    means = [chunk.mean() for chunk in np.array_split(drag_series, blocks) if len(chunk)]
    drag = float(drag_series.mean())
    stderr = float(np.std(means, ddof=1) / np.sqrt(len(means))) if len(means) > 1 else np.inf
    liquid = group_mask(ds, geometry.fluid)
    area = float(np.prod(np.subtract(ds.attrs["box_upper"], ds.attrs["box_lower"])[:2]))
    density = float(ds["mass"].values[liquid].sum()) / area
    coefficient = drag / (0.5 * density * geometry.speed ** 2 * geometry.diameter)
    details = {"drag_N": drag, "drag_stderr_N": stderr, "lift_mean_N": float(lift_series.mean()),
               "lift_rms_N": float(lift_series.std()), "flow_speed_m_s": geometry.speed,
               "diameter_m": geometry.diameter, "drag_coefficient": coefficient}
    if "group_torque" in ds:
        details["torque_mean_N_m"] = float(ds["group_torque"].values[half, index].mean())
    passed = bool(drag > 0 and drag >= 3 * stderr)
    reason = (f"the fluid pushes back on {obstacle}: drag {drag:.3g} ± {stderr:.2g} N at "
              f"{geometry.speed:.3g} m/s (C_d = {coefficient:.3g})" if passed else
              f"no significant drag on {obstacle}: {drag:.3g} ± {stderr:.2g} N")
    return Verdict("two_way_force", passed, drag, "N", reason, details)


def _frequency_details(details, name, frequency, diameter, speed):
    if frequency is None:
        return
    details.update({f"{name}_frequency_hz": frequency.frequency,
                    f"{name}_frequency_stderr_hz": frequency.stderr,
                    f"{name}_peak_significance": frequency.significance,
                    f"{name}_cycles": frequency.cycles, f"{name}_valid": frequency.valid,
                    f"{name}_strouhal": frequency.frequency * diameter / speed,
                    f"{name}_strouhal_stderr": frequency.stderr * diameter / speed})


def _contact_distance(scene, obstacle, fluid):
    """Largest proximity threshold between ``obstacle`` and any group of ``fluid`` (m)."""
    distance = 0.0
    for interaction in scene.get("interactions", {}).values():
        for a, b in interaction.get("between", []):
            if {a, b} & {obstacle} and ({a, b} - {obstacle}) & set(fluid):
                distance = max(distance, interaction.get("de0", 0.0), interaction.get("dv0", 0.0))
    return distance


# ---- energy, density fronts --------------------------------------------------------------
def free_kinetic_energy(ds):
    """Σ ½ m v² over the free masses in each frame (J)."""
    free = ds["motion"].values == FREE
    speed2 = sum(ds[f"v{axis}"].values[free] ** 2 for axis in "xyz" if f"v{axis}" in ds)
    return 0.5 * np.nansum(ds["mass"].values[free, None] * speed2, axis=0)


def dissipation(ds):
    """Dissipation: the share of the energy put in that the run lost.

    Lost energy E(0) + W(t) − E(t) − E_out(t), E the kinetic energy of the
    free masses plus the elastic energy, W the energy put in (work of driven
    masses on the rest, energy brought by sources), E_out the kinetic energy
    carried out of the box by removed masses. Value: lost / (E(0) + max W).
    Also the mean dissipated power (W) and the e-folding rate of the free
    kinetic energy (1/s, a log-linear fit).
    """
    times = ds["time"].values
    kinetic = free_kinetic_energy(ds)
    energy = kinetic + ds["potential_energy"].values
    work = ds["work_in"].values
    carried_out = ds["energy_out"].values if "energy_out" in ds else 0.0
    lost = energy[0] + work - energy - carried_out
    supplied = energy[0] + max(float(work.max()), 0.0)
    fraction = float(lost[-1] / supplied) if supplied > 0 else np.nan
    positive = kinetic > 0
    rate = (-stats.linregress(times[positive], np.log(kinetic[positive])).slope
            if positive.sum() >= 3 else np.nan)
    duration = float(times[-1] - times[0])
    details = {"energy_lost_J": float(lost[-1]), "energy_supplied_J": supplied,
               "mean_power_W": float(lost[-1]) / duration if duration > 0 else np.nan,
               "kinetic_decay_rate_s-1": rate}
    passed = bool(fraction >= DISSIPATION_FRACTION)
    reason = (f"{100 * fraction:.1f} % of the energy put in is dissipated "
              f"({'at least' if passed else 'less than'} {100 * DISSIPATION_FRACTION:g} %)"
              if np.isfinite(fraction) else "no energy in the system")
    return Verdict("dissipation", passed, fraction, "1", reason, details)


def momentum_balance(ds):
    """Momentum balance of the free masses: P(t) − P(0) = Σ_e J_e(t).

    J_e the cumulative momentum each exchange gave them (the held masses'
    forces, gravity, the sources' emitted masses less their recoil on free
    objects, the masses removed at open sides). Value: the largest residual
    over the run relative to the largest momentum exchanged (|ΔP| + Σ |J_e|);
    details give each source's recoil impulse and the jet's momentum.
    """
    axes = [a for a in "xyz" if f"free_momentum_{a}" in ds]
    P = np.stack([ds[f"free_momentum_{a}"].values for a in axes], axis=-1)
    J = np.stack([ds[f"momentum_exchange_{a}"].values for a in axes], axis=-1)  # (t, e, D)
    residual = np.linalg.norm(P - P[0] - J.sum(axis=1), axis=-1)
    scale = np.linalg.norm(P - P[0], axis=-1) + np.linalg.norm(J, axis=-1).sum(axis=-1)
    value = float(residual.max() / scale.max()) if scale.max() > 0 else 0.0
    details = {f"exchange_{name}_N_s": np.linalg.norm(J[-1, e]).item()
               for e, name in enumerate(ds["exchange"].values)}
    if "sources" in ds.coords:
        for k, name in enumerate(ds["sources"].values):
            details[f"recoil_{name}_N_s"] = [float(ds[f"source_impulse_{a}"][-1, k]) for a in axes]
            details[f"emitted_{name}"] = int(ds["source_emitted"][-1, k])
    passed = bool(value <= MOMENTUM_TOLERANCE)
    reason = (f"momentum of the free masses {'balances' if passed else 'does not balance'} what "
              f"was given to them: residual {value:.2g} of the {scale.max():.3g} N s exchanged")
    return Verdict("momentum_balance", passed, value, "1", reason, details)


def feedback(ds, reference, group):
    """Feedback: the object ``group`` moves differently in this fluid than in ``reference``
    (the same scene in another fluid, e.g. without the object-fluid contact).

    Value: the largest distance between the group's centre of mass in the two
    runs (m), at the output times where it exists in both; passes when it reaches
    ``FEEDBACK_SHARE`` of the object's size (its largest extent at t = 0, or
    the distance it travels in the reference if it is a single mass).
    """
    here, there = centre_track(ds, group), centre_track(reference, group)
    times = np.intersect1d(np.round(ds["time"].values, 9), np.round(reference["time"].values, 9))
    if len(times) < 2:
        raise ValueError("the run and its reference share fewer than two output times")
    pick = lambda d, track: track[np.searchsorted(np.round(d["time"].values, 9), times)]
    a, b = pick(ds, here), pick(reference, there)
    both = np.all(np.isfinite(a) & np.isfinite(b), axis=1)      # the object exists in both runs
    if both.sum() < 2:
        raise ValueError(f"{group} exists in both runs at fewer than two output times")
    times, a, b = times[both], a[both], b[both]
    gap = np.linalg.norm(a - b, axis=1)
    chosen = group_mask(ds, [group])
    start = np.stack([ds[axis].values[chosen, 0] for axis in "xy"], axis=1)
    size = float(np.max(np.ptp(start, axis=0)))
    if size == 0:
        size = float(np.max(np.linalg.norm(b - b[0], axis=1)))
    worst = int(np.argmax(gap))
    passed = bool(gap[worst] >= FEEDBACK_SHARE * size)
    reason = (f"{group}'s path {'departs' if passed else 'stays within'} {gap[worst]:.3g} m "
              f"(at t = {times[worst]:.3g} s) from its path in the reference fluid "
              f"({'at least' if passed else 'less than'} {FEEDBACK_SHARE:g} × its size {size:.3g} m)")
    details = {"size_m": size, "time_of_largest_gap_s": float(times[worst]),
               "final_gap_m": float(gap[-1]),
               "centre_final_m": a[-1].tolist(), "reference_centre_final_m": b[-1].tolist()}
    return Verdict("feedback", passed, float(gap[worst]), "m", reason, details)


def centre_track(ds, group):
    """Centre of mass (time, 2) of a group's existing masses (m; NaN when none exists)."""
    chosen = group_mask(ds, [group])
    mass = ds["mass"].values[chosen, None]
    xy = np.stack([ds[axis].values[chosen] for axis in "xy"], axis=-1)     # (n, t, 2)
    weight = np.where(np.isfinite(xy[..., 0]), mass, 0.0)
    total = weight.sum(axis=0)[:, None]
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.where(total > 0, np.nansum(xy * weight[..., None], axis=0) / total, np.nan)


def shock(ds, direction=(1.0, 0.0), groups=None, smoothing=None):
    """Shock: a density front that travels along ``direction``, and its speed.

    The free particles are counted in slabs of width 2h across ``direction``
    (h the default smoothing length); the front is the farthest slab along
    ``direction`` whose count exceeds the first frame's median by 5 standard
    deviations (the larger of the Poisson √median and 1.4826 × the median
    absolute deviation). Passes when a front is found in at least 3 frames
    and moves: its fitted speed is at least 3 standard errors from zero and
    it travels at least two slabs.
    """
    groups = fluid_groups(ds) if groups is None else groups
    chosen = group_mask(ds, groups)
    along = np.asarray(direction, float)[:2]
    along = along / np.hypot(*along)
    x, y = ds["x"].values[chosen], ds["y"].values[chosen]
    times = ds["time"].values
    lower = np.asarray(ds.attrs["box_lower"], float)[:2]
    upper = np.asarray(ds.attrs["box_upper"], float)[:2]
    if smoothing is None:
        smoothing = default_smoothing(np.stack([x[:, 0], y[:, 0]], axis=1), lower, upper)
    corners = np.array([[lower[0], lower[1]], [lower[0], upper[1]],
                        [upper[0], lower[1]], [upper[0], upper[1]]]) @ along
    width = 2.0 * smoothing
    edges = np.arange(corners.min(), corners.max() + width, width)
    centres = 0.5 * (edges[1:] + edges[:-1])
    s = x * along[0] + y * along[1]
    counts = np.array([np.histogram(s[:, t][np.isfinite(s[:, t])], edges)[0]
                       for t in range(len(times))])
    ambient = float(np.median(counts[0]))
    spread = 1.4826 * float(np.median(np.abs(counts[0] - ambient)))
    threshold = ambient + FRONT_SIGMAS * max(np.sqrt(ambient), spread)
    front = np.array([centres[row > threshold].max() if np.any(row > threshold) else np.nan
                      for row in counts])
    found = np.isfinite(front)
    details = {"frames_with_front": int(found.sum()), "slab_width_m": width,
               "ambient_count": ambient, "threshold_count": threshold,
               "peak_density_ratio": float(counts.max() / ambient) if ambient > 0 else np.nan}
    if found.sum() < 3:
        reason = f"no travelling density front (a front in {found.sum()} frames, needs 3)"
        return Verdict("shock", False, np.nan, "m s-1", reason, details)
    fit = stats.linregress(times[found], front[found])
    travelled = abs(fit.slope) * float(np.ptp(times[found]))
    details.update(speed_stderr_m_s=fit.stderr, travelled_m=travelled,
                   front_start_m=float(front[found][0]), front_end_m=float(front[found][-1]))
    moving = abs(fit.slope) >= 3 * fit.stderr and travelled >= 2 * width
    reason = (f"a density front travels at {fit.slope:.3g} ± {fit.stderr:.2g} m/s over "
              f"{travelled:.3g} m" if moving else
              f"a density excess is found but does not travel (speed {fit.slope:.3g} ± "
              f"{fit.stderr:.2g} m/s over {travelled:.3g} m)")
    return Verdict("shock", bool(moving), float(fit.slope), "m s-1", reason, details)


# ---- all applicable criteria -------------------------------------------------------------
def analyze(ds, layers=None, obstacle=None, until=None, direction=(1.0, 0.0), diameter=None):
    """Every criterion that applies to a result: a list of :class:`Verdict`.

    Always dissipation, and the momentum balance when the scene has sources; in 2D also curls, laminar (before ``until``) and shock
    (along ``direction``); Kelvin-Helmholtz when ``layers`` are named or the
    result has exactly two free groups; Von Kármán and the two-way force
    when an ``obstacle`` group is named.
    """
    verdicts = [dissipation(ds)]
    if "sources" in ds.coords:
        verdicts.append(momentum_balance(ds))
    if int(ds.attrs.get("dimension", 2)) != 2:
        return verdicts
    free = fluid_groups(ds)
    if layers is None and len(free) == 2:
        layers = free
    if layers is not None:
        layers = _two_layers(ds, layers)
    if obstacle is not None:
        group_mask(ds, [obstacle])
    field = velocity_field(ds, groups=free, colour=layers[0] if layers else None)
    cores = _cores(field, None)
    verdicts += [curls(ds, field, cores), laminar(ds, until, field, cores), shock(ds, direction)]
    if layers is not None:
        same = set(layers) == set(free)
        verdicts.append(kelvin_helmholtz(ds, layers, field if same else None,
                                         cores if same else None))
    if obstacle is not None:
        same = obstacle not in free
        verdicts.append(von_karman(ds, obstacle, diameter=diameter, field=field if same else None,
                                   cores=cores if same else None))
        verdicts.append(two_way_force(ds, obstacle, diameter))
    return verdicts


def write_verdicts(verdicts, prefix):
    """Write verdicts as ``PREFIX.csv`` (details as JSON text) and ``PREFIX.json``, atomically."""
    rows = [v.row() for v in verdicts]
    buffer = io.StringIO()
    writer = csv.DictWriter(buffer, fieldnames=list(Verdict.__dataclass_fields__), lineterminator="\n")
    writer.writeheader()
    writer.writerows(rows)
    prefix = str(prefix)
    return (write_text(buffer.getvalue(), prefix + ".csv"),
            write_text(json.dumps([v.to_json() for v in verdicts], indent=1) + "\n", prefix + ".json"))

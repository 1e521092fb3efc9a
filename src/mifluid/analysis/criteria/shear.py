"""Kelvin-Helmholtz roll-up of a shear layer between two labelled layers."""

import numpy as np

from ...errors import AnalysisError
from ...geometry import nearest_image
from ...io import trajectory
from ..fields import velocity_field
from ..signals import exponential_stretch, line_fit, nanmean
from ..thresholds import CROSSING_BAND, KH_BOX_FRACTION, KH_OVERTURN_FRACTION, ROW_CORES
from .verdict import Verdict
from .vortex import frame_cores, kernel_support

# Michalke (1964), tanh layer: most unstable k δω and its temporal growth rate ω_i δω / ΔU
KH_WAVENUMBER, KH_GROWTH = 0.889, 0.190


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


def kelvin_helmholtz(ds, layers=None, field=None, cores=None, viscosity=None, sound_speed=None):
    """Kelvin-Helmholtz roll-up between two layers stacked in y, flowing along x.

    Passes when the interface overturns (a column crosses it more often than
    the columns typically did at the first frame, over at least the kernel
    support and a tenth of the dominant wavelength: a billow) and a row of at
    least two cores lies on the interface (mean colour over the core within
    1/4..3/4) with the sense of rotation of the initial shear at their height. Measured beside
    the tanh-layer theory: ΔU and δω = ΔU / max |dū/dy| at the first frame;
    the dominant mode of the transverse velocity along the interface, its
    wavelength (theory 2π δω / 0.889) and growth rate (theory 0.190 ΔU / δω);
    the spreading rate dδω/dt / ΔU over the second half of the run
    (self-similar layers: 0.08–0.09). With the fluid's ``viscosity`` ν (m²/s) and
    ``sound_speed`` c (m/s), measured in its own state, the layer's Reynolds number
    Re_δ = ΔU δω / ν and convective Mach number M_c = ΔU / (2 c) are reported: the
    inviscid theory holds for Re_δ ≫ 1 and M_c ≪ 1.
    """
    layers = two_layers(ds, layers)
    if field is None or "colour" not in field:
        field, cores = velocity_field(ds, groups=list(layers), colour=layers[0]), None
    cores = frame_cores(field, cores)
    x, y = field["x"].values, field["y"].values
    dx, dy = x[1] - x[0], y[1] - y[0]
    times = field["time"].values
    colour, u, v, omega = (field[n].values for n in ("colour", "u", "v", "vorticity"))
    support = kernel_support(field)
    periods = trajectory.periods(ds)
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
    spreading = (line_fit(times[half], thickness[half]).slope / delta_u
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
        "spreading_rate": spreading, "spreading_rate_reference": "0.08-0.09",
        "reynolds_delta": delta_u * d0 / viscosity if viscosity else None,
        "convective_mach": delta_u / (2 * sound_speed) if sound_speed else None}
    box_length = len(x) * dx
    eddies = mode["index"] >= 1 and wavelength <= KH_BOX_FRACTION * box_length
    details.update(box_length_m=box_length,
                   wavelength_over_theory=wavelength / details["wavelength_theory_m"]
                   if d0 > 0 else np.nan)
    billow = eddies and widths.max() >= KH_OVERTURN_FRACTION * wavelength
    passed = bool(overturned.any() and rows.any() and eddies and billow)
    parts = [f"interface overturns over {widths.max():.3g} m (support {support:.3g} m)"
             if overturned.any() else
             f"interface never overturns (widest multi-valued stretch {widths.max():.3g} m, "
             f"needs {support:.3g} m)",
             f"a row of {row_counts.max()} same-sign cores on the interface" if rows.any() else
             f"at most {row_counts.max()} same-sign core(s) on the interface (a row needs "
             f"{ROW_CORES})"]
    if not eddies:
        parts.append(f"no row of eddies: the dominant wavelength {wavelength:.3g} m is more than "
                     f"{KH_BOX_FRACTION:g} of the box ({box_length:.3g} m)" if mode["index"] else
                     "no dominant mode along the interface")
    else:
        parts.append(f"dominant wavelength {wavelength:.3g} m, "
                     f"{details['wavelength_over_theory']:.2g} × the most unstable "
                     f"2π δω / 0.889 = {details['wavelength_theory_m']:.3g} m")
        if overturned.any() and not billow:
            parts.append(f"no billow: the overturned stretch is less than "
                         f"{KH_OVERTURN_FRACTION:g} of the wavelength")
    if np.isfinite(mode["growth"]):
        parts.append(f"it grows at {mode['growth']:.3g}/s "
                     f"(tanh theory {details['growth_rate_theory_s-1']:.3g}/s)")
    return Verdict("kelvin_helmholtz", passed, float(widths.max()), "m", "; ".join(parts), details)


def _disc_mean(values, x, y, core, periods):
    """Mean of a (y, x) grid over the nodes within a core's radius of its centre."""
    X, Y = np.meshgrid(x, y)
    inside = np.hypot(nearest_image(X - core.x, periods[0]),
                      nearest_image(Y - core.y, periods[1])) <= core.radius
    return float(nanmean(values[inside])) if inside.any() else np.nan


def two_layers(ds, layers):
    """The two layers named (checked against the result's groups), or the result's two free
    groups when none are named."""
    if layers is None:
        free = trajectory.fluid_groups(ds)
        if len(free) != 2:
            raise AnalysisError(f"name the two layers (the result has free groups {', '.join(free)})")
        layers = free
    layers = tuple(layers)
    trajectory.group_mask(ds, layers)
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

"""Effective viscosity and sound speed of a particle fluid, measured by waves.

The fluid of one group of a scene (its mass, density, placement and
interactions) fills a periodic square box; a transverse velocity
vx = A sin(k y), k = 2π / L, is imposed and its amplitude a(t) (the projection
of vx on the initial mode) followed. A viscous fluid decays as
a(t) = A exp(−ν k² t); a fluid with shear rigidity (a lattice held by
buffers) oscillates, a(t) = A e^(−γt) (cos ωt − (γ/ω) sin ωt) with
γ = ν k² / 2, and has a shear-wave speed c = √(ω² + γ²) / k. A longitudinal wave vx = A sin(k x)
oscillates the same way at the sound speed (:func:`sound_wave_speed`).

Beside it, the 2D estimate for the thresholded viscous part alone with
uncorrelated positions (pair density ρ²) and affine relative velocities,
η ≈ z ρ² π dv0⁴ / 32 (kg/s, the 2D dynamic viscosity) and ν = η / (m ρ)
(m²/s). It gives the decay rate of the first steps exactly; afterwards the
particles' velocities relax away from the affine field and a viscous gas
decays about half as fast (tests/test_viscosity.py): measure, don't trust it.
"""

import numpy as np
from scipy import optimize

from ..io import trajectory
from .criteria import Verdict
from .signals import line_fit

VISCOUS_TYPES = ("viscous", "visco_elastic_buffer")
# A mode whose amplitude goes below −0.2 a0 oscillates (an elastic fluid); one that decays
# is fitted log-linearly up to where it has fallen by e² (after that the noise of the
# particles' own motion dominates it), over at least 5 frames.
OSCILLATION, DECAY_FRAMES = 0.2, 5


def viscosity_estimate(z, dv0, density, mass):
    """ν ≈ z ρ π dv0⁴ / (32 m) (m²/s) for viscous pairs z (N·s/m) within dv0 (m), ρ in 1/m²."""
    return z * density * np.pi * dv0 ** 4 / (32.0 * mass)


def mode_amplitude(ds, chosen, velocity, along):
    """a(t) = 2 ⟨v sin(k x + φ)⟩ over the ``chosen`` particles: the amplitude of the mode
    sin(k x + φ) of the velocity component ``velocity`` ("vx", "vy") along the coordinate
    ``along`` ("x", "y"), k = 2π / box length on that axis, φ the phase at the first frame.
    Returns (k in 1/m, a(t) in m/s)."""
    axis = "xyz".index(along)
    k = 2 * np.pi / float(trajectory.box(ds).length[axis])
    x, v = ds[along].values[chosen], ds[velocity].values[chosen]
    sine = 2 * np.nanmean(v * np.sin(k * x), axis=0)
    cosine = 2 * np.nanmean(v * np.cos(k * x), axis=0)
    phase = np.arctan2(cosine[0], sine[0])
    return k, sine * np.cos(phase) + cosine * np.sin(phase)


def damped_oscillation(times, amplitude):
    """Fit a(t) = a0 e^(−γt) (cos ωt − (γ/ω) sin ωt) (a velocity mode started from rest
    positions); returns γ (1/s), ω (rad/s) and the standard error of γ. The fit starts from
    the first zero crossing (ω t = π/2) or, if a periodogram peak is above that frequency
    (a noisy record crosses zero early), from the peak."""
    def model(t, a, g, w):
        return a * np.exp(-g * t) * (np.cos(w * t) - g / w * np.sin(w * t))
    crossing = times[np.argmax(amplitude <= 0)]
    omega = np.pi / (2 * max(crossing, 1e-9))
    spectrum = np.abs(np.fft.rfft(amplitude - amplitude.mean(), 8 * len(amplitude)))
    frequencies = 2 * np.pi * np.fft.rfftfreq(8 * len(amplitude), times[1] - times[0])
    peak = frequencies[np.argmax(spectrum[1:]) + 1]
    omega = peak if peak < omega else omega
    popt, pcov = optimize.curve_fit(model, times, amplitude,
                                    p0=[amplitude[0], 0.1 * omega, omega], maxfev=20000)
    return popt[1], abs(popt[2]), np.sqrt(pcov[1, 1])


def shear_wave_viscosity(ds, groups=None):
    """Viscosity from the decay of the mode sin(k y + φ), k = 2π / box height, of vx
    (:func:`mode_amplitude`).

    If a(t) decays without oscillating (never below −0.2 a0): ν = −d ln a/dt / k²,
    log-linear up to where it has fallen by e²; otherwise the damped-oscillation
    fit of the module docstring gives ν = 2γ/k² and the shear-wave speed. Passes when the wave decayed by at least a factor e over
    the record (so the value is measured, not extrapolated).
    """
    groups = trajectory.fluid_groups(ds) if groups is None else groups
    chosen = trajectory.group_mask(ds, groups)
    k, amplitude = mode_amplitude(ds, chosen, "vx", "y")
    times = ds["time"].values - float(ds["time"].values[0])
    a0 = amplitude[0]
    details = {"wavenumber_m-1": k, "initial_amplitude_m_s": a0,
               "estimate_nu_m2_s": _estimate(ds, chosen)}
    below = np.flatnonzero(amplitude < a0 * np.exp(-2.0))
    cut = int(below[0]) if len(below) else len(amplitude)      # decayed by e², or the record
    oscillates = np.min(amplitude) < -OSCILLATION * a0
    if not oscillates and cut >= DECAY_FRAMES and np.all(amplitude[:cut] > 0):
        fit = line_fit(times[:cut], np.log(amplitude[:cut]))
        gamma, nu, stderr = -fit.slope, -fit.slope / k ** 2, fit.stderr / k ** 2
        decayed = amplitude[cut - 1] <= a0 / np.e or cut < len(amplitude)
        details.update(model="viscous decay", r_squared=fit.rvalue ** 2,
                       fit_end_s=float(times[cut - 1]))
    else:
        gamma, omega, gamma_error = damped_oscillation(times, amplitude)
        nu, stderr = 2 * gamma / k ** 2, 2 * gamma_error / k ** 2
        decayed = gamma * times[-1] >= 1.0
        details.update(model="damped shear oscillation (elastic)",
                       shear_wave_speed_m_s=float(np.hypot(omega, gamma) / k))
    details.update({"nu_stderr_m2_s": stderr, "decay_rate_s-1": gamma,
                    "duration_s": float(times[-1])})
    estimate = details["estimate_nu_m2_s"]
    versus = f" (estimate {estimate:.3g} m²/s)" if np.isfinite(estimate) else ""
    if decayed:
        reason = f"{details['model']}: ν = {nu:.3g} ± {stderr:.2g} m²/s{versus}"
    else:
        details["nu_upper_bound_m2_s"] = 1 / (k * k * times[-1])
        reason = (f"the shear wave decays by less than a factor e in {times[-1]:.3g} s: ν ≲ "
                  f"{details['nu_upper_bound_m2_s']:.3g} m²/s, fitted {nu:.3g} m²/s{versus}")
    return Verdict("viscosity", bool(decayed and nu > 0), nu, "m2 s-1", reason, details)


def sound_wave_speed(ds, groups=None):
    """Sound speed from a longitudinal wave: the mode sin(k x + φ) of vx, k = 2π / box width,
    started from the rest positions, oscillates as a damped sound wave (the fit of
    :func:`damped_oscillation`), c = √(ω² + γ²) / k. A mode that decays without changing
    sign carries no sound (a fluid without pressure): no speed, and the verdict fails.
    Passes when the record holds at least one period."""
    groups = trajectory.fluid_groups(ds) if groups is None else groups
    chosen = trajectory.group_mask(ds, groups)
    k, amplitude = mode_amplitude(ds, chosen, "vx", "x")
    times = ds["time"].values - float(ds["time"].values[0])
    details = {"wavenumber_m-1": k, "initial_amplitude_m_s": amplitude[0],
               "duration_s": float(times[-1]), "method": "damped longitudinal wave, "
               "c = sqrt(omega^2 + gamma^2) / k"}
    if np.all(amplitude > 0):
        return Verdict("sound_speed", False, float("nan"), "m s-1",
                       f"the longitudinal wave decays in {times[-1]:.3g} s without oscillating: "
                       "no sound (no pressure)", details)
    gamma, omega, _ = damped_oscillation(times, amplitude)
    speed = float(np.hypot(omega, gamma) / k)
    periods = omega * times[-1] / (2 * np.pi)
    details.update({"decay_rate_s-1": gamma, "angular_frequency_s-1": omega, "periods": periods})
    enough = periods >= 1.0
    reason = (f"c = {speed:.3g} m/s from {periods:.2g} periods of a wave of length "
              f"{2 * np.pi / k:.3g} m" + ("" if enough else ": less than one period recorded"))
    return Verdict("sound_speed", bool(enough), speed, "m s-1", reason, details)


def _estimate(ds, chosen):
    """The ν estimate of the module docstring for the chosen particles (NaN if no viscous pair)."""
    if "scene" not in ds.attrs:
        return np.nan
    scene = trajectory.scene(ds)
    names = set(np.array(trajectory.group_names(ds))[np.unique(ds["group"].values[chosen])])
    area = float(np.prod(trajectory.box(ds).length[:2]))
    density = chosen.sum() / area
    mass = float(np.mean(ds["mass"].values[chosen]))
    return sum(viscosity_estimate(entry["z"], entry["dv0"], density, mass)
               for entry in scene["interactions"].values() if entry["type"] in VISCOUS_TYPES
               and any(set(pair) <= names for pair in entry["between"]))

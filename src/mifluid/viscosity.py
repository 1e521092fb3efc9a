"""Effective viscosity of a particle fluid, measured by the decay of a shear wave.

The fluid of one group of a scene (its mass, density, placement and
interactions) fills a periodic square box; a transverse velocity
vx = A sin(k y), k = 2π / L, is imposed and its amplitude a(t) (the projection
of vx on the initial mode) followed. A viscous fluid decays as
a(t) = A exp(−ν k² t); a fluid with shear rigidity (a lattice held by
buffers) oscillates, a(t) = A e^(−γt) (cos ωt − (γ/ω) sin ωt) with
γ = ν k² / 2, and has a shear-wave speed c = √(ω² + γ²) / k.

Beside it, the 2D estimate for the thresholded viscous part alone with
uncorrelated positions (pair density ρ²) and affine relative velocities,
η ≈ z ρ² π dv0⁴ / 32 (kg/s, the 2D dynamic viscosity) and ν = η / (m ρ)
(m²/s). It gives the decay rate of the first steps exactly; afterwards the
particles' velocities relax away from the affine field and a viscous gas
decays about half as fast (tests/test_viscosity.py): measure, don't trust it.
"""

import numpy as np
import yaml
from scipy import optimize, stats

from .model import build_system
from .phenomena import Verdict, fluid_groups, group_mask
from .scene import load_scene
from .simulation import Simulation

VISCOUS_TYPES = ("viscous", "visco_elastic_buffer")


def viscosity_estimate(z, dv0, density, mass):
    """ν ≈ z ρ π dv0⁴ / (32 m) (m²/s) for viscous pairs z (N·s/m) within dv0 (m), ρ in 1/m²."""
    return z * density * np.pi * dv0 ** 4 / (32.0 * mass)


def group_density(scene, group):
    """Number density (1/m²) of a group as placed: from its lattice or random placement."""
    place = scene["groups"][group]["place"]
    if place["type"] == "lattice":
        spacing = place["spacing"]
        return 2.0 / (np.sqrt(3.0) * spacing ** 2) if place["arrangement"] == "hex" else 1.0 / spacing ** 2
    system = build_system(scene)
    count = int(np.sum(system.group == system.group_names.index(group)))
    if place["type"] == "random":
        return count / float(np.prod(np.subtract(place["upper"], place["lower"])))
    return count / float(np.prod(system.box.length))


def shear_wave_scene(scene, group, particles=1500, max_duration=10.0):
    """A periodic-box scene of ``group``'s fluid (``scene``: a path, dict or Scene) for the
    shear-wave measurement.

    Box side L so that about ``particles`` masses fill it (at least twice the
    largest threshold); duration two e-foldings of the estimated viscosity
    (at most ``max_duration`` s). The wave itself is imposed by
    :func:`measure_viscosity`.
    """
    scene = load_scene(scene)
    if scene["dimension"] != 2:
        raise ValueError("the shear-wave measurement is 2D")
    source = scene["groups"][group]
    density = group_density(scene, group)
    interactions = {name: {**entry, "between": [["fluid", "fluid"]]}
                    for name, entry in scene["interactions"].items()
                    if [group, group] in [list(pair) for pair in entry["between"]]}
    cutoff = max([entry.get(key, 0.0) for entry in interactions.values()
                  for key in ("de0", "dv0", "within")] + [0.0])
    side = max(np.sqrt(particles / density), 2.2 * cutoff)
    place = dict(source["place"])
    if place["type"] == "lattice":
        place.update(lower=[0.0, 0.0], upper=[side, side])
    else:
        place = {"type": "random", "lower": [0.0, 0.0], "upper": [side, side],
                 "count": int(round(density * side * side))}
    estimate = sum(viscosity_estimate(entry["z"], entry["dv0"], density, source["mass"])
                   for entry in interactions.values() if entry["type"] in VISCOUS_TYPES)
    k = 2 * np.pi / side
    duration = min(max_duration, 2.0 / (estimate * k * k)) if estimate > 0 else max_duration
    return {"name": f"{scene['name']}_{group}_shear_wave",
            "description": f"shear-wave viscosity measurement of group {group} of {scene['name']}",
            "dimension": 2, "time_step": scene["time_step"], "integrator": scene["integrator"],
            "duration": duration,
            "output_interval": duration / 100, "seed": scene["seed"],
            "box": {"lower": [0.0, 0.0], "upper": [side, side], "periodic": [True, True]},
            "groups": {"fluid": {"mass": source["mass"], "place": place}},
            "interactions": interactions}


def measure_viscosity(scene, group, particles=1500, amplitude=0.05, max_duration=10.0,
                      threads=None, progress=False, check_stability=True):
    """Run the shear-wave measurement of ``group`` of ``scene`` (a path, dict or Scene).

    Returns ``(verdict, dataset)``: the :func:`shear_wave_viscosity` verdict and the run.
    """
    wave = shear_wave_scene(scene, group, particles, max_duration)
    sim = Simulation.from_dict(wave, threads=threads, check_stability=check_stability)
    k = 2 * np.pi / wave["box"]["upper"][1]
    velocities = np.zeros((sim.n, 2))
    velocities[:, 0] = amplitude * np.sin(k * sim.positions[:, 1])
    sim.set_velocities(velocities)
    dataset = sim.run(progress=progress)
    return shear_wave_viscosity(dataset), dataset


def shear_wave_viscosity(ds, groups=None):
    """Viscosity from the decay of the mode sin(k y + φ), k = 2π / box height, of vx.

    a(t) = 2 ⟨vx sin(k y + φ)⟩ over the particles, φ the phase at the first
    frame. If a(t) keeps its sign: ν = −d ln a/dt / k² (log-linear fit);
    otherwise the damped-oscillation fit of the module docstring gives ν = 2γ/k²
    and the shear-wave speed. Passes when the wave decayed by at least a factor
    e over the record (so the value is measured, not extrapolated).
    """
    groups = fluid_groups(ds) if groups is None else groups
    chosen = group_mask(ds, groups)
    height = float(ds.attrs["box_upper"][1] - ds.attrs["box_lower"][1])
    k = 2 * np.pi / height
    times = ds["time"].values - float(ds["time"].values[0])
    y, vx = ds["y"].values[chosen], ds["vx"].values[chosen]
    sine = 2 * np.nanmean(vx * np.sin(k * y), axis=0)
    cosine = 2 * np.nanmean(vx * np.cos(k * y), axis=0)
    phase = np.arctan2(cosine[0], sine[0])
    amplitude = sine * np.cos(phase) + cosine * np.sin(phase)
    a0 = amplitude[0]
    details = {"wavenumber_m-1": k, "initial_amplitude_m_s": a0,
               "estimate_nu_m2_s": _estimate(ds, chosen)}
    if np.all(amplitude > 0):
        fit = stats.linregress(times, np.log(amplitude))
        gamma, nu, stderr = -fit.slope, -fit.slope / k ** 2, fit.stderr / k ** 2
        decayed = amplitude[-1] <= a0 / np.e
        details.update(model="viscous decay", r_squared=fit.rvalue ** 2)
    else:
        def model(t, a, g, w):
            return a * np.exp(-g * t) * (np.cos(w * t) - g / w * np.sin(w * t))
        crossing = times[np.argmax(amplitude <= 0)]
        popt, pcov = optimize.curve_fit(model, times, amplitude,
                                        p0=[a0, 0.1 / max(crossing, 1e-9), np.pi / (2 * crossing)])
        _, gamma, omega = popt
        nu, stderr = 2 * gamma / k ** 2, 2 * np.sqrt(pcov[1, 1]) / k ** 2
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
        reason = (f"the shear wave decays by less than a factor e in {times[-1]:.3g} s: ν ≲ "
                  f"{1 / (k * k * times[-1]):.3g} m²/s, fitted {nu:.3g} m²/s{versus}")
    return Verdict("viscosity", bool(decayed and nu > 0), nu, "m2 s-1", reason, details)


def _estimate(ds, chosen):
    """The ν estimate of the module docstring for the chosen particles (NaN if no viscous pair)."""
    if "scene" not in ds.attrs:
        return np.nan
    scene = yaml.safe_load(ds.attrs["scene"])
    names = set(np.array(ds["group"].attrs["flag_meanings"].split())[
        np.unique(ds["group"].values[chosen])])
    area = float(np.prod(np.subtract(ds.attrs["box_upper"], ds.attrs["box_lower"])[:2]))
    density = chosen.sum() / area
    mass = float(np.mean(ds["mass"].values[chosen]))
    return sum(viscosity_estimate(entry["z"], entry["dv0"], density, mass)
               for entry in scene["interactions"].values() if entry["type"] in VISCOUS_TYPES
               and any(set(pair) <= names for pair in entry["between"]))

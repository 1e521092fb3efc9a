"""The flow curve of a scene's fluid: shear stress against shear rate in a steady forced shear.

The fluid of one group (its mass, placement, velocity noise and interactions, temperature
included) fills a periodic square box of side L (:func:`.waves.fluid_sample`). Two bands of
width b = L / 10, centred at y = L/4 and 3L/4, are held at mean velocities +U and −U along x
(scene ``forcing`` with a region: a uniform body force on each band, adjusted every step), so
the two gaps between them, of width g = L/2 − b, shear at the nominal rate 2U / g. From the
second half of the run (the shear formed: momentum diffuses across a gap in g² / ν):

- the profile u(y), the mean vx of the masses in bins half a spacing high;
- the shear rate γ̇ (1/s): |du/dy| fitted in the middle 70 % of each gap, with the fit's r²
  (a linear profile: a simple shear; a plug or shear bands: not one);
- the shear stress σ (N/m, a 2D stress): the power the forcing puts in, P = dW/dt (J/s, the
  slope of the work put in), is what the shear dissipates, P = L ∫ |τ u'| dy; a uniform body
  force on each band makes |τ| = σ in the gaps, falling linearly to 0 at the bands' middles,
  so σ = P / (L ∫ φ |u'| dy), φ that shape; its error from the scatter of P over four blocks;
- the apparent kinematic viscosity ν = σ / (ρ γ̇), ρ the fluid's mass density (kg/m²).

In a thermal fluid (a viscous interaction with a temperature) holding a band's mean velocity
also takes out the random momentum the thermostat puts into it, a power that does not depend
on U and is never positive: it is measured once in the same cell with the bands held at rest
and subtracted from P at every rate (``rest_power_w``).

:func:`fit_flow_curve` fits σ = σ_y + K γ̇ⁿ (Herschel-Bulkley; σ_y the yield stress, n < 1
shear-thinning, n = 1 and σ_y = 0 Newtonian) with each parameter's error, and gives ν at a
chosen shear rate (the flow's U / D) from the fit.
"""

import numpy as np
from scipy.optimize import curve_fit

from ..engine import BlowUp, Simulation, UnstableScene
from ..scene import load_scene
from .waves import fluid_sample, group_density

BAND_SHARE = 0.1        # the bands' width b as a share of the box side L
GAP_MIDDLE = 0.7        # the share of each gap whose profile is fitted (away from the bands)
BLOCKS = 4              # blocks of the second half for the stress's error
FLOW_CURVE_DURATION = 80.0   # s of forced shear per rate (the gaps of a 0.8 m box: g²/ν ~ 30 s)


def shear_cell(scene, group, rate, particles=400, duration=FLOW_CURVE_DURATION):
    """The scene dict of a forced shear of ``group``'s fluid at the nominal ``rate`` (1/s)."""
    sample = fluid_sample(scene, group, particles, duration=duration, kind="flow_curve")
    side = sample["box"]["upper"][0]
    band, gap = BAND_SHARE * side, side / 2 - BAND_SHARE * side
    speed = rate * gap / 2
    sample["forcing"] = {
        name: {"groups": ["fluid"], "axis": "x", "velocity": sign * speed,
               "region": {"lower": [0.0, centre - band / 2], "upper": [side, centre + band / 2]}}
        for name, sign, centre in (("upper_band", 1.0, side / 4), ("lower_band", -1.0, 3 * side / 4))}
    sample["description"] = (f"forced shear of group {group} at {rate:.3g} 1/s (bands at "
                             f"±{speed:.3g} m/s)")
    return sample


def stress_weight(y, side):
    """φ(y): |τ| / σ across the periodic cell of :func:`shear_cell` (1 in the gaps, falling
    linearly to 0 at the bands' middles y = L/4 and 3L/4)."""
    half_band = BAND_SHARE * side / 2
    distance = np.minimum(np.abs(y - side / 4), np.abs(y - 3 * side / 4))
    return np.clip(distance / half_band, 0.0, 1.0)


def velocity_profile(y, vx, side, bins):
    """The mean vx (m/s) in ``bins`` equal bins of y over [0, side), and the bins' centres (m),
    from positions and velocities of any shape (frames pooled); NaN in an empty bin."""
    index = np.clip((np.asarray(y).ravel() / side * bins).astype(np.int64), 0, bins - 1)
    vx = np.asarray(vx).ravel()
    good = np.isfinite(vx)
    count = np.bincount(index[good], minlength=bins)
    total = np.bincount(index[good], weights=vx[good], minlength=bins)
    with np.errstate(invalid="ignore", divide="ignore"):
        return (np.arange(bins) + 0.5) * side / bins, total / count


def gap_rates(centres, profile, side):
    """|du/dy| (1/s) and the fit's r² in the middle of each gap: [(rate, r²), (rate, r²)]."""
    band, gap = BAND_SHARE * side, side / 2 - BAND_SHARE * side
    out = []
    for start in (side / 4 + band / 2, 3 * side / 4 + band / 2):
        lo, hi = start + gap * (1 - GAP_MIDDLE) / 2, start + gap * (1 + GAP_MIDDLE) / 2
        y = np.concatenate([centres, centres + side])
        u = np.concatenate([profile, profile])
        chosen = (y >= lo) & (y <= hi) & np.isfinite(u)
        slope, _, r2 = fitted_line(y[chosen], u[chosen])
        out.append((abs(slope), r2))
    return out


def fitted_line(x, y):
    """The least-squares line y = a x + b: (a, b, r²)."""
    slope, intercept = np.polyfit(x, y, 1)
    residual = y - (slope * x + intercept)
    return slope, intercept, 1.0 - np.sum(residual ** 2) / np.sum((y - y.mean()) ** 2)


def forcing_powers(ds):
    """The power the forcing puts in over the second half of a run (W: the slope of the work
    put in) and the slopes over its ``BLOCKS`` blocks."""
    times = ds["time"].values
    late = times >= times[-1] / 2
    work, t = ds["work_in"].values[late], times[late]
    blocks = [np.polyfit(tb, wb, 1)[0] for tb, wb in zip(np.array_split(t, BLOCKS),
                                                         np.array_split(work, BLOCKS))]
    return float(np.polyfit(t, work, 1)[0]), blocks


def shear_point(ds, side, mass_density, spacing, rest_power=0.0, rest_power_stderr=0.0):
    """One point of the flow curve from a :func:`shear_cell` run (``mass_density`` in kg/m²,
    ``spacing`` the mean spacing in m, ``rest_power`` and its error the forcing's power with
    the bands held at rest, W): a dict of γ̇ (1/s), σ and its error (N/m), ν (m²/s) and the
    profile's r² (the poorer gap's)."""
    times = ds["time"].values
    late = times >= times[-1] / 2
    bins = max(16, int(round(2 * side / spacing)))
    centres, profile = velocity_profile(ds["y"].values[:, late] % side,
                                        ds["vx"].values[:, late], side, bins)
    fits = gap_rates(centres, profile, side)
    rate = float(np.mean([r for r, _ in fits]))
    slope = np.gradient(np.concatenate([profile[-1:], profile, profile[:1]]),
                        side / bins)[1:-1]
    dissipating = side * np.sum(stress_weight(centres, side) * np.abs(slope)) * side / bins
    power, powers = forcing_powers(ds)
    stress = float((power - rest_power) / dissipating)
    stress_error = float(np.hypot(np.std(powers, ddof=1) / np.sqrt(BLOCKS), rest_power_stderr)
                         / dissipating)
    return {"shear_rate_1_s": rate, "stress_n_m": stress, "stress_stderr_n_m": stress_error,
            "nu_m2_s": stress / (mass_density * rate), "profile_r2": float(min(r for _, r in fits))}


def measure_flow_curve(scene, group, rates, particles=400, duration=FLOW_CURVE_DURATION,
                       threads=None, progress=False):
    """The flow curve of ``group``'s fluid in ``scene``: one :func:`shear_point` per nominal
    rate (1/s) in ``rates``, each with its ``nominal_rate_1_s`` and the ``rest_power_w``
    subtracted (a thermal fluid's, from one more run with the bands at rest; else 0; a run
    refused or blown up: its ``failed`` reason instead)."""
    scene = load_scene(scene)
    density, spacing = mass_density(scene, group), group_density(scene, group) ** -0.5
    rest_power = rest_stderr = 0.0
    if thermal(scene, group):
        rest = Simulation.from_dict(shear_cell(scene, group, 0.0, particles, duration),
                                    threads=threads).run(progress=progress)
        rest_power, blocks = forcing_powers(rest)
        rest_stderr = float(np.std(blocks, ddof=1) / np.sqrt(BLOCKS))
    points = []
    for rate in rates:
        cell = shear_cell(scene, group, rate, particles, duration)
        try:
            ds = Simulation.from_dict(cell, threads=threads).run(progress=progress)
        except (UnstableScene, BlowUp) as error:
            points.append({"nominal_rate_1_s": float(rate), "failed": str(error)})
            continue
        side = cell["box"]["upper"][0]
        point = shear_point(ds, side, density, spacing, rest_power, rest_stderr)
        points.append({"nominal_rate_1_s": float(rate), **point, "rest_power_w": rest_power})
    return points


def thermal(scene, group):
    """Whether an interaction of ``group`` with itself has a temperature (a validated scene)."""
    return any(entry.get("temperature", 0.0) > 0 for entry in scene["interactions"].values()
               if [group, group] in [list(pair) for pair in entry["between"]])


def mass_density(scene, group):
    """The mass per area (kg/m²) of ``group``'s fluid as placed (a validated scene)."""
    return group_density(scene, group) * scene["groups"][group]["mass"]


def herschel_bulkley(rate, yield_stress, consistency, index):
    """σ = σ_y + K γ̇ⁿ (N/m; γ̇ in 1/s)."""
    return yield_stress + consistency * np.power(rate, index)


def fit_flow_curve(rates, stresses, errors=None):
    """Fit :func:`herschel_bulkley` to a flow curve; a dict of σ_y, K, n, their standard
    errors and ``covariance`` (3 × 3, in that order), and whether a yield stress is resolved
    (σ_y more than twice its error)."""
    rates, stresses = np.asarray(rates, float), np.asarray(stresses, float)
    sigma = None if errors is None else np.maximum(np.asarray(errors, float), 1e-12)
    guess = (0.0, float(np.median(stresses / rates)), 1.0)
    values, covariance = curve_fit(herschel_bulkley, rates, stresses, p0=guess, sigma=sigma,
                                   absolute_sigma=sigma is not None,
                                   bounds=([0.0, 0.0, 0.05], [np.inf, np.inf, 3.0]))
    stderr = np.sqrt(np.diag(covariance))
    values, stderr = [float(v) for v in values], [float(e) for e in stderr]
    return {"yield_stress_n_m": values[0], "yield_stress_stderr_n_m": stderr[0],
            "consistency": values[1], "consistency_stderr": stderr[1],
            "flow_index": values[2], "flow_index_stderr": stderr[2],
            "has_yield_stress": bool(values[0] > 2 * stderr[0]),
            "covariance": covariance.tolist()}


def fitted_stress_stderr(fit, rate):
    """The standard error (N/m) of the fitted σ(γ̇) at ``rate`` (1/s), to first order in the
    fit's covariance C: √(g C gᵀ), g = ∂σ/∂(σ_y, K, n) = (1, γ̇ⁿ, K γ̇ⁿ ln γ̇)."""
    power = rate ** fit["flow_index"]
    gradient = np.array([1.0, power, fit["consistency"] * power * np.log(rate)])
    return float(np.sqrt(gradient @ np.asarray(fit["covariance"]) @ gradient))


def apparent_viscosity(fit, rate, mass_density):
    """ν (m²/s) at shear rate ``rate`` (1/s) of a :func:`fit_flow_curve` fit: σ(γ̇) / (ρ γ̇)."""
    stress = herschel_bulkley(rate, fit["yield_stress_n_m"], fit["consistency"], fit["flow_index"])
    return float(stress / (mass_density * rate))

"""A scene's flow regime, measured: viscosity, sound speed, Re, Mach, resolution and length.

A phenomenon exists only in a range of dimensionless numbers (docs/model.md,
"Regimes"). For a phenomenon of key length L (m: the obstacle's diameter D, the
vorticity thickness δω, the jet's width) and key speed U (m/s: the flow speed,
the velocity difference ΔU), in the fluid of one group of the scene:

- ν (m²/s) from a shear wave and c (m/s) from a sound wave in a periodic box
  of that fluid (:mod:`mifluid.study.waves`), with the amplitude of motion of
  the scene: a wave of amplitude A = U / (k L), whose largest shear rate A k is
  the flow's U / L (the sound wave at most 0.05 m/s: linear acoustics);
- Re = U L / ν (a shear wave that does not decay within the run gives only
  ν ≲ 1 / (k² t), so Re ≳ U L k² t: ``reynolds_lower_bound``), Ma = U / c (none
  for a fluid without sound), resolution L / a
  (a = ρ^(−1/2), the mean spacing of the particles, ρ their number density),
  and the run's length in flow times, duration · U / L;
- optionally the flow curve (:mod:`.rheology`: stress against shear rate in a steady forced
  shear, its yield stress), whose ν at the flow's own shear rate U / L then gives Re: the
  medium is shear-thinning, so the wave's ν (a fresh lattice at rest, sheared by a small
  wave) is a cross-check, not the flow's viscosity;
- optionally the slip at a wall made like the scene's obstacle (:mod:`.slip`: a plane Couette
  flow at the flow's shear rate U / L), its slip length b also in units of L (a cylinder's
  D): b ≪ D a no-slip body, b ≳ D one the fluid slides past.

:func:`outside` compares them with an experiment's target regime. :func:`match_regime`
re-chooses a simplified model's z and k so that its ν and c are its parent's (the minimal-model
search at fixed regime).
"""

import copy
import math

import numpy as np

from ..analysis.criteria import Verdict
from ..engine import BlowUp, UnstableScene
from ..scene import load_scene
from .rheology import (FLOW_CURVE_DURATION, apparent_viscosity, fit_flow_curve,
                       fitted_stress_stderr, herschel_bulkley, mass_density, measure_flow_curve)
from .slip import check_wall, measure_slip
from .waves import fluid_sample, group_density, measure_sound_speed, measure_viscosity

SOUND_AMPLITUDE = 0.05     # m/s, the largest sound-wave amplitude (a linear wave)
SHEAR_DURATION = 60.0      # s, the shear-wave run (E3's fluid: decayed by e² in about 20 s)
MATCH_TOLERANCE = 0.1      # a matched ν or c is within 10 % of the parent's
SAME_REYNOLDS = 0.05       # Re agreeing within 5 % is one flow; a matched ν at U / L keeps it
MATCH_TRIES = 3            # wave runs of re-chosen parameters after the model's own
SCALE_RANGE = (0.01, 100.0)  # the factors a parameter may be scaled by
# What each knob scales, the value it sets and the power law it is first assumed to follow
# (ν ∝ z for a damping viscosity; c ∝ √k for an elastic pressure).
KNOBS = {"z": ("nu_m2_s", 1.0, "ν"), "k": ("sound_speed_m_s", 0.5, "c")}
# A refined thermal fluid's ν follows its viscous range, not z (E3_street's fluid at 40
# particles across D: z × 0.5 moved ν by +5 %, dv0 × 1.43 by × 3.1): ν at the flow's own
# rate U / L, the ν that Re is made from (the whole flow curve a try), re-chosen by dv0
RANGE_KNOBS = {"dv0": ("nu_flow_m2_s", 3.0, "ν at U / L"), "k": KNOBS["k"]}
# The relative tolerance of a matched value, by the key it is measured as (else MATCH_TOLERANCE)
TOLERANCES = {"nu_flow_m2_s": SAME_REYNOLDS}
FIT_POINTS = 4             # flow-curve points for a Herschel-Bulkley fit (three parameters)
CELL_PARTICLES = 400       # masses in a flow-curve or slip cell


def characterize(scene, group, length, speed, particles=1500, threads=None, progress=False,
                 flow_curve=(), shear_duration=SHEAR_DURATION, slip=None,
                 cell_particles=CELL_PARTICLES, flow_curve_cell=None):
    """The regime of ``group``'s fluid in ``scene`` (a path, dict or Scene) for a phenomenon of
    key ``length`` (m) and ``speed`` (m/s): a flat dict of measured values (SI) and methods;
    the shear wave runs ``shear_duration`` s; with ``flow_curve`` (factors of U / L), also its
    flow curve (:func:`with_flow_curve`); with ``slip`` (a fixed group), the slip at a wall
    made like it (:func:`with_slip`), each cell of ``cell_particles`` masses, a flow-curve
    cell of ``flow_curve_cell`` = (masses, seconds) where given (else ``cell_particles``
    masses for :data:`~.rheology.FLOW_CURVE_DURATION`)."""
    scene = load_scene(scene)
    if slip is not None:
        check_wall(scene, group, slip)      # before the waves run
    regime = _wave_regime(scene, group, length, speed, particles, threads, progress,
                          shear_duration)
    if flow_curve:
        masses, duration = flow_curve_cell or (cell_particles, FLOW_CURVE_DURATION)
        regime = with_flow_curve(regime, scene, flow_curve, threads=threads, progress=progress,
                                 particles=masses, duration=duration)
    if slip is not None:
        regime = with_slip(regime, scene, slip, threads=threads, progress=progress,
                           particles=cell_particles)
    return regime


def with_slip(regime, scene, wall, threads=None, progress=False, particles=CELL_PARTICLES):
    """``regime`` with the slip of its fluid at a wall made like group ``wall``
    (:func:`.slip.measure_slip` at the flow's shear rate U / L, a cell of ``particles``
    masses) and the slip length in units of L, ``slip_length_l``."""
    rate = regime["speed_m_s"] / regime["length_m"]
    measured = measure_slip(scene, regime["group"], wall, rate, particles=particles,
                            threads=threads, progress=progress)
    return {**regime, **measured,
            "slip_length_l": measured.get("slip_length_m", float("nan")) / regime["length_m"]}


def with_flow_curve(regime, scene, factors, threads=None, progress=False,
                    particles=CELL_PARTICLES, duration=FLOW_CURVE_DURATION):
    """``regime`` with the flow curve of its fluid (:mod:`.rheology`, cells of ``particles``
    masses forced for ``duration`` s) at the shear rates ``factors`` × U / L: the points, the
    Herschel-Bulkley fit (with four points or more; its yield stress and whether it is
    resolved) and ν at U / L, the flow's own shear rate (from
    the fit, else from the point nearest U / L), which then gives Re, with ``nu_flow_resolved``
    whether U / L lies within the rates whose stress is resolved (:func:`resolved_rates`; else
    ν is an extrapolation and the method says so); the shear wave's ν and Re stay as
    ``nu_m2_s`` and ``reynolds_wave``, a cross-check."""
    group, length, speed = regime["group"], regime["length_m"], regime["speed_m_s"]
    scene = load_scene(scene)
    rate = speed / length
    measured = measure_flow_curve(scene, group, [f * rate for f in sorted(factors)],
                                  particles=particles, duration=duration, threads=threads,
                                  progress=progress)
    points = [p for p in measured if "failed" not in p]
    density = mass_density(scene, group)
    fit = {}
    if not points:
        return {**regime, "flow_curve": measured, "has_yield_stress": None,
                "nu_flow_m2_s": float("nan"), "nu_flow_method": "none: every shear run failed",
                "reynolds_wave": regime["reynolds"]}
    if len(points) >= FIT_POINTS:
        fit = fit_flow_curve([p["shear_rate_1_s"] for p in points],
                             [p["stress_n_m"] for p in points],
                             [p["stress_stderr_n_m"] for p in points])
        nu = apparent_viscosity(fit, rate, density)
        method = "Herschel-Bulkley fit of the flow curve at U / L"
    else:
        nearest = min(points, key=lambda p: abs(math.log(p["shear_rate_1_s"] / rate)))
        nu = nearest["nu_m2_s"]
        method = f"flow curve's point at {nearest['shear_rate_1_s']:.3g} 1/s (U / L {rate:.3g})"
    resolved = resolved_rates(points)
    inside = bool(resolved and resolved[0] <= rate <= resolved[1])
    if not inside:
        method += (f"; U / L {rate:.3g} 1/s outside the rates whose stress is resolved ("
                   + (f"{resolved[0]:.3g}-{resolved[1]:.3g} 1/s" if resolved else "none")
                   + "): an extrapolation, not a measurement")
    reynolds = speed * length / nu
    return {**regime, "flow_curve": measured, **fit,
            "has_yield_stress": fit.get("has_yield_stress"),
            "nu_flow_m2_s": nu, "nu_flow_method": method, "nu_flow_resolved": inside,
            "reynolds_wave": regime["reynolds"], "reynolds": reynolds,
            "reynolds_stderr": reynolds_stderr(fit, rate, reynolds) if fit else float("nan")}


def reynolds_stderr(fit, rate, reynolds):
    """The standard error of a ``reynolds`` taken from a flow curve's ``fit`` at ``rate`` = U / L
    (1/s): Re δσ / σ, the fitted stress's first-order error there over that stress
    (:func:`.rheology.fitted_stress_stderr`)."""
    stress = herschel_bulkley(rate, fit["yield_stress_n_m"], fit["consistency"], fit["flow_index"])
    return float(reynolds * fitted_stress_stderr(fit, rate) / stress)


def pooled_flow_curve(regimes):
    """One Herschel-Bulkley fit of the flow-curve points of several regimes of one fluid (each
    measured about its own U / L): the fit, the number of points, χ² per degree of freedom of
    the points about it (Σ ((σ − σ_fit) / δσ)² / (N − 3): near 1 where one law holds every
    point within its errors, well above where the regimes' curves disagree or one law does not
    hold over all their rates), the resolved rates of all the
    points and the mass density ρ = σ / (ν γ̇) of the points (kg/m²); None with fewer than
    ``FIT_POINTS`` points."""
    points = [p for regime in regimes for p in regime.get("flow_curve") or []
              if "failed" not in p]
    if len(points) < FIT_POINTS:
        return None
    rates, stresses, errors = (np.array([p[key] for p in points], float) for key in
                               ("shear_rate_1_s", "stress_n_m", "stress_stderr_n_m"))
    fit = fit_flow_curve(rates, stresses, errors)
    residuals = (stresses - herschel_bulkley(rates, fit["yield_stress_n_m"], fit["consistency"],
                                             fit["flow_index"])) / np.maximum(errors, 1e-12)
    density = np.median([p["stress_n_m"] / (p["nu_m2_s"] * p["shear_rate_1_s"])
                         for p in points if p["nu_m2_s"]])
    return {**fit, "points": len(points),
            "chi2_dof": float(residuals @ residuals / max(len(points) - 3, 1)),
            "resolved_rates": resolved_rates(points), "mass_density": float(density)}


def pooled_reynolds(regime, pooled, phenomenon=None):
    """(Re, its standard error, whether measured) of ``regime`` from a :func:`pooled_flow_curve`
    of its fluid: U₀ L₀ / ν with ν = σ_fit(U₀ / L₀) / (ρ U₀ / L₀) at the target's U₀ and L₀,
    the error Re δσ / σ (the fit's first-order error there, :func:`reynolds_stderr`) times the
    Birge ratio max(1, √(χ²/dof)) where the points scatter beyond their errors, measured where
    U₀ / L₀ lies within the pooled points' resolved rates; both scaled to ``phenomenon``'s own
    U and L where the regime judged it (:func:`phenomenon_scale`), as its own Re is. NaNs and
    False without a pooled fit or U₀ / L₀."""
    if pooled is None or "speed_m_s" not in regime:
        return math.nan, math.nan, False
    speed, length = regime["speed_m_s"], regime["length_m"]
    rate = speed / length
    reynolds = float(speed * length / apparent_viscosity(pooled, rate, pooled["mass_density"]))
    resolved = pooled["resolved_rates"]
    birge = max(1.0, math.sqrt(pooled["chi2_dof"]))
    scale = phenomenon_scale(regime, phenomenon)
    return (scale * reynolds, scale * birge * reynolds_stderr(pooled, rate, reynolds),
            bool(resolved and resolved[0] <= rate <= resolved[1]))


def phenomenon_scale(regime, phenomenon):
    """U L / (U₀ L₀): the factor from the regime's Re (at the target's U₀ and L₀) to
    ``phenomenon``'s own, at the U and L its verdict measured (the regime's ``by_phenomenon``,
    :func:`judged_numbers`); 1 where the regime did not judge it (or ``phenomenon`` is None)."""
    own = (regime.get("by_phenomenon") or {}).get(phenomenon) if phenomenon else None
    if not own:
        return 1.0
    return own["speed_m_s"] * own["length_m"] / (regime["speed_m_s"] * regime["length_m"])


def resolved_rates(points):
    """(lowest, highest) shear rate (1/s) of the flow-curve ``points`` whose stress is resolved
    (more than twice its error), or None: ν between them is measured, outside extrapolated."""
    rates = [p["shear_rate_1_s"] for p in points if p["stress_n_m"] > 2 * p["stress_stderr_n_m"]]
    return (min(rates), max(rates)) if rates else None


def _wave_regime(scene, group, length, speed, particles, threads, progress, shear_duration):
    """The regime from the shear and sound waves alone (see :func:`characterize`)."""
    side = fluid_sample(scene, group, particles)["box"]["upper"][0]
    amplitude = speed * side / (2 * np.pi * length)
    viscosity = _measured(measure_viscosity, scene, group, particles, amplitude,
                          threads=threads, progress=progress, duration=shear_duration)
    sound = _measured(measure_sound_speed, scene, group, particles,
                      min(amplitude, SOUND_AMPLITUDE), threads=threads, progress=progress)
    nu = viscosity.value if viscosity.passed else float("nan")
    c = sound.value if sound.passed else float("nan")
    bound = viscosity.details.get("nu_upper_bound_m2_s", float("nan"))
    spacing = group_density(scene, group) ** -0.5
    return {
        "group": group, "length_m": length, "speed_m_s": speed, "wave_amplitude_m_s": amplitude,
        "nu_m2_s": nu, "nu_stderr_m2_s": viscosity.details.get("nu_stderr_m2_s", float("nan")),
        "nu_upper_bound_m2_s": bound,
        "nu_measured": viscosity.passed, "nu_method": viscosity.details.get("model", "none"),
        "nu_reason": viscosity.reason,
        "sound_speed_m_s": c, "sound_method": sound.details.get("method", "none"),
        "sound_reason": sound.reason,
        "reynolds": speed * length / nu if nu > 0 else float("nan"),
        "reynolds_lower_bound": speed * length / bound if bound > 0 else float("nan"),
        "mach": speed / c if c > 0 else float("nan"),
        "resolution": length / spacing, "spacing_m": spacing,
        "duration_s": scene["duration"], "flow_times": scene["duration"] * speed / length,
    }


def _measured(measure, *args, **options):
    """The verdict of a wave measurement; a wave run the engine refuses or that blows up is a
    failed verdict with no value and the reason."""
    try:
        verdict, _ = measure(*args, **options)
    except (UnstableScene, BlowUp) as error:
        kind = "refused" if isinstance(error, UnstableScene) else "blew up"
        return Verdict(measure.__name__.removeprefix("measure_"), False, float("nan"), "",
                       f"the wave run {kind}: {error}", {})
    return verdict


# The regime each phenomenon needs, defined once for every experiment (DESIGN §6; docs/model.md,
# "Regimes"), on the numbers of :data:`DEFINITIONS`:
# - a street: Re = U D / ν above the 2D onset 47 (Provansal et al. 1987); Ma = U / c at most 0.5,
#   where compressible cylinder wakes still shed (Canuto & Taira 2015 studied M∞ up to 0.5; St
#   falls a few % with M∞: fidelity.csv states the Ma of each St); 10 particles across D; 35
#   flow times D / U (5-10 to form, then 10 or more cycles at St 0.2-0.3);
# - a K-H roll-up: Re_δ = ΔU δω / ν of tens or more (30), a convective Mach ΔU / 2c at most 0.3
#   (Ma = ΔU / c at most 0.6; Papamoschou & Roshko 1988: the growth falls to 0.7 of the
#   incompressible by M_c 0.5), 10 particles across δω and 26 times δω / ΔU (5 growth times of
#   the inviscid tanh layer, 0.19 ΔU / δω, Michalke 1964);
# - curls: the circulation over viscosity Γ / ν ≈ Re = ΔU L / ν of 10² or more (one turn of a
#   core before viscosity doubles it); no sound bound (a turn needs no pressure); 3 particles
#   across the eddy, 10 turns' worth of flow times L / U.
BOUNDS = {
    "von_karman": {"reynolds": [47, None], "mach": 0.5, "resolution": 10, "flow_times": 35},
    "kelvin_helmholtz": {"reynolds": [30, None], "mach": 0.6, "resolution": 10,
                         "flow_times": 26},
    "curls": {"reynolds": [100, None], "mach": None, "resolution": 3, "flow_times": 10},
    "shock": {},
}
# The one speed U and one length L each phenomenon's Re, Ma, resolution and flow times use:
# (criterion detail of U, of L, the definition in words). Before a run, and for curls, the
# target's (config/config.yaml, regime: speed and length).
DEFINITIONS = {
    "von_karman": ("flow_speed_m_s", "diameter_m",
                   "U the wake's free stream (the mean relative speed along the flow of the fluid "
                   "more than D from the body, measured), L the body's diameter D"),
    "kelvin_helmholtz": ("delta_u_m_s", "vorticity_thickness_m",
                         "U the layer's velocity difference ΔU, L its vorticity thickness δω, "
                         "both of the first frame (measured): Re is Re_δ, flow times δω / ΔU"),
    "curls": (None, None, "U and L the target's: the eddy's velocity difference and size"),
    "shock": (None, None, "U and L the target's"),
}


def judged_numbers(regime, phenomenon, details=None):
    """Re, Ma, particles across L and flow times of ``phenomenon`` from its one speed U and one
    length L (:data:`DEFINITIONS`): the measured ``regime`` (:func:`characterize`, at the
    target's U₀ and L₀) scaled to the U and L its criterion measured (``details``; None: before
    the run, the target's): Re × U L / (U₀ L₀), Ma × U / U₀, resolution × L / L₀, flow times
    × U L₀ / (U₀ L), with the fluid's ν and c as measured. Returns a dict of those, ``speed_m_s``,
    ``length_m`` and ``definition``."""
    speed_key, length_key, words = DEFINITIONS.get(phenomenon, (None, None, "the target's"))
    speed0, length0 = regime["speed_m_s"], regime["length_m"]
    speed = (details or {}).get(speed_key) if speed_key else None
    length = (details or {}).get(length_key) if length_key else None
    measured = bool(speed and length and speed > 0 and length > 0)
    if not measured:
        speed, length, words = speed0, length0, ("the target's U and L (before the run)"
                                                  if speed_key else words)
    fu, fl = speed / speed0, length / length0
    return {"reynolds": regime["reynolds"] * fu * fl,
            "reynolds_lower_bound": regime.get("reynolds_lower_bound", float("nan")) * fu * fl,
            "mach": regime["mach"] * fu, "resolution": regime["resolution"] * fl,
            "flow_times": regime["flow_times"] * fu / fl, "speed_m_s": speed,
            "length_m": length, "definition": words,
            "has_yield_stress": regime.get("has_yield_stress"),
            "yield_stress_n_m": regime.get("yield_stress_n_m"),
            "yield_stress_stderr_n_m": regime.get("yield_stress_stderr_n_m")}


def outside_each(regime, phenomena, details=None):
    """{phenomenon: its :func:`judged_numbers` with ``outside``, the reasons it misses its
    :data:`BOUNDS`} for each of ``phenomena`` (``details``: {phenomenon: criterion details})."""
    judged = {}
    for phenomenon in phenomena:
        numbers = judged_numbers(regime, phenomenon, (details or {}).get(phenomenon))
        judged[phenomenon] = {**numbers, "outside": outside(numbers, BOUNDS[phenomenon])}
    return judged


def outside(regime, target):
    """Why a measured ``regime`` (:func:`characterize`, or a phenomenon's
    :func:`judged_numbers`) is outside ``target``: a list of reasons, empty when it is inside.
    Target keys (a phenomenon's :data:`BOUNDS`): ``reynolds`` [min, max] of Re (None:
    unbounded), ``mach`` the largest Ma, ``resolution`` the fewest particles across L,
    ``flow_times`` the fewest L / U in the run."""
    reasons = []
    low, high = (target.get("reynolds") or [None, None])
    re, floor = regime["reynolds"], regime.get("reynolds_lower_bound", float("nan"))
    if (low is not None or high is not None) and math.isnan(re):
        if math.isnan(floor):
            reasons.append("Re unknown (the viscosity was not measured)")
        elif high is not None:
            reasons.append(f"Re ≳ {floor:.3g} (the shear wave did not decay), not known to be "
                           f"below {high:g}")
        elif floor < low:
            reasons.append(f"Re ≳ {floor:.3g} (the shear wave did not decay), not known to "
                           f"reach {low:g}")
    elif low is not None and re < low:
        reasons.append(f"Re = {re:.3g} below {low:g}")
    elif high is not None and re > high:
        reasons.append(f"Re = {re:.3g} above {high:g}")
    if regime.get("has_yield_stress"):
        reasons.append(f"a yield stress {regime['yield_stress_n_m']:.3g} ± "
                       f"{regime['yield_stress_stderr_n_m']:.2g} N/m (a soft solid, not a fluid)")
    if target.get("mach") is not None:
        mach = regime["mach"]
        if math.isnan(mach):
            reasons.append("no sound speed (a fluid without pressure): Mach undefined")
        elif mach > target["mach"]:
            reasons.append(f"Ma = {mach:.3g} above {target['mach']:g}")
    if target.get("resolution") is not None and regime["resolution"] < target["resolution"]:
        reasons.append(f"{regime['resolution']:.3g} particles across L, fewer than "
                       f"{target['resolution']:g}")
    if target.get("flow_times") is not None and regime["flow_times"] < target["flow_times"]:
        reasons.append(f"{regime['flow_times']:.3g} flow times L / U, fewer than "
                       f"{target['flow_times']:g}")
    return reasons


def fluid_interactions(scene, group):
    """The interactions that make ``group``'s fluid: {name: entry} of those acting between it
    and a free group (not its contact with an obstacle or a wall)."""
    free = {name for name, entry in scene["groups"].items() if entry["motion"] == "free"}
    return {name: entry for name, entry in scene["interactions"].items()
            if any(group in pair and set(pair) <= free for pair in entry["between"])}


def knob_interactions(scene, group, knobs=KNOBS):
    """The fluid's interactions with each of ``knobs`` > 0 (by default a damping z and a
    stiffness k): {"z": [names], "k": [names]}."""
    fluid = fluid_interactions(scene, group)
    return {knob: [name for name, entry in fluid.items() if (entry.get(knob) or 0.0) > 0.0]
            for knob in knobs}


def fluid_model(scene, group):
    """The model of ``group``'s fluid in words: the kinds of its interactions, e.g.
    "buffer + viscous" (the regime map's legend)."""
    kinds = {entry["type"] for entry in fluid_interactions(scene, group).values()}
    return " + ".join(sorted(kinds)) or "no interaction"


def scaled(scene, names, scales):
    """The scene with the z (k) of the interactions ``names["z"]`` (``["k"]``) multiplied by
    ``scales["z"]`` (``["k"]``), and the ``--set`` overrides that make it (none for a factor 1)."""
    scene = copy.deepcopy(scene)
    overrides = []
    for knob, factor in scales.items():
        for name in names[knob] if factor != 1.0 else ():
            value = scene["interactions"][name][knob] * factor
            scene["interactions"][name][knob] = value
            overrides.append(f"interactions.{name}.{knob}={value!r}")
    return scene, overrides


def match_regime(scene, group, length, speed, target, measure=None, knobs=KNOBS, **options):
    """The regime of a simplified model with its z and k re-chosen to keep its parent's ν and c.

    ``target``: the parent's regime (:func:`characterize`). Each knob scales every
    interaction of the fluid that has it (:func:`knob_interactions`) by one factor s: z for ν,
    k for c (``knobs``; :data:`RANGE_KNOBS`: the viscous range dv0 for ν, ν ∝ dv0³ at first).
    The first step assumes ν ∝ z and c ∝ √k; then each factor follows the secant of
    log value against log s; a knob whose factor moved the value by less than a fifth of the
    power law is left where it did best (the value does not depend on it). A value is kept
    within its :data:`TOLERANCES` (ν at U / L within :data:`SAME_REYNOLDS`, read each try on
    the whole ``flow_curve``'s fit as Re is; else :data:`MATCH_TOLERANCE`). At most
    :data:`MATCH_TRIES` wave runs after the model's own; the try nearest to the parent (sum of
    squared log ratios) is kept. Returns its regime with ``match``: the overrides, the
    factors, each quantity's status and every try. ``measure(scene)``: the regime of a scene
    (default :func:`characterize` with ``options``).
    """
    flow_curve = options.pop("flow_curve", ())
    slip = options.pop("slip", None)
    cells = options.get("cell_particles", CELL_PARTICLES)
    flow_particles, flow_duration = (options.get("flow_curve_cell")
                                     or (cells, FLOW_CURVE_DURATION))
    at_flow_rate = any(key == "nu_flow_m2_s" for key, _, _ in knobs.values())
    if measure is None:
        def measure(candidate):
            regime = characterize(candidate, group, length, speed, **options)
            return (with_flow_curve(regime, candidate, flow_curve or [1.0],
                                    threads=options.get("threads"),
                                    progress=options.get("progress"),
                                    particles=flow_particles, duration=flow_duration)
                    if at_flow_rate else regime)
    scene = load_scene(scene)
    if slip is not None:
        check_wall(scene, group, slip)
    names = knob_interactions(scene, group, knobs)
    scales = {knob: 1.0 for knob in knobs}
    tries = []
    frozen = {}
    previous = {}
    while True:
        regime = measure(scaled(scene, names, scales)[0])
        errors = _log_errors(regime, target, knobs)
        tries.append({"scales": dict(scales), "regime": regime, "errors": errors})
        if len(tries) > MATCH_TRIES:
            break
        moved = False
        for knob, (key, power, _) in knobs.items():
            error = errors[knob]
            if knob in frozen or not names[knob] or error is None:
                continue
            if abs(error) <= math.log1p(_tolerance(key)):
                continue
            slope = power
            if knob in previous:
                old_scale, old_error = previous[knob]
                step = math.log(scales[knob] / old_scale)
                slope = (error - old_error) / step if step else 0.0
                if not slope >= 0.2 * power:
                    frozen[knob] = (f"{knobs[knob][2]} changed ×{math.exp(error - old_error):.3g} "
                                    f"when {knob} was scaled ×{math.exp(step):.3g}: it does not "
                                    f"follow {knob}")
                    continue
            previous[knob] = (scales[knob], error)
            low, high = SCALE_RANGE
            scales[knob] = min(max(scales[knob] * math.exp(-error / slope), low), high)
            moved = True
        if not moved:
            break
    measured = {knob for t in tries for knob, error in t["errors"].items() if error is not None}
    best = min(tries, key=lambda t: _distance(t["errors"], measured))
    regime = dict(best["regime"])
    regime["match"] = {
        "overrides": scaled(scene, names, best["scales"])[1],
        "scales": best["scales"], "interactions": names,
        "status": {knobs[k][2]: _status(k, names, best, target, frozen, knobs)
                   for k in knobs},
        "tries": [{"scales": t["scales"], "nu_m2_s": t["regime"]["nu_m2_s"],
                   "sound_speed_m_s": t["regime"]["sound_speed_m_s"],
                   **({"nu_flow_m2_s": t["regime"]["nu_flow_m2_s"]} if at_flow_rate else {})}
                  for t in tries],
    }
    if flow_curve and not at_flow_rate:   # the kept try's: its waves were matched
        regime = with_flow_curve(regime, scaled(scene, names, best["scales"])[0], flow_curve,
                                 threads=options.get("threads"), progress=options.get("progress"),
                                 particles=flow_particles, duration=flow_duration)
    if slip is not None:
        regime = with_slip(regime, scaled(scene, names, best["scales"])[0], slip,
                           threads=options.get("threads"), progress=options.get("progress"),
                           particles=cells)
    return regime


def _tolerance(key):
    """The relative tolerance within which a matched value of ``key`` is kept."""
    return TOLERANCES.get(key, MATCH_TOLERANCE)


def _distance(errors, measured):
    """How far a try is from the parent: the sum of squared log ratios; a try that lost a
    quantity another try measured (its wave run failed) is infinitely far."""
    total = 0.0
    for knob, error in errors.items():
        if error is not None:
            total += error * error
        elif knob in measured:
            total = math.inf
    return total


def _known(value):
    return isinstance(value, float) and math.isfinite(value) and value > 0


def _log_errors(regime, target, knobs):
    """log(value / parent's value) per knob; None where either is unknown."""
    errors = {}
    for knob, (key, _, _) in knobs.items():
        value, wanted = regime.get(key), target.get(key)
        errors[knob] = math.log(value / wanted) if _known(value) and _known(wanted) else None
    return errors


def _status(knob, names, best, target, frozen, knobs):
    """One line: whether the quantity of ``knob`` was kept at the parent's, and how."""
    key, _, symbol = knobs[knob]
    value, wanted, error = best["regime"].get(key), target.get(key), best["errors"][knob]
    if not _known(wanted):
        return f"the parent has no {symbol}: nothing to keep"
    if error is None:
        return f"no {symbol} in this model (parent {wanted:.3g}): it cannot be kept"
    within = abs(error) <= math.log1p(_tolerance(key))
    scale = best["scales"][knob]
    how = f"{symbol} {value:.3g} against the parent's {wanted:.3g}"
    if within:
        return f"kept: {how}" + (f" ({knob} ×{scale:.3g})" if scale != 1.0 else "")
    if not names[knob]:
        return f"not kept: {how}; no interaction of the fluid has a {knob} to re-choose"
    reason = frozen.get(knob, f"{knob} ×{scale:.3g} is the nearest tried")
    return f"not kept: {how}; {reason}"

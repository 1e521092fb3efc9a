"""A scene's flow regime, measured: viscosity, sound speed, Re, Mach, resolution and length.

A phenomenon exists only in a range of dimensionless numbers (docs/model.md,
"Regimes"). For a phenomenon of key length L (m: the obstacle's diameter D, the
vorticity thickness δω, the jet's width) and key speed U (m/s: the flow speed,
the velocity difference ΔU), in the fluid of one group of the scene:

- ν (m²/s) from a shear wave and c (m/s) from a sound wave in a periodic box
  of that fluid (:mod:`mifluid.study.waves`), with the amplitude of motion of
  the scene: a wave of amplitude A = U / (k L), whose largest shear rate A k is
  the flow's U / L (the sound wave at most 0.05 m/s: linear acoustics);
- Re = U L / ν, Ma = U / c (none for a fluid without sound), resolution L / a
  (a = ρ^(−1/2), the mean spacing of the particles, ρ their number density),
  and the run's length in flow times, duration · U / L.

:func:`outside` compares them with an experiment's target regime.
"""

import math

import numpy as np

from ..analysis.criteria import Verdict
from ..engine import BlowUp, UnstableScene
from ..scene import load_scene
from .waves import fluid_sample, group_density, measure_sound_speed, measure_viscosity

SOUND_AMPLITUDE = 0.05     # m/s, the largest sound-wave amplitude (a linear wave)
SHEAR_DURATION = 60.0      # s, the shear-wave run (E3's fluid: decayed by e² in about 20 s)

def characterize(scene, group, length, speed, particles=1500, threads=None, progress=False):
    """The regime of ``group``'s fluid in ``scene`` (a path, dict or Scene) for a phenomenon of
    key ``length`` (m) and ``speed`` (m/s): a flat dict of measured values (SI) and methods."""
    scene = load_scene(scene)
    side = fluid_sample(scene, group, particles)["box"]["upper"][0]
    amplitude = speed * side / (2 * np.pi * length)
    viscosity = _measured(measure_viscosity, scene, group, particles, amplitude,
                          threads=threads, progress=progress, duration=SHEAR_DURATION)
    sound = _measured(measure_sound_speed, scene, group, particles,
                      min(amplitude, SOUND_AMPLITUDE), threads=threads, progress=progress)
    nu, c = viscosity.value, sound.value if sound.passed else float("nan")
    spacing = group_density(scene, group) ** -0.5
    return {
        "group": group, "length_m": length, "speed_m_s": speed, "wave_amplitude_m_s": amplitude,
        "nu_m2_s": nu, "nu_stderr_m2_s": viscosity.details.get("nu_stderr_m2_s", float("nan")),
        "nu_measured": viscosity.passed, "nu_method": viscosity.details.get("model", "none"),
        "nu_reason": viscosity.reason,
        "sound_speed_m_s": c, "sound_method": sound.details.get("method", "none"),
        "sound_reason": sound.reason,
        "reynolds": speed * length / nu if nu > 0 else float("nan"),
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


def outside(regime, target):
    """Why a measured ``regime`` (:func:`characterize`) is outside ``target``: a list of
    reasons, empty when it is inside. Target keys (config/config.yaml, ``regime``):
    ``reynolds`` [min, max] of Re (None: unbounded), ``mach`` the largest Ma, ``resolution``
    the fewest particles across L, ``flow_times`` the fewest L / U in the run."""
    reasons = []
    low, high = (target.get("reynolds") or [None, None])
    re = regime["reynolds"]
    if (low is not None or high is not None) and math.isnan(re):
        reasons.append("Re unknown (the viscosity was not measured)")
    elif low is not None and re < low:
        reasons.append(f"Re = {re:.3g} below {low:g}")
    elif high is not None and re > high:
        reasons.append(f"Re = {re:.3g} above {high:g}")
    if target.get("mach") is not None:
        mach = regime["mach"]
        if math.isnan(mach):
            reasons.append("no sound speed (a fluid without pressure): Mach undefined")
        elif mach > target["mach"]:
            reasons.append(f"Ma = {mach:.2g} above {target['mach']:g}")
    if target.get("resolution") is not None and regime["resolution"] < target["resolution"]:
        reasons.append(f"{regime['resolution']:.3g} particles across L, fewer than "
                       f"{target['resolution']:g}")
    if target.get("flow_times") is not None and regime["flow_times"] < target["flow_times"]:
        reasons.append(f"{regime['flow_times']:.3g} flow times L / U, fewer than "
                       f"{target['flow_times']:g}")
    return reasons

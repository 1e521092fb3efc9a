"""Wave measurements of a scene's fluid: a shear wave (viscosity) and a sound wave.

The fluid of one group of a scene (its mass, placement, velocity noise and the
interactions within it) fills a periodic square box; a velocity wave is imposed,
transverse (vx = A sin(k y)) or longitudinal (vx = A sin(k x)), and its decay or
oscillation fitted by :mod:`mifluid.analysis.viscosity`.
"""

import numpy as np

from ..analysis.viscosity import (
    VISCOUS_TYPES,
    shear_wave_viscosity,
    sound_wave_speed,
    viscosity_estimate,
)
from ..engine import Simulation
from ..engine.model import build_system
from ..errors import UsageError
from ..scene import load_scene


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


def fluid_sample(scene, group, particles=1500, duration=None, kind="shear_wave", max_duration=10.0):
    """A periodic-box scene of ``group``'s fluid (``scene``: a path, dict or Scene).

    Box side L so that about ``particles`` masses fill it (at least twice the
    largest threshold); ``duration`` (s) by default two e-foldings of the
    estimated viscosity for the shear wave (at most ``max_duration`` s). The
    wave itself is imposed by :func:`measure_viscosity` or :func:`measure_sound_speed`.
    """
    scene = load_scene(scene)
    if scene["dimension"] != 2:
        raise UsageError("the wave measurements are 2D")
    if group not in scene["groups"]:
        raise UsageError(f"no group {group!r}; the scene has {', '.join(scene['groups'])}")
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
        place.update(lower=[0.0, 0.0], upper=[side, side], holes=[])
    else:
        place = {"type": "random", "lower": [0.0, 0.0], "upper": [side, side],
                 "count": int(round(density * side * side))}
    if duration is None:
        estimate = sum(viscosity_estimate(entry["z"], entry["dv0"], density, source["mass"])
                       for entry in interactions.values() if entry["type"] in VISCOUS_TYPES)
        k = 2 * np.pi / side
        duration = min(max_duration, 2.0 / (estimate * k * k)) if estimate > 0 else max_duration
        duration = max(duration, 200 * scene["time_step"])        # 100 frames of 2 steps
    return {"name": f"{scene['name']}_{group}_{kind}",
            "description": f"{kind.replace('_', ' ')} measurement of group {group} of {scene['name']}",
            "dimension": 2, "time_step": scene["time_step"], "integrator": scene["integrator"],
            "duration": duration,
            "output_interval": duration / 100, "seed": scene["seed"],
            "box": {"lower": [0.0, 0.0], "upper": [side, side], "periodic": [True, True]},
            "groups": {"fluid": {"mass": source["mass"], "place": place,
                                 "velocity_noise": source["velocity_noise"]}},
            "interactions": interactions}


def _run_wave(sample, amplitude, along, threads, progress, check_stability):
    """Run ``sample`` with vx = amplitude sin(k x_along) added to its masses' velocities."""
    sim = Simulation.from_dict(sample, threads=threads, check_stability=check_stability)
    axis = "xy".index(along)
    k = 2 * np.pi / sample["box"]["upper"][axis]
    velocities = sim.velocities
    velocities[:, 0] += amplitude * np.sin(k * sim.positions[:, axis])
    sim.set_velocities(velocities)
    return sim.run(progress=progress)


def measure_viscosity(scene, group, particles=1500, amplitude=0.05, max_duration=10.0,
                      threads=None, progress=False, check_stability=True, duration=None):
    """Run the shear-wave measurement of ``group`` of ``scene`` (a path, dict or Scene) for
    ``duration`` s (default: two e-foldings of the estimate, at most ``max_duration``).

    Returns ``(verdict, dataset)``: the :func:`shear_wave_viscosity` verdict and the run.
    """
    sample = fluid_sample(scene, group, particles, duration, max_duration=max_duration)
    dataset = _run_wave(sample, amplitude, "y", threads, progress, check_stability)
    return shear_wave_viscosity(dataset), dataset


def measure_sound_speed(scene, group, particles=1500, amplitude=0.05, duration=20.0,
                        threads=None, progress=False, check_stability=True):
    """Run the sound-wave measurement of ``group`` of ``scene``: a longitudinal wave of the
    box's length (about 1.5 m at the paper's 4 cm spacing) for ``duration`` s.

    Returns ``(verdict, dataset)``: the :func:`sound_wave_speed` verdict and the run.
    """
    sample = fluid_sample(scene, group, particles, duration=duration, kind="sound_wave")
    dataset = _run_wave(sample, amplitude, "x", threads, progress, check_stability)
    return sound_wave_speed(dataset), dataset

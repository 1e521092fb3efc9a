"""The shear-wave measurement of a scene's fluid: the scene it runs, and the run.

The fluid of one group of a scene fills a periodic square box and a shear wave is imposed;
:func:`mifluid.analysis.viscosity.shear_wave_viscosity` fits its decay (the model and the
estimate it is compared with are described there).
"""

import numpy as np

from ..analysis.viscosity import VISCOUS_TYPES, shear_wave_viscosity, viscosity_estimate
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
        raise UsageError("the shear-wave measurement is 2D")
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

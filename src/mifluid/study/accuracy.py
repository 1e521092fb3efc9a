"""Speed against error and stability on hard cases (the study behind results/speed_error/).

Reference cases, each a function of the integrator and the time step T:

- :func:`collision`: two masses meet head-on through an A.4 contact with
  de0 = dv0 (a linear spring-dashpot on the reduced mass μ = m/2), whose
  restitution coefficient is e = exp(−ζ π / √(1 − ζ²)), ζ = z / (2 √(k μ));
- :func:`shear_viscosity`: the effective viscosity of a scene's fluid from the
  decay of a shear wave (:mod:`mifluid.study.waves`), compared with a converged
  reference (a statistic, not a trajectory);
- :func:`oscillator_stable`: one free mass on a linear link to a fixed one at
  (K', Z'), against the theory K' + 2 Z' < 4, Z' < 2;
- :func:`crowd_limit`: the largest stable viscous Z' per contact of a mass
  among n fixed ones, against the theory (the damping matrix Σ u uᵀ has the
  eigenvalue n/2 in 2D: Z' < 4/n);
- :func:`hard_cases`: dense clusters, a fast shock, nearly coincident masses,
  a mass squeezed between walls, a source firing into a wall;
- :func:`scaling`: time per step and memory per mass against N, 2D and 3D;
- :func:`medium_at_step`: what the time step does to the medium of a scene: its
  shear-wave viscosity, its sound speed and the granular temperature the scene's own flow
  gives it;
- :func:`wake_at_step`: what it does to a cylinder's wake: the shedding's Strouhal number
  in the probes and the lift, the drag coefficient and the medium's temperature.
"""

import time

import numpy as np

from ..engine import BlowUp, Simulation, UnstableScene
from ..scene import load_scene

CONTACT = dict(m=0.05, k=20.0, z=0.05, d0=0.09)     # a stiff, lightly damped contact


def collision(scheme, T, k=CONTACT["k"], z=CONTACT["z"], speed=0.5):
    """Restitution coefficient −Δv_out / Δv_in of a head-on collision of two masses."""
    m, d0 = CONTACT["m"], CONTACT["d0"]
    scene = {"dimension": 2, "time_step": T, "duration": 0.5, "output_interval": 0.5,
             "integrator": scheme, "box": {"lower": [-5, -5], "upper": [5, 5]},
             "groups": {"a": {"mass": m, "velocity": [speed, 0], "place": {
                            "type": "points", "positions": [[-0.2, 0.0]]}},
                        "b": {"mass": m, "velocity": [-speed, 0], "place": {
                            "type": "points", "positions": [[0.2, 0.0]]}}},
             "interactions": {"contact": {"type": "visco_elastic_buffer", "between": [["a", "b"]],
                                          "k": k, "de0": d0, "z": z, "dv0": d0}}}
    sim = Simulation.from_dict(scene, check_stability=False)
    sim.step(int(round(0.5 / T)))
    v = sim.velocities
    return float(-(v[0, 0] - v[1, 0]) / (2 * speed))


def restitution(k=CONTACT["k"], z=CONTACT["z"]):
    """The analytic restitution coefficient of :func:`collision`."""
    mu = CONTACT["m"] / 2
    zeta = z / (2 * np.sqrt(k * mu))
    return float(np.exp(-zeta * np.pi / np.sqrt(1 - zeta ** 2)))


def shear_viscosity(scene, group, scheme, T, particles=800):
    """ν (m²/s) of ``group``'s fluid of ``scene`` measured with ``scheme`` at step ``T``."""
    from .waves import measure_viscosity
    changed = load_scene(scene, [f"time_step={T!r}", f"integrator={scheme}"])
    verdict, _ = measure_viscosity(changed, group, particles=particles, max_duration=6.0,
                                   check_stability=False)
    return float(verdict.value)


def medium_at_step(scene, group, T, flow_duration, particles=800, wave_duration=8.0):
    """The medium of ``group`` of ``scene`` run at step ``T`` (cordis): a dict of its
    shear-wave ν (m²/s) and sound speed c (m/s) in periodic samples at rest
    (:mod:`.waves`), and the granular temperature T_g (m²/s², :func:`~mifluid.analysis.
    fields.granular_temperature` over cells of three lattice spacings) of the group in the
    scene's own run of ``flow_duration`` s, the mean over its second half."""
    from ..analysis.fields import granular_temperature
    from ..io.trajectory import group_mask
    from .waves import group_density, measure_sound_speed, measure_viscosity
    changed = load_scene(scene, [f"time_step={T!r}", "integrator=cordis"])
    viscosity, _ = measure_viscosity(changed, group, particles=particles, max_duration=6.0,
                                     check_stability=False)
    sound, _ = measure_sound_speed(changed, group, particles=particles, duration=wave_duration,
                                   check_stability=False)
    run = load_scene(changed, [f"duration={flow_duration!r}",
                               f"output_interval={flow_duration / 20!r}"])
    ds = Simulation(run, check_stability=False).run(progress=False)
    members = group_mask(ds, [group])
    axes = "xyz"[:run["dimension"]]
    positions = np.stack([ds[a].values[members] for a in axes], axis=-1).transpose(1, 0, 2)
    velocities = np.stack([ds[f"v{a}"].values[members] for a in axes], axis=-1).transpose(
        1, 0, 2)
    spacing = group_density(changed, group) ** (-1.0 / run["dimension"])
    temperature = granular_temperature(positions, velocities, run["box"]["lower"],
                                       run["box"]["upper"], 3 * spacing)
    half = len(temperature) // 2
    return {"viscosity": float(viscosity.value), "sound_speed": float(sound.value),
            "granular_temperature": float(np.nanmean(temperature[half:]))}


def wake_at_step(scene, T, obstacle, group):
    """The wake behind ``obstacle`` of ``scene`` run at step ``T`` (cordis), in memory: a
    dict of the shedding's Strouhal number St = f D / U in the wake's probe (and its
    standard error, its cycles, whether the probes found a frequency) and in the lift, the
    street's convection speed (/ U), whether the street criterion passes, the drag coefficient
    C_d, and the granular temperature T_g (m²/s²) and state of ``group`` over the run's second
    half (:func:`~mifluid.analysis.state.result_state`)."""
    from ..analysis.criteria.wake import two_way_force, von_karman
    from ..analysis.state import result_state
    changed = load_scene(scene, [f"time_step={T!r}", "integrator=cordis"])
    ds = Simulation(changed, check_stability=False).run(progress=False)
    street, drag = von_karman(ds, obstacle), two_way_force(ds, obstacle)
    state = result_state(ds, [group])
    found = street.details
    return {"strouhal": found.get("probe_strouhal", np.nan),
            "strouhal_stderr": found.get("probe_strouhal_stderr", np.nan),
            "cycles": found.get("probe_cycles", np.nan),
            "probe_valid": bool(found.get("probe_valid", False)),
            "lift_strouhal": found.get("lift_strouhal", np.nan),
            "convection_U": found.get("convection_U", np.nan),
            "street": street.passed,
            "drag_coefficient": drag.details["drag_coefficient"],
            "granular_temperature": state["granular_temperature"], "state": state["state"]}


def oscillator_stable(scheme, k_prime, z_prime, steps=1200, window=200, kick=1e-4):
    """Whether a free mass on a linear link (K', Z') to a fixed mass, started ``kick`` m from
    rest, stays bounded: it is unstable if it ever moves 1000 times that far (a stable
    discrete oscillator overshoots by 1/√(1 − K'/4) at most) or if its largest excursion over
    the last ``window`` steps is more than twice that over the first (growth above 1.0007 per
    step)."""
    m, T = 1.0, 1.0
    scene = {"dimension": 2, "time_step": T, "duration": steps * T, "output_interval": steps * T,
             "integrator": scheme, "box": {"lower": [-100, -100], "upper": [100, 100]},
             "groups": {"free": {"mass": m, "place": {"type": "points",
                                                      "positions": [[1.0 + kick, 0]]}},
                        "wall": {"mass": m, "motion": "fixed",
                                 "place": {"type": "points", "positions": [[0.0, 0.0]]}}},
             "interactions": {"link": {"type": "linear", "between": [["free", "wall"]],
                                       "within": 2.0, "d0": 1.0, "k": k_prime * m / T ** 2,
                                       "z": z_prime * m / T}}}
    sim = Simulation.from_dict(scene, check_stability=False)
    first = last = 0.0
    try:
        for n in range(steps):
            sim.step(1)
            excursion = abs(float(sim.positions[0, 0]) - 1.0)
            if not excursion < 1e3 * kick:
                return False
            if n < window:
                first = max(first, excursion)
            elif n >= steps - window:
                last = max(last, excursion)
    except BlowUp:
        return False
    return last <= 2.0 * first


def crowd(scheme, n, z_prime, steps=300):
    """A free mass at the centre of a ring of ``n`` fixed masses, all within dv0 of it,
    with a viscous contact of Z' = z T / m each; whether it stays bounded."""
    m, T = 0.05, 1e-3
    angles = 2 * np.pi * np.arange(n) / n
    ring = (0.02 * np.c_[np.cos(angles), np.sin(angles)]).tolist()
    scene = {"dimension": 2, "time_step": T, "duration": steps * T, "output_interval": steps * T,
             "integrator": scheme, "box": {"lower": [-1, -1], "upper": [1, 1]},
             "groups": {"mass": {"mass": m, "velocity": [0.2, 0.1], "place": {
                            "type": "points", "positions": [[0.0, 0.0]]}},
                        "cage": {"mass": 1.0, "motion": "fixed", "place": {
                            "type": "points", "positions": ring}}},
             "interactions": {"drag": {"type": "viscous", "between": [["mass", "cage"]],
                                       "z": z_prime * m / T, "dv0": 0.035}}}
    sim = Simulation.from_dict(scene, check_stability=False)
    try:
        sim.step(steps)
    except BlowUp:
        return False
    return bool(np.linalg.norm(sim.velocities[0]) < 0.3)


def crowd_limit(scheme, n, upper=8.0, tolerance=0.01):
    """The largest stable Z' per contact of :func:`crowd` (bisection; ``upper`` if none fails)."""
    low, high = 0.0, upper
    if crowd(scheme, n, high):
        return upper
    while high - low > tolerance * high:
        middle = 0.5 * (low + high)
        low, high = (middle, high) if crowd(scheme, n, middle) else (low, middle)
    return low


def run_case(scene, overrides=(), check_stability=True):
    """Run a scene: ('stable', dataset), ('refused', message) or ('stopped', message,
    dataset of the frames before)."""
    try:
        sim = Simulation(load_scene(scene, list(overrides)), check_stability=check_stability)
    except UnstableScene as error:
        return "refused", str(error), None
    try:
        return "stable", "", sim.run(progress=False)
    except BlowUp as error:
        return "stopped", str(error), sim.to_dataset() if sim.frames else None


def hard_cases():
    """The hard cases as (name, raw scene dict, overrides)."""
    paper = {"k": 0.15, "de0": 0.09, "z": 5.0, "dv0": 0.035}
    fluid = {"type": "visco_elastic_buffer", "between": [["fluid", "fluid"]], **paper}

    def scene(groups, interactions, duration=0.3, box=((0, 0), (1, 1)), **extra):
        return {"dimension": 2, "time_step": 1 / 1050, "duration": duration,
                "output_interval": 0.01, "box": {"lower": list(box[0]), "upper": list(box[1])},
                "groups": groups, "interactions": interactions, **extra}

    cluster = {"fluid": {"mass": 0.05, "place": {"type": "lattice", "lower": [0.45, 0.45],
                                                 "upper": [0.55, 0.55], "spacing": 0.01}}}
    coincident = {"fluid": {"mass": 0.05, "place": {"type": "points", "positions": [
        [0.5, 0.5], [0.5 + 1e-9, 0.5], [0.5, 0.5 + 1e-12], [0.6, 0.5]]}}}
    shock = {"fluid": {"mass": 0.05, "place": {"type": "lattice", "lower": [0.02, 0.02],
                                               "upper": [0.98, 0.98], "spacing": 0.04}},
             "piston": {"mass": 1.0, "motion": "driven", "place": {
                 "type": "lattice", "lower": [0.0, 0.0], "upper": [0.0, 1.0], "spacing": 0.02},
                 "path": {"type": "line", "velocity": [3.0, 0.0]}}}
    squeezed = {"fluid": {"mass": 0.05, "place": {"type": "points", "positions": [[0.5, 0.5]]}},
                "wall": {"mass": 1.0, "motion": "fixed", "place": {
                    "type": "lattice", "lower": [0.47, 0.0], "upper": [0.47, 1.0], "spacing": 0.01}},
                "press": {"mass": 1.0, "motion": "driven", "place": {
                    "type": "lattice", "lower": [0.6, 0.0], "upper": [0.6, 1.0], "spacing": 0.01},
                    "path": {"type": "line", "velocity": [-0.3, 0.0]}}}
    wall = {"wall": {"mass": 1.0, "motion": "fixed", "place": {
                "type": "lattice", "lower": [0.8, 0.0], "upper": [0.8, 1.0], "spacing": 0.01}},
            "jet": {"mass": 0.05, "place": {"type": "reserve", "count": 301}}}
    contact = {"type": "visco_elastic_buffer", "k": 2.0, "de0": 0.05, "z": 1.0, "dv0": 0.05}
    return [
        ("dense cluster (1 cm lattice, 121 masses)", scene(cluster, {"fluid": fluid}), ()),
        ("nearly coincident masses (r = 1e-9, 1e-12 m)", scene(coincident, {"fluid": fluid}), ()),
        ("shock: piston at 3 m/s", scene(shock, {"fluid": fluid, "push": {
            **contact, "between": [["fluid", "piston"]]}}), ()),
        ("a mass squeezed between walls", scene(squeezed, {"walls": {
            **contact, "between": [["fluid", "wall"], ["fluid", "press"]]}}, duration=0.5), ()),
        ("a source firing into a wall", scene(wall, {"hit": {
            **contact, "between": [["jet", "wall"]]}, "jet": {**fluid, "between": [["jet", "jet"]]}},
            duration=1.0, sources={"gun": {"group": "jet", "position": [0.2, 0.5],
                                           "direction": [1, 0], "speed": 2.0, "rate": 300}}), ()),
    ]


def memory_per_mass(sim):
    """Bytes of the engine's per-mass arrays (state, buffers, neighbour list) per mass."""
    arrays = [sim._X, sim._S, sim._Xn, sim._Sn, sim._F, sim._A, sim._X_built, *sim._lists,
              sim.system.mass, sim.system.group, sim._motion, sim._t2_over_m]
    return sum(a.nbytes for a in arrays) / sim.n


def scaling(sizes, dimension, seconds=1.0):
    """Per N: steps/s, s per particle-step, bytes per mass, and the pairs the cell lists
    examine beside the paper's n (n − 1) / 2, for the paper's fluid at ~30 neighbours."""
    rows = []
    for n in sizes:
        side = (n * (0.09 ** dimension) / (30 / (np.pi if dimension == 2 else 4.19))) ** (
            1 / dimension)
        spacing = side / round(n ** (1 / dimension))
        scene = {"dimension": dimension, "time_step": 1 / 1050, "duration": 1.0,
                 "output_interval": 1.0,
                 "box": {"lower": [0.0] * dimension, "upper": [side] * dimension,
                         "periodic": [True] * dimension},
                 "groups": {"fluid": {"mass": 0.05, "velocity_noise": 0.05, "place": {
                     "type": "lattice", "lower": [0.0] * dimension,
                     "upper": [side - 0.5 * spacing] * dimension, "spacing": spacing,
                     "jitter": 0.2 * spacing}}},
                 "interactions": {"fluid": {"type": "visco_elastic_buffer",
                                            "between": [["fluid", "fluid"]], "k": 0.15,
                                            "de0": 0.09, "z": 5.0, "dv0": 0.035}}}
        sim = Simulation.from_dict(scene, check_stability=False)
        sim.step(2)
        done, start = 0, time.perf_counter()
        while time.perf_counter() - start < seconds or done < 2:
            sim.step(5)
            done += 5
        rate = done / (time.perf_counter() - start)
        rows.append({"dimension": dimension, "masses": sim.n, "steps_per_s": rate,
                     "s_per_particle_step": 1.0 / (rate * sim.n),
                     "bytes_per_mass": memory_per_mass(sim),
                     "pairs_examined": int(sim._lists.nnbr.sum()),
                     "all_pairs": sim.n * (sim.n - 1) // 2})
    return rows

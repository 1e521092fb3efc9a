"""Temperature as a model element: the random force of DPD on viscous pairs
(σ ξ / √T along the pair, σ² = 2 z kT) holds the medium at kT, conserves momentum and gives
the same numbers for any thread count."""

import numpy as np
import pytest
from conftest import points_scene, proximity, random_fluid

from mifluid import Simulation
from mifluid.engine.kernels import pair_gaussian
from mifluid.jit import numba

KT = 2e-5        # J: velocity fluctuations √(kT / m) = 2 cm/s per axis at m = 0.05 kg


def thermal_scene(n, z, time_step, seed=0, kT=KT, dim=2):
    """About n masses of 0.05 kg in a periodic box, buffers and viscous pairs at temperature
    kT, at rest (2D: a perfect triangular lattice of 3.1 cm, six neighbours within dv0, in
    equilibrium until the random forces agitate it; 3D: uniformly random)."""
    if dim == 2:
        spacing, columns = 0.031, int(round(np.sqrt(n)))
        rows = 2 * int(round(n / columns / 2))
        i, j = np.meshgrid(np.arange(columns), np.arange(rows))
        x = np.stack([(i + 0.5 * (j % 2)).ravel() * spacing,
                      j.ravel() * spacing * np.sqrt(3) / 2], axis=1)
        box = ([0, 0], [columns * spacing, rows * spacing * np.sqrt(3) / 2])
    else:
        x, _, length = random_fluid(n, dim, neighbours=20.0, seed=seed)
        box = ([0] * dim, [length] * dim)
    return points_scene(x, box=box, periodic=[True] * dim,
                        interactions={"p": proximity(z=z, temperature=kT)},
                        time_step=time_step)


def kinetic_temperature(sim):
    """m ⟨|v − v̄|²⟩ / D over the masses (J)."""
    v = sim.velocities
    return float(np.mean(sim.system.mass * np.sum((v - v.mean(axis=0)) ** 2, axis=1)) / sim.dim)


def test_the_pair_draws_are_standard_normal_and_independent():
    draws = np.array([pair_gaussian(7, step, a, a + 1 + step % 5)
                      for step in range(200) for a in range(100)])
    assert abs(draws.mean()) < 0.03 and draws.std() == pytest.approx(1.0, abs=0.02)
    assert abs(np.corrcoef(draws[:-1], draws[1:])[0, 1]) < 0.03
    assert pair_gaussian(7, 3, 1, 2) == pair_gaussian(7, 3, 1, 2) != pair_gaussian(8, 3, 1, 2)


def measured_temperature(z, time_step, seconds=1.5):
    """The mean kinetic temperature (J) of the thermal lattice over ``seconds`` of samples
    after 0.25 s of heating (about 30 relaxation times m / (6 z) at z = 0.5)."""
    sim = Simulation.from_dict(thermal_scene(800, z=z, time_step=time_step))
    sim.step(int(round(0.25 / time_step)))
    samples = []
    for _ in range(60):
        sim.step(int(round(seconds / 60 / time_step)))
        samples.append(kinetic_temperature(sim))
    return float(np.mean(samples))


def test_equipartition_the_medium_settles_at_the_set_temperature():
    """A lattice at rest heats to kT: within 2 % where z T / m per contact is small."""
    assert measured_temperature(0.5, 1 / 4200) == pytest.approx(KT, rel=0.02)


def test_the_scheme_s_temperature_error_shrinks_with_the_step():
    """At E3's z = 5 N s/m the explicit scheme runs the medium hot at the paper's step (z T / m
    = 0.1 per contact, six contacts; 11 % measured); a quarter of the step more than halves
    the excess."""
    paper = measured_temperature(5.0, 1 / 1050) / KT - 1
    quarter = measured_temperature(5.0, 1 / 4200) / KT - 1
    assert paper > 0.05 and abs(quarter) < paper / 2


def test_random_forces_conserve_momentum_to_round_off():
    sim = Simulation.from_dict(thermal_scene(400, z=5.0, time_step=1 / 1050))
    sim.step(500)
    p = sim.momentum()
    scale = np.sum(sim.system.mass[:, None] * np.abs(sim.velocities))
    assert np.all(np.abs(p) < 1e-12 * scale) and scale > 0


@pytest.mark.parametrize("dim", [2, 3])
def test_thermal_results_do_not_depend_on_the_thread_count(dim):
    scene = thermal_scene(500, z=5.0, time_step=1 / 1050, dim=dim)
    results = []
    for threads in (1, 2):
        sim = Simulation.from_dict(scene, threads=threads)
        sim.step(200)
        results.append(sim.positions)
    numba.set_num_threads(numba.config.NUMBA_NUM_THREADS)
    assert np.array_equal(*results) and np.any(results[0] != Simulation.from_dict(scene).positions)

"""Temperature as a model element: the random force of DPD on viscous pairs
(σ ξ / √T along the pair, σ² = 2 z kT) holds the medium at kT, conserves momentum and gives
the same numbers for any thread count."""

import numpy as np
import pytest
from conftest import points_scene, proximity, random_fluid

from mifluid import Simulation
from mifluid.engine.kernels import band_random, pair_random, step_key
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


def pair_draws(seed, steps, pairs):
    """The random numbers of ``pairs`` (a, b) at steps 0 .. steps - 1 under ``seed``: (steps,
    pairs)."""
    keys = [np.uint64(step_key(seed, step)) for step in range(steps)]
    return np.array([[pair_random(key, a, b) for a, b in pairs] for key in keys])


# neighbouring pairs of a lattice's masses: consecutive indices, rows 100 apart
NEIGHBOURING = [(a, a + d) for a in range(0, 4000, 20) for d in (1, 2, 100, 101)]


def test_the_pair_draws_have_the_moments_of_eight_uniform_bytes():
    """Mean 0, variance 1, no skew, kurtosis 3 − 1.2 / 8 = 2.85 (a normal number's: 3), each
    within 4 standard errors, and |ξ| ≤ 1020 / 209.02 (the eight bytes' sum, centred)."""
    draws = pair_draws(7, 100, NEIGHBOURING).ravel()             # 80,000 numbers
    error = 1 / np.sqrt(draws.size)                             # of the mean, in σ
    assert abs(draws.mean()) < 4 * error
    assert draws.var() == pytest.approx(1.0, abs=4 * error * np.sqrt(2))   # var of ξ²: ≈ 2
    assert abs(np.mean(draws ** 3)) < 4 * error * np.sqrt(15)             # of ξ³: ≈ 15
    assert np.mean(draws ** 4) == pytest.approx(2.85, abs=4 * error * np.sqrt(90))  # ξ⁴: ≈ 90
    assert np.max(np.abs(draws)) <= 1020 / np.sqrt(8 * (256 ** 2 - 1) / 12)
    assert len(np.unique(draws)) > 1000                          # of the 2,041 sums


def test_the_pair_draws_are_uncorrelated_between_pairs_steps_and_seeds():
    """No correlation between neighbouring pairs, between consecutive steps of a pair, and
    between seeds s and s + 1 (each within 4 standard errors of 0)."""
    draws = pair_draws(7, 100, NEIGHBOURING)
    bound = 4 / np.sqrt(draws.size)

    def correlation(a, b):
        return np.corrcoef(a.ravel(), b.ravel())[0, 1]
    assert abs(correlation(draws[:, :-1], draws[:, 1:])) < bound          # pair to next pair
    assert abs(correlation(draws[:-1], draws[1:])) < bound                # step to next step
    assert abs(correlation(draws, pair_draws(8, 100, NEIGHBOURING))) < bound   # seed to seed
    key, other_seed = np.uint64(step_key(7, 3)), np.uint64(step_key(8, 3))
    assert pair_random(key, 1, 2) == pair_random(key, 2, 1) != pair_random(other_seed, 1, 2)


def test_the_band_draws_are_independent_of_seed_band_and_axis():
    """A refreshing band's kicks: mean 0, variance 1, and no seed's, band's or axis's kicks are
    another's (their keys once made seed s's y-kicks seed s + 1's x-kicks), nor a pair's."""
    def kicks(seed, band, axis):
        return np.array([band_random(np.uint64(step_key(seed, step)), band, i, axis)
                         for step in range(50) for i in range(400)])
    x1, y1, x2, other = kicks(1, 0, 0), kicks(1, 0, 1), kicks(2, 0, 0), kicks(1, 1, 0)
    bound = 4 / np.sqrt(x1.size)
    assert abs(x1.mean()) < bound and x1.std() == pytest.approx(1.0, abs=3 * bound)
    pair = np.array([pair_random(np.uint64(step_key(1, step)), i, i + 1)
                     for step in range(50) for i in range(400)])
    for a, b in ((x1, y1), (y1, x2), (x1, x2), (x1, other), (x1, pair)):
        # independent draws coincide where their sums do (about 1 in 740), the same key always
        assert abs(np.corrcoef(a, b)[0, 1]) < bound and np.mean(a == b) < 0.01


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

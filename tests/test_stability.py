"""Refusing scenes that cannot be stable; stopping cleanly on a blow-up."""

import numpy as np
import pytest
from conftest import SCENES, points_scene, proximity

from mifluid import BlowUp, Simulation, UnstableScene, load_scene
from mifluid.engine.stability import largest_stable_step, scheme_stable


def test_scheme_stability_region_matches_the_single_oscillator():
    # the region is 0 < Z' < 2 and K' + 2Z' < 4: check it against the roots of the recurrence
    rng = np.random.default_rng(0)
    for K, Z in rng.uniform(0, 4.2, (2000, 2)):
        roots = np.roots([1.0, -(2 - K - Z), 1 - Z])
        assert scheme_stable(K, Z) == bool(np.all(np.abs(roots) < 1 - 1e-9)) or abs(
            K + 2 * Z - 4) < 1e-6 or abs(Z - 2) < 1e-6


def test_largest_stable_step_is_on_the_boundary():
    k_m, z_m = 3000.0, 40.0
    t = largest_stable_step(k_m, z_m)
    assert scheme_stable(k_m * t * t, z_m * t)
    assert not scheme_stable(k_m * (1.001 * t) ** 2, z_m * 1.001 * t)


def test_the_contact_product_is_the_mass_weighted_stiffness_matrix():
    """contact_product applies M^(-1/2) K M^(-1/2), K = sum c (e_i - e_j)(e_i - e_j)^T (x) u u^T,
    to a vector as the matrix assembled term by term does (held masses weigh 0), and the
    largest eigenvalue, dense or by Lanczos, is that of the matrix."""
    from mifluid.engine.stability import _largest_eigenvalue, contact_product
    rng = np.random.default_rng(4)
    for n, dim in ((7, 2), (6, 3), (150, 3)):
        i = rng.integers(0, n, 4 * n)
        j = (i + rng.integers(1, n, i.size)) % n
        u = rng.normal(size=(i.size, dim))
        u /= np.linalg.norm(u, axis=1)[:, None]
        c = rng.uniform(0.1, 2.0, i.size)
        w = np.where(rng.random(n) < 0.8, 1 / np.sqrt(rng.uniform(0.5, 2, n)), 0.0)
        matrix = np.zeros((n * dim, n * dim))
        for a, b, cab, e in zip(i, j, c, u):
            block = cab * np.outer(e, e)
            for p, q, sign in ((a, a, 1), (b, b, 1), (a, b, -1), (b, a, -1)):
                matrix[p * dim:(p + 1) * dim, q * dim:(q + 1) * dim] += sign * w[p] * w[q] * block
        z, out = rng.normal(size=(n, dim)), np.empty((n, dim))
        contact_product(z, i, j, c, u, w, out)
        assert np.allclose(out.ravel(), matrix @ z.ravel(), rtol=1e-12, atol=1e-12)
        assert _largest_eigenvalue(i, j, c, u, w) == pytest.approx(
            np.linalg.eigvalsh(matrix)[-1], rel=1e-6)


def test_a_single_contact_that_cannot_be_stable_is_refused_with_the_largest_step():
    scene = points_scene([[0.0, 0.0], [0.5, 0.0]], interactions={"v": proximity("viscous", z=80.0)})
    with pytest.raises(UnstableScene, match=r"largest stable time step 0\.000625"):
        Simulation.from_dict(scene)          # Z' = 2 z T / m = 3.05 > 2; T_max = m / z


def test_a_dense_initial_cluster_is_refused():
    # 40 masses within 1 cm: ~40 simultaneous viscous contacts at Z' = 0.19 each
    rng = np.random.default_rng(1)
    scene = points_scene(rng.random((40, 2)) * 0.01, interactions={"v": proximity()})
    with pytest.raises(UnstableScene, match="initial configuration is unstable"):
        Simulation.from_dict(scene)
    report = Simulation.from_dict(scene, check_stability=False).stability()
    assert report.initial_contacts == 39
    assert report.contacts_to_instability == pytest.approx(2 / (2 * 5.0 / 1050 / 0.05))


def test_blow_up_stops_with_the_step_and_the_masses():
    rng = np.random.default_rng(1)
    x = rng.random((40, 2)) * 0.01
    sim = Simulation.from_dict(points_scene(x, interactions={"v": proximity()}), check_stability=False)
    sim.set_velocities(rng.normal(0, 0.1, (40, 2)))
    with pytest.raises(BlowUp) as caught:
        sim.step(2000)
    error = caught.value
    assert 0 < error.step < 2000 and error.time == pytest.approx(error.step / 1050)
    assert error.masses and set(error.masses) <= set(range(40))
    assert f"step {error.step}" in str(error) and "fluid" in str(error)
    # the state kept is the last good one: finite
    assert np.all(np.isfinite(sim.positions)) and sim.step_index == error.step


def test_a_stability_analysis_too_large_for_memory_is_refused_with_the_way_round(monkeypatch):
    """A million masses' contact matrices took 24 GB before the run was killed; now the
    analysis is refused first, with its size and --force."""
    from mifluid import memory
    from mifluid.errors import MifluidError
    scene = load_scene(SCENES / "example.yaml")
    monkeypatch.setattr(memory, "physical_memory", lambda: 10 ** 6)
    with pytest.raises(MifluidError, match=r"the stability analysis of 1600 masses with \d+ "
                                           r"contacts needs .* run with --force"):
        Simulation(scene)
    Simulation(scene, check_stability=False)       # the way round

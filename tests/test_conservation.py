"""Newton's third law, momentum, and energy conservation of purely elastic systems."""

import numpy as np
import pytest
from conftest import points_scene, proximity, random_fluid

from mifluid import Simulation


@pytest.mark.parametrize("dim", [2, 3])
def test_forces_sum_to_zero_and_momentum_is_conserved(dim):
    x, v, side = random_fluid(400, dim, seed=dim)
    sim = Simulation.from_dict(points_scene(x, box=([0] * dim, [side] * dim), periodic=[True] * dim,
                                            interactions={"p": proximity()}))
    sim.set_velocities(v - v.mean(axis=0))
    scale = np.abs(sim.forces).max()
    assert np.abs(sim.forces.sum(axis=0)).max() < 1e-13 * scale * sim.n
    p0 = sim.momentum()
    sim.step(200)
    assert np.abs(sim.momentum() - p0).max() < 1e-13


def _energy_error(time_step, interactions, neighbours=15):
    """Largest relative deviation of the energy with central-difference velocities.

    The Störmer-Verlet scheme conserves a shadow energy: with v(n) = (X(n+1) −
    X(n−1)) / 2T the energy error is O(T²) for smooth forces (with the
    backward difference it would be O(T)).
    """
    x, v, side = random_fluid(200, 2, neighbours=neighbours, seed=7, speed=0.3)
    sim = Simulation.from_dict(points_scene(
        x, box=([0, 0], [side, side]), periodic=[True, True], time_step=time_step,
        interactions=interactions))
    sim.set_velocities(v)
    energy = []
    for _ in range(40):
        sim.step(int(round(0.005 / time_step)) - 1)
        potential, before = sim.potential_energy(), sim.velocities
        sim.step()
        central = 0.5 * (before + sim.velocities)
        energy.append(potential + 0.5 * np.sum(sim.system.mass[:, None] * central ** 2))
    energy = np.array(energy)
    return np.abs(energy - energy.mean()).max() / energy.mean()


SPRINGS = {"springs": {"type": "linear", "between": [["fluid", "fluid"]], "within": 0.05,
                       "k": 5.0, "z": 0.0, "d0": "auto"}}


def test_spring_network_energy_is_conserved_to_second_order():
    coarse, fine = _energy_error(2e-3, SPRINGS), _energy_error(1e-3, SPRINGS)
    assert coarse < 1e-2
    # halving T divides the energy error by about 4
    assert 3.5 < coarse / fine < 4.5


def test_buffer_gas_energy_is_conserved():
    # the buffer force has a kink at de0, so the error is small but not a clean power of T:
    # only a fourfold change of T is asked to show a clear fall
    buffers = {"b": proximity("buffer", k=5.0)}
    coarse, fine = _energy_error(1e-3, buffers), _energy_error(2.5e-4, buffers)
    assert coarse < 1e-3 and fine < coarse / 4


def test_viscous_systems_lose_energy():
    x, v, side = random_fluid(300, 2, seed=2, speed=0.3)
    sim = Simulation.from_dict(points_scene(x, box=([0, 0], [side, side]), periodic=[True, True],
                                            interactions={"p": proximity()}))
    sim.set_velocities(v)
    e0 = sim.kinetic_energy() + sim.potential_energy()
    sim.step(500)
    assert sim.kinetic_energy() + sim.potential_energy() < 0.9 * e0

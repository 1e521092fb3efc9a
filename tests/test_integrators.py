"""The integration schemes: they agree as T → 0, velocity Verlet keeps energy better, the
exponential damping survives crowds that blow the explicit scheme up, and momentum is booked."""

import numpy as np
import pytest

from mifluid.analysis.criteria import momentum_balance
from mifluid.engine.simulation import Simulation
from mifluid.scene import SceneError, load_scene
from mifluid.study.accuracy import collision, crowd, restitution

M, K = 0.05, 20.0


@pytest.mark.parametrize("scheme", ["cordis", "verlet", "exponential_viscous"])
def test_every_scheme_converges_to_the_analytic_collision(scheme):
    exact = restitution()
    errors = [abs(collision(scheme, T) - exact) for T in (4e-4, 2e-4, 1e-4)]
    assert errors[-1] < 0.02 * exact
    assert errors[0] > errors[-1]                       # smaller steps, smaller error


def oscillator_energy(scheme, T):
    """Relative spread of the total energy of an undamped pair on a linear link."""
    scene = {"dimension": 2, "time_step": T, "duration": 1.0, "output_interval": T * 5,
             "integrator": scheme, "box": {"lower": [-1, -1], "upper": [1, 1]},
             "groups": {"a": {"mass": M, "velocity": [0.3, 0.0], "place": {
                            "type": "points", "positions": [[-0.05, 0.0]]}},
                        "b": {"mass": M, "velocity": [-0.3, 0.0], "place": {
                            "type": "points", "positions": [[0.05, 0.0]]}}},
             "interactions": {"spring": {"type": "linear", "between": [["a", "b"]],
                                         "within": 0.2, "k": K, "z": 0.0}}}
    ds = Simulation.from_dict(scene).run(progress=False)
    energy = ds.kinetic_energy.values + ds.potential_energy.values
    return float(np.ptp(energy) / energy.mean())


def test_velocity_verlet_keeps_the_energy_of_an_oscillator_better():
    T = 2e-3                                            # ω T = 0.057
    assert oscillator_energy("verlet", T) < 0.1 * oscillator_energy("cordis", T)


def test_the_exponential_damping_survives_a_crowd_that_blows_the_explicit_scheme_up():
    """8 fixed masses around a free one, Z' = 0.7 per contact: beyond the explicit limit 4/8."""
    assert not crowd("cordis", 8, 0.7)
    assert crowd("exponential_viscous", 8, 0.7)
    assert crowd("cordis", 8, 0.4)


def test_velocity_verlet_books_the_momentum_of_walls_and_driven_masses(scenes):
    ds = Simulation.from_yaml(scenes / "e5_moved_obstacle.yaml",
                              ["integrator=verlet", "duration=0.3 s"]).run(progress=False)
    verdict = momentum_balance(ds)
    assert verdict.passed and verdict.details["exchange_held_N_s"] > 0
    assert float(ds.work_in[-1]) > 0


def test_verlet_refuses_what_it_does_not_integrate(scenes):
    with pytest.raises(SceneError, match="verlet does not support sources"):
        load_scene(scenes / "e5_source.yaml", ["integrator=verlet"])
    with pytest.raises(SceneError, match="verlet does not support gravity"):
        load_scene(scenes / "e5_leaf.yaml", ["integrator=verlet"])

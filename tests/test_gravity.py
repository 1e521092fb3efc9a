"""A body force m g on free groups: exact discrete free fall, energy, and its checks."""

import numpy as np
import pytest
from conftest import points_scene

from mifluid import SceneError, Simulation, load_scene


def falling(gravity=(0.0, -9.81), velocity=(1.0, 2.0), periodic=None, motion="free"):
    scene = points_scene([[0.0, 5.0], [3.0, 5.0]], duration=1.0, periodic=periodic, motion=motion)
    scene["groups"]["fluid"]["gravity"] = list(gravity)
    if motion == "free":
        scene["groups"]["fluid"]["velocity"] = list(velocity)
    return scene


def test_free_fall_follows_the_discrete_parabola_exactly():
    """S(n+1) = S(n) + T² g gives X_n = X_0 + n v0 T + g T² n (n+1) / 2."""
    sim = Simulation.from_dict(falling())
    n, T = 1050, sim.T
    sim.step(n)
    expected = np.array([[0.0, 5.0], [3.0, 5.0]]) + n * T * np.array([1.0, 2.0]) \
        + np.array([0.0, -9.81]) * T * T * n * (n + 1) / 2
    assert sim.positions == pytest.approx(expected, abs=1e-12)


def test_gravitational_energy_balances_the_kinetic_energy():
    ds = Simulation.from_dict(falling()).run(progress=False)
    total = ds.kinetic_energy.values + ds.potential_energy.values
    # kinetic energy from backward differences: O(g T) off the shadow energy
    assert np.abs(total - total[0]).max() < 0.01 * ds.kinetic_energy.values.max()
    assert ds.potential_energy.values[-1] < -1.0       # it fell


def test_gravity_is_checked():
    with pytest.raises(SceneError, match="only a free group falls"):
        load_scene(falling(motion="fixed"))
    with pytest.raises(SceneError, match="gravity along a periodic axis"):
        load_scene(falling(periodic=[False, True]))
    with pytest.raises(SceneError, match="acceleration"):
        load_scene(falling(gravity=("0 m", "-9.81 m")))


def test_a_pendulum_of_a_stiff_link_swings_at_its_period():
    """A bob on a stiff link from a fixed pivot: T = 2π √(L/g) (1 + θ0²/16) for a small θ0."""
    length, theta0, g = 0.5, 0.1, 9.81
    bob = [length * np.sin(theta0), -length * np.cos(theta0)]
    scene = points_scene([bob], duration=3.0, mass=0.2)
    scene["groups"]["fluid"]["gravity"] = [0.0, -g]
    scene["groups"]["pivot"] = {"mass": 1.0, "motion": "fixed",
                                "place": {"type": "points", "positions": [[0.0, 0.0]]}}
    scene["interactions"] = {"rod": {"type": "linear", "between": [["fluid", "pivot"]],
                                     "within": 0.6, "k": 2000.0, "z": 0.0}}
    scene["output_interval"] = 1 / 1050
    ds = Simulation.from_dict(scene).run(progress=False)
    x = ds.x.values[0]
    crossings = np.flatnonzero((x[:-1] > 0) & (x[1:] <= 0))          # downward zero crossings of x
    exact = [i + x[i] / (x[i] - x[i + 1]) for i in crossings]       # interpolated between frames
    period = np.mean(np.diff(exact)) * ds.attrs["time_step"]
    expected = 2 * np.pi * np.sqrt(length / g) * (1 + theta0 ** 2 / 16)
    assert len(crossings) >= 2 and period == pytest.approx(expected, rel=0.005)

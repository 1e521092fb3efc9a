"""Effective viscosity: the shear-wave fit on synthetic decays, then on the engine."""

import numpy as np
import pytest
from synthetic import velocity_mode

from mifluid import Simulation
from mifluid.analysis.viscosity import shear_wave_viscosity, viscosity_estimate
from mifluid.study.waves import measure_viscosity

K = 2 * np.pi          # unit box


def wave_dataset(amplitude):
    """A shear wave vx = a(t) sin(k y + 0.4) in the unit box (:func:`synthetic.velocity_mode`)."""
    return velocity_mode(amplitude, "y")


def test_viscous_decay_gives_the_viscosity():
    nu = 0.02
    verdict = shear_wave_viscosity(wave_dataset(lambda t: 0.05 * np.exp(-nu * K * K * t)))
    assert verdict.passed and verdict.details["model"] == "viscous decay"
    assert verdict.value == pytest.approx(nu, rel=0.02)


def test_damped_shear_oscillation_gives_viscosity_and_wave_speed():
    nu, speed = 0.02, 0.3
    gamma = nu * K * K / 2
    omega = np.sqrt((speed * K) ** 2 - gamma ** 2)
    wave = lambda t: 0.05 * np.exp(-gamma * t) * (np.cos(omega * t) - gamma / omega * np.sin(omega * t))
    verdict = shear_wave_viscosity(wave_dataset(wave))
    assert verdict.passed and verdict.details["model"].startswith("damped shear oscillation")
    assert verdict.value == pytest.approx(nu, rel=0.02)
    assert verdict.details["shear_wave_speed_m_s"] == pytest.approx(speed, rel=0.02)


def test_too_short_a_record_is_an_upper_bound_not_a_value():
    verdict = shear_wave_viscosity(wave_dataset(lambda t: 0.05 * np.exp(-0.1 * t)))
    assert not verdict.passed and "less than a factor e" in verdict.reason


GAS = {"name": "gas", "dimension": 2, "time_step": 1 / 1050, "duration": 1,
       "output_interval": 0.1, "seed": 2,
       "box": {"lower": [0, 0], "upper": [1, 1], "periodic": [True, True]},
       "groups": {"gas": {"mass": 0.05,
                          "place": {"type": "random", "lower": [0, 0], "upper": [1, 1],
                                    "count": 1000}}},
       "interactions": {"drag": {"type": "viscous", "between": [["gas", "gas"]],
                                 "z": 1.0, "dv0": 0.07}}}


def test_estimate_is_the_initial_decay_rate_of_a_viscous_gas():
    """With uncorrelated positions and the imposed (affine) wave, the force on the particles
    decays the wave at exactly ν k² of the estimate (to sampling noise)."""
    sim = Simulation.from_dict(GAS)
    velocities = np.zeros((sim.n, 2))
    velocities[:, 0] = 0.05 * np.sin(K * sim.positions[:, 1])
    sim.set_velocities(velocities)
    force = sim.forces[:, 0]
    rate = -np.sum(force * velocities[:, 0]) / np.sum(0.05 * velocities[:, 0] ** 2)
    assert rate == pytest.approx(viscosity_estimate(1.0, 0.07, 1000.0, 0.05) * K * K, rel=0.05)


def test_measured_viscosity_of_a_viscous_gas_is_linear_in_the_amplitude():
    first, run = measure_viscosity(GAS, "gas", particles=1000, amplitude=0.05)
    second, _ = measure_viscosity(GAS, "gas", particles=1000, amplitude=0.02)
    assert first.passed and first.details["r_squared"] > 0.99
    assert second.value == pytest.approx(first.value, rel=0.05)
    # the particles relax away from the affine field: slower than the estimate
    assert first.value < first.details["estimate_nu_m2_s"]
    assert run.sizes["trajectory"] == 1000 and run.attrs["box_periodic"].tolist() == [1, 1]


def test_the_shear_wave_keeps_the_scene_s_integrator_and_step(scenes):
    from mifluid.scene import load_scene
    from mifluid.study.waves import fluid_sample
    scene = load_scene(scenes / "example.yaml", ["integrator=verlet", "time_step=1/2000 s"])
    wave = fluid_sample(scene, "upper")
    assert wave["integrator"] == "verlet" and wave["time_step"] == 1 / 2000

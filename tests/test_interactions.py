"""Each interaction against its formula on two-body cases with an analytic answer."""

import numpy as np
import pytest
import xarray as xr
from conftest import PAPER, points_scene, proximity

from mifluid import Simulation


def discrete_omega(K):
    """Angular frequency × T of the undamped scheme x(n+1) = (2 − K) x(n) − x(n−1)."""
    return 2 * np.arcsin(np.sqrt(K) / 2)


def test_buffer_collision_rebounds_with_the_right_speed_and_contact_time():
    m, k, de0, T = 0.05, 50.0, 0.09, 1 / 1050
    speed = 0.3                                    # each mass, towards the other
    sim = Simulation.from_dict(points_scene(
        [[-0.2, 0.0], [0.2, 0.0]], interactions={"b": proximity("buffer", k=k, de0=de0)},
        mass=m, time_step=T))
    sim.set_velocities([[speed, 0.0], [-speed, 0.0]])
    in_contact = []
    for _ in range(3000):
        sim.step()
        in_contact.append(abs(sim.positions[0, 0] - sim.positions[1, 0]) < de0)
    in_contact = np.array(in_contact)
    assert in_contact.any() and not in_contact[-1]
    # a pair with reduced mass m/2: K' = 2 k T² / m; contact lasts half a discrete period
    K = 2 * k * T * T / m
    expected_steps = np.pi / discrete_omega(K)
    assert abs(in_contact.sum() - expected_steps) <= 1.0
    v = sim.velocities
    assert v[0, 0] == pytest.approx(-speed, rel=2e-3) and v[1, 0] == pytest.approx(speed, rel=2e-3)
    assert v[0, 0] + v[1, 0] == pytest.approx(0.0, abs=1e-14)   # momentum


def test_undamped_linear_spring_oscillates_at_the_discrete_frequency():
    m, k, d0, T = 0.05, 20.0, 0.1, 1 / 1050
    scene = points_scene([[0.0, 0.0], [d0 + 0.01, 0.0]], mass=m, time_step=T)
    scene["interactions"] = {"spring": {"type": "linear", "between": [["fluid", "fluid"]],
                                        "within": 0.5, "k": k, "z": 0.0, "d0": d0}}
    sim = Simulation.from_dict(scene)
    stretch = []
    for _ in range(4000):
        sim.step()
        stretch.append(sim.positions[1, 0] - sim.positions[0, 0] - d0)
    stretch = np.array(stretch)
    down = np.flatnonzero((stretch[:-1] > 0) & (stretch[1:] <= 0))
    # linear interpolation of the downward zero crossings
    crossings = down + stretch[down] / (stretch[down] - stretch[down + 1])
    period_steps = np.mean(np.diff(crossings))
    expected = 2 * np.pi / discrete_omega(2 * k * T * T / m)
    assert period_steps == pytest.approx(expected, rel=1e-4)
    # and it differs measurably from the continuous period 2π/ω
    assert abs(period_steps - 2 * np.pi / (np.sqrt(2 * k / m) * T)) > 1e-3


def test_viscous_pair_loses_relative_velocity_geometrically():
    m, z, T = 0.05, 5.0, 1 / 1050
    sim = Simulation.from_dict(points_scene(
        [[0.0, 0.0], [0.01, 0.0]], interactions={"v": proximity("viscous", z=z, dv0=0.035)},
        mass=m, time_step=T))
    sim.set_velocities([[-0.05, 0.0], [0.05, 0.0]])       # separating along the line
    relative = []
    for _ in range(20):
        sim.step()
        relative.append(sim.velocities[1, 0] - sim.velocities[0, 0])
    # head-on projected viscous force: u(n+1) = (1 − Z') u(n) with Z' = 2 z T / m
    ratio = np.array(relative[1:]) / np.array(relative[:-1])
    assert ratio == pytest.approx(1 - 2 * z * T / m, rel=1e-12)
    assert sim.velocities.sum(axis=0) == pytest.approx([0.0, 0.0], abs=1e-15)


def test_viscous_force_is_zero_beyond_its_threshold_and_elastic_beyond_its_own():
    sim = Simulation.from_dict(points_scene(
        [[0.0, 0.0], [0.05, 0.0]], interactions={"p": proximity()}))
    sim.set_velocities([[0.1, 0.0], [-0.1, 0.0]])
    force = sim.forces
    # r = 5 cm: inside de0 = 9 cm (elastic), outside dv0 = 3.5 cm (no viscous)
    assert force[0, 0] == pytest.approx(-PAPER["k"] * (PAPER["de0"] - 0.05), rel=1e-12)
    assert force[1] == pytest.approx(-force[0], abs=0)


def test_visco_elastic_buffer_force_matches_formula_oblique():
    rng = np.random.default_rng(4)
    x = np.array([[0.0, 0.0, 0.0], [0.012, -0.02, 0.007]])
    v = rng.normal(0, 0.2, (2, 3))
    sim = Simulation.from_dict(points_scene(x, interactions={"p": proximity()}))
    sim.set_velocities(v)
    d = x[0] - x[1]
    r = np.linalg.norm(d)
    u = d / r
    drdt = u @ (v[0] - v[1])          # projected backward difference (S/T)
    expected = (PAPER["k"] * (PAPER["de0"] - r) - PAPER["z"] * drdt) * u
    assert sim.forces[0] == pytest.approx(expected, rel=1e-12)
    assert sim.forces[1] == pytest.approx(-expected, rel=1e-12)


def test_link_to_a_fixed_mass_with_damping_decays_like_the_discrete_oscillator():
    m, k, z, T = 0.05, 10.0, 0.05, 1 / 1050
    scene = points_scene([[0.11, 0.0]], mass=m, time_step=T, extra_groups={
        "anchor": {"mass": 1.0, "motion": "fixed", "place": {"type": "points", "positions": [[0.0, 0.0]]}}})
    scene["interactions"] = {"s": {"type": "linear", "between": [["fluid", "anchor"]], "within": 0.5,
                                   "k": k, "z": z, "d0": 0.1}}
    sim = Simulation.from_dict(scene)
    x = [sim.positions[0, 0] - 0.1]
    for _ in range(300):
        sim.step()
        x.append(sim.positions[0, 0] - 0.1)
    # x(n+1) = (2 − K' − Z') x(n) − (1 − Z') x(n−1), K' = k T²/m, Z' = z T/m
    K, Z = k * T * T / m, z * T / m
    x = np.array(x)
    predicted = (2 - K - Z) * x[1:-1] - (1 - Z) * x[:-2]
    assert x[2:] == pytest.approx(predicted, abs=1e-15)
    assert sim.positions[0, 1] == 0.0


def test_each_linear_interaction_says_how_many_links_it_made(tmp_path):
    """A linear interaction whose threshold is below every initial distance links nothing
    (E2_layer's viscous pairs made linear: 3.5 cm on a 4 cm lattice); the count is in the
    result and read back."""
    from mifluid.engine.model import build_system
    from mifluid.engine.runs import run_to_file
    from mifluid.io import trajectory
    from mifluid.scene import load_scene
    linear = ["interactions.viscous.type=linear", "interactions.viscous.k=0",
              "interactions.viscous.d0=auto", "interactions.viscous.dv0=null"]
    scene = "config/scenes/e2_layer.yaml"
    short = load_scene(scene, linear + ["interactions.viscous.within=3.5 cm"])
    assert build_system(short).links.made == {"viscous": 0}
    wide = load_scene(scene, linear + ["interactions.viscous.within=4.5 cm",
                                       "groups.inner.place.upper=[1 m, 1.2 m]",
                                       "groups.outer.place.upper=[1 m, 0.8 m]",
                                       "duration=0.01 s", "output_interval=0.01 s"])
    made = build_system(wide).links.made["viscous"]
    assert made > 0
    run_to_file(wide, tmp_path / "wide.nc", progress=False)
    with xr.open_dataset(tmp_path / "wide.nc") as ds:
        assert trajectory.links_made(ds) == {"viscous": made}


def test_groups_that_interact_alike_are_one_class_to_the_kernels():
    """A dye and the fluid it marks are one class; an obstacle with its own contact is another;
    every pair keeps its parameters (that a run keeps its bits: the golden cases, whose two
    groups are alike)."""
    from mifluid.engine.model import PairTable
    k = np.array([[1.0, 1.0, 2.0], [1.0, 1.0, 2.0], [2.0, 2.0, 0.0]])       # fluid, dye, wall
    table = PairTable(3, k.ravel(), (k > 0).ravel() * 0.09, np.zeros(9), np.zeros(9),
                      np.zeros(9))
    classes, merged = table.merged()
    assert classes.tolist() == [0, 0, 1] and merged.ngroups == 2
    for g in range(3):
        for h in range(3):
            assert merged.k[classes[g] * 2 + classes[h]] == k[g, h]
    classes, merged = PairTable(2, np.ones(4), np.full(4, 0.09), np.zeros(4), np.zeros(4),
                                np.zeros(4)).merged()
    assert classes.tolist() == [0, 0] and merged.ngroups == 1

"""The medium's state on synthetic particle systems with known answers: a perfect and a
vibrating triangular lattice (crystal), a frozen random arrangement (glass), a random
arrangement whose neighbours part (liquid), and the same with more kinetic than elastic
energy (gas)."""

import numpy as np
import pytest

from mifluid.analysis.state import bond_order, lindemann, medium_state, state_word

SPACING = 0.04


def triangular(columns=30, rows=30):
    """A triangular lattice filling a periodic box: positions (N, 2) and the box's upper
    corner (m)."""
    i, j = np.meshgrid(np.arange(columns), np.arange(rows))
    x = np.stack([(i + 0.5 * (j % 2)).ravel() * SPACING,
                  j.ravel() * SPACING * np.sqrt(3) / 2], axis=1)
    return x, np.array([columns * SPACING, rows * SPACING * np.sqrt(3) / 2])


def random_arrangement(n, upper, seed):
    return np.random.default_rng(seed).random((n, 2)) * upper


PERIODIC = np.array([True, True])


def test_a_perfect_triangular_lattice_has_full_order_and_no_relative_motion():
    x, upper = triangular()
    assert np.allclose(bond_order(x, [0, 0], upper, PERIODIC), 1.0)
    assert lindemann(x, x + 0.3 * SPACING, [0, 0], upper, PERIODIC) == pytest.approx(0.0, abs=1e-20)
    state = medium_state(x, x, [0, 0], upper, PERIODIC, kinetic=0.0, elastic=1.0)
    assert state["state"] == "crystal" and state["crystalline_fraction"] == 1.0


def test_a_vibrating_lattice_is_a_crystal():
    x, upper = triangular()
    rng = np.random.default_rng(1)
    first = x + rng.normal(0, 0.05 * SPACING, x.shape)       # vibrations about the sites
    last = x + rng.normal(0, 0.05 * SPACING, x.shape)
    order = bond_order(last, [0, 0], upper, PERIODIC)
    assert np.mean(order) > 0.85 and np.mean(order > 0.7) > 0.95
    gamma = lindemann(first, last, [0, 0], upper, PERIODIC)
    # 8 σ² / (2 a²) per bond, less the part the fitted affine map (4 of the 12 numbers of
    # six bonds) absorbs: about 2/3 of it
    assert gamma == pytest.approx(4 * 0.05 ** 2 * 2 / 3, rel=0.15)
    assert medium_state(first, last, [0, 0], upper, PERIODIC, 0.1, 1.0)["state"] == "crystal"


def test_random_arrangements_frozen_and_parting():
    _, upper = triangular()
    x = random_arrangement(900, upper, 2)
    order = bond_order(x, [0, 0], upper, PERIODIC)
    assert 0.25 < np.mean(order) < 0.5 and np.mean(order > 0.7) < 0.2
    frozen = medium_state(x, x, [0, 0], upper, PERIODIC, kinetic=0.1, elastic=1.0)
    assert frozen["state"] == "glass"
    walked = x + np.random.default_rng(3).normal(0, 0.5 * SPACING, x.shape)   # Brownian steps
    assert lindemann(x, walked, [0, 0], upper, PERIODIC) > 10 * 0.033
    assert medium_state(x, walked, [0, 0], upper, PERIODIC, 0.1, 1.0)["state"] == "liquid"
    assert medium_state(x, walked, [0, 0], upper, PERIODIC, 3.0, 1.0)["state"] == "gas"


def test_a_lattice_that_a_flow_shears_and_turns_is_still_a_solid():
    x, upper = triangular()
    inside = x[(x[:, 0] > 0.3) & (x[:, 0] < 0.9) & (x[:, 1] > 0.2) & (x[:, 1] < 0.8)]
    open_box = np.array([False, False])
    angle = 0.3
    turn = np.array([[np.cos(angle), -np.sin(angle)], [np.sin(angle), np.cos(angle)]])
    sheared = inside @ np.array([[1.0, 0.0], [0.8, 1.0]]) @ turn.T   # strain 0.8, then a turn
    assert lindemann(inside, sheared, [0, 0], upper, open_box) == pytest.approx(0.0, abs=1e-12)
    jostled = sheared + np.random.default_rng(4).normal(0, 0.5 * SPACING, inside.shape)
    assert lindemann(inside, jostled, [0, 0], upper, open_box) > 10 * 0.033


def test_displacements_wrap_across_periodic_sides_and_open_boxes_do_not_wrap():
    x, upper = triangular()
    across = (x + [upper[0] / 3, 0]) % upper             # a rigid shift by a third of the box
    assert lindemann(x, across, [0, 0], upper, PERIODIC) == pytest.approx(0.0, abs=1e-20)
    inside = x[(x[:, 0] > 0.2) & (x[:, 0] < 0.8)]
    order = bond_order(inside, [0, 0], upper, np.array([False, True]))
    assert np.median(order) == pytest.approx(1.0)        # the interior keeps its order


def test_a_missing_measurement_gives_an_unknown_state():
    assert state_word(np.nan, 0.0, 0.0, 1.0) == "unknown"
    assert state_word(0.0, 1.0, np.nan, 1.0) == "unknown"
    assert np.isnan(bond_order(np.zeros((10, 3)), [0] * 3, [1] * 3, [True] * 3)).all()


def test_a_result_s_state_is_measured_over_the_second_half_of_its_record():
    from mifluid import Simulation
    from mifluid.analysis.state import STATES, result_state
    from conftest import SCENES
    ds = Simulation.from_yaml(SCENES / "example.yaml", ["duration=0.4 s",
                                                         "output_interval=0.05 s"]).run(
        progress=False)
    state = result_state(ds)
    assert state["state"] in STATES and state["end"] == float(ds.time[-1])
    assert 0.4 - 0.05 < state["end"] <= 0.4                        # frames every 52 steps
    assert state["start"] == pytest.approx(0.2, abs=0.026)         # the frame nearest 0.2 s
    assert 0 <= state["crystalline_fraction"] <= 1 and state["granular_temperature"] > 0

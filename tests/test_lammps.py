"""The model is zero-temperature DPD: LAMMPS and mifluid agree to round-off.

LAMMPS comes from the PyPI wheels installed by the test setup. Where it cannot
be loaded the test is skipped, except when MIFLUID_REQUIRE_LAMMPS=1 (CI).
"""

import os

import numpy as np
import pytest

from mifluid import Simulation
from mifluid import lammps_ref
from conftest import PAPER, points_scene, proximity, random_fluid

if not lammps_ref.available():
    if os.environ.get("MIFLUID_REQUIRE_LAMMPS") == "1":
        raise RuntimeError("LAMMPS is required (MIFLUID_REQUIRE_LAMMPS=1) but cannot be loaded")
    pytest.skip("LAMMPS Python module not available", allow_module_level=True)


def periodic_difference(a, b, side):
    d = a - b
    return d - side * np.rint(d / side)


@pytest.mark.parametrize("exact_fast", [False, True], ids=["dpd", "harmonic-cut"])
def test_forces_and_trajectories_agree_with_lammps(exact_fast):
    x, v, side = random_fluid(300, 2, neighbours=30, seed=21, speed=0.15)
    p = PAPER
    sim = Simulation.from_dict(points_scene(x, box=([0, 0], [side, side]), periodic=[True, True],
                                            interactions={"fluid": proximity()}))
    sim.set_velocities(v)
    lmp = lammps_ref.LammpsDPD(sim.positions, sim.velocities, [0, 0], [side, side], p["m"],
                               p["k"], p["de0"], p["z"], p["dv0"], p["T"], exact_fast=exact_fast)
    try:
        ours, theirs = sim.forces, lmp.forces()
        # both buffer and viscous parts are active in this configuration
        assert np.count_nonzero(np.abs(v).sum(1)) == len(v)
        assert np.abs(ours - theirs).max() <= 1e-12 * np.abs(theirs).max()
        # after one LAMMPS step both codes hold X(n) and X(n) − X(n−1): continue together
        x0 = lmp.positions
        lmp.run(1)
        x1 = lmp.positions
        sim.set_positions(x1)
        sim.set_velocities(periodic_difference(x1, x0, side) / p["T"])
        sim.step(100)
        lmp.run(100)
        assert np.abs(periodic_difference(sim.positions, lmp.positions, side)).max() < 1e-9
        moved = np.abs(periodic_difference(sim.positions, x1, side)).max()
        assert moved > 1e-3          # the systems did evolve
    finally:
        lmp.close()

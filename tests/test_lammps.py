"""The model is zero-temperature DPD: LAMMPS and mifluid agree to round-off.

LAMMPS comes from the PyPI wheels installed by the test setup. Where it cannot
be loaded the test is skipped, except when MIFLUID_REQUIRE_LAMMPS=1 (CI).
"""

import os

import numpy as np
import pytest
from conftest import PAPER, random_fluid

from mifluid import Simulation
from mifluid.study import lammps_ref

if not lammps_ref.available():
    if os.environ.get("MIFLUID_REQUIRE_LAMMPS") == "1":
        raise RuntimeError("LAMMPS is required (MIFLUID_REQUIRE_LAMMPS=1) but cannot be loaded")
    pytest.skip("LAMMPS Python module not available", allow_module_level=True)

P = {key: PAPER[key] for key in ("k", "de0", "z", "dv0")}
# two groups: A–A all of A.4, A–B buffer only (other k, de0), B–B viscous only (other z, dv0)
MIXED = {("a", "a"): ("visco_elastic_buffer", P),
         ("a", "b"): ("buffer", {"k": 0.4, "de0": 0.07}),
         ("b", "b"): ("viscous", {"z": 3.0, "dv0": 0.05})}


def periodic_difference(a, b, side):
    d = a - b
    return d - side * np.rint(d / side)


def compare(x, v, side, types, pairs, masses, exact_fast):
    names = sorted({name for pair in pairs for name in pair})
    groups = {name: {"mass": masses[name], "place": {"type": "points", "positions":
                                                    x[types == names.index(name) + 1].tolist()}}
              for name in names}
    order = np.argsort(types, kind="stable")      # the scene lists the masses group by group
    x, v, types = x[order], v[order], types[order]
    scene = {"dimension": x.shape[1], "time_step": PAPER["T"], "duration": 1.0,
             "output_interval": 1.0,
             "box": {"lower": [0.0] * x.shape[1], "upper": [side] * x.shape[1],
                     "periodic": [True] * x.shape[1]},
             "groups": groups,
             "interactions": {f"{a}-{b}": {"type": kind, "between": [[a, b]], **params}
                              for (a, b), (kind, params) in pairs.items()}}
    sim = Simulation.from_dict(scene)
    sim.set_velocities(v)
    table = {(names.index(a) + 1, names.index(b) + 1): params for (a, b), (_, params) in pairs.items()}
    lmp = lammps_ref.LammpsDPD(sim.positions, sim.velocities, [0.0] * x.shape[1],
                               [side] * x.shape[1], {names.index(n) + 1: masses[n] for n in names},
                               table, PAPER["T"], types=types, exact_fast=exact_fast)
    try:
        ours, theirs = sim.forces, lmp.forces()
        assert np.abs(ours - theirs).max() <= 1e-12 * np.abs(theirs).max()
        # after one LAMMPS step both codes hold X(n) and X(n) − X(n−1): continue together
        x0 = lmp.positions
        lmp.run(1)
        x1 = lmp.positions
        sim.set_positions(x1)
        sim.set_velocities(periodic_difference(x1, x0, side) / PAPER["T"])
        sim.step(100)
        lmp.run(100)
        assert np.abs(periodic_difference(sim.positions, lmp.positions, side)).max() < 1e-9
        assert np.abs(periodic_difference(sim.positions, x1, side)).max() > 1e-3   # it moved
    finally:
        lmp.close()


@pytest.mark.parametrize("exact_fast", [False, True], ids=["dpd", "harmonic-cut"])
def test_one_fluid_agrees_with_lammps(exact_fast):
    x, v, side = random_fluid(300, 2, neighbours=30, seed=21, speed=0.15)
    compare(x, v, side, np.ones(len(x), int), {("a", "a"): MIXED[("a", "a")]},
            {"a": PAPER["m"]}, exact_fast)


@pytest.mark.parametrize("dim", [2, 3])
def test_two_groups_with_all_proximity_types_agree_with_lammps(dim):
    x, v, side = random_fluid(300, dim, neighbours=25, seed=22, speed=0.15)
    types = 1 + (np.arange(len(x)) % 3 == 0)            # a third of the masses in group b
    compare(x, v, side, types, MIXED, {"a": PAPER["m"], "b": 0.08}, exact_fast=False)

"""A body cut from the fluid after it settles: the cut takes exactly the fluid's masses in its
regions, the run starts where the settling run ended (bit for bit, any thread count, continued
exactly), bad cuts are refused before anything runs, and a wall cut from the settled thermal
fluid holds it where one cut from its lattice lets it slide."""

import numpy as np
import pytest
from conftest import SCENES

from mifluid import Simulation, load_scene
from mifluid.engine.model import build_system, inside
from mifluid.engine.runs import run_to_file
from mifluid.engine.settle import settling_scene
from mifluid.io import trajectory
from mifluid.scene import SceneError
from mifluid.study import slip

# example.yaml's fluid melted by a temperature, a body cut from it, 0.2 s of settling
CUT = ["interactions.viscous.temperature=1e-5 J",
       "groups.body={mass: 0.05 kg, motion: fixed, place: {type: cut, group: upper, "
       "regions: [{type: disc, center: [0.5 m, 0.75 m], radius: 10 cm}, "
       "{type: box, lower: [0 m, 0.9 m], upper: [0.2 m, 1 m]}]}}",
       "interactions.pressure.between=[[upper, upper], [upper, lower], [lower, lower], "
       "[upper, body], [lower, body]]",
       "output_interval=0.05 s", "duration=0.2 s"]
STREET_CUT = ["time_step=1/50 s", "groups.fluid.place.holes=[]", "interactions.obstacle=null",
              "groups.obstacle.place={type: cut, group: fluid, regions: [{type: disc, "
              "center: [2.4 m, 2.4 m], radius: 39 cm}]}",
              "interactions.pressure.between=[[fluid, fluid], [fluid, obstacle]]",
              "interactions.viscous.between=[[fluid, fluid], [fluid, obstacle]]"]


def test_a_cut_takes_its_group_s_masses_inside_its_regions():
    whole = build_system(load_scene(SCENES / "example.yaml"))
    cut = build_system(load_scene(SCENES / "example.yaml", CUT))
    upper, body = (cut.group_names.index(name) for name in ("upper", "body"))
    inside = np.hypot(*(cut.positions[cut.group == body] - [0.5, 0.75]).T) < 0.1
    corner = np.all(cut.positions[cut.group == body] >= [0, 0.9], axis=1) & \
        (cut.positions[cut.group == body][:, 0] <= 0.2)
    assert np.all(inside | corner) and inside.any() and corner.any()
    taken = np.vstack([cut.positions[cut.group == upper], cut.positions[cut.group == body]])
    before = whole.positions[whole.group == whole.group_names.index("upper")]
    assert np.array_equal(np.sort(taken, axis=0), np.sort(before, axis=0))
    assert np.all(cut.velocities[cut.group == body] == 0)
    assert np.array_equal(cut.positions[cut.group == cut.group_names.index("lower")],
                          whole.positions[whole.group == whole.group_names.index("lower")])


def test_a_settled_scene_starts_where_its_settling_run_ended():
    """The settling run: the fluid at rest (the groups' ±0.2 m/s gone), the body part of it;
    the run starts from its last state plus each group's velocity, for 1 or 2 threads."""
    scene = load_scene(SCENES / "example.yaml", [*CUT, "settle=0.3 s"])
    settling = load_scene(settling_scene(scene))
    assert set(settling["groups"]) == {"upper", "lower"} and not settling["forcing"]
    assert settling["duration"] == 0.3 and settling["settle"] == 0
    rest = Simulation(settling, threads=1)
    rest.run(progress=False)
    starts = [Simulation(scene, threads=threads) for threads in (1, 2)]
    regions = scene["groups"]["body"]["place"]["regions"]
    for sim in starts:
        system = sim.system
        for name, velocity in (("upper", 0.2), ("lower", -0.2)):
            here = system.group == system.group_names.index(name)
            settled = rest.system.group == rest.system.group_names.index(name)
            kept = np.ones(settled.sum(), bool)
            if name == "upper":                      # the body is cut from it
                for region in regions:
                    kept &= ~inside(rest.positions[settled], region)
            assert np.array_equal(sim.positions[here], rest.positions[settled][kept])
            assert sim.velocities[here][:, 0] == pytest.approx(     # (X(n) − X(n−1)) / T
                rest.velocities[settled][kept][:, 0] + velocity, rel=1e-12, abs=1e-15)
    assert np.array_equal(starts[0].run(progress=False)["x"].values,
                          starts[1].run(progress=False)["x"].values, equal_nan=True)


def test_a_settled_run_is_continued_exactly(tmp_path):
    whole = load_scene(SCENES / "example.yaml", [*CUT, "settle=0.1 s", "duration=0.3 s"])
    half = load_scene(SCENES / "example.yaml", [*CUT, "settle=0.1 s", "duration=0.15 s"])
    uninterrupted = Simulation(whole).run(progress=False)
    first = trajectory.read(run_to_file(half, tmp_path / "first.nc", progress=False).path)
    rest = Simulation.continued(first).run(duration=0.15, progress=False)
    joined = np.concatenate([first["x"].values, rest["x"].values], axis=-1)
    assert np.array_equal(joined, uninterrupted["x"].values, equal_nan=True)


@pytest.mark.parametrize("override, where, message", [
    ("groups.body.place.group=air", "groups.body.place.group",
     "must name a group placed by a lattice, random, points or ring placement; "
     "such groups: upper, lower"),
    ("groups.body.place.regions=[]", "groups.body.place.regions", "at least 1"),
    ("time_step=auto", "settle", "settling needs a time step"),
])
def test_a_bad_cut_or_settle_is_named(override, where, message):
    with pytest.raises(SceneError) as error:
        load_scene(SCENES / "example.yaml", [*CUT, "settle=0.1 s", override])
    assert where in str(error.value) and message in str(error.value)


def test_a_wall_cut_from_the_settled_fluid_holds_it():
    """E3_street's fluid sheared at U / D past a wall cut from it: from the lattice (its
    flat rows) the fluid slides at 16-25 % of the band's speed; settled 100 s first (the
    lattice melted, rms displacement 4 spacings), at -1 to 2 % (measured over two seeds)."""
    points = {}
    for settle in (0, 100):
        scene = load_scene("config/scenes/e3_street.yaml", [*STREET_CUT, f"settle={settle} s"])
        cell = slip.couette_cell(scene, "fluid", "obstacle", 0.114)
        assert cell["groups"]["wall"]["place"]["type"] == "cut" and cell["settle"] == settle
        points[settle] = slip.measure_slip(scene, "fluid", "obstacle", 0.114, threads=2)
    lattice, settled = points[0], points[100]
    assert lattice["slip_fraction"] > 0.1
    assert abs(settled["slip_fraction"]) < 0.05
    assert lattice["slip_length_m"] > abs(settled["slip_length_m"]) + 3 * (
        lattice["slip_length_stderr_m"] + settled["slip_length_stderr_m"])


def test_a_body_cut_from_the_settled_fluid_keeps_it_out_where_the_ring_lets_it_in():
    """E3_street's flow at 0.09 m/s for 20 s in a quarter of its box: past the porous ring
    (27 masses 8 cm apart, an empty hole of 41 cm) the fluid fills the hole; past the body cut
    from the fluid settled 100 s, a few masses are pushed into it by the sudden start (measured
    of the 214 places inside r < 33 cm: 202 past the ring, 4 past the cut body, and 4 in the
    whole box's 450 s run)."""
    quarter = ["box.upper=[4.8 m, 2.4 m]", "groups.fluid.place.upper=[4.8 m, 2.4 m]",
               "groups.fluid.velocity=[0.09 m/s, 0 m/s]", "forcing.flow.velocity=0.09 m/s",
               "duration=20 s", "output_interval=20 s", "time_step=1/50 s"]
    ring = load_scene("config/scenes/e3_street.yaml", [
        *quarter, "groups.obstacle.place.center=[1.2 m, 1.2 m]",
        "groups.fluid.place.holes=[{type: disc, center: [1.2 m, 1.2 m], radius: 41 cm}]"])
    cut = load_scene("config/scenes/e3_street.yaml", [
        *quarter, *STREET_CUT[1:], "settle=100 s",
        "groups.obstacle.place.regions=[{type: disc, center: [1.2 m, 1.2 m], radius: 39 cm}]"])
    inside = {}
    for name, scene in (("ring", ring), ("cut", cut)):
        sim = Simulation(scene, threads=2)
        sim.run(progress=False)
        fluid = sim.system.group == sim.system.group_names.index("fluid")
        inside[name] = int(np.sum(np.hypot(*(sim.positions[fluid] - [1.2, 1.2]).T) < 0.33))
    places = np.pi * 0.33 ** 2 / 0.04 ** 2
    assert inside["ring"] > 0.2 * places
    assert inside["cut"] < 0.05 * places

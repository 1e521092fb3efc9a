"""Scene files: every kind of mistake is named with its line before anything runs."""

import pathlib

import numpy as np
import pytest
from conftest import points_scene, proximity

from mifluid import SceneError, Simulation, load_scene
from mifluid.scene import scene_reference
from mifluid.scene.units import parse_quantity

ROOT = pathlib.Path(__file__).resolve().parents[1]

GOOD = """\
dimension: 2
time_step: 1/1050 s
duration: 0.1 s
output_interval: 0.01 s
box: {lower: [0, 0], upper: [1 m, 100 cm], periodic: [true, true]}
groups:
  fluid:
    mass: 50 g
    place: {type: lattice, lower: [0, 0], upper: [1, 1], spacing: 5 cm}
interactions:
  viscous:
    type: viscous
    between: [[fluid, fluid]]
    z: 5 N*s/m
    dv0: 3.5 cm
"""


def write(tmp_path, text):
    path = tmp_path / "scene.yaml"
    path.write_text(text)
    return path


def problems(tmp_path, text, overrides=()):
    with pytest.raises(SceneError) as caught:
        load_scene(write(tmp_path, text), overrides)
    return str(caught.value)


def test_a_good_scene_is_normalised_to_SI(tmp_path):
    scene = load_scene(write(tmp_path, GOOD))
    assert scene["time_step"] == pytest.approx(1 / 1050)
    assert scene["groups"]["fluid"]["mass"] == pytest.approx(0.05)
    assert scene["interactions"]["viscous"]["dv0"] == pytest.approx(0.035)
    assert scene["box"]["upper"] == [1.0, 1.0] and scene["name"] == "scene"


@pytest.mark.parametrize("old, new, line, message", [
    ("    mass: 50 g", "    mass: 50 g\n    colour: red", 9, "unknown key 'colour'"),
    ("    mass: 50 g\n", "", 7, "groups.fluid.mass: missing"),
    ("50 g", "-50 g", 8, "must be > 0 kg"),
    ("dv0: 3.5 cm", "dv0: 0 cm", 15, "dv0: must be > 0 m"),
    ("dv0: 3.5 cm", "dv0: -1", 15, "dv0: must be > 0 m"),
    ("[[fluid, fluid]]", "[[fluid, air]]", 13, "undefined group 'air'"),
    ("dimension: 2", "dimension: two", 1, "dimension: must be 2 | 3"),
    ("duration: 0.1 s", "duration: 0.1 kg", 3, "unit 'kg' is a mass, not a time"),
    ("duration: 0.1 s", "duration: 0.1 parsec", 3, "unknown unit 'parsec'"),
    ("dv0: 3.5 cm", "dv0: 3.5 cm\n    temperature: 300 K", 16,
     "unknown unit 'K' for an energy; use J"),
    ("duration: 0.1 s", "duration: soon", 3, "cannot read 'soon' as a time"),
    ("upper: [1 m, 100 cm]", "upper: [1 m]", 5, "must be a list of 2 values"),
    ("type: lattice", "type: cloud", 9, "must be one of lattice, random, points, reserve, cut, ring"),
    ("periodic: [true, true]", "periodic: [yes please, true]", 5, "booleans"),
    ("type: viscous", "type: sticky", 12, "must be one of buffer, viscous"),
    ("upper: [1 m, 100 cm]", "upper: [0.05 m, 100 cm]", 5, "periodic axis must be at least twice"),
])
def test_each_mistake_is_named_with_its_line(tmp_path, old, new, line, message):
    assert old in GOOD
    text = problems(tmp_path, GOOD.replace(old, new, 1))
    assert message in text
    assert f"scene.yaml:{line}:" in text


def test_all_mistakes_are_reported_at_once(tmp_path):
    text = problems(tmp_path, GOOD.replace("50 g", "-1 g").replace("5 N*s/m", "5 N/m"))
    assert "mass: must be > 0" in text and "unit 'N/m' is a stiffness, not a damping" in text


def test_invalid_yaml_and_missing_file(tmp_path):
    assert "not valid YAML" in problems(tmp_path, "dimension: [2\n")
    with pytest.raises(SceneError, match="cannot read the scene"):
        load_scene(tmp_path / "nothing.yaml")


def test_overrides_are_applied_and_checked(tmp_path):
    path = write(tmp_path, GOOD)
    scene = load_scene(path, ["interactions.viscous.z=2.5", "duration='3 s'"])
    assert scene["interactions"]["viscous"]["z"] == 2.5 and scene["duration"] == 3.0
    with pytest.raises(SceneError, match="'interactions.visc' is not in the scene"):
        load_scene(path, ["interactions.visc.z=2.5"])
    with pytest.raises(SceneError, match="z: must be >= 0") as refused:
        load_scene(path, ["interactions.viscous.z=-1"])
    # blamed on the option, not on the scene's line that the option replaced
    assert str(refused.value).startswith("--set interactions.viscous.z=-1: interactions.viscous.z")
    with pytest.raises(SceneError) as refused:
        load_scene(path, ["interactions.viscous={type: viscous, between: [[fluid, fluid]], z: 1}"])
    assert str(refused.value).startswith("--set interactions.viscous={type: viscous")
    assert "interactions.viscous.dv0: missing" in str(refused.value)
    with pytest.raises(SceneError, match="not KEY=VALUE"):
        load_scene(path, ["duration"])


def test_driven_group_needs_a_path(tmp_path):
    text = GOOD.replace("    mass: 50 g", "    mass: 50 g\n    motion: driven")
    assert "a driven group needs a path" in problems(tmp_path, text)


def test_driven_group_follows_its_path():
    scene = points_scene([[0.3, 0.3]], box=([0, 0], [1, 1]), interactions={
        "push": proximity("buffer", groups=("fluid", "paddle"))}, extra_groups={"paddle": {
            "mass": 1.0, "motion": "driven", "place": {"type": "points", "positions": [[0.5, 0.5]]},
            "path": {"type": "circle", "radius": 0.1, "frequency": "1 Hz"}}})
    sim = Simulation.from_dict(scene)
    start = sim.positions[1].copy()
    sim.step(525)                                 # half a turn at 1 Hz and 1050 steps/s
    assert sim.positions[1] - start == pytest.approx([-0.2, 0.0], abs=1e-12)
    # backward difference of the circular motion: (0, −2π f R) up to O(T)
    assert sim.velocities[1] == pytest.approx([0.0, -2 * np.pi * 0.1], abs=3e-3)


@pytest.mark.parametrize("text, dimension, expected", [
    ("9 cm", "length", 0.09), ("1/1050 s", "time", 1 / 1050), (0.5, "length", 0.5),
    ("5 N*s/m", "damping", 5.0), ("2 mm", "length", 0.002), ("90 deg", "angle", np.pi / 2)])
def test_units(text, dimension, expected):
    assert parse_quantity(text, dimension) == pytest.approx(expected)


EXAMPLES = sorted((ROOT / "config" / "scenes").glob("*.yaml"))


@pytest.mark.parametrize("path", EXAMPLES, ids=[p.stem for p in EXAMPLES])
def test_example_scenes_run(path):
    sim = Simulation.from_yaml(path, ["duration=40/1050 s", "output_interval=20/1050 s"])
    dataset = sim.run(progress=False)
    exists = np.isfinite(dataset.time_created.values[:, None]) & \
        (dataset.time_created.values[:, None] <= dataset.time.values[None, :] + 1e-12)
    exists &= ~(dataset.time_removed.values[:, None] <= dataset.time.values[None, :])
    # values exactly where a mass exists (sources' reserves are missing until emitted)
    assert dataset.sizes["time"] == 3
    assert np.array_equal(dataset.x.notnull().values, exists)


def test_reference_page_is_up_to_date():
    page = (ROOT / "docs" / "scenes.md").read_text()
    assert page == scene_reference(), "regenerate with: make docs"


@pytest.mark.parametrize("dimension", [2, 3])
@pytest.mark.parametrize("arrangement", ["square", "hex"])
def test_lattices_have_the_asked_nearest_neighbour_spacing(dimension, arrangement):
    from scipy.spatial import cKDTree

    from mifluid.engine.model import place_masses
    place = {"type": "lattice", "lower": [0.0] * dimension, "upper": [0.3] * dimension,
             "spacing": 0.03, "arrangement": arrangement, "jitter": 0.0}
    X = place_masses(place, dimension, np.random.default_rng(0))
    distance, _ = cKDTree(X).query(X, k=2)
    assert distance[:, 1] == pytest.approx(0.03, rel=1e-9)
    assert np.all((X >= -1e-12) & (X <= 0.3 + 1e-12))
    # hexagonal packing is denser than square: more masses in the same region
    if arrangement == "hex":
        square = place_masses({**place, "arrangement": "square"}, dimension, np.random.default_rng(0))
        assert len(X) > len(square)


def test_holes_leave_their_regions_empty():
    scene = points_scene([[0.0, 0.0]])
    scene["groups"]["fluid"]["place"] = {
        "type": "lattice", "lower": [0, 0], "upper": [1, 1], "spacing": 0.05,
        "holes": [{"type": "disc", "center": [0.3, 0.3], "radius": 0.1},
                  {"type": "box", "lower": [0.6, 0.0], "upper": [1.0, 0.5]}]}
    x = Simulation.from_dict(scene).positions
    assert np.all(np.hypot(x[:, 0] - 0.3, x[:, 1] - 0.3) >= 0.1)
    assert not np.any((x[:, 0] >= 0.6) & (x[:, 1] <= 0.5))
    full = 21 * 21
    assert full - len(x) == pytest.approx(np.pi * 0.1 ** 2 / 0.05 ** 2 + 9 * 11, abs=6)


def test_a_lattice_within_a_disc_is_the_complement_of_the_same_hole():
    """A body cut from the fluid's lattice: the sites within a disc, and the fluid's sites
    with that disc as a hole, make the whole lattice once."""
    lattice = {"type": "lattice", "lower": [0, 0], "upper": [1, 1], "spacing": 0.05}
    disc = {"center": [0.43, 0.5], "radius": 0.21}
    scene = points_scene([[0.0, 0.0]])
    scene["groups"]["fluid"]["place"] = {**lattice, "within": disc}
    body = Simulation.from_dict(scene).positions
    scene["groups"]["fluid"]["place"] = {**lattice, "holes": [{"type": "disc", **disc}]}
    fluid = Simulation.from_dict(scene).positions
    assert np.all(np.hypot(body[:, 0] - 0.43, body[:, 1] - 0.5) < 0.21)
    assert len(body) + len(fluid) == 21 * 21 and len(body) > 50
    together = np.unique(np.round(np.concatenate([body, fluid]) / 0.05).astype(int), axis=0)
    assert len(together) == 21 * 21


def test_null_override_removes_an_entry():
    scene = points_scene([[0.0, 0.0], [0.05, 0.0]], interactions={"push": proximity("buffer")})
    assert load_scene(scene, ["interactions.push=null"])["interactions"] == {}
    with pytest.raises(SceneError, match="nothing to remove"):
        load_scene(scene, ["interactions.pull=null"])


def test_a_temperature_under_the_exponential_integrator_is_refused(tmp_path):
    """exponential_viscous scales each mass's impulse by its damping gain φ(x), the random one
    too, so the temperature it would hold is off by about 2 tanh(x/2) / x (issue 43, item 8):
    the combination is named with its line, before anything runs; without a temperature, or
    with cordis, the scene loads."""
    thermal = GOOD.replace("    dv0: 3.5 cm\n", "    dv0: 3.5 cm\n    temperature: 1e-5 J\n")
    assert thermal != GOOD
    text = problems(tmp_path, "integrator: exponential_viscous\n" + thermal)
    line = 1 + ("integrator: exponential_viscous\n" + thermal).splitlines().index(
        "    temperature: 1e-5 J")
    assert f"scene.yaml:{line}: interactions.viscous.temperature: exponential_viscous" in text
    load_scene(write(tmp_path, "integrator: exponential_viscous\n" + GOOD))
    load_scene(write(tmp_path, thermal))

"""Driven groups: analytic paths, swings, recorded gestures (CSV and NetCDF) replayed exactly."""

import numpy as np
import pytest
import xarray as xr
from conftest import points_scene, proximity

from mifluid import SceneError, Simulation, load_scene
from mifluid.io import trajectory
from mifluid.scene.gestures import read_gesture, write_gesture

SQUARE = [[0.45, 0.45], [0.55, 0.45], [0.55, 0.55], [0.45, 0.55]]


def driven_scene(path, fluid=False, duration=1.0):
    """A driven square of 4 masses (and optionally a few fluid masses it pushes)."""
    scene = points_scene([[0.38, 0.5], [0.5, 0.38], [0.62, 0.5]] if fluid else [[5.0, 5.0]],
                         box=([0, 0], [1, 1]), duration=duration,
                         interactions={"push": proximity("visco_elastic_buffer", ("fluid", "body"))})
    scene["output_interval"] = 0.01
    scene["groups"]["body"] = {"mass": 1.0, "motion": "driven", "path": path,
                               "place": {"type": "points", "positions": SQUARE}}
    return scene


def body_positions(ds):
    body = ds["group"].values == trajectory.group_index(ds, "body")
    return np.stack([ds.x.values[body], ds.y.values[body]], axis=-1)      # (4, time, 2)


def test_a_recorded_circle_replays_the_analytic_circle(tmp_path):
    t = np.arange(0, 1.2, 0.005)
    radius, frequency = 0.1, 0.5
    phase = 2 * np.pi * frequency * t
    write_gesture(tmp_path / "circle.csv", t, radius * np.cos(phase), radius * np.sin(phase))
    circle = {"type": "circle", "radius": radius, "frequency": frequency}
    analytic = body_positions(Simulation.from_dict(driven_scene(circle)).run(progress=False))
    gesture = {"type": "gesture", "file": str(tmp_path / "circle.csv")}
    recorded = body_positions(Simulation.from_dict(driven_scene(gesture)).run(progress=False))
    assert np.abs(recorded - analytic).max() < 1e-6        # spline through 5 ms samples


def test_a_gesture_replays_bit_for_bit(tmp_path):
    rng = np.random.default_rng(0)
    t = np.arange(0, 1.0, 0.04)                             # a hand at 25 Hz: jittery
    x = np.cumsum(rng.normal(0, 0.01, len(t)))
    y = np.cumsum(rng.normal(0, 0.01, len(t)))
    write_gesture(tmp_path / "hand.csv", t, x, y, angle=np.cumsum(rng.normal(0, 0.05, len(t))))
    scene = driven_scene({"type": "gesture", "file": str(tmp_path / "hand.csv")}, fluid=True)
    first = Simulation.from_dict(scene).run(progress=False)
    second = Simulation.from_dict(scene).run(progress=False)
    assert np.array_equal(first.x.values, second.x.values)
    assert np.array_equal(first.vy.values, second.vy.values)
    fluid = first["group"].values == trajectory.group_index(first, "fluid")
    assert np.abs(first.vx.values[fluid, -1]).max() > 0              # the fluid was pushed


def test_a_gesture_turns_the_group_about_its_centroid(tmp_path):
    t = np.linspace(0, 1, 11)
    write_gesture(tmp_path / "turn.csv", t, 0.1 * t, 0 * t, angle=np.pi / 2 * t)
    ds = Simulation.from_dict(driven_scene({"type": "gesture", "file": str(tmp_path / "turn.csv")})
                              ).run(progress=False)
    body = body_positions(ds)
    start = np.array(SQUARE)
    centre = start.mean(axis=0)
    quarter = (start - centre) @ np.array([[0, 1], [-1, 0]]) + centre + [0.1, 0]   # rotated by +π/2
    assert np.abs(body[:, -1] - quarter).max() < 1e-12
    assert np.allclose(np.hypot(*(body[:, 5] - body[:, 5].mean(axis=0)).T), np.hypot(0.05, 0.05))


def test_a_swing_turns_about_its_pivot():
    pivot, amplitude, frequency = [0.5, 0.8], 0.4, 2.0
    ds = Simulation.from_dict(driven_scene({"type": "swing", "pivot": pivot, "amplitude": amplitude,
                                            "frequency": frequency})).run(progress=False)
    body = body_positions(ds) - pivot
    times = ds.time.values
    radius = np.hypot(body[..., 0], body[..., 1])
    assert np.allclose(radius, radius[:, :1], atol=1e-12)
    angle = np.arctan2(body[0, :, 1], body[0, :, 0]) - np.arctan2(body[0, 0, 1], body[0, 0, 0])
    assert np.allclose(angle, amplitude * np.sin(2 * np.pi * frequency * times), atol=1e-12)


def test_moving_a_driven_group_by_hand_keeps_its_motion():
    sim = Simulation.from_dict(driven_scene({"type": "swing", "pivot": [0.5, 0.8],
                                             "amplitude": 0.4, "frequency": 2.0}))
    sim.step(100)
    before = sim.positions
    sim.set_positions(before)                     # the same positions: nothing changes
    sim.step(50)
    reference = Simulation.from_dict(driven_scene({"type": "swing", "pivot": [0.5, 0.8],
                                                   "amplitude": 0.4, "frequency": 2.0}))
    reference.step(150)
    assert np.abs(sim.positions - reference.positions).max() < 1e-12


def test_a_netcdf_gesture_is_read_like_a_csv(tmp_path):
    t = np.linspace(0, 1, 5)
    xr.Dataset({"t": ("sample", t), "x": ("sample", t ** 2), "y": ("sample", -t)}).to_netcdf(
        tmp_path / "g.nc")
    samples = read_gesture(tmp_path / "g.nc")
    assert np.allclose(samples["x"], t ** 2) and np.all(samples["angle"] == 0)


@pytest.mark.parametrize("content, message", [
    ("t,x\n0,0\n1,1\n", "no column y"),
    ("t,x,y\n0,0,0\n", "at least 2 samples"),
    ("t,x,y\n0,0,0\n0,1,1\n", "times must increase"),
])
def test_a_bad_gesture_file_is_named_with_its_line(tmp_path, content, message):
    (tmp_path / "bad.csv").write_text(content)
    scene = tmp_path / "scene.yaml"
    import yaml
    raw = driven_scene({"type": "gesture", "file": "bad.csv"})
    scene.write_text(yaml.safe_dump(raw, sort_keys=False))
    with pytest.raises(SceneError, match=message) as error:
        load_scene(scene)
    assert "groups.body.path.file" in str(error.value)


def test_a_missing_gesture_file_is_named(tmp_path):
    with pytest.raises(SceneError, match="no such gesture file"):
        load_scene(driven_scene({"type": "gesture", "file": str(tmp_path / "none.csv")}))

"""A run continued from a result's last step is the uninterrupted run, bit for bit, frames and all."""

import numpy as np
import pytest
from conftest import SCENES

from mifluid import Simulation, load_scene
from mifluid.apps import cli
from mifluid.engine.runs import run_to_file
from mifluid.errors import ResultError, UsageError
from mifluid.io import trajectory


@pytest.mark.parametrize("scene, overrides", [
    ("example.yaml", ["output_interval=0.1 s"]),
    ("lattice_shear_3d.yaml", ["output_interval=0.1 s"]),
    ("e5_moved_obstacle.yaml", ["output_interval=0.1 s"]),
    ("example.yaml", ["output_interval=0.1 s", "interactions.viscous.temperature=1e-5 J"]),
])
def test_a_continued_run_is_the_uninterrupted_one(tmp_path, scene, overrides):
    """The first run ends between frames (0.15 s; frames every 0.1 s): its frames and the
    continuation's together are the uninterrupted run's, bit for bit."""
    whole = load_scene(SCENES / scene, [*overrides, "duration=0.4 s"])
    half = load_scene(SCENES / scene, [*overrides, "duration=0.15 s"])
    uninterrupted = Simulation(whole).run(progress=False)
    first = trajectory.read(run_to_file(half, tmp_path / "first.nc", progress=False).path)
    rest = Simulation.continued(first).run(duration=0.4 - float(first.attrs["steps"]) *
                                           first.attrs["time_step"], progress=False)
    assert first.sizes["time"] + rest.sizes["time"] == uninterrupted.sizes["time"]
    for name in ("time", "x", "y", "vx", "vy", "kinetic_energy", "potential_energy",
                 "momentum_exchange_x", "group_force_x", "work_in"):
        joined = np.concatenate([first[name].values, rest[name].values], axis=-1)
        assert np.array_equal(joined, uninterrupted[name].values, equal_nan=True), name
    for name in ("restart_position_x", "restart_step_x", "restart_exchange_x"):
        assert np.array_equal(rest[name].values, uninterrupted[name].values, equal_nan=True)
    assert rest.attrs["steps"] == uninterrupted.attrs["steps"]


def test_continue_command_and_what_cannot_be_continued(tmp_path, capsys):
    first = tmp_path / "first.nc"
    assert cli.main(["run", str(SCENES / "example.yaml"), "--set", "duration=0.1 s",
                     "-o", str(first)]) == 0
    assert cli.main(["continue", str(first), "--for", "0.1 s", "-o",
                     str(tmp_path / "rest.nc")]) == 0
    rest = trajectory.read(tmp_path / "rest.nc")     # frames every 52 steps: 156, 208
    assert rest.time.values.tolist() == [156 * rest.attrs["time_step"], 208 * rest.attrs["time_step"]]
    assert cli.main(["continue", str(first), "--for", "0.1 s", "-o", str(tmp_path / "end.nc"),
                     "--final-frame"]) == 0
    assert float(trajectory.read(tmp_path / "end.nc").time[-1]) == pytest.approx(0.2)
    source = trajectory.read(run_to_file(load_scene(SCENES / "e5_source.yaml", ["duration=0.1 s"]),
                                         tmp_path / "s.nc", progress=False).path)
    with pytest.raises(UsageError, match="sources"):
        Simulation.continued(source)


def test_a_run_joined_with_its_continuation_is_the_whole_run(tmp_path, capsys):
    """`mifluid join` of a 0.2 s run (it ends on a frame) and its 0.2 s continuation is the
    file of the 0.4 s run: every variable bit for bit, every attribute but the history."""
    scene = str(SCENES / "example.yaml")
    whole, first, rest, joined = (tmp_path / f"{name}.nc" for name in ("whole", "first",
                                                                       "rest", "joined"))
    interval = "output_interval=0.1 s"
    assert cli.main(["run", scene, "--set", interval, "--set", "duration=0.4 s", "-o",
                     str(whole), "--threads", "2"]) == 0
    assert cli.main(["run", scene, "--set", interval, "--set", "duration=0.2 s", "-o",
                     str(first), "--threads", "2"]) == 0
    assert cli.main(["continue", str(first), "--for", "0.2 s", "-o", str(rest),
                     "--threads", "2"]) == 0
    assert cli.main(["join", str(first), str(rest), "-o", str(joined)]) == 0
    expected, got = trajectory.read(whole), trajectory.read(joined)
    assert got.sizes == expected.sizes and set(got.variables) == set(expected.variables)
    for name in expected.variables:         # values (NaN where NaN), dimensions, attributes
        assert got[name].variable.identical(expected[name].variable), name
    assert _same_attributes({k: v for k, v in got.attrs.items() if k != "history"},
                            {k: v for k, v in expected.attrs.items() if k != "history"})
    assert "joined with its continuation rest.nc (steps" in got.attrs["history"]


def _same_attributes(got, expected):
    return got.keys() == expected.keys() and all(
        np.array_equal(got[key], expected[key]) for key in expected)


def test_what_is_not_a_continuation_is_refused_and_nothing_written(tmp_path):
    scene = SCENES / "example.yaml"
    first = run_to_file(load_scene(scene, ["output_interval=0.1 s", "duration=0.2 s"]),
                        tmp_path / "first.nc", progress=False).path
    between = run_to_file(load_scene(scene, ["output_interval=0.1 s", "duration=0.15 s"]),
                          tmp_path / "between.nc", progress=False).path
    other = run_to_file(load_scene(scene, ["output_interval=0.1 s", "duration=0.2 s",
                                           "interactions.viscous.z=2.5"]),
                        tmp_path / "other.nc", progress=False).path
    assert cli.main(["continue", str(first), "--for", "0.1 s", "-o",
                     str(tmp_path / "rest.nc")]) == 0
    assert cli.main(["continue", str(between), "--for", "0.1 s", "-o",
                     str(tmp_path / "rest_between.nc")]) == 0
    out = tmp_path / "joined.nc"
    with pytest.raises(ResultError, match="between frames"):
        trajectory.join(between, tmp_path / "rest_between.nc", out)
    with pytest.raises(ResultError, match="scenes differ"):
        trajectory.join(other, tmp_path / "rest.nc", out)
    with pytest.raises(ResultError, match="first frame is not the first's last"):
        trajectory.join(tmp_path / "rest.nc", tmp_path / "rest.nc", out)
    assert not out.exists() and not list(tmp_path.glob(".joined*"))


def test_join_names_a_file_that_is_no_run(tmp_path, capsys):
    first = run_to_file(load_scene(SCENES / "example.yaml", ["duration=0.1 s"]),
                        tmp_path / "first.nc", progress=False).path
    text = tmp_path / "notes.nc"
    text.write_text("not a result")
    assert cli.main(["join", str(first), str(text), "-o", str(tmp_path / "out.nc")]) == 2
    assert "notes.nc: not a NetCDF file" in capsys.readouterr().err
    assert cli.main(["join", str(first), str(tmp_path / "none.nc"), "-o",
                     str(tmp_path / "out.nc")]) == 2
    assert "no such file" in capsys.readouterr().err
    assert not (tmp_path / "out.nc").exists()

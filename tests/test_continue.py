"""A run continued from a result's last step is the uninterrupted run, bit for bit, frames and all."""

import numpy as np
import pytest
from conftest import SCENES

from mifluid import Simulation, load_scene
from mifluid.apps import cli
from mifluid.engine.runs import run_to_file
from mifluid.errors import UsageError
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

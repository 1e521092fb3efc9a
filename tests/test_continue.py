"""A run continued from a result's last frame is the uninterrupted run, bit for bit."""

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
    whole = load_scene(SCENES / scene, [*overrides, "duration=0.4 s"])
    half = load_scene(SCENES / scene, [*overrides, "duration=0.2 s"])
    uninterrupted = Simulation(whole).run(progress=False)
    first = trajectory.read(run_to_file(half, tmp_path / "first.nc", progress=False).path)
    rest = Simulation.continued(first).run(duration=0.2, progress=False)
    # frames at the same times (the continuation's schedule starts at its first frame)
    both, ours, theirs = np.intersect1d(rest.time.values, uninterrupted.time.values,
                                        return_indices=True)
    assert len(both) >= 2 and both[-1] == uninterrupted.time.values[-1]
    for name in ("x", "y", "vx", "vy", "kinetic_energy", "potential_energy",
                 "momentum_exchange_x", "group_force_x"):
        assert np.array_equal(rest[name].isel(time=ours).values,
                              uninterrupted[name].isel(time=theirs).values, equal_nan=True), name
    assert rest.attrs["steps"] == uninterrupted.attrs["steps"]


def test_continue_command_and_what_cannot_be_continued(tmp_path, capsys):
    first = tmp_path / "first.nc"
    assert cli.main(["run", str(SCENES / "example.yaml"), "--set", "duration=0.1 s",
                     "-o", str(first)]) == 0
    assert cli.main(["continue", str(first), "--for", "0.1 s", "-o",
                     str(tmp_path / "rest.nc")]) == 0
    rest = trajectory.read(tmp_path / "rest.nc")
    assert float(rest.time[0]) == pytest.approx(0.1) and float(rest.time[-1]) == pytest.approx(0.2)
    source = trajectory.read(run_to_file(load_scene(SCENES / "e5_source.yaml", ["duration=0.1 s"]),
                                         tmp_path / "s.nc", progress=False).path)
    with pytest.raises(UsageError, match="sources"):
        Simulation.continued(source)

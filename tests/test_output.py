"""NetCDF results: CF trajectory layout, units, round trip, atomic writing."""

import numpy as np
import pytest
import xarray as xr
import yaml
from conftest import SCENES, points_scene, proximity, random_fluid

from mifluid import Simulation, load_scene, write_netcdf
from mifluid.io import trajectory


@pytest.fixture(scope="module")
def result():
    x, v, side = random_fluid(150, 2, seed=5)
    scene = points_scene(x, box=([0, 0], [side, side]), periodic=[True, True], duration=0.2,
                         interactions={"p": proximity()})
    sim = Simulation.from_dict(scene)
    sim.set_velocities(v)
    return sim, sim.run(progress=False)


def test_dataset_layout_and_units(result):
    sim, ds = result
    assert ds.attrs["Conventions"] == "CF-1.11" and ds.attrs["featureType"] == "trajectory"
    assert ds.x.dims == ("trajectory", "time") and ds.sizes["time"] == 11
    assert ds.trajectory.attrs["cf_role"] == "trajectory_id"
    assert "x" in ds.coords and ds.vx.coords["y"].dims == ("trajectory", "time")
    for name in list(ds.data_vars) + ["time", "x", "y"]:
        if name not in ("group", "motion"):
            assert "units" in ds[name].attrs, name
    assert ds["group"].attrs["flag_meanings"] == "fluid"
    assert np.allclose(ds.x.isel(time=-1), sim.positions[:, 0])
    assert np.allclose(ds.vy.isel(time=-1), sim.velocities[:, 1])
    assert ds.time.values[-1] == pytest.approx(0.2)
    # the stored scene is the normalised one, and loads back to the same scene
    assert load_scene(yaml.safe_load(ds.attrs["scene"])) == sim.scene
    assert ds.attrs["mifluid_version"].startswith("0.")


def test_netcdf_round_trip(result, tmp_path):
    _, ds = result
    path = write_netcdf(ds, tmp_path / "out.nc")
    back = trajectory.read(path)
    xr.testing.assert_equal(back, ds)     # values, coordinates
    assert back.attrs.keys() == ds.attrs.keys()
    assert all(back[name].attrs.keys() == ds[name].attrs.keys() for name in ds.variables)
    assert [p.name for p in tmp_path.iterdir()] == ["out.nc"]


def test_interrupted_write_leaves_no_file(result, tmp_path, monkeypatch):
    _, ds = result

    def broken(self, path, **kwargs):
        open(path, "wb").write(b"CDF half a file")
        raise KeyboardInterrupt

    monkeypatch.setattr(xr.Dataset, "to_netcdf", broken)
    with pytest.raises(KeyboardInterrupt):
        write_netcdf(ds, tmp_path / "out.nc")
    assert list(tmp_path.iterdir()) == []


def test_group_force_and_torque_about_the_centre_of_mass():
    """A buffer pushes one end of a fixed two-mass rod: force −y, torque −0.1 m × force."""
    scene = points_scene([[0.1, 0.05]], interactions={
        "push": proximity("buffer", ("fluid", "rod"), k=2.0, de0=0.09)},
        extra_groups={"rod": {"mass": 1.0, "motion": "fixed",
                              "place": {"type": "points", "positions": [[-0.1, 0.0], [0.1, 0.0]]}}},
        duration=1 / 1050)
    scene["output_interval"] = 1 / 1050
    ds = Simulation.from_dict(scene).run(progress=False)
    push = 2.0 * (0.09 - 0.05)
    rod = trajectory.group_index(ds, "rod")
    assert ds.group_force_y.values[rod, 0] == pytest.approx(-push)
    assert ds.group_force_y.values[1 - rod, 0] == pytest.approx(push)
    assert ds.group_torque.values[rod, 0] == pytest.approx(-0.1 * push)
    assert ds.group_torque.values[1 - rod, 0] == pytest.approx(0.0, abs=1e-15)
    assert ds.group_torque.attrs["units"] == "N m"


@pytest.mark.parametrize("most_frames", [64, 3], ids=["one_chunk", "chunks_and_a_rest"])
def test_a_streamed_result_is_the_in_memory_one(tmp_path, monkeypatch, most_frames):
    """run_to_file streams frames to disk, a chunk of frames at a time (16 frames: all at the
    end, or five chunks of 3 and one more); the file holds what Simulation.run returns."""
    from mifluid.engine.runs import run_to_file
    monkeypatch.setattr(trajectory, "CHUNK_FRAMES", most_frames)
    scene = load_scene(SCENES / "e5_source.yaml", ["duration=0.3 s"])
    memory = Simulation(scene).run(progress=False)
    outcome = run_to_file(scene, tmp_path / "out.nc", progress=False)
    streamed = trajectory.read(outcome.path)
    assert streamed.attrs["run_status"] == "complete"
    assert streamed.attrs["steps"] == memory.attrs["steps"]
    for name in memory.variables:
        assert np.array_equal(streamed[name].values, memory[name].values,
                              equal_nan=streamed[name].dtype.kind == "f"), name
        assert streamed[name].dims == memory[name].dims
    assert [p.name for p in tmp_path.iterdir()] == ["out.nc"]
    assert streamed.sizes["time"] == 16


def test_streamed_memory_does_not_grow_with_the_frames(tmp_path):
    """Peak memory traced during a streamed run of 40 frames is that of 20 frames, within a
    frame's worth, and that of 4 frames within the chunk of frames that waits to be written
    (:func:`~mifluid.io.trajectory.frames_per_chunk`); kept in memory, 40 frames take ten
    times more."""
    import tracemalloc

    from mifluid.io.trajectory import FrameWriter, frames_per_chunk
    T = 1 / 1050
    scene = {"dimension": 2, "time_step": T, "duration": 40 * T, "output_interval": T,
             "box": {"lower": [0, 0], "upper": [1, 1], "periodic": [True, True]},
             "groups": {"gas": {"mass": 0.05, "velocity_noise": 0.1, "place": {
                 "type": "lattice", "lower": [0, 0], "upper": [1, 1], "spacing": 0.007}}}}

    def peak(frames, stream):
        sim = Simulation.from_dict({**scene, "output_interval": 40 * T / frames})
        tracemalloc.start()
        with FrameWriter(tmp_path / f"{frames}.nc") as writer:
            sim.run(progress=False, writer=writer if stream else None)
        used = tracemalloc.get_traced_memory()[1]
        tracemalloc.stop()
        return used, sim.n

    (streamed_4, n), (streamed_20, _), (streamed_40, _) = (peak(4, True), peak(20, True),
                                                           peak(40, True))
    frame = n * 2 * 2 * 8                # positions and velocities of one frame, bytes
    chunk = frames_per_chunk(n)
    assert chunk < 20
    assert streamed_40 - streamed_20 < frame
    assert streamed_40 - streamed_4 < chunk * frame
    kept_4, kept_40 = peak(4, False)[0], peak(40, False)[0]
    assert kept_40 - kept_4 > 30 * frame


def test_a_callback_sees_the_run_as_it_goes_and_changes_nothing():
    scene = load_scene(SCENES / "example.yaml", ["duration=0.1 s"])
    seen = []
    with_callback = Simulation(scene).run(progress=False, callback_every=7,
                                          callback=lambda sim: seen.append(sim.step_index))
    assert seen == list(range(7, 106, 7))
    plain = Simulation(scene).run(progress=False)
    for name in ("x", "y", "vx", "vy", "kinetic_energy"):
        assert np.array_equal(with_callback[name].values, plain[name].values), name


def test_a_frame_writer_block_leaves_a_complete_file_or_none(tmp_path):
    """``with FrameWriter(path)`` around a run: a complete result at the end of the block that
    ``continue`` accepts, nothing (no hidden temporary either) when the block raises; a writer
    handed to ``run`` outside a block is finished by the run."""
    from mifluid.io import trajectory
    from mifluid.io.trajectory import FrameWriter
    scene = load_scene(SCENES / "example.yaml", ["duration=50/1050 s", "output_interval=10/1050 s"])
    with FrameWriter(tmp_path / "block.nc") as writer:
        Simulation(scene).run(progress=False, writer=writer)
    done = trajectory.read_result(tmp_path / "block.nc")
    assert trajectory.status(done) == "complete" and done.sizes["time"] == 6
    Simulation.continued(done)                       # a complete result of a run
    assert Simulation(scene).run(progress=False, writer=FrameWriter(tmp_path / "plain.nc")) is None
    assert trajectory.status(trajectory.read_result(tmp_path / "plain.nc")) == "complete"
    with pytest.raises(RuntimeError, match="stop"):
        with FrameWriter(tmp_path / "raised.nc") as writer:
            Simulation(scene).run(progress=False, writer=writer)
            raise RuntimeError("stop")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["block.nc", "plain.nc"]


def test_frames_are_evenly_spaced_with_the_interval_they_make_stated(capsys):
    """0.05 s is 52.5 steps of 1/1050 s: a frame every 52 steps from the start, none at the
    run's last step (525) unless asked; the interval the frames make is in the result, and
    `mifluid check` says how the one asked was rounded."""
    from mifluid.apps import cli
    scene = load_scene(SCENES / "example.yaml", ["duration=0.5 s"])
    T = scene["time_step"]
    ds = Simulation(scene).run(progress=False)
    assert np.round(ds.time.values / T).astype(int).tolist() == list(range(0, 521, 52))
    assert ds.attrs["output_interval"] == 52 * T and ds.attrs["output_interval_steps"] == 52
    assert ds.attrs["steps"] == 525
    assert not np.array_equal(ds.restart_position_x.values, ds.x.isel(time=-1).values)
    asked = Simulation(scene).run(progress=False, final_frame=True)
    assert np.round(asked.time.values / T).astype(int).tolist() == [*range(0, 521, 52), 525]
    assert np.array_equal(asked.x.isel(time=-1).values, ds.restart_position_x.values)
    assert cli.main(["check", str(SCENES / "example.yaml")]) == 0
    assert "output_interval 0.05 s is 52.5 steps of 0.000952381 s: frames every 52 steps, " \
           "0.0495238 s (53 steps would be 0.0504762 s)" in capsys.readouterr().out

"""The Python API as a user meets it at the prompt: names to complete, readable reports."""

import xarray as xr

import mifluid
from mifluid import Simulation

EXAMPLE = "config/scenes/example.yaml"


def test_the_package_lists_its_names_and_layers():
    names = dir(mifluid)
    assert {"Simulation", "load_scene", "write_netcdf", "io", "engine", "study"} <= set(names)
    assert mifluid.io.trajectory.FrameWriter is not None         # a layer, loaded on first use


def test_a_stability_report_prints_as_mifluid_check_prints_it():
    report = Simulation.from_yaml(EXAMPLE, check_stability=False).stability()
    assert str(report) == report.text() and "np.float64" not in str(report)
    assert "stable" in str(report)


def test_an_in_memory_result_is_a_complete_result(tmp_path, capsys):
    """``sim.run()``'s Dataset, written with write_netcdf, is what `mifluid run` writes: `info`
    and `analyze` read it, and `continued` goes on from it as from the file."""
    from mifluid.apps.cli import main
    from mifluid.io import trajectory
    overrides = ["duration=50/1050 s", "output_interval=10/1050 s"]
    ds = Simulation(mifluid.load_scene(EXAMPLE, overrides)).run(progress=False)
    assert trajectory.status(ds) == "complete"
    path = mifluid.write_netcdf(ds, tmp_path / "out.nc")
    assert main(["info", str(path)]) == 0 and "run status: complete" in capsys.readouterr().out
    assert main(["analyze", str(path)]) == 0
    from_memory = Simulation.continued(ds).run(duration=20 / 1050, progress=False)
    from_file = Simulation.continued(trajectory.read_result(path)).run(duration=20 / 1050,
                                                                        progress=False)
    assert (from_memory.x.values == from_file.x.values).all()


def test_open_result_gives_names_a_user_can_select_and_compare(tmp_path):
    """Seconds of simulated time as floats (no 1970 dates), group names per mass and as the
    index of the per-group variables."""
    import numpy as np
    ds = Simulation.from_yaml(EXAMPLE, ["duration=50/1050 s", "output_interval=10/1050 s"],
                              check_stability=False).run(progress=False)
    path = mifluid.write_netcdf(ds, tmp_path / "r.nc")
    opened = mifluid.open_result(path)
    assert opened.time.dtype.kind == "f" and float(opened.time[-1]) == float(ds.time[-1])
    assert opened.time.attrs["units"] == "s"                # a plot's axis: seconds, no date
    plain = xr.open_dataset(path, decode_times=False)       # the README's recipe, xarray alone
    assert np.array_equal(plain.set_xindex("group_name").group_force_x.sel(
        group_name="lower").values, ds.group_force_x.values[1])
    plain.close()
    upper = int((ds.group == 0).sum())
    assert 0 < upper < ds.sizes["trajectory"] and int((opened.group == "upper").sum()) == upper
    assert opened.group.dtype.kind == "U" and set(np.unique(opened.group)) == {"upper", "lower"}
    assert np.array_equal(opened.group_number.values, ds.group.values)
    force = opened.group_force_x.sel(groups="lower")
    assert np.array_equal(force.values, ds.group_force_x.values[1])
    assert opened.momentum_exchange_x.sel(exchange="held").sizes == {"time": ds.sizes["time"]}


def test_a_result_says_whether_its_scene_reproduces_it(tmp_path):
    """After sim.step(100) or set_velocities, run()'s result cannot be had again from the
    scene it stores (issue 43, item 5): scene_reproduces says no and what was done, and info
    prints it; a plain run, a streamed one and a continued one say yes."""
    import numpy as np
    from mifluid.io import trajectory
    quick = ["duration=50/1050 s", "output_interval=10/1050 s"]
    plain = Simulation.from_yaml(EXAMPLE, quick, check_stability=False)
    assert plain.run(progress=False).attrs["scene_reproduces"] == "yes"
    stepped = Simulation.from_yaml(EXAMPLE, quick, check_stability=False)
    stepped.step(100)
    said = stepped.run(progress=False).attrs["scene_reproduces"]
    assert said.startswith("no: 100 steps by step() before run() at step 100")
    slowed = Simulation.from_yaml(EXAMPLE, quick, check_stability=False)
    slowed.set_velocities(0.5 * slowed.velocities)
    path = mifluid.write_netcdf(slowed.run(progress=False), tmp_path / "slowed.nc")
    assert "no: velocities set at step 0" in trajectory.describe(path)
    streamed = tmp_path / "streamed.nc"
    from mifluid.apps.cli import main
    assert main(["run", EXAMPLE, "-o", str(streamed), "--threads", "1",
                 *[w for q in quick for w in ("--set", q)]]) == 0
    with xr.open_dataset(streamed) as ds:
        assert ds.attrs["scene_reproduces"] == "yes"
    longer = Simulation.continued(trajectory.read_result(streamed))
    assert longer.run(duration=50 / 1050, progress=False).attrs["scene_reproduces"] == "yes"
    assert np.isclose(float(longer.time), 100 / 1050)

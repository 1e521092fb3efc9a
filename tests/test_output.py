"""NetCDF results: CF trajectory layout, units, round trip, atomic writing."""

import numpy as np
import pytest
import xarray as xr
import yaml
from conftest import points_scene, proximity, random_fluid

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

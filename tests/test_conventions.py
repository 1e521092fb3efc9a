"""Every kind of NetCDF file mifluid writes passes the IOOS CF-1.11 checker, and cf_xarray
finds its axes: results (2D with sources, 3D, a refused run), fields, presence fields and the
workflow's tables."""

import json
import pathlib
import shutil
import subprocess
import sys

import cf_xarray  # noqa: F401  (registers the .cf accessor)
import numpy as np
import pandas as pd
import pytest
import xarray as xr
from conftest import SCENES

from mifluid import Simulation, load_scene, write_netcdf
from mifluid.analysis.fields import velocity_field
from mifluid.io import conventions, trajectory
from mifluid.refine.phyxels import refine

CHECKER = shutil.which("compliance-checker", path=str(pathlib.Path(sys.executable).parent))


def cf_problems(path):
    """The checker's errors (high priority) and warnings (medium) for ``path``, as text."""
    run = subprocess.run([CHECKER, "--test=cf:1.11", "--format=json", "--output=-", str(path)],
                         capture_output=True, text=True, timeout=120)
    report = json.loads(run.stdout[run.stdout.index("{"):])["cf:1.11"]
    found = {}
    for level in ("high_priorities", "medium_priorities"):
        found[level] = [f"{item['name']}: {item['msgs'][0] if item['msgs'] else ''}"
                        for item in report[level] if item["value"][0] < item["value"][1]]
    crashed = [line for line in run.stderr.splitlines() if line.startswith("cf:1.11.")]
    return found["high_priorities"], found["medium_priorities"], crashed


@pytest.fixture(scope="module")
def outputs(tmp_path_factory):
    folder = tmp_path_factory.mktemp("cf")
    source = Simulation.from_yaml(SCENES / "e5_source.yaml", ["duration=0.3 s"]).run(progress=False)
    files = {"result_2d_sources": write_netcdf(trajectory.mark(source, "complete"),
                                               folder / "source.nc")}
    cube = Simulation.from_yaml(SCENES / "lattice_shear_3d.yaml", ["duration=0.05 s"])
    files["result_3d"] = write_netcdf(trajectory.mark(cube.run(progress=False), "complete"),
                                      folder / "cube.nc")
    scene = load_scene(SCENES / "example.yaml")
    files["result_refused"] = write_netcdf(trajectory.without_frames(scene, "REFUSED: unstable"),
                                           folder / "refused.nc")
    files["fields"] = write_netcdf(velocity_field(source), folder / "fields.nc")
    files["presence"] = write_netcdf(refine(source, resolution=120),
                                     folder / "presence.nc", compress=True)
    table = pd.DataFrame({"experiment": ["E1", "E2"], "agrees": [True, None],
                          "passed": [True, False], "Re": [1.2, 52.0]})
    files["table"] = write_netcdf(conventions.table(table, "a table", "mifluid",
                                                    units={"Re": "1"}), folder / "table.nc")
    return files


@pytest.mark.skipif(CHECKER is None, reason="compliance-checker is not installed ([test] extra)")
@pytest.mark.parametrize("kind", ["result_2d_sources", "result_3d", "result_refused", "fields",
                                  "presence", "table"])
def test_the_cf_checker_finds_no_error(outputs, kind):
    errors, warnings, crashed = cf_problems(outputs[kind])
    assert not errors, errors
    assert not crashed, crashed
    # what is left are recommendations CF cannot meet for a particle run: the energies are
    # time series beside the trajectories of one file (§9.1)
    assert all(w.startswith("§9.1") for w in warnings), warnings


def test_a_table_keeps_its_booleans_and_units(outputs):
    with xr.open_dataset(outputs["table"]) as table:
        assert table.passed.dtype == bool and list(table.passed.values) == [True, False]
        assert table.agrees.attrs["flag_meanings"] == "false true"     # a CF flag, missing -1
        assert table.agrees.values[0] == 1 and np.isnan(table.agrees.values[1])
        assert table.Re.attrs["units"] == "1" and "units" not in table.experiment.attrs


def test_cf_xarray_finds_the_axes_of_a_result_and_a_field(outputs):
    with xr.open_dataset(outputs["result_2d_sources"]) as ds:
        assert (ds.cf["X"].name, ds.cf["Y"].name, ds.cf["T"].name) == ("x", "y", "time")
        assert set(ds.vx.coords) >= {"x", "y", "time"}        # velocities carry their positions
        assert ds.cf.cf_roles == {"trajectory_id": ["trajectory"]}
    with xr.open_dataset(outputs["result_3d"]) as ds:
        assert ds.cf["height"].name == "z" and ds.z.attrs["positive"] == "up"
    with xr.open_dataset(outputs["fields"]) as field:
        assert (field.cf["X"].name, field.cf["Y"].name, field.cf["T"].name) == ("x", "y", "time")


def test_time_is_seconds_for_mifluid_and_a_date_for_cf_readers(outputs):
    ours = trajectory.read(outputs["result_2d_sources"])
    assert ours.time.dtype.kind == "f" and ours.time.values[0] == 0.0
    with xr.open_dataset(outputs["result_2d_sources"]) as decoded:
        elapsed = (decoded.time - decoded.time[0]).values / np.timedelta64(1, "s")
        assert elapsed == pytest.approx(ours.time.values, abs=1e-9)

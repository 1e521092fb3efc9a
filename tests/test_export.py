"""Exports open in the format's own library with the result's masses, positions, velocities
and box: gsd (HOOMD's reader), lammps-dump and extxyz (ASE), vtk (VTK's legacy reader)."""

import json

import numpy as np
import pytest
from conftest import SCENES

from mifluid import Simulation
from mifluid.apps import cli
from mifluid.io import trajectory
from mifluid.io import export as export_module
from mifluid.io.export import export


@pytest.fixture(scope="module")
def result(tmp_path_factory):
    """A 2D run with a source (masses appear during the run) and an obstacle group."""
    ds = trajectory.mark(Simulation.from_yaml(SCENES / "e5_source.yaml", ["duration=0.2 s"])
                         .run(progress=False), "complete")
    return ds, tmp_path_factory.mktemp("export")


def present(ds, k):
    x = np.stack([ds.x.values[:, k], ds.y.values[:, k]], axis=1)
    index = np.flatnonzero(np.isfinite(x[:, 0]))
    return index, x[index], np.stack([ds.vx.values[index, k], ds.vy.values[index, k]], axis=1)


def test_gsd_opens_in_hoomd_s_reader(result):
    gsd_hoomd = pytest.importorskip("gsd.hoomd")
    ds, folder = result
    path = export(ds, folder / "r.gsd", "gsd")
    with gsd_hoomd.open(path, "r") as frames:
        assert len(frames) == ds.sizes["time"]
        last = frames[-1]
        index, x, v = present(ds, -1)
        assert last.particles.N == len(index) and last.configuration.dimensions == 2
        assert last.particles.types == trajectory.group_names(ds)
        centre = last.log["mifluid/box_centre"][:2]
        order = last.log["particles/mifluid_index"]
        assert np.array_equal(order, index)
        assert np.allclose(last.particles.position[:, :2] + centre, x, atol=1e-6)   # float32
        assert np.allclose(last.particles.velocity[:, :2], v, atol=1e-6)
        box = trajectory.box(ds)
        assert np.allclose(last.configuration.box[:2], box.upper - box.lower)
        assert np.array_equal(last.particles.typeid, ds.group.values[index])
        # drawn at their contact size: the air's viscous dv0, the nozzle's contact threshold
        diameters = export_module.group_diameters(ds)
        assert np.allclose(last.particles.diameter, diameters[ds.group.values[index]])
        assert 0.01 < diameters.min() and diameters.max() < 0.2
        assert frames[0].particles.N == len(present(ds, 0)[0]) < len(index)   # masses emitted


@pytest.mark.parametrize("fmt, reader", [("lammps-dump", "lammps-dump-text"),
                                         ("extxyz", "extxyz")])
def test_text_formats_open_in_ase(result, fmt, reader):
    ase_io = pytest.importorskip("ase.io")
    ds, folder = result
    path = export(ds, folder / f"r.{fmt}", fmt)
    frames = ase_io.read(path, index=":", format=reader, **({"units": "si"} if fmt != "extxyz"
                                                            else {}))
    assert len(frames) == ds.sizes["time"]
    index, x, v = present(ds, -1)
    last = frames[-1]
    assert len(last) == len(index)
    names = trajectory.group_names(ds)
    species = [export_module.SPECIES[g] for g in ds.group.values[index]]
    if fmt == "extxyz":
        # ASE's defaults: the masses, velocities and a species per group as they are
        assert np.array_equal(last.arrays["id"], index)
        assert np.array_equal(last.positions[:, :2], x)                 # text at full precision
        assert np.array_equal(last.get_masses(), ds.mass.values[index])
        assert np.allclose(last.get_velocities()[:, :2], v, rtol=1e-14, atol=0)
        assert np.array_equal(last.arrays["velo"][:, :2], v)            # OVITO's column
        assert last.get_chemical_symbols() == species
        assert list(last.arrays["group"]) == [names[g] for g in ds.group.values[index]]
        assert last.info["Time"] == float(ds.time[-1])
        assert last.info["groups"] == " ".join(f"{export_module.SPECIES[g]}={name}"
                                               for g, name in enumerate(names))
        scale = 1.0
    else:
        # a LAMMPS dump in SI units read as the README says (issue 43, item 2): units="si",
        # then ASE's own units (Å, ...) divided by its metre and second; masses from the result
        from ase.units import m, s
        last = ase_io.read(path, index=-1, format=reader, units="si")
        scale = m
        x_m, v_m_s = last.positions / m, last.get_velocities() / (m / s)   # sorted by id
        assert np.allclose(x_m[:, :2], x, rtol=1e-12, atol=1e-14)
        assert np.allclose(v_m_s[:, :2], v, rtol=1e-12)
        mass = ds.mass.values[index]
        kinetic = 0.5 * (mass[:, None] * v_m_s ** 2).sum()
        assert kinetic == pytest.approx(0.5 * (mass[:, None] * v ** 2).sum(), rel=1e-12)
        assert not np.allclose(last.get_masses(), mass)   # ASE keeps no masses from a dump
        header, rows = path.read_text().rsplit("ITEM: ATOMS ", 1)[1].split("\n", 1)
        radius = np.loadtxt(rows.splitlines(), usecols=header.split().index("radius"))
        assert np.array_equal(radius, export_module.group_diameters(ds)[ds.group.values[index]] / 2)
    box = trajectory.box(ds)
    assert np.allclose(np.diag(last.cell)[:2] / scale, box.upper - box.lower)


def test_vtk_opens_in_vtk_s_reader(result):
    vtk = pytest.importorskip("vtkmodules.vtkIOLegacy")
    from vtkmodules.util.numpy_support import vtk_to_numpy
    ds, folder = result
    out = export(ds, folder / "r_vtk", "vtk")
    series = json.loads((out / "frames.vtk.series").read_text())["files"]
    assert [f["time"] for f in series] == pytest.approx(list(ds.time.values))
    reader = vtk.vtkPolyDataReader()
    reader.SetFileName(str(out / series[-1]["name"]))
    reader.Update()                                   # its defaults (issue 43, item 6)
    polydata = reader.GetOutput()
    index, x, v = present(ds, -1)
    assert polydata.GetNumberOfPoints() == len(index) == polydata.GetNumberOfVerts()
    points = vtk_to_numpy(polydata.GetPoints().GetData())
    assert np.array_equal(points[:, :2], x) and np.all(points[:, 2] == 0)
    data = polydata.GetPointData()
    assert np.array_equal(vtk_to_numpy(data.GetArray("velocity"))[:, :2], v)
    assert np.array_equal(vtk_to_numpy(data.GetArray("id")), index)
    assert np.array_equal(vtk_to_numpy(data.GetArray("group")), ds.group.values[index])
    assert np.array_equal(vtk_to_numpy(data.GetArray("mass")), ds.mass.values[index])
    diameters = export_module.group_diameters(ds)[ds.group.values[index]]
    assert np.array_equal(vtk_to_numpy(data.GetArray("diameter")), diameters)
    export(ds, out, "vtk")                            # written again over itself, atomically
    assert sorted(p.name for p in folder.iterdir() if p.name.startswith(".")) == []


def test_vtu_frames_open_in_vtk_s_xml_reader_with_their_times(result):
    vtk = pytest.importorskip("vtkmodules.vtkIOXML")
    import xml.etree.ElementTree as ElementTree

    from vtkmodules.util.numpy_support import vtk_to_numpy
    ds, folder = result
    out = export(ds, folder / "r_vtu", "vtu")
    collection = ElementTree.parse(out / "frames.pvd").getroot().find("Collection")
    listed = [(float(d.get("timestep")), d.get("file")) for d in collection]
    assert [t for t, _ in listed] == list(ds.time.values)
    reader = vtk.vtkXMLUnstructuredGridReader()
    reader.SetFileName(str(out / listed[-1][1]))
    reader.Update()
    grid = reader.GetOutput()
    index, x, v = present(ds, -1)
    assert grid.GetNumberOfPoints() == len(index) == grid.GetNumberOfCells()
    assert np.array_equal(vtk_to_numpy(grid.GetPoints().GetData())[:, :2], x)
    data = grid.GetPointData()
    assert np.array_equal(vtk_to_numpy(data.GetArray("velocity"))[:, :2], v)
    assert np.array_equal(vtk_to_numpy(data.GetArray("id")), index)
    assert np.array_equal(vtk_to_numpy(data.GetArray("mass")), ds.mass.values[index])


@pytest.mark.parametrize("fmt", ["gsd", "extxyz", "vtu"])
def test_exports_take_the_users_umask(result, tmp_path, fmt):
    """A library may create its file 0600 or 0640; the export has the mode of a new file."""
    import os
    pytest.importorskip("gsd.hoomd")
    ds, _ = result
    old = os.umask(0o022)
    try:
        out = export(ds, tmp_path / f"r{export_module.FORMATS[fmt]}", fmt)
    finally:
        os.umask(old)
    assert out.stat().st_mode & 0o777 == (0o755 if out.is_dir() else 0o644)


def test_export_command(result, tmp_path, capsys):
    ds, _ = result
    path = tmp_path / "run.nc"
    from mifluid import write_netcdf
    write_netcdf(ds, path)
    assert cli.main(["export", str(path), "--format", "extxyz"]) == 0
    assert (tmp_path / "run.extxyz").exists()
    assert capsys.readouterr().out == f"written: {tmp_path / 'run.extxyz'}\n"
    with pytest.raises(SystemExit):
        cli.main(["export", str(path), "--format", "pdb"])
    assert "invalid choice: 'pdb'" in capsys.readouterr().err

"""A result in the formats that particle tools open: GSD (HOOMD, OVITO), LAMMPS dump (OVITO,
VMD, ASE), extended XYZ (ASE, OVITO) and legacy VTK polydata with a ``.vtk.series`` index
(ParaView). Each frame holds the masses that exist at its time (a source's reserve, masses
removed at an open side are left out) with their index, group, mass, position (m) and
backward-difference velocity (m/s); a 2D result has z = 0. Units are SI throughout.

- ``gsd``: types are the group names; positions relative to the box centre (HOOMD's
  convention; the centre is ``log/mifluid/box_centre``), ``log/particles/mifluid_index``.
- ``lammps-dump``: ``ITEM: ATOMS id type mass x y z vx vy vz``, id = index + 1, type = group
  number + 1 (in the order of ``group_name``), TIMESTEP the step, box bounds ``pp`` or ``ff``.
- ``extxyz``: ``species`` X (no element: ASE wants one), columns ``pos``, ``velo``, ``mass``,
  ``id`` and ``group`` (the group's name); ``Time`` (s), ``Lattice``, ``Origin`` and ``pbc`` on
  each comment line.
- ``vtk``: a folder of ``frame_NNNNN.vtk`` (points with point data ``velocity``, ``group``,
  ``id``, ``mass``) and ``frames.vtk.series`` listing them with their times.

Every file is written atomically (a folder for vtk: built beside it, then renamed into place).
"""

import io
import json
import pathlib
import shutil

import numpy as np

from ..errors import UsageError
from . import atomic, trajectory

FORMATS = {"gsd": ".gsd", "lammps-dump": ".dump", "extxyz": ".extxyz", "vtk": "_vtk"}


def frames(ds):
    """Per frame: (index of the frame, time in s, mass indices, (n, 3) positions, (n, 3)
    velocities) of the masses that exist then."""
    dim = trajectory.dimension(ds)
    axes = "xyz"[:dim]
    X = np.stack([ds[a].values for a in axes], axis=-1)          # (trajectory, time, D)
    V = np.stack([ds[f"v{a}"].values for a in axes], axis=-1)
    for k, t in enumerate(ds["time"].values):
        present = np.flatnonzero(np.all(np.isfinite(X[:, k]), axis=1))
        positions, velocities = np.zeros((len(present), 3)), np.zeros((len(present), 3))
        positions[:, :dim], velocities[:, :dim] = X[present, k], V[present, k]
        yield k, float(t), present, positions, velocities


def _box(ds):
    """Lower and upper corners (3,) m (z from −0.5 to 0.5 in 2D) and periodicity (3,)."""
    box = trajectory.box(ds)
    dim = trajectory.dimension(ds)
    lower, upper = np.full(3, -0.5), np.full(3, 0.5)
    lower[:dim], upper[:dim] = box.lower, box.upper
    periodic = np.zeros(3, bool)
    periodic[:dim] = box.wrap[:dim] > 0
    return lower, upper, periodic


def _step(ds, t):
    return int(round(t / float(ds.attrs["time_step"])))


def write_gsd(ds, path):
    import gsd.hoomd
    lower, upper, _ = _box(ds)
    dim = trajectory.dimension(ds)
    length = upper - lower
    if dim == 2:
        length[2] = 0.0
    centre = (lower + upper) / 2
    group, mass = ds["group"].values, ds["mass"].values

    def write(temporary):
        with gsd.hoomd.open(temporary, mode="w") as file:
            for _, t, present, positions, velocities in frames(ds):
                frame = gsd.hoomd.Frame()
                frame.configuration.step = _step(ds, t)
                frame.configuration.dimensions = dim
                frame.configuration.box = [*length, 0.0, 0.0, 0.0]
                frame.particles.N = len(present)
                frame.particles.types = trajectory.group_names(ds)
                frame.particles.typeid = group[present].astype(np.uint32)
                frame.particles.mass = mass[present].astype(np.float32)
                frame.particles.position = (positions - centre).astype(np.float32)
                frame.particles.velocity = velocities.astype(np.float32)
                frame.log["particles/mifluid_index"] = present.astype(np.int64)
                frame.log["mifluid/box_centre"] = centre
                frame.log["mifluid/time"] = np.array([t])
                file.append(frame)
    return atomic.write_atomically(path, write)


def _lammps_dump_text(ds):
    lower, upper, periodic = _box(ds)
    group, mass = ds["group"].values, ds["mass"].values
    bounds = " ".join("pp" if p else "ff" for p in periodic)
    for _, t, present, positions, velocities in frames(ds):
        yield (f"ITEM: TIMESTEP\n{_step(ds, t)}\nITEM: NUMBER OF ATOMS\n{len(present)}\n"
               f"ITEM: BOX BOUNDS {bounds}\n" +
               "".join(f"{lo:.17g} {hi:.17g}\n" for lo, hi in zip(lower, upper)) +
               "ITEM: ATOMS id type mass x y z vx vy vz\n")
        yield _rows("%d %d" + " %.17g" * 7, present + 1, group[present] + 1, mass[present],
                    positions, velocities)


def _extxyz_text(ds):
    lower, upper, periodic = _box(ds)
    names = np.array(trajectory.group_names(ds))
    group, mass = ds["group"].values, ds["mass"].values
    lattice = " ".join(f"{v:.17g}" for v in np.diag(upper - lower).ravel())
    pbc = " ".join("T" if p else "F" for p in periodic)
    origin = " ".join(f"{v:.17g}" for v in lower)
    for _, t, present, positions, velocities in frames(ds):
        yield (f"{len(present)}\nLattice=\"{lattice}\" Origin=\"{origin}\" "
               f"Properties=species:S:1:pos:R:3:velo:R:3:mass:R:1:id:I:1:group:S:1 "
               f"Time={t:.17g} "
               f"pbc=\"{pbc}\"\n")
        numbers = _rows(" ".join(["%.17g"] * 7) + " %d", positions, velocities, mass[present],
                        present).splitlines()
        yield "".join(f"X {line} {names[g]}\n" for g, line in zip(group[present], numbers))


def _rows(fmt, *columns):
    """Text rows of ``columns`` ((n,) or (n, k) arrays side by side) in the printf ``fmt``."""
    table = np.hstack([np.asarray(c, float).reshape(len(c), -1) for c in columns])
    text = io.StringIO()
    np.savetxt(text, table, fmt=fmt)
    return text.getvalue()


def _write_text(chunks, path):
    def write(temporary):
        with open(temporary, "w", encoding="utf-8") as file:
            for chunk in chunks:
                file.write(chunk)
    return atomic.write_atomically(path, write)


def _vtk_frame(t, present, positions, velocities, group, mass, names):
    """One legacy binary VTK polydata file (big-endian, as the format requires), bytes."""
    n = len(present)
    header = (f"# vtk DataFile Version 4.2\nmifluid frame t = {t!r} s; groups: "
              f"{', '.join(f'{k} {name}' for k, name in enumerate(names))}\nBINARY\n"
              f"DATASET POLYDATA\nPOINTS {n} double\n").encode()
    cells = np.column_stack([np.ones(n), np.arange(n)]).astype(">i4")
    parts = [header, positions.astype(">f8").tobytes(), f"\nVERTICES {n} {2 * n}\n".encode(),
             cells.tobytes(), f"\nPOINT_DATA {n}\nVECTORS velocity double\n".encode(),
             velocities.astype(">f8").tobytes()]
    for name, values, kind in (("group", group[present], "int"), ("id", present, "int"),
                               ("mass", mass[present], "double")):
        dtype = ">i4" if kind == "int" else ">f8"
        parts += [f"\nSCALARS {name} {kind} 1\nLOOKUP_TABLE default\n".encode(),
                  np.asarray(values).astype(dtype).tobytes()]
    return b"".join(parts) + b"\n"


def write_vtk(ds, folder):
    folder = pathlib.Path(folder)
    building = atomic.temporary_for(folder)
    names = trajectory.group_names(ds)
    group, mass = ds["group"].values, ds["mass"].values
    try:
        building.mkdir()
        series = []
        for k, t, present, positions, velocities in frames(ds):
            name = f"frame_{k:05d}.vtk"
            (building / name).write_bytes(_vtk_frame(t, present, positions, velocities, group,
                                                     mass, names))
            series.append({"name": name, "time": t})
        (building / "frames.vtk.series").write_text(json.dumps(
            {"file-series-version": "1.0", "files": series}, indent=1) + "\n")
        if folder.exists():
            replaced = atomic.temporary_for(folder.with_name(folder.name + "-old"))
            folder.rename(replaced)
            atomic.move_into_place(building, folder)
            shutil.rmtree(replaced)
        else:
            atomic.move_into_place(building, folder)
    finally:
        if building.exists():
            shutil.rmtree(building)
    return folder


def export(ds, path, fmt):
    """Write result ``ds`` to ``path`` in format ``fmt`` (a key of :data:`FORMATS`)."""
    if fmt not in FORMATS:
        raise UsageError(f"unknown export format {fmt!r}; choose one of {', '.join(FORMATS)}")
    if not trajectory.has_frames(ds):
        raise UsageError("the result has no frames to export (the run was refused or blew up "
                         "at once)")
    if fmt == "gsd":
        return write_gsd(ds, path)
    if fmt == "vtk":
        return write_vtk(ds, path)
    chunks = _lammps_dump_text(ds) if fmt == "lammps-dump" else _extxyz_text(ds)
    return _write_text(chunks, path)

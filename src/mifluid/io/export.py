"""A result in the formats that particle tools open: GSD (HOOMD, OVITO), LAMMPS dump (OVITO,
VMD, ASE), extended XYZ (ASE, OVITO), and for ParaView VTK XML (``.vtu`` frames, a ``.pvd``
collection) or legacy VTK polydata with a ``.vtk.series`` index. Each frame holds the masses that exist at its time (a source's reserve, masses
removed at an open side are left out) with their index, group, mass, position (m) and
backward-difference velocity (m/s); a 2D result has z = 0. Units are SI throughout.

- ``gsd``: types are the group names; positions relative to the box centre (HOOMD's
  convention; the centre is ``log/mifluid/box_centre``), ``log/particles/mifluid_index``;
  diameters the group's contact size (:func:`group_diameters`).
- ``lammps-dump``: ``ITEM: ATOMS id type mass radius x y z vx vy vz``, id = index + 1,
  type = group number + 1 (in the order of ``group_name``), radius half the contact size,
  TIMESTEP the step, box bounds ``pp`` or ``ff``; SI units (LAMMPS ``units si``: ASE converts
  them to its own with ``ase.io.read(path, format="lammps-dump-text", units="si")``).
- ``extxyz``: ``species`` a chemical symbol per group (H for the first, He for the second…:
  the readers want one; ``groups="H=upper He=lower"`` on the comment line says which), columns
  ``pos``, ``masses`` and ``momenta`` (ASE's names: ``get_masses()`` and ``get_velocities()``
  give the masses and velocities), ``velo`` (OVITO's), ``id`` and ``group`` (the group's
  name); ``Time`` (s), ``Lattice``, ``Origin`` and ``pbc`` on each comment line.
- ``vtk``: a folder of ``frame_NNNNN.vtk`` (points with point data ``velocity``, ``group``,
  ``id``, ``mass``) and ``frames.vtk.series`` listing them with their times.
- ``vtu``: a folder of ``frame_NNNNN.vtu`` (VTK XML unstructured grids of vertices, point data
  ``velocity``, ``group``, ``id``, ``mass``, ``diameter``) and the collection ``frames.pvd``
  with their times: what current ParaView opens as one time series.

Every file is written atomically (a folder for vtk: built beside it, then renamed into place).
"""

import base64
import io
import json
import pathlib
import shutil

import numpy as np

from ..constants import AXES
from ..errors import OutputError, UsageError
from . import atomic, trajectory

FORMATS = {"gsd": ".gsd", "lammps-dump": ".dump", "extxyz": ".extxyz", "vtk": "_vtk",
           "vtu": "_vtu"}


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


THRESHOLDS = ("dv0", "de0", "within")      # the distances at which an interaction acts (m)


def group_diameters(ds):
    """A drawing diameter (m) per group, its contact size: the smallest threshold of the
    interactions between its masses (a fluid's viscous dv0, say), else of those it has with
    other groups (an obstacle's contact), else the mean spacing of all masses in the box."""
    scene = trajectory.scene(ds)
    box = trajectory.box(ds)
    existing = int(np.sum(np.isfinite(ds[AXES[0]].values[:, 0])))
    dimension = trajectory.dimension(ds)
    spacing = float(np.prod(box.upper - box.lower) / max(existing, 1)) ** (1 / dimension)
    diameters = []
    for name in trajectory.group_names(ds):
        own, other = [], []
        for entry in scene.get("interactions", {}).values():
            sizes = [entry[key] for key in THRESHOLDS if entry.get(key)]
            for a, b in entry.get("between", []):
                if name in (a, b):
                    (own if a == b else other).extend(sizes)
        diameters.append(min(own or other or [spacing]))
    return np.array(diameters, float)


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
    diameters = group_diameters(ds)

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
                frame.particles.diameter = diameters[group[present]].astype(np.float32)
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
    radius = group_diameters(ds) / 2
    bounds = " ".join("pp" if p else "ff" for p in periodic)
    for _, t, present, positions, velocities in frames(ds):
        yield (f"ITEM: TIMESTEP\n{_step(ds, t)}\nITEM: NUMBER OF ATOMS\n{len(present)}\n"
               f"ITEM: BOX BOUNDS {bounds}\n" +
               "".join(f"{lo:.17g} {hi:.17g}\n" for lo, hi in zip(lower, upper)) +
               "ITEM: ATOMS id type mass radius x y z vx vy vz\n")
        yield _rows("%d %d" + " %.17g" * 8, present + 1, group[present] + 1, mass[present],
                    radius[group[present]], positions, velocities)


# The species standing for each group, by group number: the readers want chemical symbols
# (ASE refuses others); the group's own name is the ``group`` column.
SPECIES = ("H", "He", "Li", "Be", "B", "C", "N", "O", "F", "Ne", "Na", "Mg", "Al", "Si", "P",
           "S", "Cl", "Ar", "K", "Ca")


def species_of_groups(ds):
    """The species of each group (:data:`SPECIES` in group order; X past the twentieth)."""
    return [SPECIES[g] if g < len(SPECIES) else "X" for g in range(len(trajectory.group_names(ds)))]


def _extxyz_text(ds):
    lower, upper, periodic = _box(ds)
    names = np.array(trajectory.group_names(ds))
    species = species_of_groups(ds)
    legend = " ".join(f"{s}={name}" for s, name in zip(species, names))
    group, mass = ds["group"].values, ds["mass"].values
    lattice = " ".join(f"{v:.17g}" for v in np.diag(upper - lower).ravel())
    pbc = " ".join("T" if p else "F" for p in periodic)
    origin = " ".join(f"{v:.17g}" for v in lower)
    for _, t, present, positions, velocities in frames(ds):
        yield (f"{len(present)}\nLattice=\"{lattice}\" Origin=\"{origin}\" "
               f"Properties=species:S:1:pos:R:3:masses:R:1:momenta:R:3:velo:R:3:id:I:1:"
               f"group:S:1 Time={t:.17g} groups=\"{legend}\" pbc=\"{pbc}\"\n")
        m = mass[present]
        numbers = _rows(" ".join(["%.17g"] * 10) + " %d", positions, m, m[:, None] * velocities,
                        velocities, present).splitlines()
        yield "".join(f"{species[g]} {line} {names[g]}\n"
                      for g, line in zip(group[present], numbers))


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


def _vtk_frame(t, present, positions, velocities, group, mass, diameter, names):
    """One legacy binary VTK polydata file (big-endian, as the format requires), bytes: the
    velocity as its vectors, the group as its scalars (what a reader takes by default), and
    id, mass and the group's contact diameter as field arrays, which VTK's reader reads
    with its defaults too (a second SCALARS block needs ReadAllScalarsOn)."""
    n = len(present)
    header = (f"# vtk DataFile Version 4.2\nmifluid frame t = {t!r} s; groups: "
              f"{', '.join(f'{k} {name}' for k, name in enumerate(names))}\nBINARY\n"
              f"DATASET POLYDATA\nPOINTS {n} double\n").encode()
    cells = np.column_stack([np.ones(n), np.arange(n)]).astype(">i4")
    parts = [header, positions.astype(">f8").tobytes(), f"\nVERTICES {n} {2 * n}\n".encode(),
             cells.tobytes(), f"\nPOINT_DATA {n}\nVECTORS velocity double\n".encode(),
             velocities.astype(">f8").tobytes()]
    parts += [b"\nSCALARS group int 1\nLOOKUP_TABLE default\n",
              np.asarray(group[present]).astype(">i4").tobytes(), b"\nFIELD FieldData 3\n"]
    for name, values, kind in (("id", present, "int"), ("mass", mass[present], "double"),
                               ("diameter", diameter[group[present]], "double")):
        parts += [f"{name} 1 {n} {kind}\n".encode(),
                  np.asarray(values).astype(">i4" if kind == "int" else ">f8").tobytes(), b"\n"]
    return b"".join(parts)


def _vtu_array(name, values, components=1):
    """One inline binary DataArray of a VTU file (base64 of a UInt64 byte count and the
    little-endian values)."""
    values = np.ascontiguousarray(values)
    kind = {"f": "Float64", "i": "Int64", "u": "UInt8"}[values.dtype.kind]
    raw = values.astype({"Float64": "<f8", "Int64": "<i8", "UInt8": "u1"}[kind]).tobytes()
    encoded = base64.b64encode(np.uint64(len(raw)).astype("<u8").tobytes() + raw).decode()
    named = f' Name="{name}"' if name else ""
    return (f'<DataArray type="{kind}"{named} NumberOfComponents="{components}" '
            f'format="binary">{encoded}</DataArray>\n')


def _vtu_frame(present, positions, velocities, group, mass, diameter):
    """One VTK XML unstructured grid of vertices (ParaView's .vtu), bytes."""
    n = len(present)
    point_data = "".join([
        _vtu_array("velocity", velocities, 3), _vtu_array("group", group[present].astype(np.int64)),
        _vtu_array("id", present.astype(np.int64)), _vtu_array("mass", mass[present].astype(float)),
        _vtu_array("diameter", diameter[group[present]].astype(float))])
    return ('<?xml version="1.0"?>\n<VTKFile type="UnstructuredGrid" version="1.0" '
            'byte_order="LittleEndian" header_type="UInt64">\n<UnstructuredGrid>\n'
            f'<Piece NumberOfPoints="{n}" NumberOfCells="{n}">\n'
            f'<PointData Vectors="velocity" Scalars="group">\n{point_data}</PointData>\n'
            f'<Points>\n{_vtu_array("", positions.astype(float), 3)}</Points>\n<Cells>\n'
            + _vtu_array("connectivity", np.arange(n, dtype=np.int64))
            + _vtu_array("offsets", np.arange(1, n + 1, dtype=np.int64))
            + _vtu_array("types", np.ones(n, np.uint8))             # VTK_VERTEX
            + '</Cells>\n</Piece>\n</UnstructuredGrid>\n</VTKFile>\n').encode()


def _frame_files(ds, kind):
    """(file name, bytes) of each frame in ``kind`` (vtk or vtu), then the index: the
    ``.vtk.series`` (JSON) or the ``.pvd`` collection, with the frames' times (s)."""
    names = trajectory.group_names(ds)
    group, mass, diameter = ds["group"].values, ds["mass"].values, group_diameters(ds)
    listed = []
    for k, t, present, positions, velocities in frames(ds):
        name = f"frame_{k:05d}.{kind}"
        listed.append((name, t))
        yield name, (_vtk_frame(t, present, positions, velocities, group, mass, diameter, names)
                     if kind == "vtk" else
                     _vtu_frame(present, positions, velocities, group, mass, diameter))
    if kind == "vtk":
        yield "frames.vtk.series", (json.dumps({"file-series-version": "1.0", "files": [
            {"name": name, "time": t} for name, t in listed]}, indent=1) + "\n").encode()
    else:
        yield "frames.pvd", ('<?xml version="1.0"?>\n<VTKFile type="Collection" version="0.1">'
                             "\n<Collection>\n" + "".join(
                                 f'<DataSet timestep="{t!r}" part="0" file="{name}"/>\n'
                                 for name, t in listed) + "</Collection>\n</VTKFile>\n").encode()


def write_frames(ds, folder, kind):
    """A folder of one file per frame and its index (see :func:`_frame_files`), built beside
    ``folder`` and renamed into place (replacing one already there)."""
    folder = pathlib.Path(folder)
    building = None
    try:
        building = atomic.temporary_for(folder)
        building.mkdir()
        for name, content in _frame_files(ds, kind):
            (building / name).write_bytes(content)
        if folder.exists():
            replaced = atomic.temporary_for(folder.with_name(folder.name + "-old"))
            folder.rename(replaced)
            atomic.move_into_place(building, folder)
            shutil.rmtree(replaced)
        else:
            atomic.move_into_place(building, folder)
    except OSError as error:
        raise OutputError(f"{folder}: could not be written ({atomic.system_reason(folder, error)})"
                          "; nothing was left there") from None
    finally:
        if building is not None and building.exists():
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
    if fmt in ("vtk", "vtu"):
        return write_frames(ds, path, fmt)
    chunks = _lammps_dump_text(ds) if fmt == "lammps-dump" else _extxyz_text(ds)
    return _write_text(chunks, path)

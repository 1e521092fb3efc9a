"""The result file: xarray Datasets in the CF-1.11 trajectory layout; its writer and reader.

Dimensions ``(trajectory, time)``: one trajectory per mass; positions ``x, y[, z]``
(m), auxiliary coordinates of the backward-difference velocities ``vx, vy[, vz]`` (m/s);
NaN where a mass does not exist (a source's mass before it is emitted, or after it left
the box), with ``time_created`` and ``time_removed`` per mass. Time series of energies,
momentum and the total interaction force on each group ``group_force_x, …`` over
``(groups, time)`` (N) and the torque about its centre of mass ``group_torque`` (2D, N m;
``group_torque_x, …`` in 3D); with sources, the masses each has emitted ``source_emitted``
and its cumulative recoil impulse ``source_impulse_x, …`` over ``(sources, time)`` (N s).
Names along ``groups``, ``exchange`` and ``sources`` are the labels ``group_name``,
``exchange_name`` and ``source_name``; time and the other CF metadata are
:mod:`~mifluid.io.conventions`'. The normalised scene (YAML, SI units) and the code version
are attributes.
"""

import pathlib
import re

import numpy as np
import xarray as xr
import yaml

from ..constants import AXES, EXCHANGES, FREE, MOTIONS
from ..errors import OutputError, ResultError
from ..geometry import Box
from . import atomic, conventions
from .provenance import code_version


# ---- the writer ----------------------------------------------------------------------------
def _per_frame(sim, frames):
    """The variables along ``time`` of ``frames``: {name: (dimensions, values, attributes)}."""
    dim = sim.system.dimension
    X = np.stack([f["positions"] for f in frames], axis=1)      # (trajectory, time, D)
    V = np.stack([f["velocities"] for f in frames], axis=1)
    data = {"time": conventions.time_coordinate(np.array([f["time"] for f in frames]))}
    for a in range(dim):
        data[AXES[a]] = (("trajectory", "time"), X[:, :, a],
                         conventions.position_attributes(AXES[a]))
        data[f"v{AXES[a]}"] = (("trajectory", "time"), V[:, :, a], {
            "units": "m s-1", "long_name": f"{AXES[a]} velocity (X(n) - X(n-1)) / T"})
    data["kinetic_energy"] = (("time",), [f["kinetic_energy"] for f in frames], {
        "units": "J", "long_name": "kinetic energy, sum of m v^2 / 2"})
    data["potential_energy"] = (("time",), [f["potential_energy"] for f in frames], {
        "units": "J", "long_name": "elastic energy of buffers and links plus the "
                                   "gravitational energy (0 at the start)"})
    data["work_in"] = (("time",), [f["work_in"] for f in frames], {
        "units": "J", "long_name": "cumulative energy put in: work done by driven masses on the "
                                   "rest and by the forcing, and the kinetic energy sources "
                                   "bring"})
    data["energy_out"] = (("time",), [f["energy_out"] for f in frames], {
        "units": "J", "long_name": "cumulative kinetic energy of the masses removed at the box's "
                                   "open sides"})
    momentum = np.array([f["momentum"] for f in frames])
    for a in range(dim):
        data[f"momentum_{AXES[a]}"] = (("time",), momentum[:, a], {
            "units": "kg m s-1", "long_name": f"total momentum, {AXES[a]} component"})
    free_momentum = np.array([f["free_momentum"] for f in frames])
    exchange = np.array([f["exchange"] for f in frames])             # (time, exchanges, D)
    for a in range(dim):
        data[f"free_momentum_{AXES[a]}"] = (("time",), free_momentum[:, a], {
            "units": "kg m s-1", "long_name": f"momentum of the free masses, {AXES[a]} component"})
        data[f"momentum_exchange_{AXES[a]}"] = (("exchange", "time"), exchange[:, :, a].T, {
            "units": "N s", "long_name": f"cumulative momentum given to the free masses, "
                                        f"{AXES[a]} component"})
    group_force = np.array([f["group_force"] for f in frames])     # (time, groups, D)
    for a in range(dim):
        data[f"group_force_{AXES[a]}"] = (("groups", "time"), group_force[:, :, a].T, {
            "units": "N", "long_name": f"total interaction force on the group's masses, "
                                       f"{AXES[a]} component (internal forces cancel: the force "
                                       "of the other groups)"})
    group_torque = np.array([f["group_torque"] for f in frames])   # (time, groups, 3)
    for a in (range(3) if dim == 3 else [2]):
        name = f"group_torque_{AXES[a]}" if dim == 3 else "group_torque"
        component = f", {AXES[a]} component" if dim == 3 else " (z, counter-clockwise positive)"
        data[name] = (("groups", "time"), group_torque[:, :, a].T, {
            "units": "N m", "long_name": "total interaction torque on the group's masses about "
                                        "its centre of mass" + component})
    if sim.sources:
        data["source_emitted"] = (("sources", "time"), np.transpose([f["source_emitted"] for f in frames]), {
            "long_name": "masses the source has emitted", "units": "1"})
        impulse = np.array([f["source_impulse"] for f in frames])    # (time, sources, D)
        for a in range(dim):
            data[f"source_impulse_{AXES[a]}"] = (("sources", "time"), impulse[:, :, a].T, {
                "units": "N s", "long_name": f"cumulative recoil impulse on the object the source "
                                             f"is mounted on, {AXES[a]} component"})
    return data


def _restart_state(sim):
    """What a run continued from the last step needs, bit for bit (the last step need not be a
    frame): the positions X(n) and the step X(n) − X(n−1) (a frame's velocity is it divided
    by T, rounded), where the neighbour list in use was built (its order is the order forces
    are summed in), and the momentum given so far; its scalars are :func:`_end_attributes`."""
    state = sim.restart_state()
    data = {}
    for a in range(sim.system.dimension):
        data[f"restart_position_{AXES[a]}"] = (("trajectory",), state["position"][:, a], {
            "units": "m", "long_name": f"position at the last step, {AXES[a]} component (the "
                                       "state a continued run starts from)"})
        data[f"restart_step_{AXES[a]}"] = (("trajectory",), state["step"][:, a], {
            "units": "m", "long_name": f"X(n) - X(n-1) at the last step, {AXES[a]} component"})
        data[f"restart_list_{AXES[a]}"] = (("trajectory",), state["list"][:, a], {
            "units": "m", "long_name": f"positions at which the neighbour list of the last step "
                                       f"was built, {AXES[a]} component"})
        data[f"restart_exchange_{AXES[a]}"] = (("exchange",), state["exchange"][:, a], {
            "units": "N s", "long_name": f"cumulative momentum given to the free masses at the "
                                         f"last step, {AXES[a]} component"})
    return data


def _end_attributes(sim):
    """What only the end of the run knows: the step count, the list rebuilds, the lists' skin
    (m) and their mean steps between rebuilds, the threads the steps ran on, the energy put
    in and taken out until the last step (``restart_work_in``, ``restart_energy_out``, J) and
    the blow-up watch's bounds (``restart_energy_bound``, ``restart_most_supplied``, J), and
    whether the stored scene reproduces the run (``scene_reproduces``: "yes", or "no:" and
    what was done besides it: steps taken before run(), positions or velocities set)."""
    outside = sim.outside_scene
    return {"steps": sim.step_index, "neighbour_list_rebuilds": sim.rebuilds,
            "scene_reproduces": "no: " + "; ".join(outside) + " (the stored scene is the one "
            "the run started from)" if outside else "yes",
            "neighbour_list_skin_m": float(sim.skin),
            "steps_per_rebuild": sim.step_index / sim.rebuilds if sim.rebuilds else np.nan,
            "threads": sim.threads.used(),
            **{f"restart_{key}": value for key, value in sim.restart_state().items()
               if np.ndim(value) == 0}}


def to_dataset(sim, frames=None):
    """The recorded frames (default: all ``sim.frames``) of a
    :class:`~mifluid.engine.simulation.Simulation` as a Dataset."""
    frames = sim.frames if frames is None else frames
    system = sim.system
    dim = system.dimension
    names = system.group_names
    data = _per_frame(sim, frames)
    positions = {AXES[a]: data.pop(AXES[a]) for a in range(dim)}
    time = data.pop("time")
    data["group"] = (("trajectory",), system.group.astype(np.int32), {
        "long_name": "group of the mass", "flag_values": np.arange(len(names), dtype=np.int32),
        "flag_meanings": " ".join(names)})
    data["mass"] = (("trajectory",), system.mass, {"units": "kg", "long_name": "mass"})
    data["motion"] = (("trajectory",), system.motion.astype(np.int32), {
        "long_name": "motion of the mass", "flag_values": np.arange(len(MOTIONS), dtype=np.int32),
        "flag_meanings": " ".join(MOTIONS)})
    data["time_created"] = (("trajectory",), sim.time_created, {
        "units": "s", "long_name": "time the mass appeared (0: from the start; NaN: never "
                                   "emitted)"})
    data["time_removed"] = (("trajectory",), sim.time_removed, {
        "units": "s", "long_name": "time the mass was removed at an open side (NaN: never)"})
    data.update(_restart_state(sim))
    coords = {
        **positions,
        "group_name": conventions.label("groups", names, "group name"),
        "exchange_name": conventions.label("exchange", EXCHANGES, (
            "where momentum comes from: held (fixed and driven) masses, gravity, sources "
            "(emitted masses less the recoil on free objects), outflow (masses removed), "
            "forcing (held mean velocities)")),
        "time": time,
        "trajectory": ("trajectory", np.arange(system.n, dtype=np.int32), {
            "cf_role": "trajectory_id", "long_name": "mass index"}),
    }
    if sim.sources:
        coords["source_name"] = conventions.label("sources", [s.name for s in sim.sources],
                                                  "source name")
    scene = dict(sim.scene)
    attrs = {
        **conventions.global_attributes(
            f"mifluid simulation of scene {scene['name']}",
            f"mifluid {code_version()} (CORDIS-ANIMA mass-interaction model)"),
        "featureType": "trajectory", "mifluid_version": code_version(), "scene": yaml.safe_dump(scene, sort_keys=False),
        "scene_name": scene["name"], "dimension": dim, "time_step": sim.T,
        "time_step_units": "s", "output_interval": sim.frame_every * sim.T,
        "output_interval_units": "s", "output_interval_steps": sim.frame_every,
        **system.box.attributes(),
        **(sim.step_choice.attributes() if sim.step_choice else {}),
        **_end_attributes(sim),
    }
    attrs.update(links_attribute(system.links.made))
    return xr.Dataset(data, coords=coords, attrs=attrs)


def links_attribute(made):
    """The attribute saying how many links each linear interaction made at t = 0 (``made``:
    {name: count}; read back by :func:`links_made`), or none."""
    return {"linear_links_made": ", ".join(f"{name}: {count}" for name, count in made.items())
            } if made else {}


# A chunk of a (trajectory, time) variable: at most this many bytes, at most CHUNK_FRAMES frames
# (HDF5 reads and writes whole chunks; a chunk per frame cost each frame a write per variable)
CHUNK_BYTES, CHUNK_FRAMES = 2 ** 20, 64


def frames_per_chunk(masses):
    """Frames per chunk along ``time`` for ``masses`` trajectories of float64."""
    return int(np.clip(CHUNK_BYTES // (8 * max(masses, 1)), 1, CHUNK_FRAMES))


class FrameWriter:
    """A run's frames written to NetCDF as they are recorded, so that memory does not grow
    with their number: the first frame makes the file in :func:`to_dataset`'s layout, with
    ``time`` unlimited and chunks of :func:`frames_per_chunk` frames, and the later frames are
    appended to it a chunk at a time (at most that many frames wait in memory). The file has
    a temporary name until :meth:`finish` writes the frames waiting and what only the end
    knows (the run status, the step count, when masses were created and removed) and renames
    it into place; :meth:`discard` (or an exception inside ``with``) removes it, so an
    interrupted run leaves no file. Used as::

        with FrameWriter("out.nc") as writer:     # out.nc complete at the end of the block,
            sim.run(writer=writer)                # absent if anything in it raised

    (``sim.run(writer=FrameWriter("out.nc"))`` outside a ``with`` finishes the file itself.)"""

    def __init__(self, path):
        self.path = pathlib.Path(path)
        self.temporary = atomic.temporary_for(path)
        self.frames = 0            # frames appended (written, or waiting in ``_pending``)
        self.entered = False       # inside ``with``: the block's end finishes the file
        self._file = None
        self._pending = []         # frames not yet written: the rest of the current chunk
        self._chunk = 1            # frames per chunk along time (set by the first frame)
        self._sim = None           # the simulation whose frames these are
        self._finish_tried = False

    def append(self, sim, frame):
        """Add ``frame`` (a dict of :meth:`Simulation.record`) after the others: the first
        makes the file, the others are written a whole chunk at a time; a terminating signal
        that a callback from C dropped stops the run here (atomic.raise_swallowed_termination)."""
        atomic.raise_swallowed_termination()
        self._sim = sim
        self._written(lambda: self._append(sim, frame))

    def _written(self, write):
        """Run ``write``, a full disk or a file-size limit named as an :class:`OutputError`."""
        try:
            with atomic.signals_deferred():
                write()
        except (OSError, RuntimeError) as error:
            raise OutputError(f"{self.path}: could not be written (frame {self.frames}: "
                              f"{atomic.system_reason(self.path, error)}); nothing was left "
                              "there") from None

    def _append(self, sim, frame):
        if self._file is None:
            dataset = to_dataset(sim, [frame])
            self._chunk = frames_per_chunk(sim.system.n)
            encoding = conventions.encoding(dataset)
            for name, variable in dataset.variables.items():
                if "time" in variable.dims:
                    encoding.setdefault(name, {})["chunksizes"] = tuple(
                        self._chunk if d == "time" else dataset.sizes[d] for d in variable.dims)
            dataset.to_netcdf(self.temporary, engine="netcdf4", unlimited_dims=["time"],
                              encoding=encoding)
            import netCDF4
            self._file = netCDF4.Dataset(self.temporary, "a")
            for variable in self._file.variables.values():   # whole chunks are written:
                variable.set_var_chunk_cache(size=0)          # HDF5 need not cache them
        else:
            self._pending.append(frame)
        self.frames += 1
        if self.frames % self._chunk == 0:
            self._write_pending(sim)

    def _write_pending(self, sim):
        """Write the frames waiting, after those in the file."""
        if not self._pending:
            return
        first = self.frames - len(self._pending)
        for name, (dims, values, _) in _per_frame(sim, self._pending).items():
            where = tuple(slice(first, self.frames) if d == "time" else slice(None)
                          for d in dims)
            self._file[name][where] = np.asarray(values)
        self._pending = []

    def finish(self, sim, run_status, path):
        """Complete the file (``run_status``, see :func:`status`) and rename it to ``path``."""
        self._finish_tried = True
        with atomic.signals_deferred():
            return self._finish(sim, run_status, path)

    def _finish(self, sim, run_status, path):
        self._written(lambda: self._write_pending(sim))
        self._file["time_created"][:] = sim.time_created
        self._file["time_removed"][:] = sim.time_removed
        for name, (_, values, _) in _restart_state(sim).items():
            self._file[name][:] = values
        self._file.setncatts({"run_status": run_status, **_end_attributes(sim)})
        self._file.close()
        self._file = None
        return atomic.move_into_place(self.temporary, path)

    def discard(self):
        self._pending = []
        with atomic.signals_deferred():
            if self._file is not None:
                self._file.close()
                self._file = None
            self.temporary.unlink(missing_ok=True)

    def __enter__(self):
        self.entered = True
        return self

    def __exit__(self, kind, error, trace):
        """A block that ended cleanly leaves a complete file (unless it was finished or tried
        to be); one that raised leaves none."""
        if kind is None and self._file is not None and not self._finish_tried:
            self.finish(self._sim, "complete", self.path)
        self.discard()


# ---- a run and its continuation as one result ------------------------------------------------
BLOCK_FRAMES = 64      # frames of each variable copied at a time by :func:`join`


def join(first, rest, path):
    """Write to ``path`` (atomically) the one result of ``first`` (a complete ``mifluid run``
    file) and ``rest``, its continuation (``mifluid continue first``): ``first``'s frames, then
    ``rest``'s after its first, with ``rest``'s end (restart state, step count, when masses
    were created and removed) and the scene's duration the steps of both times T. That is
    the file a run of the whole duration writes, bit for bit, but for ``threads``, the
    ``history`` line and, where two versions ran the parts, ``mifluid_version`` (both, with
    their steps) and ``source`` (the second's). ``rest`` must begin with ``first``'s last frame, bit for bit, at
    ``first``'s last step: that is how it is known to go on from it (a run that ended
    between frames cannot be joined); anything else is refused, with what differs, before
    anything is written."""
    import shutil

    import netCDF4
    first, rest = pathlib.Path(first), pathlib.Path(rest)
    with _open_result(first) as a, _open_result(rest) as b:
        _check_continues(a, b, f"{rest}: not a continuation of {first}")
        duration = yaml.safe_dump({"duration": float(f"{b.steps * b.time_step:.12g}")})
        scene = re.sub(r"^duration: .*\n", duration, a.scene, count=1, flags=re.MULTILINE)
        versions = a.mifluid_version if a.mifluid_version == b.mifluid_version else (
            f"{a.mifluid_version} (steps 0-{a.steps}), {b.mifluid_version} "
            f"(steps {a.steps}-{b.steps})")
        attributes = {**b.__dict__, "scene": scene,
                      "mifluid_version": versions,
                      "history": f"{a.history}\n{conventions.now()} joined with its "
                                 f"continuation {rest.name} (steps {a.steps}-{b.steps})"}

        def write(temporary):
            shutil.copyfile(first, temporary)
            with netCDF4.Dataset(temporary, "a") as out:
                out.set_auto_mask(False)
                start, frames = len(out.dimensions["time"]) - 1, len(b.dimensions["time"])
                for name, variable in b.variables.items():
                    if "time" in variable.dimensions:
                        axis = variable.dimensions.index("time")
                        for block in range(1, frames, BLOCK_FRAMES):
                            taken = [slice(None)] * variable.ndim
                            taken[axis] = slice(block, min(block + BLOCK_FRAMES, frames))
                            put = list(taken)
                            put[axis] = slice(start + taken[axis].start,
                                              start + taken[axis].stop)
                            out[name][tuple(put)] = variable[tuple(taken)]
                    elif name.startswith("restart_") or name in ("time_created", "time_removed"):
                        out[name][:] = variable[:]
                out.setncatts(attributes)
        return atomic.write_atomically(path, write)


def _open_result(source):
    """``source`` opened for reading with netCDF4, masks off; a missing file or one that is
    not NetCDF is named."""
    import netCDF4
    if not source.is_file():
        raise FileNotFoundError(f"no such file: {source}")
    try:
        dataset = netCDF4.Dataset(source)
    except OSError as error:
        raise ResultError(f"{source}: not a NetCDF file that can be read ({error})") from None
    dataset.set_auto_mask(False)
    return dataset


def _check_continues(a, b, refused):
    """Refuse (``refused``: the error's start) a ``b`` that does not begin with the last frame
    of ``a`` (netCDF4 Datasets of two complete results) at ``a``'s last step, bit for bit, or
    whose scene, masses or variables are not ``a``'s."""
    def differs(why):
        raise ResultError(f"{refused} ({why})")
    for result in (a, b):
        if "scene" not in result.ncattrs() or "time" not in result.variables:
            differs(f"{result.filepath()} is not a mifluid run's result with frames")
        if result.__dict__.get("run_status") != "complete":
            differs(f"{result.filepath()} is {result.__dict__.get('run_status')!r}, not "
                    "complete")
    if yaml.safe_load(a.scene) != yaml.safe_load(b.scene):
        differs("their scenes differ")
    if set(a.variables) != set(b.variables) or a.dimensions["trajectory"].size != \
            b.dimensions["trajectory"].size:
        differs("their masses or variables differ")
    last = a["time"][-1]
    if round(last / a.time_step) != a.steps:
        differs(f"the first ends at step {a.steps}, between frames (its last frame is at "
                f"{last:.6g} s); only a run that ends on a frame can be joined")
    for name, variable in a.variables.items():
        if "time" in variable.dimensions:
            if not np.array_equal(_frame(variable, len(a.dimensions["time"]) - 1),
                                  _frame(b[name], 0), equal_nan=True):
                differs(f"its first frame is not the first's last: {name} differs")
        elif name in ("group", "mass", "motion") and not np.array_equal(variable[:], b[name][:]):
            differs(f"their {name} differs")


def _frame(variable, index):
    """Frame ``index`` of a netCDF4 variable along ``time``."""
    return variable[tuple(index if d == "time" else slice(None) for d in variable.dimensions)]


def without_frames(scene, run_status, links_made=None):
    """A result that only says how a run of ``scene`` ended (a refused scene, a blow-up before
    the first frame, a run not made), so that a workflow still has its file; ``links_made``
    ({name: count}) the links its linear interactions made at t = 0, where they were made."""
    ended = run_status.split(":")[0].lower()
    return xr.Dataset(attrs={
        **conventions.global_attributes(f"mifluid run of scene {scene['name']} ({ended})",
                                        f"mifluid {code_version()}"),
        "run_status": run_status, "scene": yaml.safe_dump(dict(scene), sort_keys=False),
        "scene_name": scene["name"], "mifluid_version": code_version(),
        **links_attribute(links_made or {})})


# ---- the reader -----------------------------------------------------------------------------
def read(path):
    """A result (or field, presence) file loaded into memory, the file closed again."""
    path = pathlib.Path(path)
    if not path.exists():
        raise FileNotFoundError(f"no such file: {path}")
    if path.is_dir():
        raise ResultError(f"{path}: is a folder, not a result file")
    try:
        with xr.open_dataset(path, engine="netcdf4", decode_times=False) as ds:
            return ds.load()
    except (OSError, ValueError, RuntimeError) as error:
        reason = str(error).splitlines()[0] if str(error) else type(error).__name__
        raise ResultError(f"{path}: not a NetCDF file that can be read ({reason})") from None


RESULT_VARIABLES = ("time", "x", "group", "mass", "motion")   # what every reader of a run needs


def read_result(path):
    """A ``mifluid run`` result (:func:`read`), refused with its name when another program
    wrote it or when it lacks what a run writes; a run that ended before its first frame
    (refused, blown up at once) is a result without frames."""
    ds = read(path)
    if "run_status" not in ds.attrs or "scene" not in ds.attrs:
        if str(ds.attrs.get("source", "")).startswith("mifluid"):
            raise ResultError(f"{path}: a mifluid file, but not a run's result: "
                              f"{ds.attrs.get('title', 'untitled')!r} (open it with xarray)")
        raise ResultError(f"{path}: not a mifluid result (no run_status or scene attribute; "
                          f"written by another program?)")
    missing = [name for name in RESULT_VARIABLES if name not in ds.variables]
    if missing and len(missing) < len(RESULT_VARIABLES):
        raise ResultError(f"{path}: a mifluid result without {', '.join(missing)}: damaged")
    return ds


def open_result(path):
    """A ``mifluid run`` result as xarray users work with it, with seconds and names in place
    of CF's reference date and codes:

    - ``time`` seconds of simulated time as floats, ``units: s`` (the file's CF units,
      "seconds since 1970-01-01", would label a plot's axis with a date);

    - ``group`` the name of each mass's group, a coordinate along ``trajectory``
      (``ds.where(ds.group == "upper")``, a discrete ``hue="group"``); the stored number is
      ``group_number``;
    - the ``groups``, ``exchange`` and ``sources`` dimensions indexed by their names
      (``ds.group_force_x.sel(groups="obstacle")``).

    The file keeps the layout CF asks for (flag-coded integers, label variables);
    :func:`read_result` gives it as stored."""
    ds = read_result(path)
    if not has_frames(ds):
        return ds
    ds["time"].attrs = {"long_name": "simulated time (0 at the start of the run)", "units": "s"}
    names = np.array(group_names(ds))
    ds = ds.rename({"group": "group_number"})
    ds = ds.assign_coords(group=("trajectory", names[ds["group_number"].values],
                                 {"long_name": "group of the mass"}))
    for dimension, label in (("groups", "group_name"), ("exchange", "exchange_name"),
                             ("sources", "source_name")):
        if label in ds.variables:
            ds = ds.assign_coords({dimension: ds[label].values.astype(str)})
    return ds


def has_frames(ds):
    """Whether a result holds frames (a refused run's result has none)."""
    return "time" in ds.variables


def status(ds):
    """How the run ended: ``complete``, ``FAILED: …``, ``REFUSED: …`` (``unknown`` if unsaid)."""
    return ds.attrs.get("run_status", "unknown")


def mark(ds, run_status):
    """Record how the run ended (see :func:`status`) in ``ds``; returns it."""
    ds.attrs["run_status"] = run_status
    return ds


def dimension(ds):
    return int(ds.attrs.get("dimension", 2))


def scene(ds):
    """The normalised scene (SI units) the result was run from."""
    return yaml.safe_load(ds.attrs["scene"]) if "scene" in ds.attrs else {"interactions": {}}


def links_made(ds):
    """How many links each linear interaction of the scene made at t = 0: {name: count}."""
    text = ds.attrs.get("linear_links_made", "")
    return yaml.safe_load("{" + text + "}") if text else {}


def box(ds):
    """The :class:`~mifluid.geometry.Box` of a result."""
    return Box.from_attributes(ds.attrs)


def periods(ds):
    """Period of each of the first two axes (0 for an open axis), m."""
    return box(ds).wrap[:2]


def group_names(ds):
    return ds["group"].attrs["flag_meanings"].split()


def group_index(ds, name):
    """Index of group ``name`` along the ``groups`` dimension."""
    return group_names(ds).index(name)


def group_mask(ds, groups):
    """Boolean mask over trajectories of the masses in ``groups`` (names)."""
    names = group_names(ds)
    unknown = [g for g in groups if g not in names]
    if unknown:
        raise ResultError(f"unknown group(s) {', '.join(unknown)}; the result has "
                          f"{', '.join(names)}")
    return np.isin(ds["group"].values, [names.index(g) for g in groups])


def fluid_groups(ds):
    """Names of the groups whose masses are all free (the fluid, as opposed to objects)."""
    names = group_names(ds)
    group = ds["group"].values
    motion = ds["motion"].values if "motion" in ds else np.full(len(group), FREE)
    return [name for index, name in enumerate(names)
            if np.any(group == index) and np.all(motion[group == index] == FREE)]


def describe(path):
    """A short human summary of a result file."""
    ds = read_result(path)
    if not has_frames(ds):
        return (f"{path}: {ds.attrs.get('title', '(no title)')}\n  no frames: "
                f"{status(ds)}\n  written by {ds.attrs.get('mifluid_version', '?')}")
    lines = [f"{path}: {ds.attrs.get('title', '(no title)')}",
             f"  {ds.sizes.get('trajectory', 0)} masses, {ds.sizes.get('time', 0)} frames, "
             f"t = {float(ds.time[0]):.4g} .. {float(ds.time[-1]):.4g} s, "
             f"T = {ds.attrs.get('time_step', float('nan')):.6g} s, "
             f"dimension {ds.attrs.get('dimension')}",
             f"  run status: {status(ds)}" + (
                 f"; {ds.attrs['steps']} steps, a frame every {ds.attrs['output_interval_steps']}"
                 if "output_interval_steps" in ds.attrs and "steps" in ds.attrs else ""),
             f"  groups: {ds['group'].attrs.get('flag_meanings', '?')}",
             f"  its scene reproduces it: {ds.attrs.get('scene_reproduces', 'not recorded')}",
             f"  kinetic energy: {float(ds.kinetic_energy[0]):.4g} -> "
             f"{float(ds.kinetic_energy[-1]):.4g} J",
             f"  written by {ds.attrs.get('mifluid_version', '?')}; {ds.attrs.get('history', '')}"]
    lines.append("  variables: " + ", ".join(
        f"{name} [{ds[name].attrs.get('units', '-')}]"
        for name in [*ds.coords, *ds.data_vars] if name not in ds.dims))
    return "\n".join(lines)

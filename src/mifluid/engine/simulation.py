"""The simulation: state, stepping, blow-up detection, recording (the Python API).

State is the CORDIS-ANIMA pair (X(n), S(n) = X(n) − X(n−1)); the velocity is
the backward difference v(n) = S(n) / T, the one the viscous terms use.

>>> sim = Simulation.from_yaml("config/scenes/example.yaml")
>>> sim.step(100); sim.positions, sim.velocities, sim.forces
>>> ds = sim.run()          # the whole scene, recorded as an xarray Dataset
"""

from __future__ import annotations

import os
import sys
from collections.abc import Callable, Sequence
from typing import TYPE_CHECKING

import numpy as np
from tqdm import tqdm

from ..constants import DORMANT, EXCHANGES, FREE
from ..errors import MifluidError, UsageError
from ..geometry import wrap_positions
from ..io.trajectory import mark, to_dataset
from ..scene import Scene, load_scene
from ..scene.format import frame_steps
from . import kernels
from .kernels import BLOW_UP, LIST_STALE, OK, SCHEMES, engine_kernels
from .model import build_system, group_loads
from .motions import centre_of_rotation, motion, rigid, unmoved
from .neighbours import CellGrid, empty_lists, pairs_within
from .settle import settling_scene
from .sources import (
    REMOVAL_EVERY,
    emit_due,
    make_sources,
    remove_leaving,
    steps_to_next_emission,
)
from .stability import analyse
from .threads import Threads, timed
from .timestep import choose_time_step, observables, with_step

if TYPE_CHECKING:
    import xarray as xr

    from ..io.trajectory import FrameWriter

# Verlet-list skin as a fraction of the largest threshold: measured best at the paper's
# parameters by `mifluid bench` (a thinner skin means more rebuilds, a thicker one longer lists).
SKIN_FRACTION = 0.15

# Steps handed to the compiled loop at once (bounds the driven-path buffer).
MAX_CHUNK = 4096


class UnstableScene(MifluidError, ValueError):
    """The scene's time step cannot be stable; the message names the largest stable step."""


class BlowUp(MifluidError, RuntimeError):
    """The simulation became unstable: ``step``, ``time`` (s) and the ``masses`` involved."""

    def __init__(self, step, time, masses, groups, reason):
        self.step, self.time, self.masses = step, time, masses
        shown = ", ".join(f"{m} ({g})" for m, g in zip(masses[:10], groups[:10]))
        more = f" and {len(masses) - 10} more" if len(masses) > 10 else ""
        super().__init__(f"blow-up at step {step} (t = {time:.6g} s): {reason}; "
                         f"masses involved: {shown}{more}")


class Simulation:
    """A scene being simulated. Arrays in and out are ``(N, D)`` numpy arrays in SI units.

    ``threads``: numba threads (default: one or all, whichever runs faster, measured as
    the run goes: :mod:`mifluid.engine.threads`); ``skin``: Verlet-list skin in m
    (default 0.15 of the largest threshold); ``check_stability``: refuse
    a scene whose time step cannot be stable (:class:`UnstableScene`; the
    theory is the CORDIS scheme's, other integrators are only watched for
    blow-ups).
    """

    def __init__(self, scene: Scene | dict, threads: int | None = None,
                 skin: float | None = None, check_stability: bool = True) -> None:
        scene = scene if isinstance(scene, Scene) else load_scene(scene)
        self.step_choice = None            # what time_step: auto measured (StepChoice)
        if scene["time_step"] == "auto":
            self.step_choice = choose_time_step(scene, _stable_limit(scene),
                                                lambda *probe: _probe(scene, *probe))
            scene = with_step(scene, self.step_choice.time_step)
        self.scene = scene
        self.system = system = build_system(self.scene, _settled_state(scene, threads))
        self.threads = Threads(threads)     # fixed, or chosen piece by piece by speed
        self.T = system.time_step
        self.dim = system.dimension
        n = system.n
        self._X = np.array(system.positions, dtype=float, order="C")   # system keeps t = 0
        self._S = np.ascontiguousarray(system.velocities * self.T)
        self._active = system.active.copy()
        self._motion = np.where(self._active, system.motion, DORMANT).astype(np.int8)
        self._S[~self._active] = 0.0
        self.time_created = np.where(self._active, 0.0, np.nan)     # s; NaN: not (yet) emitted
        self.time_removed = np.full(n, np.nan)                       # s; NaN: not removed
        self.sources = make_sources(self.scene, system)
        self._outflow = self.scene["box"]["outflow"] == "remove"
        self.energy_out = 0.0
        self._Xn, self._Sn = np.empty_like(self._X), np.empty_like(self._S)
        self._F = np.zeros_like(self._X)
        self._forces_valid = False
        classes, pairs = system.pairs.merged()     # groups alike are one class to the kernels
        self.cutoff = pairs.cutoff
        self.skin = (SKIN_FRACTION * self.cutoff if skin is None else float(skin)) if self.cutoff > 0 else 0.0
        self.scheme = self.scene["integrator"]
        self._scheme_code = SCHEMES.index(self.scheme)     # the kernels' argument
        self._forces_kernel, self._run_kernel = engine_kernels(self.dim)
        self._A = np.zeros_like(self._X)          # T² F / m of the last step (verlet)
        self._accelerations_valid = self.scheme != "verlet"
        self._t2_over_m = self.T * self.T / system.mass
        thresholds = [v for v in np.concatenate([pairs.de0, pairs.dv0]) if v > 0]
        # a move of more than half the smallest threshold in one step cannot resolve a contact
        self.max_move = 0.5 * min(thresholds) if thresholds else float(np.min(system.box.length))
        mass_class = classes[system.group]
        bulk = int(np.argmax(np.bincount(mass_class, minlength=pairs.ngroups)))  # most numerous
        self._minor = mass_class != bulk          # listed after the bulk pairs in each row
        self._pairs = kernels.Pairs(mass_class, pairs.ngroups, bulk * pairs.ngroups + bulk,
                                    pairs.k, pairs.de0, pairs.z, pairs.dv0, pairs.sigma,
                                    int(self.scene["seed"]))
        self._box = kernels.Periodic(system.box.wrap, system.box.inv_wrap, system.box.lower,
                                     system.box.upper)
        self._masses = kernels.Masses(self._motion, self._t2_over_m)
        self._links = kernels.LinkRows(*system.links.per_mass(n))
        self._driven = np.concatenate([idx for idx, _ in system.paths.values()] or
                                      [np.zeros(0, np.int64)]).astype(np.int64)
        self._driven_start = self._X[self._driven].copy()
        self._centres = [centre_of_rotation(path, self._X[idx]) for idx, path in system.paths.values()]
        self._falling = np.flatnonzero(np.any(system.gravity != 0, axis=1)).astype(np.int64)
        self._fall = np.ascontiguousarray(system.gravity[self._falling] * self.T * self.T)
        self._fall_start = self._X[self._falling].copy()
        self._held = np.flatnonzero(system.motion != FREE).astype(np.int64)
        self._forcing = _forcing_arrays(system.forcing, self.T, n)
        # momentum (N s) given to the free masses by: held masses, gravity, sources, outflow
        self.exchange = np.zeros((len(EXCHANGES), self.dim))
        self._lists = empty_lists(n, self.dim)    # the half lists, until built
        self._X_built = np.empty_like(self._X)
        self._list_valid = False
        self.rebuilds = 0
        self.step_index = 0
        self.outside_scene = []      # what was done to the state besides the scene's own run
        self._run_end = 0            # the step the last run() (or the start) left it at
        self.frame_every = frame_steps(self.scene["output_interval"], self.T)   # steps per frame
        self.work_in = 0.0
        self.frames: list[dict] = []
        self.writer: FrameWriter | None = None   # where record() sends frames (None: memory)
        if check_stability and self.scheme == "cordis":     # the theory is the CORDIS scheme's
            report = self.stability()
            if report.problems():
                raise UnstableScene("; ".join(report.problems()))
        self._energy_bound = None
        self._most_supplied = 0.0
        self._emit()        # the masses due at t = 0 are part of the initial state:
        self.exchange[:] = 0.0      # their momentum is initial momentum, not momentum given

    # ---- construction -------------------------------------------------------------------
    @classmethod
    def from_yaml(cls, path: str | os.PathLike, overrides: Sequence[str] = (),
                  **options) -> Simulation:
        """A simulation of the scene file ``path``, with ``KEY=VALUE`` overrides."""
        return cls(load_scene(path, overrides), **options)

    @classmethod
    def from_dict(cls, scene: dict, overrides: Sequence[str] = (), **options) -> Simulation:
        """A simulation of a scene given as a (raw, unvalidated) dict."""
        return cls(load_scene(scene, overrides), **options)

    # ---- state --------------------------------------------------------------------------
    @property
    def n(self):
        return self.system.n

    @property
    def time(self):
        """Simulated time t = n T (s)."""
        return self.step_index * self.T

    @property
    def active(self):
        """Which masses exist now, (N,) bool (False: a source's mass not yet emitted, or removed)."""
        return self._active.copy()

    @property
    def positions(self):
        """Positions X(n), (N, D) m (periodic axes wrapped into the box; NaN where a mass does
        not exist)."""
        return np.where(self._active[:, None], self._X, np.nan)

    @property
    def velocities(self):
        """Backward-difference velocities (X(n) − X(n−1)) / T, (N, D) m/s (NaN where a mass
        does not exist)."""
        return np.where(self._active[:, None], self._S / self.T, np.nan)

    @property
    def forces(self):
        """Total interaction force on each mass at the current state, (N, D) N."""
        if not self._forces_valid:
            with self.threads.kept():
                self._forces_at_state()
            self._forces_valid = True
        return self._F.copy()

    def set_positions(self, positions: np.ndarray) -> None:
        """Move the existing masses to ``positions`` (N, D) m, keeping their velocities."""
        self.outside_scene.append(f"positions set at step {self.step_index}")
        self._X[self._active] = self._checked(positions, "positions")[self._active]
        self._X[:] = wrap_positions(self._X, self.system.box)
        self._restart_paths()
        self._list_valid = False
        self._forces_valid = False
        self._accelerations_valid = self.scheme != "verlet"

    def set_velocities(self, velocities: np.ndarray) -> None:
        """Set the velocities (N, D) m/s of the free masses (others keep theirs)."""
        self.outside_scene.append(f"velocities set at step {self.step_index}")
        v = self._checked(velocities, "velocities")
        free = self._motion == FREE
        self._S[free] = v[free] * self.T
        self._forces_valid = False
        self._accelerations_valid = self.scheme != "verlet"

    def set_path(self, group, path):
        """Drive ``group`` (a driven group's name) along ``path`` (a path dict of
        :mod:`mifluid.engine.motions`) instead of its scene path; only before the first step."""
        if self.step_index != 0:
            raise ValueError("a path can only be replaced before the first step")
        index = self.system.group_names.index(group)
        if index not in self.system.paths:
            raise ValueError(f"group {group!r} is not driven: only a driven group follows a path")
        members, _ = self.system.paths[index]
        self.system.paths[index] = (members, path)
        number = list(self.system.paths).index(index)
        self._centres[number] = centre_of_rotation(path, self._X[members])

    def _checked(self, array, what):
        array = np.asarray(array, dtype=float)
        if array.shape != self._X.shape:
            raise ValueError(f"{what} must have shape {self._X.shape}, got {array.shape}")
        if not np.all(np.isfinite(array[self._active])):
            raise ValueError(f"{what} must be finite for every existing mass")
        return array

    # ---- analysis -----------------------------------------------------------------------
    def stability(self):
        """The stability report (:class:`mifluid.stability.StabilityReport`) of the current state."""
        if self.cutoff > 0:
            contacts = pairs_within(self._X, self.system.box, self.cutoff, self._active)
        else:
            contacts = np.zeros(0, int), np.zeros(0, int), np.zeros(0)
        return analyse(self.system, self._X, contacts)

    def kinetic_energy(self, free_only=False):
        """Σ ½ m v² over all masses, or the free ones only (J); v the backward difference."""
        energy = 0.5 * self.system.mass[:, None] * (self._S / self.T) ** 2
        if free_only:
            energy = energy[self._motion == FREE]
        return float(np.sum(energy))

    def potential_energy(self):
        """Elastic energy of buffers and links plus the gravitational energy (J)."""
        with self.threads.kept():
            elastic = self._elastic_energy()
        return elastic + self._gravitational_energy()

    def _gravitational_energy(self):
        """−Σ m g · (x − x(0)) over the masses with gravity (J; 0 at the start)."""
        falling = self._falling
        return -float(np.sum(self.system.mass[falling, None] * self.system.gravity[falling]
                             * (self._X[falling] - self._fall_start)))

    def _elastic_energy(self):
        self._ensure_list()
        links = self.system.links
        return float(kernels.potential_energy(self._X, self._pairs, self._box, self._lists,
                                              links.i, links.j, links.k, links.d0))

    def momentum(self, free_only=False):
        """Σ m v (kg·m/s) over the existing masses, or the free ones only, length D."""
        chosen = self._motion == FREE if free_only else slice(None)
        return np.sum(self.system.mass[chosen, None] * self._S[chosen], axis=0) / self.T

    # ---- stepping -----------------------------------------------------------------------
    def _ensure_list(self):
        """A neighbour list valid for the next step's forces: at X (verlet: at the predicted
        positions, where it evaluates them)."""
        if not self._list_valid and self.cutoff > 0:
            self._build_list(self._X if self.scheme != "verlet" else self._predicted())

    def _build_list(self, at):
        """The half lists at ``at``: the pairs within the largest elastic threshold plus the
        skin, and those within the largest viscous threshold plus the skin (the bulk pairs:
        within their own thresholds plus the skin)."""
        pairs = self._pairs
        radii = tuple(float(np.max(d, initial=0.0)) + self.skin if np.any(d > 0) else 0.0
                      for d in (pairs.de0, pairs.dv0))
        radii += tuple(d[pairs.bulk] + self.skin if d[pairs.bulk] > 0 else 0.0
                       for d in (pairs.de0, pairs.dv0))
        grid = CellGrid(self.system.box, at, max(radii), self._active)
        self._lists = grid.half_lists(at, self._active, radii, self._lists, self._minor)
        self._X_built[:] = at
        self._list_valid = True
        self.rebuilds += 1

    def _forces_at_state(self):
        """F at the current (X, S) into ``_F`` (verlet: with a list built at X for the purpose,
        then left to be rebuilt at the predicted positions)."""
        if self.scheme == "verlet":
            if self.cutoff > 0:
                self._build_list(self._X)
            self._list_valid = False
        else:
            self._ensure_list()
        self._forces_kernel(self._X, self._S, self._F, self._pairs, self._box, self._lists,
                            self._links, 1.0 / self.T, self.step_index, self._scheme_code)

    def _predicted(self):
        """Where velocity Verlet evaluates the next forces: X + S + ½ A for the free masses, the
        next path position for driven ones."""
        if not self._accelerations_valid:            # it starts from A(0) = T² F(0) / m
            self._forces_at_state()
            self._A[:] = self._t2_over_m[:, None] * self._F
            self._accelerations_valid = True
        at = self._X + np.where((self._motion == FREE)[:, None], self._S + 0.5 * self._A, 0.0)
        if len(self._driven):
            at[self._driven] = self._path_positions(self.step_index + 1)[0]
        return wrap_positions(at, self.system.box)

    def _path_positions(self, steps):
        """Positions (len(steps), n_driven, D) of the driven masses at the given steps."""
        steps = np.atleast_1d(steps)
        out = np.zeros((len(steps), len(self._driven), self.dim))
        column = 0
        for (idx, path), centre in zip(self.system.paths.values(), self._centres):
            d, angle = motion(path, steps * self.T)
            columns = slice(column, column + len(idx))
            out[:, columns] = rigid(self._driven_start[columns], centre, d, angle)
            column += len(idx)
        return out

    def _restart_paths(self):
        """After the driven masses were moved by hand: the start positions (and centres) that put
        them where they are now at the current step."""
        column = 0
        for number, (idx, path) in enumerate(self.system.paths.values()):
            d, angle = motion(path, [self.step_index * self.T])
            here = self._X[idx]
            centre = centre_of_rotation(path, here)
            if path["type"] != "swing":
                centre[:self.dim] -= d[0, :self.dim]       # the centroid where the path started
            self._centres[number] = centre
            self._driven_start[column:column + len(idx)] = unmoved(here, centre, d[0], angle[0])
            column += len(idx)

    def step(self, nsteps: int = 1) -> None:
        """Advance ``nsteps`` time steps. Raises :class:`BlowUp` if the scheme blows up."""
        remaining = int(nsteps)
        while remaining > 0:
            chunk = min(remaining, MAX_CHUNK)
            if self.sources:
                to_next = steps_to_next_emission(self.sources, self.step_index, self.T)
                chunk = min(chunk, to_next or chunk)
            if self._outflow:
                chunk = min(chunk, REMOVAL_EVERY - self.step_index % REMOVAL_EVERY)
            done, status, work = self._chunk(chunk)
            self.work_in += work
            remaining -= done
            if status == BLOW_UP:
                self._raise_blow_up()
            if self.sources:
                self.work_in += self._emit()
            if self._outflow and self.step_index % REMOVAL_EVERY == 0:
                self._remove_leaving()

    def _chunk(self, chunk):
        """Up to ``chunk`` steps, in pieces on the thread count that :mod:`.threads` chooses,
        ended as one call of the compiled loop ends (a stale list, a blow-up): (steps done,
        status, work done in J, summed step by step, so the same bits however it was cut)."""
        done, status, work = 0, OK, 0.0
        while done < chunk and status == OK:
            steps, status, work = timed(self.threads, lambda: self._steps(
                self.threads.limit(chunk - done), work))
            if steps % 2 == 1 and self.scheme != "verlet":
                self._X, self._Xn = self._Xn, self._X
                self._S, self._Sn = self._Sn, self._S
            self.step_index += steps
            done += steps
            # verlet's last forces are those at the state reached: F(X(n), ṽ(n))
            self._forces_valid = self.scheme == "verlet" and steps > 0 and status != BLOW_UP
            if status == LIST_STALE:
                self._list_valid = False
        return done, status, work

    def _steps(self, chunk, work):
        """Up to ``chunk`` steps in the compiled loop, the list built first if it must be:
        (steps done, status, ``work`` plus the work done, J)."""
        self._ensure_list()
        path = _wrap_path(self._path_positions(self.step_index + 1 + np.arange(chunk)),
                          self.system.box)
        half_skin = 0.5 * self.skin if self.cutoff > 0 else np.inf
        reach = 0.5 * self.cutoff + self.skin     # (watch_kernel)
        return self._run_kernel(
            chunk, self.step_index, self._X, self._S, self._Xn, self._Sn, self._F, self._A,
            self._masses, self._pairs, self._box, self._lists, self._links, 1.0 / self.T,
            kernels.Limits(self.max_move, self._X_built, half_skin, reach),
            kernels.Driving(self._driven, path, self._falling, self._fall, self._held,
                            self.exchange, self._forcing), self._scheme_code, work)

    def _emit(self):
        """Emit the sources' masses due now; returns the energy they bring (J)."""
        before = sum(source.emitted for source in self.sources)
        energy = emit_due(self.sources, self.step_index, self._X, self._S, self._motion,
                          self._active, self.system.mass, self.system.box, self.T,
                          self.time_created, self.exchange[2])
        if sum(source.emitted for source in self.sources) > before:
            self._list_valid = False
            self._forces_valid = False
        return energy

    def _remove_leaving(self):
        """Remove the free masses that left the box across an open side."""
        leaving, energy = remove_leaving(self._X, self._S, self._motion, self._active,
                                         self.system.mass, self.system.box, self.T,
                                         self.exchange[3])
        if len(leaving):
            self.time_removed[leaving] = self.time
            self.energy_out += energy
            self._list_valid = False
            self._forces_valid = False

    def _raise_blow_up(self):
        moves = np.sqrt(np.sum(self._Sn ** 2, axis=1))     # the failed step's, in the scratch
        bad = np.flatnonzero(~(moves < self.max_move) & self._active)
        bad = bad[np.argsort(-np.nan_to_num(moves[bad], nan=np.inf))]
        groups = [self.system.group_names[g] for g in self.system.group[bad]]
        reason = (f"{len(bad)} mass(es) would move more than {self.max_move:.3g} m in one step "
                  "(or to a non-finite position)")
        raise BlowUp(self.step_index, self.time, bad.tolist(), groups, reason)

    def _check_energy(self, elastic, gravitational):
        """Stop if the kinetic energy of the free masses plus the elastic energy grew beyond
        twice its initial value plus the most energy supplied so far by driven masses, sources,
        forcing and gravity (J): a dissipative system never holds more."""
        energy = self.kinetic_energy(free_only=True) + elastic
        if self._energy_bound is None:
            self._energy_bound = energy
        supplied = max(self.work_in, 0.0) + max(-gravitational, 0.0)
        self._most_supplied = max(self._most_supplied, supplied)
        allowed = 2.0 * (self._energy_bound + self._most_supplied) + 1e-12
        if not energy <= allowed:
            speed = np.sqrt(np.sum(self._S ** 2, axis=1)) / self.T
            worst = np.argsort(-np.nan_to_num(speed, nan=np.inf))[:10]
            raise BlowUp(self.step_index, self.time, worst.tolist(),
                         [self.system.group_names[g] for g in self.system.group[worst]],
                         f"energy {energy:.4g} J exceeds twice the initial energy plus the work "
                         f"put in by driven masses, sources, forcing and gravity ({allowed:.4g} J); fastest masses")

    # ---- recording ----------------------------------------------------------------------
    def record(self, check_energy=True):
        """Store the current state as an output frame (positions, velocities, energies, and
        the total interaction force and torque on each group); ``check_energy``: stop if the
        energy grew beyond what was put in (:meth:`_check_energy`)."""
        with self.threads.kept():
            elastic = self._elastic_energy()
        gravitational = self._gravitational_energy()
        if check_energy:
            self._check_energy(elastic, gravitational)
        potential = elastic + gravitational
        force, torque = group_loads(self._X, self.forces, self.system.mass, self.system.group,
                                    len(self.system.group_names), self.system.box, self._active)
        frame = {
            "time": self.time, "positions": self.positions, "velocities": self.velocities,
            "kinetic_energy": self.kinetic_energy(), "potential_energy": potential,
            "momentum": self.momentum(), "free_momentum": self.momentum(free_only=True),
            "exchange": self.exchange.copy(), "work_in": self.work_in, "energy_out": self.energy_out,
            "group_force": force, "group_torque": torque,
            "source_emitted": [source.emitted for source in self.sources],
            "source_impulse": [source.impulse.copy() for source in self.sources]}
        if self.writer is None:
            self.frames.append(frame)
        else:                          # streamed: only the last frame stays in memory
            self.writer.append(self, frame)
            self.frames[:] = [frame]

    # ---- continuing a run ---------------------------------------------------------------
    def restart_state(self) -> dict:
        """The state at the last step (which need not be a frame) that :meth:`continued` goes
        on from bit for bit: ``position`` X(n) and ``step`` S = X(n) − X(n−1) (N, D) m (NaN
        where a mass does not exist), ``list`` the positions the neighbour list was built at
        (N, D) m (NaN: none built), ``exchange`` (exchanges, D) N s, ``work_in`` and
        ``energy_out`` (J), ``energy_bound`` and ``most_supplied`` (J) of the blow-up watch."""
        built = self._X_built if self._list_valid else np.full_like(self._X, np.nan)
        return {"position": np.where(self._active[:, None], self._X, np.nan),
                "step": np.where(self._active[:, None], self._S, np.nan), "list": built.copy(),
                "exchange": self.exchange.copy(), "work_in": self.work_in,
                "energy_out": self.energy_out,
                "energy_bound": np.nan if self._energy_bound is None else self._energy_bound,
                "most_supplied": self._most_supplied}

    @classmethod
    def continued(cls, result: xr.Dataset, threads: int | None = None) -> Simulation:
        """A simulation at the last step of ``result`` (a complete run of mifluid; its
        restart state, :meth:`restart_state`), which goes on exactly as the run would have:
        the same numbers, bit for bit, and frames on the same schedule. Refused for scenes
        with sources (their random draws are not stored) and the verlet integrator (its last
        accelerations are not)."""
        from ..io import trajectory
        if trajectory.status(result) != "complete" or "restart_position_x" not in result:
            raise UsageError("only a complete result of mifluid run (this version) can be "
                             f"continued; this one is {trajectory.status(result)!r}")
        scene = load_scene(trajectory.scene(result))
        if scene["sources"] or scene["integrator"] == "verlet":
            raise UsageError("a run with sources or the verlet integrator cannot be continued "
                             "exactly (their random draws or last accelerations are not stored)")
        sim = cls(scene, threads=threads, check_stability=False)
        axes = "xyz"[:sim.dim]
        X = np.stack([result[f"restart_position_{a}"].values for a in axes], axis=1)
        sim._active = np.all(np.isfinite(X), axis=1)
        sim._motion = np.where(sim._active, sim.system.motion, DORMANT).astype(np.int8)
        sim._X[sim._active] = X[sim._active]
        sim._S[:] = np.nan_to_num(np.stack([result[f"restart_step_{a}"].values for a in axes], 1))
        built = np.stack([result[f"restart_list_{a}"].values for a in axes], axis=1)
        if np.all(np.isfinite(built[sim._active])):
            sim._build_list(np.where(np.isfinite(built), built, sim._X))
        sim.rebuilds = int(result.attrs["neighbour_list_rebuilds"])
        sim.step_index = sim._run_end = int(result.attrs["steps"])
        sim.work_in = float(result.attrs["restart_work_in"])
        sim.energy_out = float(result.attrs["restart_energy_out"])
        sim.exchange[:] = np.stack([result[f"restart_exchange_{a}"].values for a in axes], 1)
        sim.time_created[:] = result["time_created"].values
        sim.time_removed[:] = result["time_removed"].values
        bound = float(result.attrs["restart_energy_bound"])
        sim._energy_bound = None if np.isnan(bound) else bound
        sim._most_supplied = float(result.attrs["restart_most_supplied"])
        sim._forces_valid = False
        return sim

    def run(self, duration: float | None = None, output_interval: float | None = None,
            progress: bool | None = None, writer: FrameWriter | None = None,
            callback: Callable[[Simulation], object] | None = None,
            callback_every: int | None = None, final_frame: bool = False) -> xr.Dataset | None:
        """Simulate ``duration`` s (default: the scene's), recording a frame at every step that
        is a multiple of the ``output_interval`` in whole steps (default: the scene's;
        :func:`~mifluid.scene.format.frame_steps`), steps counted from the scene's start: the
        frames are evenly spaced, and a continued run keeps the uninterrupted run's schedule.
        The last step is recorded as well where it falls between frames only if
        ``final_frame`` is asked, or if the run would record no frame at all; the result's
        restart state is the last step's either way (:meth:`continued`).

        Returns the recorded frames as an xarray Dataset (:meth:`to_dataset`), a complete
        result (``run_status``) that ``write_netcdf``, the command line and :meth:`continued`
        take as they take a file of ``mifluid run``, or, with a
        ``writer`` (:class:`~mifluid.io.trajectory.FrameWriter`), hands each frame to it as it
        is recorded, keeps only the last in memory and returns None; a writer not used as a
        context manager is then finished (its file complete, "complete").
        ``progress``: show a progress bar (default: when stderr is a terminal).
        ``callback(sim)`` is called at every step that is a multiple of ``callback_every``
        (default: at every frame), e.g. to plot a notebook's figure as the run goes.
        """
        duration = self.scene["duration"] if duration is None else duration
        interval = self.scene["output_interval"] if output_interval is None else output_interval
        every = self.frame_every = frame_steps(interval, self.T)
        call_every = every if callback_every is None else max(1, int(callback_every))
        end = self.step_index + int(round(duration / self.T))
        if self.step_index != self._run_end:
            self.outside_scene.append(f"{self.step_index - self._run_end} steps by step() "
                                      f"before run() at step {self.step_index}")
        self.writer = writer
        recorded = False                     # by this run
        if self.step_index % every == 0 and (not self.frames or
                                             self.frames[-1]["time"] != self.time):
            self.record()
            recorded = True
        show = sys.stderr.isatty() if progress is None else progress
        with tqdm(total=end - self.step_index, disable=not show, unit="step",
                  desc=self.scene["name"], file=sys.stderr) as bar:
            while self.step_index < end:
                chunk = min(every - self.step_index % every, end - self.step_index)
                if callback is not None:
                    chunk = min(chunk, call_every - self.step_index % call_every)
                self.step(chunk)
                bar.update(chunk)
                if self.step_index % every == 0 or (self.step_index == end and
                                                    (final_frame or not recorded)):
                    self.record()
                    recorded = True
                if callback is not None and self.step_index % call_every == 0:
                    callback(self)
        self._run_end = self.step_index
        if writer is not None and not writer.entered:
            writer.finish(self, "complete", writer.path)
        return mark(self.to_dataset(), "complete") if writer is None else None

    def to_dataset(self) -> xr.Dataset:
        """The recorded frames as a CF trajectory Dataset."""
        return to_dataset(self)


def _settled_state(scene, threads):
    """{group: (positions (M, D) m, velocities (M, D) m/s)} of a scene's placed groups after
    its ``settle`` at rest (:mod:`.settle`); None where it has none."""
    if not scene["settle"]:
        return None
    settling = Simulation(load_scene(settling_scene(scene)), threads=threads)
    settling.run(progress=False)
    system = settling.system
    return {name: (settling.positions[system.group == g], settling.velocities[system.group == g])
            for g, name in enumerate(system.group_names)}


def _stable_limit(scene):
    """The largest stable step (s) of a scene's initial configuration, per pair of groups
    and for the contacts each mass has at once (CORDIS theory); inf where nothing limits it."""
    trial = Simulation(with_step(scene, scene["output_interval"]), check_stability=False)
    return trial.stability().stable_limit


def _probe(scene, step, duration, interval):
    """The :func:`~mifluid.engine.timestep.observables` of ``duration`` s of the scene at the
    time step ``step``, a frame every ``interval`` s; None if it blew up."""
    sim = Simulation(with_step(scene, step), check_stability=False)
    try:
        return observables(sim.run(duration=duration, output_interval=interval, progress=False),
                           sim.system)
    except BlowUp:
        return None


def _forcing_arrays(forcing, time_step, n):
    """The kernels' :class:`~mifluid.engine.kernels.Forcing` of a system's held velocities
    (``n`` masses)."""
    if len(forcing) > 64:
        raise UsageError(f"forcing: {len(forcing)} entries; at most 64 (one bit of a mass's "
                         "word each)")
    forced = np.zeros(n, np.uint64)
    for f, held in enumerate(forcing):
        forced[held.members] |= np.uint64(1) << np.uint64(f)
    dim = len(forcing[0].lower) if forcing else 1
    return kernels.Forcing(forced, np.array([held.axis for held in forcing], np.int64),
                           np.array([held.velocity * time_step for held in forcing], float),
                           np.array([held.lower for held in forcing], float).reshape(-1, dim),
                           np.array([held.upper for held in forcing], float).reshape(-1, dim),
                           np.array([np.exp(-time_step / held.refresh_time) if held.refresh_time
                                     else 1.0 for held in forcing], float),
                           np.array([held.refresh_kT for held in forcing], float))


def _wrap_path(path, box):
    shape = path.shape
    return np.ascontiguousarray(wrap_positions(path.reshape(-1, shape[-1]), box).reshape(shape))

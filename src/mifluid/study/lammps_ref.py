"""The same model in LAMMPS, as an independent reference (tests and benchmark).

The thresholded elastic + thresholded viscous pair is exactly zero-temperature
DPD (docs/model.md): ``pair_style hybrid/overlay dpd 0 de0 SEED dpd/ext/tstat 0 0
dv0 SEED`` with ``pair_coeff * * dpd (k de0) 0 de0`` and ``pair_coeff * *
dpd/ext/tstat z 0 0 0 dv0`` under ``fix nve``. ``exact_fast=True`` replaces the
``dpd`` part by ``harmonic/cut`` with coefficient k/2 (E = (k/2)(de0 − r)²),
which draws no random numbers. Needs the PyPI wheels ``lammps`` and ``mpich``.
"""

import ctypes
import pathlib
import sys

import numpy as np


def _load_lammps():
    """Import the lammps module, preloading the MPI library of the ``mpich`` wheel."""
    for folder in (pathlib.Path(sys.prefix) / "lib", pathlib.Path(sys.base_prefix) / "lib"):
        library = folder / "libmpi.so.12"
        if library.exists():
            ctypes.CDLL(str(library), mode=ctypes.RTLD_GLOBAL)
            break
    import lammps
    return lammps


def available():
    """Whether the LAMMPS Python module can be loaded here."""
    try:
        _load_lammps()
        return True
    except (ImportError, OSError):
        return False


class LammpsDPD:
    """N masses in a periodic 2D or 3D box, in LAMMPS (SI units).

    ``types`` (N,) numbers the masses' groups from 1 (default: all 1);
    ``masses`` maps a type to its mass (kg); ``pairs`` maps a pair of types
    ``(a, b)`` with a ≤ b to its parameters as in the scene: ``k`` (N/m),
    ``de0`` (m), ``z`` (N·s/m), ``dv0`` (m), a missing part being 0.
    """

    def __init__(self, positions, velocities, lower, upper, masses, pairs, time_step, types=None,
                 threads=1, exact_fast=False, skin=None):
        lammps = _load_lammps()
        positions = np.asarray(positions, float)
        n, dim = positions.shape
        types = np.ones(n, int) if types is None else np.asarray(types, int)
        ntypes = int(types.max())
        args = ["-log", "none", "-screen", "none", "-nocite"]
        if threads > 1:
            args += ["-sf", "omp", "-pk", "omp", str(threads)]
        self.lmp = lmp = lammps.lammps(cmdargs=args)
        self.n, self.dim = n, dim
        cutoff = max(max(q.get("de0", 0.0), q.get("dv0", 0.0)) for q in pairs.values())
        skin = 0.25 * cutoff if skin is None else skin
        lo = [float(v) for v in lower] + [-0.5] * (3 - dim)
        hi = [float(v) for v in upper] + [0.5] * (3 - dim)
        commands = [
            "units si", f"dimension {dim}", "atom_style atomic", "atom_modify map array sort 0 0.0",
            "boundary p p p", "comm_modify vel yes", "newton on",
            f"region box block {lo[0]!r} {hi[0]!r} {lo[1]!r} {hi[1]!r} {lo[2]!r} {hi[2]!r}",
            f"create_box {ntypes} box",
        ]
        commands += [f"mass {t} {float(m)!r}" for t, m in masses.items()]
        elastic = "harmonic/cut" if exact_fast else f"dpd 0.0 {cutoff!r} 12345"
        commands.append(f"pair_style hybrid/overlay {elastic} dpd/ext/tstat 0.0 0.0 {cutoff!r} 12345")
        for (a, b), q in sorted(pairs.items()):
            k, de0 = q.get("k", 0.0), q.get("de0", 0.0) or cutoff   # absent part: zero force
            z, dv0 = q.get("z", 0.0), q.get("dv0", 0.0) or cutoff
            if exact_fast:
                commands.append(f"pair_coeff {a} {b} harmonic/cut {0.5 * k!r} {de0!r}")
            else:
                commands.append(f"pair_coeff {a} {b} dpd {k * de0!r} 0.0 {de0!r}")
            commands.append(f"pair_coeff {a} {b} dpd/ext/tstat {z!r} 0.0 0.0 0.0 {dv0!r}")
        commands += [f"neighbor {skin!r} bin", "neigh_modify every 1 delay 0 check yes",
                     f"timestep {time_step!r}", "fix integrate all nve"]
        if dim == 2:
            commands.append("fix flat all enforce2d")
        lmp.commands_list(commands)
        x3 = np.zeros((n, 3))
        x3[:, :dim] = positions
        v3 = np.zeros((n, 3))
        v3[:, :dim] = velocities
        lmp.create_atoms(n, list(range(1, n + 1)), types.tolist(), x3.ravel().tolist(),
                         v3.ravel().tolist())
        lmp.command("run 0 post no")

    def _gather(self, name):
        data = self.lmp.gather_atoms(name, 1, 3)
        return np.ctypeslib.as_array(data).reshape(self.n, 3)[:, :self.dim].copy()

    def _scatter(self, name, values):
        full = np.zeros((self.n, 3))
        full[:, :self.dim] = values
        array = (ctypes.c_double * (3 * self.n))(*full.ravel())
        self.lmp.scatter_atoms(name, 1, 3, array)

    @property
    def positions(self):
        return self._gather("x")

    @property
    def velocities(self):
        return self._gather("v")

    def forces(self):
        """Forces (N, D) N at the current positions and velocities."""
        self.lmp.command("run 0 post no")
        return self._gather("f")

    def set_state(self, positions, velocities):
        self._scatter("x", positions)
        self._scatter("v", velocities)

    def run(self, steps):
        """Advance ``steps`` steps continuing the previous run.

        ``pre no`` keeps the forces of the last step: a fresh setup would
        recompute them with the full-step velocity v(n) instead of the
        half-step v(n − 1/2) = (x(n) − x(n−1)) / T that ``fix nve`` uses
        inside a run (and that the CORDIS-ANIMA scheme uses).
        """
        self.lmp.command(f"run {int(steps)} pre no post no")

    def close(self):
        self.lmp.close()


class LammpsScene:
    """A scene in LAMMPS as ``mifluid lammps`` writes it (:mod:`mifluid.study.lammps_deck`: its
    forcing by the nearest equivalents), in this process, on ``threads`` OpenMP threads, for
    timing its steps beside mifluid's."""

    def __init__(self, scene, threads=1):
        import tempfile

        from ..engine.simulation import Simulation
        from .lammps_deck import data_file, setup_lines, start_lines
        lammps = _load_lammps()
        sim = Simulation(scene, threads=1, check_stability=False)
        self.n = sim.n
        self._folder = tempfile.TemporaryDirectory(prefix="mifluid-lammps-")
        data = pathlib.Path(self._folder.name) / "scene.data"
        data.write_text(data_file(sim))
        args = ["-log", "none", "-screen", "none", "-nocite"]
        if threads > 1:
            args += ["-sf", "omp", "-pk", "omp", str(threads)]
        self.lmp = lammps.lammps(cmdargs=args)
        self.lmp.commands_list([line for line in setup_lines(sim, data) + start_lines(sim)
                                if not line.startswith("#")])

    def run(self, steps):
        """Advance ``steps`` steps, continuing (``pre no``: see :meth:`LammpsDPD.run`)."""
        self.lmp.command(f"run {int(steps)} pre no post no")

    def close(self):
        self.lmp.close()
        self._folder.cleanup()

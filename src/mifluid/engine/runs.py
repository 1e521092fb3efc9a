"""One run protocol: a scene simulated to a result file, used by ``mifluid run`` and the workflow.

A complete run writes OUT (``run_status = complete``). A physics failure is a result too:

- a blow-up stops the run with the step and the masses; the frames before it are written,
  marked ``run_status = FAILED: …``, to ``OUT.failed.nc`` (``keep_failures=False``, the command
  line: OUT itself is never written) or to OUT (``keep_failures=True``, the workflow, whose
  tables then show a failed row);
- a scene whose time step cannot be stable raises :class:`UnstableScene`, or with
  ``keep_failures`` gives OUT without frames, marked ``REFUSED: …``.
"""

import sys
import time
from dataclasses import dataclass

from ..errors import OutputError
from ..io import trajectory
from ..io.atomic import check_output, drop_stdout, write_netcdf
from .simulation import BlowUp, Simulation, UnstableScene


@dataclass
class RunOutcome:
    """What a run left: ``status`` (``complete``, ``FAILED: …``, ``REFUSED: …``), the file
    written, the simulation (None if refused), the wall time (s), the blow-up, if any, why
    its frames could not be written (``lost``) and how many frames were recorded."""
    status: str
    path: object
    simulation: Simulation = None
    seconds: float = 0.0
    error: Exception = None
    lost: str = ""
    frames: int = 0


class Thermo:
    """A LAMMPS-like thermo line each time it is called (a run's callback), to ``out``
    (default stdout): the step, the time (s), the kinetic, potential and total energy and the
    work put in (J), the particle-steps per second since the line before, the neighbour list
    builds so far and the mean steps between builds since the line before. If its reader goes
    (``mifluid run … --thermo 10 | head -2``), the lines stop, stderr says so once, and the
    run goes on to its result."""

    COLUMNS = ("step", "time_s", "kinetic_J", "potential_J", "total_J", "work_in_J",
               "particle_steps_per_s", "rebuilds", "steps_per_rebuild")

    def __init__(self, out=None):
        self.out = out
        self._last = None
        self._closed = False

    def _print(self, line):
        if self._closed:
            return
        try:
            print(line, file=self.out, flush=True)
        except BrokenPipeError:
            self._closed = True
            if self.out is None:               # stdout: later prints (and the exit) go nowhere
                drop_stdout()
            print("mifluid: the thermo lines' reader has gone (a closed pipe); the run goes "
                  "on without them", file=sys.stderr, flush=True)

    def header(self):
        self._print(" ".join(f"{name:>14}" for name in self.COLUMNS))

    def __call__(self, sim):
        now = time.perf_counter()
        step = sim.step_index
        kinetic, potential = sim.kinetic_energy(), sim.potential_energy()   # (may build a list)
        rate = every = float("nan")
        if self._last is not None:
            steps, builds = step - self._last[0], sim.rebuilds - self._last[2]
            rate = sim.n * steps / (now - self._last[1]) if now > self._last[1] else rate
            every = steps / builds if builds else float("inf")
        self._last = (step, now, sim.rebuilds)
        values = (kinetic, potential, kinetic + potential, sim.work_in, rate)
        self._print(f"{step:>14d} {sim.time:>14.6g} " + " ".join(f"{v:>14.6g}" for v in values)
                    + f" {sim.rebuilds:>14d} {every:>14.4g}")


def run_to_file(scene, output, threads=None, check_stability=True, progress=None,
                keep_failures=False, thermo=None, final_frame=False):
    """Simulate ``scene`` (a validated :class:`~mifluid.scene.Scene`) and write the result to
    ``output`` atomically; see the module docstring for failures. Returns a :class:`RunOutcome`.
    An output that cannot be written is refused before the run (:func:`check_output`).
    ``thermo``: print a :class:`Thermo` line every that many steps (the numbers of the run do
    not change: a callback between steps); ``final_frame``: see :meth:`Simulation.run`."""
    check_output(output)
    try:
        sim = Simulation(scene, threads=threads, check_stability=check_stability)
    except UnstableScene as error:
        if not keep_failures:
            raise
        status = f"REFUSED: {error}"
        return RunOutcome(status, write_netcdf(trajectory.without_frames(scene, status), output),
                          error=error)
    started = time.perf_counter()
    with trajectory.FrameWriter(output) as writer:       # frames go to disk as they come
        try:
            line = Thermo() if thermo else None
            if line is not None:
                line.header()
                line(sim)
            sim.run(progress=progress, writer=writer, callback=line, callback_every=thermo,
                    final_frame=final_frame)
            return RunOutcome("complete", writer.finish(sim, "complete", output), sim,
                              time.perf_counter() - started, frames=writer.frames)
        except BlowUp as error:
            status = f"FAILED: {error}"
            failed = output if keep_failures else output.with_suffix(".failed.nc")
            written, lost = None, ""
            try:
                if writer.frames:
                    written = writer.finish(sim, status, failed)
                elif keep_failures:
                    written = write_netcdf(trajectory.without_frames(scene, status), failed)
            except (OSError, RuntimeError, OutputError) as unwritten:  # the blow-up stays the error
                lost = str(unwritten)
            return RunOutcome(status, written, sim, time.perf_counter() - started, error, lost,
                              writer.frames)


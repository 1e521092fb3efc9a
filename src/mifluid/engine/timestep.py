"""``time_step: auto``: the largest step whose measured error is within the scene's budget.

The candidates start at ``SHARE`` of the largest stable step of the initial configuration
(the CORDIS theory of :mod:`.stability`: per pair and for the contacts one mass has at
once) and are halved until one passes. A candidate T passes when a probe of the scene's
first ``time_step_probe`` seconds at T and the same probe at T/4 agree on every observable
within ``time_step_error`` (relative; default 2 %):

- the time mean of the kinetic energy of all masses (J),
- the time mean of the elastic and gravitational energy (J),
- the time mean of the granular temperature of each free group, ⟨|v − v̄|²⟩ about the
  group's mean velocity v̄ (m²/s²),
- the time mean of the magnitude of the force on each held group (N),
- where something puts energy in (driven masses, held flows, sources), the mean power it puts
  in over the probe, Δ work_in / Δt (W): in a held flow, the power the fluid dissipates, so a
  probe of the flow's own viscosity (a thermostat whose viscosity moves with the step moves
  it, where the energies alone may not).

The step is rounded down to a whole fraction of the output interval, so frames stay evenly
spaced. What was measured is kept (:class:`StepChoice`) and stated in the result.
"""

from dataclasses import dataclass

import numpy as np

from ..constants import FREE
from ..errors import MifluidError

# The first candidate's share of the largest stable step of the initial configuration: the
# contacts a mass has grow as a flow compresses the medium.
SHARE = 0.8
# Candidates tried, each half the one before, before the scene is refused.
MOST_CANDIDATES = 8
# The reference step of a candidate T.
REFERENCE = 4
# Frames recorded in a probe (the time means are over them).
PROBE_FRAMES = 20


class NoStepWithinBudget(MifluidError, ValueError):
    """No candidate time step met the error budget; the message gives each one's error."""


@dataclass
class StepChoice:
    """The step ``time_step: auto`` chose (s), its measured ``error`` against the run at T/4
    (the largest relative difference, and per observable in ``errors``), the ``budget``, the
    ``stable_limit`` (s) and the ``probe`` duration (s)."""
    time_step: float
    error: float
    errors: dict
    budget: float
    stable_limit: float
    probe: float

    def attributes(self):
        """The choice as result-file attributes."""
        return {"time_step_choice": "auto", "time_step_error_budget": self.budget,
                "time_step_error_measured": self.error,
                "time_step_error_reference": f"the same probe at T/{REFERENCE}",
                "time_step_probe_duration": self.probe,
                "time_step_stable_limit": self.stable_limit,
                "time_step_observable_errors": "; ".join(f"{name}: {value:.3g}"
                                                         for name, value in self.errors.items())}


def observables(ds, system):
    """The time means a step must keep (see the module), by name, from a probe's frames."""
    values = {"kinetic energy": float(ds["kinetic_energy"].mean()),
              "potential energy": float(ds["potential_energy"].mean())}
    axes = [a for a in "xyz"[:system.dimension]]
    velocity = np.stack([ds[f"v{a}"].values for a in axes], axis=-1)      # (N, time, D)
    for g, name in enumerate(system.group_names):
        members = (system.group == g)
        if np.all(system.motion[members] == FREE):
            v = velocity[members]
            mean = np.nanmean(v, axis=0, keepdims=True)
            values[f"granular temperature of {name}"] = float(
                np.nanmean(np.nansum((v - mean) ** 2, axis=-1)))
        else:
            force = np.stack([ds[f"group_force_{a}"].values[g] for a in axes], axis=-1)
            values[f"force on {name}"] = float(np.mean(np.sqrt(np.sum(force ** 2, axis=-1))))
    work, times = ds["work_in"].values, ds["time"].values
    if len(times) > 1 and np.any(work != 0):
        values["power put in"] = float((work[-1] - work[0]) / (times[-1] - times[0]))
    return values


def relative_errors(trial, reference):
    """|trial − reference| / |reference| per observable (0 where both are 0)."""
    errors = {}
    for name, expected in reference.items():
        difference = abs(trial[name] - expected)
        errors[name] = 0.0 if difference == 0 else (
            difference / abs(expected) if expected != 0 else float("inf"))
    return errors


def choose_time_step(scene, stable_limit, probe):
    """The :class:`StepChoice` of a scene whose ``time_step`` is ``auto``, given the largest
    stable step of its initial configuration (s; inf: none) and ``probe(step, duration,
    interval)``, the :func:`observables` of a run of the scene at that step (None if it blew
    up); raises :class:`NoStepWithinBudget` when no candidate meets the budget."""
    budget, duration = scene["time_step_error"], min(scene["time_step_probe"], scene["duration"])
    interval = scene["output_interval"]
    limit = stable_limit if np.isfinite(stable_limit) else min(interval, duration / PROBE_FRAMES)
    runs = {}

    def measured(step):
        if step not in runs:
            runs[step] = probe(step, duration, duration / PROBE_FRAMES)
        return runs[step]

    tried = []
    step = _whole_fraction(SHARE * limit, interval)
    for _ in range(MOST_CANDIDATES):
        reference = measured(_whole_fraction(step / REFERENCE, interval))
        found = measured(step)
        if reference is None:
            raise NoStepWithinBudget(f"time_step: auto: the reference run at {step / REFERENCE:.4g}"
                                     " s blew up: the scene is unstable at any step tried")
        if found is not None:
            errors = relative_errors(found, reference)
            error = max(errors.values(), default=0.0)
            if error <= budget:
                return StepChoice(step, error, errors, budget, limit, duration)
            tried.append(f"{step:.4g} s: {error:.3g}")
        else:
            tried.append(f"{step:.4g} s: blew up")
        step = _whole_fraction(step / 2, interval)
    raise NoStepWithinBudget(f"time_step: auto: no step within the error budget {budget:g} "
                             f"(stable limit {limit:.4g} s; tried {', '.join(tried)})")


def _whole_fraction(step, interval):
    """The largest interval / n (n whole) that is at most ``step`` (s)."""
    return interval / max(1, int(np.ceil(interval / step - 1e-9)))


def with_step(scene, step):
    """The scene with the numeric time step ``step`` (s)."""
    return type(scene)({**scene, "time_step": float(step)})

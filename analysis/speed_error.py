"""Speed against error, stability on hard cases, cost against size: results/speed_error/.

  collision.csv  restitution of a two-body collision against the analytic value, per scheme and T
  shear.csv      the paper fluid's shear-wave viscosity against a converged reference
  stability.csv  one oscillator's stability over (K', Z') per scheme, beside the theory
  crowd.csv      the largest stable viscous Z' per contact among n neighbours, beside 4 / n
  hard.csv       the hard cases: ran stably, refused, or stopped with the engine's message;
                 whether a stored frame holds a non-finite value where a mass exists
  scaling.csv    time per step and bytes per mass against N, 2D and 3D, beside n(n-1)/2 pairs
  needs.csv      what an unused interaction kind (an empty list) or a denser output costs
  scenes.csv     per scene, the largest stable step (theory) and a run at 0.9 of it
  medium.csv     E3's fluid at T from T/4 of the paper's up to the stable limit: shear-wave
                 viscosity, sound speed and the granular temperature of E3_driven's own flow,
                 each against the run at a quarter of the paper's step (figure medium.png)
  street.csv     a Kármán wake (E3_street at Re 79) at steps from near its stable limit down:
                 the shedding's Strouhal number, C_d and the medium's granular temperature,
                 each against the smallest step (figure street.png; full profile only: four
                 runs of 28,500 masses for 850 s, 60 min on two threads here)
  summary.md     the Pareto fronts and the conclusions; figures error_cost.png, stability.png,
                 scaling.png

The workflow runs it as three jobs (--part): the accuracy studies on one thread beside the
simulations, the timings alone on the machine, then the summary (tables with their cost,
figures); the first two leave their tables in parts/. The full profile adds a fourth, the
wake (--part street, on every core).

Cost of a choice (scheme, T): seconds of wall time per simulated second for the paper fluid at
N = 20,000 on this machine, (time per step of the scheme, measured here) / T.
"""

import argparse
import json
import pathlib
import sys
import time

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.ticker import NullFormatter  # noqa: E402
import numba  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402

from mifluid.apps import workflow  # noqa: E402
from mifluid.engine.kernels import SCHEMES  # noqa: E402
from mifluid.engine.simulation import BlowUp, Simulation  # noqa: E402
from mifluid.io.atomic import write_atomically, write_text  # noqa: E402
from mifluid.scene import load_scene  # noqa: E402
from mifluid.study import accuracy  # noqa: E402
from mifluid.study.bench import benchmark_scene, timed  # noqa: E402

T_PAPER = 1 / 1050
PROFILES = {
    "quick": {"collision_steps": [3e-4, 1e-3, 3e-3, 1e-2, 2e-2, 4e-2, 6e-2],
              "shear_factors": [0.25, 0.5, 1, 2, 4], "grid": 9, "crowds": [3, 4, 6, 8, 12],
              "sizes_2d": [100, 1000, 10_000, 100_000, 1_000_000],
              "sizes_3d": [100, 1000, 10_000, 100_000], "seconds": 0.5,
              "medium_factors": [0.25, 1, 2, 2.1, 4, 8], "medium_particles": 400,
              "medium_flow": 3.0, "street_steps": []},
    "full": {"collision_steps": list(np.geomspace(5e-5, 6.5e-2, 16)),
             "shear_factors": [0.125, 0.25, 0.5, 1, 2, 4, 8], "grid": 24,
             "crowds": [3, 4, 5, 6, 8, 10, 12, 16], "sizes_2d": [100, 1000, 10_000, 100_000,
                                                                 1_000_000],
             "sizes_3d": [100, 1000, 10_000, 100_000, 1_000_000], "seconds": 2.0,
             "medium_factors": [0.25, 1, 1.5, 2, 2.1, 3, 4, 6, 8], "medium_particles": 1500,
             "medium_flow": 10.0, "street_steps": [1 / 25, 1 / 50, 1 / 100, 1 / 200]},
}


def paper_fluid_rate(change=lambda scene: scene, n=20_000, seconds=0.5):
    """Steps per second of the benchmark's paper fluid at N masses (``change``: a function
    of its scene dict), and the Simulation."""
    scene, velocities = benchmark_scene(n)
    sim = Simulation.from_dict(change(scene), check_stability=False)
    sim.set_velocities(velocities)
    return timed(sim.step, seconds, 10), sim


def step_seconds(scheme, seconds=0.5):
    """Wall time (s) per step of ``scheme`` for the paper fluid at N = 20,000."""
    return 1.0 / paper_fluid_rate(lambda scene: {**scene, "integrator": scheme},
                                  seconds=seconds)[0]


def pareto(frame, cost="cost", error="error"):
    """Mark the rows no other row beats on both cost and error (finite errors only)."""
    front = np.zeros(len(frame), bool)
    finite = frame[np.isfinite(frame[error])]
    for index, row in finite.iterrows():
        beaten = ((finite[cost] <= row[cost]) & (finite[error] <= row[error]) &
                  ((finite[cost] < row[cost]) | (finite[error] < row[error]))).any()
        front[frame.index.get_loc(index)] = not beaten
    return front


def with_cost(frame, per_step):
    """``frame`` (rows of a scheme and a time step) with its cost (wall s per simulated s:
    the scheme's time per step / T) and its Pareto front."""
    frame = frame.assign(cost=[per_step[scheme] / T
                               for scheme, T in zip(frame.scheme, frame.time_step)])
    frame["pareto"] = pareto(frame)
    return frame


def collisions(steps):
    exact = accuracy.restitution()
    rows = []
    for scheme in SCHEMES:
        for T in steps:
            try:
                e = accuracy.collision(scheme, T)
            except BlowUp:
                e = np.nan
            rows.append({"scheme": scheme, "time_step": T, "restitution": e, "exact": exact,
                         "error": abs(e - exact) / exact if np.isfinite(e) else np.inf})
    return pd.DataFrame(rows)


def shears(factors):
    rows = []
    for scheme in SCHEMES:
        for factor in factors:
            T = factor * T_PAPER
            try:
                nu = accuracy.shear_viscosity("config/scenes/example.yaml", "upper", scheme, T)
            except BlowUp:
                nu = np.nan
            rows.append({"scheme": scheme, "time_step": T, "viscosity": nu})
    frame = pd.DataFrame(rows)
    chosen = frame[frame.scheme == "cordis"].time_step.idxmin()     # the reference run itself
    reference = frame.viscosity[chosen]
    frame["reference"] = reference
    frame["error"] = np.where(np.isfinite(frame.viscosity),
                              np.abs(frame.viscosity - reference) / reference, np.inf)
    frame.loc[chosen, "error"] = np.nan          # not a measurement of its own error
    return frame


def stability_map(grid):
    rows = []
    for scheme in SCHEMES:
        for k_prime in np.linspace(0.0, 4.4, grid):
            for z_prime in np.linspace(0.0, 2.4, grid):
                rows.append({"scheme": scheme, "K_prime": k_prime, "Z_prime": z_prime,
                             "stable": accuracy.oscillator_stable(scheme, k_prime, z_prime),
                             "theory_cordis": bool(z_prime < 2 and k_prime + 2 * z_prime < 4)})
    return pd.DataFrame(rows)


def crowds(counts):
    return pd.DataFrame([{"scheme": scheme, "contacts": n,
                          "largest_stable_Z_prime": accuracy.crowd_limit(scheme, n),
                          "theory_cordis": 4.0 / n}
                         for scheme in SCHEMES for n in counts])


def hard():
    rows = []
    for name, scene, overrides in accuracy.hard_cases():
        for scheme in SCHEMES:
            if scheme == "verlet" and "sources" in scene:
                continue
            status, message, ds = accuracy.run_case({**scene, "integrator": scheme}, overrides)
            garbage = False
            if ds is not None:
                exists = np.isfinite(ds.time_created.values)[:, None] & (
                    ds.time_created.values[:, None] <= ds.time.values[None, :] + 1e-12) & ~(
                    ds.time_removed.values[:, None] <= ds.time.values[None, :])
                garbage = bool(np.any(~np.isfinite(ds.x.values[exists])))
            rows.append({"case": name, "scheme": scheme, "outcome": status,
                         "message": message[:200], "non_finite_stored": garbage})
    return pd.DataFrame(rows)


def needs(seconds):
    """What an unused interaction kind costs: force evaluations per second on one state of the
    paper fluid (N = 20,000) with both its parts, with its elastic part only (a scene without
    viscosity: an empty viscous list, whose loop is skipped) and with a viscous part of z = 0
    (its pairs listed and evaluated for nothing); and what denser output frames cost."""
    def elastic_only(scene):
        fluid = scene["interactions"]["fluid"]
        return {**scene, "interactions": {"fluid": {"type": "buffer", "between": fluid["between"],
                                                    "k": fluid["k"], "de0": fluid["de0"]}}}
    _, full = paper_fluid_rate(seconds=0.1)
    _, elastic = paper_fluid_rate(elastic_only, seconds=0.1)
    cases = {"the scene's parts (elastic and viscous)": (full, full._pairs),
             "elastic part only (a scene without viscosity)": (elastic, elastic._pairs),
             "elastic part, and a viscous part with z = 0": (full, full._pairs._replace(
                 z=0.0 * full._pairs.z))}
    rows = []
    for name, (sim, pairs) in cases.items():
        sim._forces_at_state()
        arguments = (sim._X, sim._S, sim._F, pairs, sim._box, sim._lists, sim._links,
                     1.0 / sim.T, 0, sim._scheme_code)
        rate = timed(lambda batch: [sim._forces_kernel(*arguments) for _ in range(batch)],
                     seconds, 5)
        rows.append({"case": name, "force_evaluations_per_s": rate, "frames": None})
    for interval in (1, 21, 210):               # every step, 50 Hz, 5 Hz
        scene, velocities = benchmark_scene(5000)
        scene.update(duration=210 * T_PAPER, output_interval=interval * T_PAPER)
        run = Simulation.from_dict(scene, check_stability=False)
        start = time.perf_counter()
        ds = run.run(progress=False)
        rows.append({"case": f"N = 5,000, 210 steps, a frame every {interval} steps",
                     "force_evaluations_per_s": 210 / (time.perf_counter() - start),
                     "frames": ds.sizes["time"]})
    return pd.DataFrame(rows)


def scene_steps(folder="config/scenes", share=0.9, seconds_simulated=0.5):
    """Per scene: its T, the largest stable T of its initial configuration (theory, cordis),
    and whether 0.5 s at ``share`` of that step runs (cordis)."""
    rows = []
    for path in sorted(pathlib.Path(folder).glob("*.yaml")):
        sim = Simulation(load_scene(path), check_stability=False)
        limit = sim.stability().stable_limit
        step = share * limit
        status = "not tried (no limit)"
        if np.isfinite(step):
            status, message, _ = accuracy.run_case(path, [f"time_step={step!r}",
                                                          f"duration={seconds_simulated}",
                                                          f"output_interval={seconds_simulated}"],
                                                   check_stability=False)
        rows.append({"scene": path.stem, "time_step": sim.T, "largest_stable_step": limit,
                     "safety_factor": limit / sim.T, "tried_step": step, "outcome": status})
    return pd.DataFrame(rows)


MEDIUM_SCENE, MEDIUM_GROUP = "config/scenes/e3_driven.yaml", "fluid"
MEDIUM_OBSERVABLES = {"viscosity": "shear-wave ν", "sound_speed": "sound speed c",
                      "granular_temperature": "granular temperature of the flow"}


def against_smallest_step(steps, measure, observables, limit, budget):
    """Each observable of ``measure(T)`` (a dict) at every step T (s): a table of them, smallest
    step first, with their relative differences from the run at the smallest step (the
    reference) and whether every one is within ``budget``, beside the stable ``limit`` (s);
    a run that blows up has NaN observables."""
    rows = []
    for T in sorted(steps):
        try:
            values, outcome = measure(T), "ran"
        except BlowUp:
            values, outcome = {name: np.nan for name in observables}, "blew up"
        rows.append({"time_step": T, "factor_of_paper_step": T / T_PAPER,
                     "stable_limit": limit, "outcome": outcome, **values})
    frame = pd.DataFrame(rows)
    reference = frame.iloc[0]
    for name in observables:
        frame[f"{name}_error"] = (frame[name] - reference[name]).abs() / abs(reference[name])
    frame.loc[0, [f"{name}_error" for name in observables]] = np.nan   # the reference
    frame["within_budget"] = (frame[[f"{n}_error" for n in observables]].max(axis=1)
                              <= budget)
    frame.loc[0, "within_budget"] = True
    frame["budget"] = budget
    return frame


def medium(factors, particles, flow_duration, budget=0.02):
    """E3's fluid at T = factor × the paper's step, for the factors below the stable limit of
    E3_driven's initial configuration (cordis theory) and one at 0.9 of it: each observable
    and its relative difference from the run at the smallest factor (the reference)."""
    sim = Simulation(load_scene(MEDIUM_SCENE), check_stability=False)
    limit = sim.stability().stable_limit
    steps = sorted({f * T_PAPER for f in factors if f * T_PAPER < 0.9 * limit} | {0.9 * limit})
    return against_smallest_step(
        steps, lambda T: accuracy.medium_at_step(MEDIUM_SCENE, MEDIUM_GROUP, T, flow_duration,
                                                 particles),
        MEDIUM_OBSERVABLES, limit, budget)


def medium_figure(out, frame):
    fig, ax = plt.subplots(figsize=(6, 3.8), constrained_layout=True)
    rows = frame.iloc[1:]
    for k, (name, label) in enumerate(MEDIUM_OBSERVABLES.items()):
        ax.loglog(rows.time_step, np.maximum(rows[f"{name}_error"], 1e-6), "o-",
                  color=f"C{k}", label=label)
    blown = frame[frame.outcome != "ran"]
    if len(blown):
        ax.plot(blown.time_step, np.full(len(blown), 0.5), "kx", label="blew up")
    ax.axhline(frame.budget.iloc[0], color="k", ls=":", lw=1,
               label=f"budget {frame.budget.iloc[0]:g}")
    ax.axvline(T_PAPER, color="0.5", ls="--", lw=1, label="paper's T = 1/1050 s")
    ax.axvline(frame.stable_limit.iloc[0], color="tab:red", lw=1, label="stable limit (theory)")
    ax.set(xlabel="time step T (s)", ylabel=f"relative error against T = "
           f"{frame.time_step.iloc[0]:.3g} s",
           title="E3's fluid: what the time step does to the medium")
    ax.legend(fontsize=7)
    write_atomically(out / "medium.png", lambda t: fig.savefig(t, dpi=150, format="png"))


# The wake: E3_street's scene (Re 79, Ma 0.41 at its own step, 1/100 s), the cylinder and fluid.
STREET_SCENE, STREET_OBSTACLE, STREET_GROUP = "config/scenes/e3_street.yaml", "obstacle", "fluid"
STREET_OBSERVABLES = {"strouhal": "St (probe)", "lift_strouhal": "St (lift)",
                      "drag_coefficient": "C_d", "granular_temperature": "granular temperature"}


def street(steps, budget=0.02):
    """E3_street's wake at each step (s; ``accuracy.wake_at_step``): its observables and their
    relative differences from the run at the smallest step (the reference), beside the
    scene's stable limit (cordis theory, its initial configuration)."""
    limit = Simulation(load_scene(STREET_SCENE), check_stability=False).stability().stable_limit
    return against_smallest_step(
        steps, lambda T: accuracy.wake_at_step(STREET_SCENE, T, STREET_OBSTACLE, STREET_GROUP),
        STREET_OBSERVABLES, limit, budget)


def street_figure(out, frame):
    """St (probe and lift, with the probe's standard error) and C_d against T."""
    fig, axes = plt.subplots(1, 2, figsize=(9, 3.6), constrained_layout=True)
    ran = frame[frame.outcome == "ran"]
    axes[0].errorbar(ran.time_step, ran.strouhal, yerr=ran.strouhal_stderr, fmt="o-",
                     label="St, wake probe 2 D behind")
    axes[0].plot(ran.time_step, ran.lift_strouhal, "s--", label="St, lift")
    axes[0].set(ylabel="Strouhal number f D / U")
    axes[1].plot(ran.time_step, ran.drag_coefficient, "o-", color="C2")
    axes[1].set(ylabel="drag coefficient C_d")
    for ax in axes:
        ax.set_xscale("log")
        ax.axvline(frame.stable_limit.iloc[0], color="tab:red", lw=1,
                   label="stable limit (theory)")
        ax.set(xlabel="time step T (s)")
        ax.legend(fontsize=7)
    fig.suptitle("E3_street (Re 79, D/H 1/6): what the time step does to the wake")
    write_atomically(out / "street.png", lambda t: fig.savefig(t, dpi=150, format="png"))


def street_summary(frame):
    """The wake table as markdown, with the largest step within the budget."""
    names = list(STREET_OBSERVABLES)
    good = frame[frame.within_budget]
    lines = ["", "## A Kármán wake against the time step (street.csv, street.png)", "",
             f"E3_street (Re 79, Ma 0.41, D/H 1/6). Reference: T = {frame.time_step.iloc[0]:.4g}"
             f" s; the scene's stable limit (theory): {frame.stable_limit.iloc[0]:.4g} s.", "",
             "| T (s) | " + " | ".join(STREET_OBSERVABLES.values()) +
             " | cycles | street | state | largest error |",
             "|---|" + "---|" * (len(names) + 4)]
    for index, r in enumerate(frame.itertuples()):
        if r.outcome != "ran":
            lines.append(f"| {r.time_step:.4g} | " + " | ".join("–" for _ in names) +
                         f" | – | – | – | {r.outcome} |")
            continue
        errors = [getattr(r, f"{n}_error") for n in names]
        lines.append(f"| {r.time_step:.4g} | " + " | ".join(
            f"{getattr(r, n):.3g} ({e:.1%})" if np.isfinite(e) else f"{getattr(r, n):.3g}"
            for n, e in zip(names, errors)) + f" | {r.cycles:.3g} | "
            f"{'yes' if r.street else 'no'} | {r.state} | " +
            ("reference" if index == 0 else f"{np.nanmax(errors):.1%}") + " |")
    lines += ["", f"Largest T with every observable within {frame.budget.iloc[0]:.0%} of the "
              f"reference: {good.time_step.max():.4g} s.", ""]
    return "\n".join(lines)


def figures(out, collision, shear, stability, crowd, scaling):
    fig, axes = plt.subplots(1, 2, figsize=(10, 3.8), constrained_layout=True)
    for ax, frame, title in ((axes[0], collision, "two-body collision (restitution)"),
                             (axes[1], shear, "paper fluid: shear-wave viscosity")):
        for k, scheme in enumerate(SCHEMES):
            rows = frame[(frame.scheme == scheme) & np.isfinite(frame.error)]
            ax.loglog(rows.cost, np.maximum(rows.error, 1e-16), "o-", color=f"C{k}", label=scheme)
        front = frame[frame.pareto].sort_values("cost")
        ax.plot(front.cost, np.maximum(front.error, 1e-16), "k--", lw=0.8, label="Pareto front")
        top = ax.get_ylim()[1]           # the runs that blew up (no error) along the top edge
        for k, scheme in enumerate(SCHEMES):
            blown = frame[(frame.scheme == scheme) & np.isinf(frame.error)
                          & np.isfinite(frame.cost)]
            ax.plot(blown.cost, np.full(len(blown), top), "x", color=f"C{k}", ms=8,
                    label=f"{scheme}: blew up" if len(blown) else None)
        ax.set_ylim(top=top * 1.5)
        ax.xaxis.set_minor_formatter(NullFormatter())
        ax.set(xlabel="wall s per simulated s (paper fluid, N = 20,000)", ylabel="relative error",
               title=title)
        ax.legend(fontsize=8)
    write_atomically(out / "error_cost.png", lambda t: fig.savefig(t, dpi=150, format="png"))
    fig, axes = plt.subplots(1, len(SCHEMES) + 1, figsize=(4 * (len(SCHEMES) + 1), 3.4),
                             constrained_layout=True)
    k_line = np.linspace(0, 4.4, 50)
    for ax, scheme in zip(axes, SCHEMES):
        rows = stability[stability.scheme == scheme]
        ax.scatter(rows.K_prime, rows.Z_prime, c=np.where(rows.stable, "tab:green", "tab:red"),
                   s=12)
        ax.plot(k_line, np.minimum((4 - k_line) / 2, 2), "k-", lw=1, label="theory (cordis)")
        ax.set(xlabel="K' = k T² / m", ylabel="Z' = z T / m", title=f"{scheme}: green stable",
               xlim=(0, 4.4), ylim=(0, 2.4))
        ax.legend(fontsize=7)
    ax = axes[-1]
    for k, scheme in enumerate(SCHEMES):
        rows = crowd[crowd.scheme == scheme]
        ax.plot(rows.contacts, rows.largest_stable_Z_prime, "o-", color=f"C{k}", label=scheme)
    rows = crowd[crowd.scheme == "cordis"]
    ax.plot(rows.contacts, rows.theory_cordis, "k--", label="4 / n (theory)")
    ax.set(xlabel="viscous contacts n", ylabel="largest stable Z' per contact", yscale="log",
           title="a mass among n neighbours")
    ax.legend(fontsize=7)
    write_atomically(out / "stability.png", lambda t: fig.savefig(t, dpi=150, format="png"))
    fig, axes = plt.subplots(1, 2, figsize=(10, 3.6), constrained_layout=True)
    for k, dim in enumerate((2, 3)):
        rows = scaling[scaling.dimension == dim]
        axes[0].loglog(rows.masses, 1 / rows.steps_per_s, "o-", color=f"C{k}",
                       label=f"mifluid {dim}D (cell lists)")
        axes[0].loglog(rows.masses, rows.all_pairs / rows.pairs_examined / rows.steps_per_s, ":",
                       color=f"C{k}", label=f"{dim}D scaled to n(n−1)/2 pairs (the paper)")
        axes[1].semilogx(rows.masses, rows.bytes_per_mass, "o-", color=f"C{k}", label=f"{dim}D")
    axes[0].set(xlabel="masses N", ylabel="s per step", title="cost against size")
    axes[1].set(xlabel="masses N", ylabel="bytes per mass", title="memory per mass")
    for ax in axes:
        ax.legend(fontsize=7)
    write_atomically(out / "scaling.png", lambda t: fig.savefig(t, dpi=150, format="png"))


def largest_step(frame, tolerance):
    """Per scheme, the largest T whose error is at most ``tolerance`` (NaN if none)."""
    good = frame[frame.error <= tolerance]
    return {scheme: (float(good[good.scheme == scheme].time_step.max())
                     if (good.scheme == scheme).any() else np.nan) for scheme in SCHEMES}


def summary(collision, shear, stability, crowd, hard, scaling, needs, per_step):
    lines = ["# Speed against error", "",
             "Crosses in error_cost.png: runs that blew up (infinite error).", "",
             "Cost: wall seconds per simulated second for the paper fluid at N = 20,000 on this "
             "machine (time per step measured here: " + ", ".join(
                 f"{s} {1e3 * t:.2f} ms" for s, t in per_step.items()) + ").", ""]
    for name, frame in (("Two-body collision (restitution, analytic)", collision),
                        ("Paper fluid, shear-wave viscosity (reference: cordis at the "
                         "smallest step)", shear)):
        lines += [f"## {name}", "", "Pareto front (scheme, T, relative error, cost):", ""]
        for _, row in frame[frame.pareto].sort_values("cost").iterrows():
            lines.append(f"- {row.scheme}, T = {row.time_step:.3g} s: error {row.error:.2g}, "
                         f"cost {row.cost:.3g}")
        for tolerance in (0.01, 0.05):
            steps = largest_step(frame, tolerance)
            lines.append(f"- largest T with error ≤ {tolerance:g}: " + ", ".join(
                f"{s} {t:.3g} s" for s, t in steps.items()))
        lines.append("")
    agree = stability[stability.scheme == "cordis"]
    lines += ["## Stability", "",
              f"- one oscillator, cordis: the measured region agrees with K' + 2 Z' < 4, Z' < 2 "
              f"at {100 * np.mean(agree.stable == agree.theory_cordis):.0f} % of "
              f"{len(agree)} grid points"]
    for scheme in SCHEMES:
        rows = stability[stability.scheme == scheme]
        lines.append(f"- {scheme}: stable at {100 * rows.stable.mean():.0f} % of the grid")
    for scheme in SCHEMES:
        rows = crowd[crowd.scheme == scheme]
        lines.append(f"- a mass among n viscous contacts, {scheme}: largest stable Z' " + ", ".join(
            f"n = {r.contacts}: {r.largest_stable_Z_prime:.3g}" for r in rows.itertuples()) +
            " (theory for cordis: 4/n)")
    lines += ["", "## Hard cases", "", "| case | scheme | outcome | non-finite stored |",
              "|---|---|---|---|"]
    lines += [f"| {r.case} | {r.scheme} | {r.outcome}{': ' + r.message[:90] if r.message else ''} "
              f"| {r.non_finite_stored} |" for r in hard.itertuples()]
    lines += ["", "## Cost against size", "", "| D | N | steps/s | ns per particle-step | "
              "bytes per mass | pairs examined | n(n-1)/2 |", "|---|---|---|---|---|---|---|"]
    lines += [f"| {r.dimension} | {r.masses} | {r.steps_per_s:.3g} | "
              f"{1e9 * r.s_per_particle_step:.3g} | {r.bytes_per_mass:.0f} | {r.pairs_examined} | "
              f"{r.all_pairs:.3g} |" for r in scaling.itertuples()]
    lines += ["", "## Only what a scene needs", "",
              "Force evaluations per second on one state (N = 20,000), then whole steps per "
              "second of runs that store frames more or less often (N = 5,000).", "",
              "| case | per second | frames |", "|---|---|---|"]
    lines += [f"| {r.case} | {r.force_evaluations_per_s:.3g} | "
              f"{'' if r.frames is None or r.frames != r.frames else int(r.frames)} |"
              for r in needs.itertuples()]
    return "\n".join(lines) + "\n"


def medium_summary(frame):
    """The medium table as markdown, with the largest step within the budget."""
    names = list(MEDIUM_OBSERVABLES)
    good = frame[frame.within_budget]
    lines = ["", "## E3's fluid against the time step (medium.csv, medium.png)", "",
             f"Reference: T = {frame.time_step.iloc[0]:.4g} s; stable limit of E3_driven's "
             f"initial configuration (theory): {frame.stable_limit.iloc[0]:.4g} s = "
             f"{frame.stable_limit.iloc[0] / T_PAPER:.3g} × the paper's step.", "",
             "| T (s) | × paper | " + " | ".join(MEDIUM_OBSERVABLES.values()) +
             " | largest error |", "|---|---|" + "---|" * (len(names) + 1)]
    for index, r in enumerate(frame.itertuples()):
        errors = [getattr(r, f"{n}_error") for n in names]
        if r.outcome != "ran":
            lines.append(f"| {r.time_step:.4g} | {r.factor_of_paper_step:.3g} | " +
                         " | ".join("–" for _ in names) + f" | {r.outcome} |")
            continue
        lines.append(f"| {r.time_step:.4g} | {r.factor_of_paper_step:.3g} | " + " | ".join(
            f"{getattr(r, n):.3g} ({e:.1%})" if np.isfinite(e) else f"{getattr(r, n):.3g}"
            for n, e in zip(names, errors)) + " | " + (
            "reference" if index == 0 else f"{np.nanmax(errors):.1%}") + " |")
    lines += ["", f"Largest T with every observable within {frame.budget.iloc[0]:.0%}: "
              f"{good.time_step.max():.4g} s ({good.factor_of_paper_step.max():.3g} × the "
              "paper's step). A wake's Strouhal number is in street.csv (the full profile).",
              ""]
    return "\n".join(lines)


ACCURACY_TABLES = ("collision", "shear", "stability", "crowd", "hard", "scenes", "medium")
TIMING_TABLES = ("scaling", "needs")


def accuracy_part(parts, settings):
    """The studies that time nothing (one thread, beside other work): their tables in
    ``parts``, and the medium figure."""
    frames = {"collision": collisions(settings["collision_steps"]),
              "shear": shears(settings["shear_factors"]),
              "stability": stability_map(settings["grid"]), "crowd": crowds(settings["crowds"]),
              "hard": hard(), "scenes": scene_steps(),
              "medium": medium(settings["medium_factors"], settings["medium_particles"],
                               settings["medium_flow"])}
    for name, frame in frames.items():
        write_text(frame.to_csv(index=False), parts / f"{name}.csv")


def timing_part(parts, settings):
    """The timed studies (alone on the machine): each scheme's time per step, the cost
    against size and what a scene's needs cost, in ``parts``."""
    # twice each, interleaved, the faster kept: a first pass also loads the compiled kernels
    timings = [(scheme, step_seconds(scheme, seconds=settings["seconds"]))
               for _ in range(2) for scheme in SCHEMES]
    per_step = {scheme: min(t for s, t in timings if s == scheme) for scheme in SCHEMES}
    write_text(json.dumps(per_step) + "\n", parts / "per_step.json")
    scaling = pd.DataFrame(accuracy.scaling(settings["sizes_2d"], 2, settings["seconds"]) +
                           accuracy.scaling(settings["sizes_3d"], 3, settings["seconds"]))
    write_text(scaling.to_csv(index=False), parts / "scaling.csv")
    write_text(needs(settings["seconds"]).to_csv(index=False), parts / "needs.csv")


def summary_part(out, parts, settings):
    """The tables of ``parts`` with the cost of each choice, the figures and summary.md (with
    the wake if the profile has street steps)."""
    per_step = json.loads((parts / "per_step.json").read_text())
    frames = {name: pd.read_csv(parts / f"{name}.csv") for name in ACCURACY_TABLES + TIMING_TABLES}
    for name in ("collision", "shear"):
        frames[name] = with_cost(frames[name], per_step)
    frames["hard"] = frames["hard"].assign(message=frames["hard"].message.fillna(""))
    medium_figure(out, frames["medium"])
    if settings["street_steps"]:                # the full profile's wake
        frames["street"] = pd.read_csv(parts / "street.csv")
        street_figure(out, frames["street"])
    for name, frame in frames.items():
        write_text(frame.to_csv(index=False), out / f"{name}.csv")
    f = frames
    figures(out, f["collision"], f["shear"], f["stability"], f["crowd"], f["scaling"])
    text = summary(f["collision"], f["shear"], f["stability"], f["crowd"], f["hard"],
                   f["scaling"], f["needs"], per_step)
    text += ("\n## The largest stable step of each scene (cordis, its initial configuration)\n\n"
             "| scene | T (s) | largest stable T (s) | factor | 0.5 s at 0.9 of it |\n"
             "|---|---|---|---|---|\n" + "".join(
                 f"| {r.scene} | {r.time_step:.3g} | {r.largest_stable_step:.3g} | "
                 f"{r.safety_factor:.3g} | {r.outcome} |\n" for r in f["scenes"].itertuples()))
    text += medium_summary(f["medium"])
    if "street" in f:
        text += street_summary(f["street"])
    write_text(text, out / "summary.md")
    print(text)


PARTS = ("all", "accuracy", "timing", "street", "summary")


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("output", type=pathlib.Path, help="folder (results/speed_error)")
    parser.add_argument("--profile", choices=list(PROFILES), default="quick")
    parser.add_argument("--part", choices=PARTS, default="all",
                        help="all (default), or one of the workflow's jobs: the "
                        "accuracy studies, the timings (alone on the machine), the wake (the "
                        "profile's street_steps; none in quick), the summary; the parts' "
                        "tables are in OUTPUT/parts")
    parser.add_argument("--threads", type=int, default=None, help="numba threads (default all)")
    args = parser.parse_args(argv)
    if args.threads is not None:
        numba.set_num_threads(args.threads)
    settings, parts = PROFILES[args.profile], args.output / "parts"
    parts.mkdir(parents=True, exist_ok=True)
    if args.part in ("all", "accuracy"):
        accuracy_part(parts, settings)
    if args.part in ("all", "timing"):
        timing_part(parts, settings)
    if args.part in ("all", "street") and settings["street_steps"]:
        write_text(street(settings["street_steps"]).to_csv(index=False), parts / "street.csv")
    if args.part in ("all", "summary"):
        summary_part(args.output, parts, settings)
    return 0


def rule_arguments(snakemake):
    """The command line of a ``speed_error`` job: its part and threads."""
    return [snakemake.params.folder, "--profile", snakemake.config["profile"],
            "--part", snakemake.params.part, "--threads", str(snakemake.threads)]


if __name__ == "__main__":      # by hand, or by Snakemake's script: directive
    sys.exit(workflow.run(main, rule_arguments))

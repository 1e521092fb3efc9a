"""``mifluid bench``: steps/s of the engine beside LAMMPS and a numpy all-pairs version.

The bench system: N masses at the paper's parameters (m, k, de0, z, dv0, T of
section 3) on a jittered triangular lattice in a periodic 2D box, spaced for
about 30 neighbours within de0, with Gaussian velocities of 0.1 m/s. Then the
scenes the workflow spends its time on (:data:`WORKLOAD`, as the quick profile
runs them), on mifluid and on LAMMPS running the same scene
(:class:`~mifluid.study.lammps_ref.LammpsScene`), each against the bench system's
particle-steps per second, and where a step of each goes
(:func:`~mifluid.engine.costs.step_costs`).

Machines differ (the vector width, a shared or virtual core): the table names the CPU
and its vector instructions, and the codes are timed in alternating rounds, each
code's best round kept, so that a neighbour's load on a shared machine slows a
round and not a ratio.
"""

import csv
import pathlib
import platform
import time

import numpy as np
import yaml

from ..errors import UsageError
from ..jit import checked_threads, numba

PAPER = dict(m=0.05, k=0.15, de0=0.09, z=5.0, dv0=0.035, T=1 / 1050)
NEIGHBOURS = 30


def benchmark_system(n, seed=0):
    """Positions, velocities and box side (m) of the N-mass benchmark system."""
    rng = np.random.default_rng(seed)
    spacing = np.sqrt(2 * np.pi * PAPER["de0"] ** 2 / (np.sqrt(3) * NEIGHBOURS))
    columns = max(4, int(round(np.sqrt(n * np.sqrt(3) / 2))))
    rows = int(np.ceil(n / columns))
    rows += rows % 2
    i, j = np.meshgrid(np.arange(columns), np.arange(rows), indexing="xy")
    x = (i + 0.5 * (j % 2)) * spacing
    y = j * spacing * np.sqrt(3) / 2
    positions = np.stack([x.ravel(), y.ravel()], axis=1)[:n]
    side = np.array([columns * spacing, rows * spacing * np.sqrt(3) / 2])
    positions += rng.uniform(-0.15, 0.15, positions.shape) * spacing
    positions %= side
    velocities = rng.normal(0.0, 0.1, positions.shape)
    return positions, velocities, side


def benchmark_scene(n, seed=0):
    positions, velocities, side = benchmark_system(n, seed)
    p = PAPER
    scene = {
        "name": f"bench-{n}", "dimension": 2, "time_step": p["T"], "duration": 1.0,
        "output_interval": 1.0,
        "box": {"lower": [0.0, 0.0], "upper": side.tolist(), "periodic": [True, True]},
        "groups": {"fluid": {"mass": p["m"], "place": {"type": "points",
                                                       "positions": positions.tolist()}}},
        "interactions": {"fluid": {"type": "visco_elastic_buffer", "between": [["fluid", "fluid"]],
                                   "k": p["k"], "de0": p["de0"], "z": p["z"], "dv0": p["dv0"]}},
    }
    return scene, velocities


def timed(step, seconds, batch):
    """Steps per second of ``step(batch)`` run repeatedly for about ``seconds``."""
    step(batch)                         # warm up (compilation, first neighbour list)
    done, start = 0, time.perf_counter()
    while time.perf_counter() - start < seconds:
        step(batch)
        done += batch
    return done / (time.perf_counter() - start)


def best_rates(steppers, seconds, rounds=5):
    """Steps per second of each ``name: (step, batch)``: ``rounds`` alternating rounds of
    about ``seconds / rounds`` each, the best round of each code kept."""
    best = {name: 0.0 for name in steppers}
    for step, batch in steppers.values():
        step(batch)                     # warm up (compilation, first neighbour list)
    for _ in range(rounds):
        for name, (step, batch) in steppers.items():
            best[name] = max(best[name], timed(step, seconds / rounds, batch))
    return best


def cpu_description():
    """The CPU's model name, the target numba compiles for and its widest vector
    instructions, e.g. ``("AMD EPYC 7B13", "znver3", "AVX2")``."""
    import llvmlite.binding as llvm

    from ..jit import numba  # noqa: F401  (the CPU features mifluid compiles for)
    model = platform.processor() or platform.machine()
    try:
        for line in pathlib.Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                model = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    features = set(llvm.get_host_cpu_features().flatten().split(","))
    vector = next((name for flag, name in (("+avx512f", "AVX-512"), ("+avx2", "AVX2"),
                                           ("+avx", "AVX"), ("+sse4.2", "SSE4.2"),
                                           ("+neon", "NEON"), ("+sve", "SVE"))
                   if flag in features), "none known")
    return model, llvm.get_host_cpu_name(), vector


def mifluid_stepper(n, threads):
    """(step, batch) of the engine on the N-mass system, with ``threads`` numba threads."""
    from ..engine import Simulation
    scene, velocities = benchmark_scene(n)
    sim = Simulation.from_dict(scene, threads=threads)
    sim.set_velocities(velocities)

    def step(batch):
        numba.set_num_threads(threads)
        sim.step(batch)
    return step, max(1, 200_000 // n)


def numpy_all_pairs_step(X, S, side, p, chunk=512):
    """One step of the same model with vectorised numpy over all pairs (the O(N²) baseline)."""
    n = len(X)
    F = np.zeros_like(X)
    for start in range(0, n, chunk):
        d = X[start:start + chunk, None, :] - X[None, :, :]
        d -= side * np.rint(d / side)
        r2 = np.einsum("ijk,ijk->ij", d, d)
        with np.errstate(divide="ignore"):
            inv_r = np.where(r2 > 0, 1.0 / np.sqrt(r2), 0.0)
        elastic = np.where(r2 < p["de0"] ** 2, p["k"] * (p["de0"] * inv_r - 1.0), 0.0)
        proj = np.einsum("ijk,ijk->ij", d, S[start:start + chunk, None, :] - S[None, :, :])
        viscous = np.where(r2 < p["dv0"] ** 2, p["z"] / p["T"] * proj * inv_r * inv_r, 0.0)
        F[start:start + chunk] = np.einsum("ij,ijk->ik", elastic - viscous, d)
    S = S + p["T"] ** 2 / p["m"] * F
    return (X + S) % side, S, F


def numpy_stepper(n):
    """(step, batch) of the numpy all-pairs version on the N-mass system."""
    X, V, side = benchmark_system(n)
    state = [X, V * PAPER["T"]]

    def step(batch):
        for _ in range(batch):
            state[0], state[1], _ = numpy_all_pairs_step(state[0], state[1], side, PAPER)
    return step, 1


def lammps_stepper(n, threads):
    """(step, batch) of LAMMPS on the N-mass system (the exact fast deck), and its closer."""
    from ..engine.simulation import SKIN_FRACTION
    from .lammps_ref import LammpsDPD
    X, V, side = benchmark_system(n)
    p = PAPER
    pairs = {(1, 1): {key: p[key] for key in ("k", "de0", "z", "dv0")}}
    lmp = LammpsDPD(X, V, [0.0, 0.0], side, {1: p["m"]}, pairs, p["T"], threads=threads,
                    exact_fast=True, skin=SKIN_FRACTION * p["de0"])
    return (lmp.run, max(1, 200_000 // n)), lmp.close


# The workflow's costliest runs, as the quick profile runs them: name -> (experiment, variant).
WORKLOAD = {"street": ("E3_street", "re95_quick"), "jet": ("E4_steady_jet", "held")}
# Steps each code runs before a workload scene is timed (the first lists, a flow under way).
WARM_STEPS = 100


def workload_scene(name, root="."):
    """The scene of workload ``name`` (:data:`WORKLOAD`) with the quick profile's and its
    variant's overrides and first seed, from ``root``/config/config.yaml."""
    from ..scene import load_scene
    from .search import plan
    root = pathlib.Path(root)
    config_file = root / "config" / "config.yaml"
    if not config_file.exists():
        raise UsageError(f"{config_file}: not found: the workload scenes are the workflow's "
                         "(run mifluid bench from the project's folder, or give --scenes no "
                         "name)")
    experiment, variant = WORKLOAD[name]
    config = yaml.safe_load(config_file.read_text())
    config.update(profile="quick", only_experiments=[experiment])
    run = plan(config, root)[experiment, variant]
    return load_scene(root / run["scene"], run["overrides"] + [f"seed={run['seeds'][0]}"])


def scene_stepper(scene, threads):
    """(step, batch) of the engine on ``scene`` with ``threads`` threads, warmed up, and its
    number of masses."""
    from ..engine import Simulation
    sim = Simulation(scene, threads=threads, check_stability=False)
    sim.step(WARM_STEPS)
    return (sim.step, max(1, 200_000 // sim.n)), sim.n


def lammps_scene_stepper(scene, threads):
    """(step, batch) of LAMMPS on ``scene`` (its deck) with ``threads`` OpenMP threads, warmed
    up, and its closer."""
    from .lammps_ref import LammpsScene
    lmp = LammpsScene(scene, threads=threads)
    lmp.run(WARM_STEPS)
    return (lmp.run, max(1, 50_000 // lmp.n)), lmp.close


def _table_row(row):
    return (f"{row['code']:<10}{row['scene']:>8}{row['threads']:>8}{row['n']:>9}"
            f"{row['steps_per_s']:>11.1f}{row['particle_steps_per_s']:>19.4g}"
            f"{row['ratio_to_lammps']:>11.2f}{row['ratio_to_one_thread']:>13.2f}"
            f"{row['ratio_to_bench']:>10.2f}")


def run_benchmark(sizes, thread_counts, seconds, with_lammps, output, rounds=5,
                  scenes=tuple(WORKLOAD), root="."):
    """Measure every code at every size and thread count, then on each workload scene, in
    alternating rounds; print a table with the CPU, the ratio to LAMMPS at the same thread
    count, each code's gain over its one-thread rate and its particle-steps per second over
    the bench system's (at N = 20,000 or the nearest size measured, the same threads), and
    each scene's step costs; write CSV (the costs beside it, ``*_costs.csv``)."""
    from .lammps_ref import available
    for count in thread_counts:                       # refused before anything is timed
        checked_threads(count)
    workload = {name: workload_scene(name, root) for name in scenes}
    rows = []
    lammps_ok = with_lammps and available()
    if with_lammps and not lammps_ok:
        print("LAMMPS is not available: its rows are skipped (install the test extras)")
    model, target, vector = cpu_description()
    print(f"CPU: {model} (numba target {target}, vector instructions {vector}), "
          f"{rounds} alternating rounds, best kept")
    header = (f"{'code':<10}{'scene':>8}{'threads':>8}{'N':>9}{'steps/s':>11}"
              f"{'particle-steps/s':>19}{'vs LAMMPS':>11}{'vs 1 thread':>13}{'vs bench':>10}")
    print(header)
    print("-" * len(header))
    cpu = {"cpu": model, "cpu_target": target, "vector_instructions": vector}

    def measured(steppers, closers, scene, n):
        try:
            rates = best_rates(steppers, seconds, rounds)
        finally:
            for close in closers:
                close()
        numba.set_num_threads(numba.config.NUMBA_NUM_THREADS)
        done = []
        for (code, threads), rate in rates.items():
            lammps = rates.get(("lammps", threads), float("nan"))
            one = rates.get((code, 1), float("nan"))
            bench = _bench_rate(rows, code, threads)
            done.append({"code": code, "threads": threads, "scene": scene, "n": n,
                         "steps_per_s": rate, "particle_steps_per_s": rate * n,
                         "ratio_to_lammps": rate / lammps, "ratio_to_one_thread": rate / one,
                         "ratio_to_bench": rate * n / bench, **cpu})
            print(_table_row(done[-1]), flush=True)
        rows.extend(done)

    for n in sizes:
        steppers, closers = {}, []
        for threads in thread_counts:
            steppers[("mifluid", threads)] = mifluid_stepper(n, threads)
            if lammps_ok:
                stepper, close = lammps_stepper(n, threads)
                steppers[("lammps", threads)] = stepper
                closers.append(close)
        if n <= 5000:
            steppers[("numpy-all-pairs", 1)] = numpy_stepper(n)
        measured(steppers, closers, "bench", n)
    costs = []
    for name, scene in workload.items():
        steppers, closers = {}, []
        for threads in thread_counts:
            steppers[("mifluid", threads)], n = scene_stepper(scene, threads)
            if lammps_ok:
                stepper, close = lammps_scene_stepper(scene, threads)
                steppers[("lammps", threads)] = stepper
                closers.append(close)
        measured(steppers, closers, name, n)
        for threads in thread_counts:
            costs.append({"scene": name, "threads": threads,
                          **step_costs_of(scene, threads), **cpu})
    for row in costs:
        parts = ", ".join(f"{key} {value:.3g}" for key, value in row.items()
                          if key not in ("scene", "threads", "step", "steps per rebuild", *cpu))
        print(f"{row['scene']} on {row['threads']} thread(s): a step {row['step']:.3g} ms "
              f"({parts} ms; lists rebuilt every {row['steps per rebuild']:.3g} steps)")
    _write_csv(rows, output)
    if costs:
        _write_csv(costs, pathlib.Path(output).with_name(pathlib.Path(output).stem +
                                                          "_costs.csv"))
    return rows


def step_costs_of(scene, threads):
    """Where a step of ``scene`` goes on ``threads`` threads (ms; a fresh run, warmed up)."""
    from ..engine import Simulation
    from ..engine.costs import step_costs
    sim = Simulation(scene, threads=threads, check_stability=False)
    sim.step(WARM_STEPS)
    before = numba.get_num_threads()
    numba.set_num_threads(threads)
    try:
        return step_costs(sim)
    finally:
        numba.set_num_threads(before)


def _bench_rate(rows, code, threads):
    """The bench system's particle-steps/s on ``code`` at ``threads`` threads: at N = 20,000,
    else the size measured nearest to it (NaN if none)."""
    mine = [row for row in rows if row["scene"] == "bench" and row["code"] == code
            and row["threads"] == threads]
    if not mine:
        return float("nan")
    return min(mine, key=lambda row: abs(np.log(row["n"] / 20_000)))["particle_steps_per_s"]


def _write_csv(rows, output):
    """``rows`` (dicts) to CSV at ``output``, atomically."""
    output = pathlib.Path(output)
    output.parent.mkdir(parents=True, exist_ok=True)
    temporary = output.with_name(f".{output.name}.tmp")
    with open(temporary, "w", newline="") as handle:
        writer = csv.DictWriter(handle, fieldnames=list(rows[0]))
        writer.writeheader()
        writer.writerows(rows)
    temporary.replace(output)
    print(f"written {output}")


# The paper (§5): 400 smoke particles, 57,600 phyxels at 100 Hz, 7.06 s per frame (one surface
# step per frame) on a Silicon Graphics Indigo 2 Extreme.
PAPER_PHYXEL_SECONDS_PER_STEP = 7.06


def numpy_surface_step(surface, particles):
    """The same surface step with numpy array operations (the baseline of the benchmark)."""
    from ..refine.phyxels import press
    p = surface.parameters
    u, s = surface.u, surface.s
    force = np.zeros_like(u)
    press(particles, u, s, force, surface.lower, surface.spacing, p.footprint, p.k_b, p.d_b,
          p.z_b / p.step)
    force -= p.k_s * u + p.z_s * s / p.step
    for axis in (0, 1):
        for shift in (1, -1):
            du = u - np.roll(u, shift, axis)
            ds = s - np.roll(s, shift, axis)
            edge = [slice(None)] * 2
            edge[axis] = 0 if shift == 1 else -1            # free edges: no neighbour there
            du[tuple(edge)] = ds[tuple(edge)] = 0.0
            force -= p.k_n * du + p.z_n * ds / p.step
    surface.s = s + p.step ** 2 / p.mass * force
    surface.u = u + surface.s


def run_phyxel_benchmark(grids, particles=400, threads=(1, 2), seconds=2.0, output=None):
    """Surface steps per second at the paper's scale (400 particles) for square grids of the
    given sides, numba (per thread count) beside numpy; prints a table, writes CSV."""
    from ..refine.phyxels import surface_for
    for count in threads:
        checked_threads(count)
    rng = np.random.default_rng(0)
    rows = []
    for side in grids:
        points = rng.random((particles, 2))
        codes = [("numba", t) for t in threads] + [("numpy", 1)]
        for code, count in codes:
            numba.set_num_threads(count)
            surface = surface_for([0, 0], [1, 1], resolution=side, preset="smoke")
            advance = surface.advance if code == "numba" else (
                lambda pts, s=surface: numpy_surface_step(s, pts))
            rate = timed(lambda batch: [advance(points) for _ in range(batch)],
                          seconds if side <= 500 or code == "numba" else 0.5 * seconds,
                          max(1, 20000 // side))
            rows.append({"code": code, "threads": count, "phyxels": side * side,
                         "particles": particles, "steps_per_s": rate,
                         "phyxel_steps_per_s": rate * side * side,
                         "vs_paper": rate * PAPER_PHYXEL_SECONDS_PER_STEP})
    numba.set_num_threads(numba.config.NUMBA_NUM_THREADS)
    print(f"{'code':<8}{'threads':>8}{'phyxels':>10}{'steps/s':>12}{'phyxel-steps/s':>17}"
          f"{'x paper':>11}")
    print("-" * 66)
    for row in rows:
        print(f"{row['code']:<8}{row['threads']:>8}{row['phyxels']:>10}{row['steps_per_s']:>12.1f}"
              f"{row['phyxel_steps_per_s']:>17.3e}{row['vs_paper']:>11.3g}")
    print(f"(paper: {PAPER_PHYXEL_SECONDS_PER_STEP} s per step at 57600 phyxels, 400 particles, "
          "on an SGI Indigo 2 Extreme)")
    if output is not None:
        _write_csv(rows, output)
    return rows

"""``mifluid bench``: steps/s of the engine beside LAMMPS and a numpy all-pairs version.

The system: N masses at the paper's parameters (m, k, de0, z, dv0, T of
section 3) on a jittered triangular lattice in a periodic 2D box, spaced for
about 30 neighbours within de0, with Gaussian velocities of 0.1 m/s.
"""

import csv
import pathlib
import time

import numba
import numpy as np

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


def _timed(step, seconds, batch):
    """Steps per second of ``step(batch)`` run repeatedly for about ``seconds``."""
    step(batch)                         # warm up (compilation, first neighbour list)
    done, start = 0, time.perf_counter()
    while time.perf_counter() - start < seconds:
        step(batch)
        done += batch
    return done / (time.perf_counter() - start)


def time_mifluid(n, threads, seconds):
    from .simulation import Simulation
    scene, velocities = benchmark_scene(n)
    sim = Simulation.from_dict(scene, threads=threads)
    sim.set_velocities(velocities)
    rate = _timed(sim.step, seconds, max(1, 200_000 // n))
    numba.set_num_threads(numba.config.NUMBA_NUM_THREADS)
    return rate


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


def time_numpy(n, seconds):
    X, V, side = benchmark_system(n)
    state = [X, V * PAPER["T"]]

    def step(batch):
        for _ in range(batch):
            state[0], state[1], _ = numpy_all_pairs_step(state[0], state[1], side, PAPER)
    return _timed(step, seconds, 1)


def time_lammps(n, threads, seconds):
    from .lammps_ref import LammpsDPD
    from .simulation import SKIN_FRACTION
    X, V, side = benchmark_system(n)
    p = PAPER
    pairs = {(1, 1): {key: p[key] for key in ("k", "de0", "z", "dv0")}}
    lmp = LammpsDPD(X, V, [0.0, 0.0], side, {1: p["m"]}, pairs, p["T"], threads=threads,
                    exact_fast=True, skin=SKIN_FRACTION * p["de0"])
    try:
        return _timed(lmp.run, seconds, max(1, 200_000 // n))
    finally:
        lmp.close()


def run_benchmark(sizes, thread_counts, seconds, with_lammps, output):
    """Measure every code at every size and thread count; print a table and write CSV."""
    from .lammps_ref import available
    rows = []
    lammps_ok = with_lammps and available()
    if with_lammps and not lammps_ok:
        print("LAMMPS is not available: its rows are skipped (install the test extras)")
    header = f"{'code':<16}{'threads':>8}{'N':>9}{'steps/s':>12}{'particle-steps/s':>19}{'vs LAMMPS':>11}"
    print(header)
    print("-" * len(header))
    for n in sizes:
        measured = []
        for threads in thread_counts:
            measured.append(("mifluid", threads, time_mifluid(n, threads, seconds)))
            if lammps_ok:
                measured.append(("lammps", threads, time_lammps(n, threads, seconds)))
        if n <= 5000:
            measured.append(("numpy-all-pairs", 1, time_numpy(n, seconds)))
        lammps_rate = {t: r for code, t, r in measured if code == "lammps"}
        for code, threads, rate in measured:
            ratio = rate / lammps_rate[threads] if threads in lammps_rate else float("nan")
            rows.append({"code": code, "threads": threads, "n": n, "steps_per_s": rate,
                         "particle_steps_per_s": rate * n, "ratio_to_lammps": ratio})
            print(f"{code:<16}{threads:>8}{n:>9}{rate:>12.1f}{rate * n:>19.4g}{ratio:>11.2f}",
                  flush=True)
    output = pathlib.Path(output)
    output.parent.mkdir(parents=True, exist_ok=True)
    temporary = output.with_name(f".{output.name}.tmp")
    with open(temporary, "w", newline="") as handle:
        writer = csv.DictWriter(handle, fieldnames=list(rows[0]))
        writer.writeheader()
        writer.writerows(rows)
    temporary.replace(output)
    print(f"written {output}")
    return rows

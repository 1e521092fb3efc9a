"""Where the time of a step goes, for a scene as it runs: ``mifluid bench`` prints it per scene.

Each part is timed on its own at the simulation's current state (the best of a few rounds),
the stepping loop with and without a part for those inside it:

- ``pairs``: the proximity forces without their random part;
- ``random force``: what the random part adds (DPD's temperature);
- ``list rebuilds``: one build of the neighbour lists times the builds per step of the run;
- ``held flows`` and ``bands``: what each kind of forcing adds to the stepping loop with the
  other, and ``forcing passes`` what the two passes over the masses cost with either;
- ``integration``: the stepping loop without forcing, less the forces;
- ``output``: one recorded frame (energies, group loads) over the steps between frames;
- ``other``: the measured step less all of these (Python between pieces, the list watch).
"""

import time

import numpy as np

from . import kernels


def best_seconds(call, repeats=3, rounds=3):
    """The best over ``rounds`` of the mean wall time of ``repeats`` calls (s), after one call
    not timed (compilation)."""
    call()
    best = np.inf
    for _ in range(rounds):
        started = time.perf_counter()
        for _ in range(repeats):
            call()
        best = min(best, (time.perf_counter() - started) / repeats)
    return best


def step_costs(sim, steps=200):
    """Milliseconds per step of each part (module docstring) of ``sim`` (a
    :class:`~mifluid.engine.simulation.Simulation`), measured over ``steps`` steps of its run
    and at its state after them; the run goes on from there (the state is not restored)."""
    built = sim.rebuilds
    started = time.perf_counter()
    sim.step(steps)
    total = (time.perf_counter() - started) / steps
    builds = (sim.rebuilds - built) / steps
    sim._ensure_list()
    pairs = sim._pairs
    quiet = pairs._replace(sigma=np.zeros_like(pairs.sigma))

    def forces(table):
        sim._forces_kernel(sim._X, sim._S, sim._F, table, sim._box, sim._lists, sim._links,
                           1.0 / sim.T, sim.step_index, sim._scheme_code)
    with_random = best_seconds(lambda: forces(pairs))
    without = best_seconds(lambda: forces(quiet))
    build = best_seconds(lambda: sim._build_list(sim._X), repeats=2) if sim.cutoff > 0 else 0.0
    sim._ensure_list()
    X, S = sim._X.copy(), sim._S.copy()
    forcing = sim._forcing
    held = forcing.keep >= 1.0

    def loop(kept, count=10):
        """``count`` steps of the stepping loop with the forcings ``kept`` (a mask), the list
        kept (no rebuild), from the same state each time."""
        bits = np.uint64(sum(1 << int(f) for f in np.flatnonzero(kept)))
        chosen = forcing._replace(forced=forcing.forced & bits)
        limits = kernels.Limits(sim.max_move, sim._X_built, np.inf, np.inf)
        driving = kernels.Driving(sim._driven, np.repeat(sim._X[sim._driven][None], count, 0),
                                  sim._falling, sim._fall, sim._held, sim.exchange.copy(), chosen)
        sim._X[:], sim._S[:] = X, S
        sim._run_kernel(count, sim.step_index, sim._X, sim._S, sim._Xn, sim._Sn, sim._F, sim._A,
                        sim._masses, sim._pairs, sim._box, sim._lists, sim._links, 1.0 / sim.T,
                        limits, driving, sim._scheme_code, 0.0)
    none = best_seconds(lambda: loop(np.zeros_like(held))) / 10
    every = best_seconds(lambda: loop(np.ones_like(held))) / 10 if held.size else none
    only_held = best_seconds(lambda: loop(held)) / 10 if np.any(held) else none
    only_bands = best_seconds(lambda: loop(~held)) / 10 if np.any(~held) else none
    sim._X[:], sim._S[:] = X, S
    sim._forces_valid = False
    recorded = len(sim.frames)
    record = best_seconds(sim.record, repeats=1)
    del sim.frames[recorded:]              # the frames recorded to time them
    thermal = np.any(pairs.sigma > 0)      # a part the scene lacks costs nothing
    costs = {"pairs": without, "random force": with_random - without if thermal else 0.0,
             "list rebuilds": build * builds,
             "held flows": every - only_bands if np.any(held) else 0.0,
             "bands": every - only_held if np.any(~held) else 0.0,
             "forcing passes": ((every - none) - (every - only_bands) - (every - only_held)
                                if held.size else 0.0),
             "integration": none - with_random, "output": record / sim.frame_every}
    costs = {name: max(0.0, value) * 1e3 for name, value in costs.items()}
    costs["other"] = max(0.0, total * 1e3 - sum(costs.values()))
    costs["step"] = total * 1e3
    costs["steps per rebuild"] = 1.0 / builds if builds else np.inf
    return costs

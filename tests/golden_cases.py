"""The golden regression: short runs whose every stored value is kept as a checksum.

A refactor must leave these bit for bit (``tests/test_golden.py``). Record them
again only when a change is meant to alter results, and say so in the commit:

    .venv/bin/python tests/golden_cases.py        # writes tests/golden/<this CPU>.json

A change of summation order (meant to alter the last bits only) must keep the physics:
``tests/golden/statistics.json`` holds each case's physical statistics (energies,
momentum, work, mean speed, the verdicts) as recorded before such a change, with the
spread that round-off alone gives them (the same run started one ulp away). Record it
only on code whose physics is trusted (``--statistics``); it holds on any CPU.

Checksums are of the exact bytes, so they hold on the CPU they were recorded on
(the kernels vectorise to the host's width): one file per CPU, and on a CPU with
none the test says so and skips. A refactor may add this CPU's file, recorded
on the commit before it. A change meant to alter results records this CPU's
file again and deletes the others (they cannot be recorded here), saying so.
"""

import hashlib
import json
import pathlib

import numpy as np

HERE = pathlib.Path(__file__).resolve().parent
SCENES = HERE.parent / "config" / "scenes"
GOLDEN_DIR = HERE / "golden"

# name: (scene, overrides, analyze options); each runs in a few seconds
CASES = {
    "fluid_2d": ("example.yaml", ["duration=0.5 s", "output_interval=0.05 s"],
                 {"layers": ["upper", "lower"]}),
    "fluid_2d_verlet": ("example.yaml", ["duration=0.2 s", "integrator=verlet"], {}),
    "fluid_2d_exponential": ("example.yaml", ["duration=0.2 s", "integrator=exponential_viscous"],
                             {}),
    "lattice_3d": ("lattice_shear_3d.yaml", ["duration=0.2 s"], {}),
    "source_driven": ("e5_source.yaml", ["duration=0.6 s"], {}),
    "paddle_links": ("grid_and_paddle.yaml", ["duration=0.3 s"], {}),
    "thurible_gravity": ("e5_thurible.yaml", ["duration=0.4 s"], {}),
    "obstacle_moved": ("e5_moved_obstacle.yaml", ["duration=1.5 s"], {"obstacle": "obstacle"}),
    "driven_cylinder": ("e3_driven.yaml", ["duration=0.3 s", "output_interval=0.05 s"],
                        {"obstacle": "obstacle"}),
}


def host():
    """The CPU the kernels were compiled for: name and whether 512-bit vectors are used."""
    import os

    import llvmlite.binding as llvm

    import mifluid.jit  # noqa: F401  (sets NUMBA_CPU_FEATURES before numba loads)
    return {"cpu": llvm.get_host_cpu_name(),
            "features": hashlib.sha256(os.environ.get("NUMBA_CPU_FEATURES", "").encode()
                                       ).hexdigest()[:12]}


def golden_file(cpu):
    """The file of the checksums recorded on ``cpu`` (a :func:`host` dict)."""
    return GOLDEN_DIR / f"{cpu['cpu']}-{cpu['features']}.json"


def checksum(values):
    array = np.ascontiguousarray(np.asarray(values))
    if array.dtype.kind in "OU":
        return hashlib.sha256("\x1f".join(map(str, array.ravel())).encode()).hexdigest()[:20]
    return hashlib.sha256(array.tobytes()).hexdigest()[:20]


def run_case(name):
    """Every variable's checksum (its dimensions in alphabetical order, so that a change of
    layout alone keeps it), the step count, the verdicts and the :func:`statistics` of one
    case."""
    from mifluid import Simulation
    from mifluid.analysis.criteria import analyze
    scene, overrides, options = CASES[name]
    sim = Simulation.from_yaml(SCENES / scene, overrides, threads=1)
    ds = sim.run(progress=False)
    verdicts = [v.to_json() for v in analyze(ds, **options)]
    return {"statistics": statistics(ds),
            "steps": int(ds.attrs["steps"]),
            "rebuilds": int(ds.attrs["neighbour_list_rebuilds"]),
            "variables": {v: checksum(ds[v].transpose(*sorted(ds[v].dims)).values)
                          for v in sorted(ds.variables)},
            "verdicts": json.loads(json.dumps(verdicts))}


# Physical statistics of a run, each a float (see statistics.json).
def statistics(ds):
    """Scalars a change of summation order must keep within round-off growth: the final
    kinetic, potential and total energy (J), the energy put in (J), the final momentum (N s),
    the mean speed of the existing masses at the end (m/s) and its time mean."""
    import numpy as np
    axes = [a for a in "xyz" if f"v{a}" in ds]
    speed = np.sqrt(sum(ds[f"v{a}"] ** 2 for a in axes))
    final = ds.isel(time=-1)
    return {"kinetic_energy": float(final["kinetic_energy"]),
            "potential_energy": float(final["potential_energy"]),
            "total_energy": float(final["kinetic_energy"] + final["potential_energy"]),
            "work_in": float(final["work_in"]),
            "momentum": float(np.sqrt(sum(float(final[f"momentum_{a}"]) ** 2 for a in axes))),
            "final_mean_speed": float(speed.isel(time=-1).mean()),
            "mean_speed": float(speed.mean())}


def run_statistics(name, nudge=0.0):
    """The :func:`statistics` and verdicts of one case, its free masses' initial positions
    moved by ``nudge`` (relative, e.g. 1e-15: round-off's size) when asked."""
    import numpy as np

    from mifluid import Simulation
    from mifluid.analysis.criteria import analyze
    scene, overrides, options = CASES[name]
    sim = Simulation.from_yaml(SCENES / scene, overrides, threads=1)
    if nudge:
        sim.set_positions(np.where(sim.active[:, None], sim.positions * (1.0 + nudge), 0.0))
    ds = sim.run(progress=False)
    return {"statistics": statistics(ds),
            "verdicts": {v.phenomenon: bool(v.passed) for v in analyze(ds, **options)}}


def record_statistics():
    """statistics.json: each case's statistics and their round-off spread (the largest
    difference over runs started 1e-15 and -1e-15 away)."""
    cases = {}
    for name in CASES:
        found = run_statistics(name)
        spread = {key: 0.0 for key in found["statistics"]}
        for nudge in (1e-15, -1e-15):
            nudged = run_statistics(name, nudge)["statistics"]
            for key, value in nudged.items():
                spread[key] = max(spread[key], abs(value - found["statistics"][key]))
        cases[name] = {**found, "round_off_spread": spread}
        print(name, cases[name])
    path = GOLDEN_DIR / "statistics.json"
    path.write_text(json.dumps({"cases": cases}, indent=1, sort_keys=True) + "\n")
    print(f"written: {path}")


def record():
    cases = {name: run_case(name) for name in CASES}
    for case in cases.values():
        del case["statistics"]          # statistics.json holds them, for every CPU
    golden = {"host": host(), "cases": cases}
    path = golden_file(golden["host"])
    path.parent.mkdir(exist_ok=True)
    path.write_text(json.dumps(golden, indent=1, sort_keys=True) + "\n")
    print(f"written: {path}")


if __name__ == "__main__":
    import sys
    record_statistics() if "--statistics" in sys.argv[1:] else record()

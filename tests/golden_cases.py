"""The golden regression: short runs whose every stored value is kept as a checksum.

A refactor must leave these bit for bit (``tests/test_golden.py``). Record them
again only when a change is meant to alter results, and say so in the commit:

    .venv/bin/python tests/golden_cases.py        # writes tests/golden/<this CPU>.json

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
    layout alone keeps it), the step count and the verdicts of one case."""
    from mifluid import Simulation
    from mifluid.analysis.criteria import analyze
    scene, overrides, options = CASES[name]
    sim = Simulation.from_yaml(SCENES / scene, overrides, threads=2)
    ds = sim.run(progress=False)
    verdicts = [v.to_json() for v in analyze(ds, **options)]
    return {"steps": int(ds.attrs["steps"]),
            "rebuilds": int(ds.attrs["neighbour_list_rebuilds"]),
            "variables": {v: checksum(ds[v].transpose(*sorted(ds[v].dims)).values)
                          for v in sorted(ds.variables)},
            "verdicts": json.loads(json.dumps(verdicts))}


def record():
    golden = {"host": host(), "cases": {name: run_case(name) for name in CASES}}
    path = golden_file(golden["host"])
    path.parent.mkdir(exist_ok=True)
    path.write_text(json.dumps(golden, indent=1, sort_keys=True) + "\n")
    print(f"written: {path}")


if __name__ == "__main__":
    record()

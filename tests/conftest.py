"""Shared helpers: small scenes built as dicts, with the paper's parameters by default."""

import os
import pathlib

import numpy as np
import pytest

from mifluid.jit import numba

# Under pytest-xdist the workers share the machine's cores: one numba thread each. A
# parallel region whose second thread waits for a core that another worker holds costs a time
# slice per barrier (characterize of a 400-mass fluid took 600 s instead of 22 with two
# workers of two threads on two cores). Tests that compare thread counts set theirs; the
# commands tests start take --threads 1. (Not NUMBA_NUM_THREADS: numba reads its environment
# again when it compiles, and a worker's pool would then have one thread.)
SHARED_CORES = int(os.environ.get("PYTEST_XDIST_WORKER_COUNT", "1")) > 1


@pytest.fixture(autouse=True)
def one_numba_thread_per_worker():
    if SHARED_CORES:
        numba.set_num_threads(1)

SCENES = pathlib.Path(__file__).resolve().parents[1] / "config" / "scenes"
PAPER = dict(m=0.05, k=0.15, de0=0.09, z=5.0, dv0=0.035, T=1 / 1050)


def points_scene(positions, velocities=None, interactions=None, box=None, periodic=None,
                 mass=PAPER["m"], time_step=PAPER["T"], duration=1.0, motion="free", extra_groups=None):
    """A one-group scene with masses at explicit positions."""
    positions = np.asarray(positions, float)
    dim = positions.shape[1]
    if box is None:
        box = ([-10.0] * dim, [10.0] * dim)
    scene = {
        "dimension": dim, "time_step": time_step, "duration": duration,
        "output_interval": duration / 10,
        "box": {"lower": list(box[0]), "upper": list(box[1]),
                "periodic": list(periodic) if periodic is not None else [False] * dim},
        "groups": {"fluid": {"mass": mass, "motion": motion,
                             "place": {"type": "points", "positions": positions.tolist()}}},
        "interactions": interactions or {},
    }
    scene["groups"].update(extra_groups or {})
    return scene


def proximity(kind="visco_elastic_buffer", groups=("fluid", "fluid"), **params):
    values = {"k": PAPER["k"], "de0": PAPER["de0"], "z": PAPER["z"], "dv0": PAPER["dv0"]}
    values.update(params)
    keep = {"buffer": ("k", "de0"), "viscous": ("z", "dv0"),
            "visco_elastic_buffer": ("k", "de0", "z", "dv0")}[kind]
    keep += ("temperature",) if "temperature" in params else ()
    return {"type": kind, "between": [list(groups)], **{key: values[key] for key in keep}}


def random_fluid(n, dim, neighbours=20.0, seed=0, speed=0.1):
    """n masses uniform in a periodic box sized for ``neighbours`` masses within de0."""
    rng = np.random.default_rng(seed)
    volume = n * (np.pi * PAPER["de0"] ** 2 if dim == 2 else 4 / 3 * np.pi * PAPER["de0"] ** 3) / neighbours
    side = volume ** (1 / dim)
    return rng.random((n, dim)) * side, rng.normal(0.0, speed, (n, dim)), side


@pytest.fixture
def paper():
    return dict(PAPER)


@pytest.fixture
def scenes():
    """The folder of the shipped scenes."""
    return SCENES


@pytest.fixture
def example_scene(scenes):
    return scenes / "example.yaml"

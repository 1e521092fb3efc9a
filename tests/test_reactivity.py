"""Reactivity: objects and fluid act on each other."""

import numpy as np

from mifluid import Simulation


def censer_x(scenes, overrides):
    ds = Simulation.from_yaml(scenes / "e5_thurible.yaml", overrides + ["duration=3 s"]).run(
        progress=False)
    censer = ds["group"].values == list(ds["groups"].values).index("censer")
    return np.nanmean(ds.x.values[censer], axis=0)


def test_the_medium_damps_the_swinging_thurible(scenes):
    """Feedback: the same hand motion swings the censer less when it pushes through the medium."""
    free = censer_x(scenes, ["interactions.contact=null"])
    in_smoke = censer_x(scenes, [])
    assert np.abs(free - in_smoke).max() > 0.05             # the fluid changes the object's motion
    assert in_smoke.std() < 0.85 * free.std()

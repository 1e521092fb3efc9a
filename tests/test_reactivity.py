"""Reactivity: objects and fluid act on each other."""

import numpy as np

from mifluid import Simulation
from mifluid.io import trajectory


def censer_x(scenes, overrides):
    ds = Simulation.from_yaml(scenes / "e5_thurible.yaml", overrides + ["duration=3 s"]).run(
        progress=False)
    censer = ds["group"].values == trajectory.group_index(ds, "censer")
    return np.nanmean(ds.x.values[censer], axis=0)


def test_the_medium_damps_the_swinging_thurible(scenes):
    """Feedback: the same hand motion swings the censer less when it pushes through the medium."""
    free = censer_x(scenes, ["interactions.contact=null"])
    in_smoke = censer_x(scenes, [])
    assert np.abs(free - in_smoke).max() > 0.05             # the fluid changes the object's motion
    assert in_smoke.std() < 0.85 * free.std()


def test_a_leaf_rises_in_the_current_then_falls(scenes):
    """The paper's leaf (§3.1): lifted by a rising puff, it falls back when the puff is spent."""
    ds = Simulation.from_yaml(scenes / "e5_leaf.yaml").run(progress=False)
    leaf = ds["group"].values == trajectory.group_index(ds, "leaf")
    height = np.nanmean(ds.y.values[leaf], axis=0)
    top = int(np.argmax(height))
    assert height[top] - height[0] > 0.5                  # carried up by the current
    assert height[top] - height[-1] > 0.5                 # and back down under its weight
    assert 0 < top < len(height) - 1

"""The run protocol shared by `mifluid run` and the workflow: what a run leaves behind."""

import pytest

from mifluid.engine import BlowUp, UnstableScene
from mifluid.engine.runs import run_to_file
from mifluid.io import trajectory
from mifluid.scene import load_scene

CLUSTER = {        # 40 masses within 1 cm: more simultaneous viscous contacts than stable
    "dimension": 2, "time_step": 1 / 1050, "duration": 1.0, "output_interval": 10 / 1050,
    "box": {"lower": [-1, -1], "upper": [1, 1]},
    "groups": {"fluid": {"mass": 0.05, "velocity_noise": 0.1,
                         "place": {"type": "random", "lower": [0, 0], "upper": [0.01, 0.01],
                                   "count": 40}}},
    "interactions": {"viscous": {"type": "viscous", "between": [["fluid", "fluid"]], "z": 5.0,
                                 "dv0": 0.035}},
}


def test_a_complete_run_is_marked_complete(tmp_path, example_scene):
    out = tmp_path / "r.nc"
    outcome = run_to_file(load_scene(example_scene, ["duration=0.05 s"]), out, progress=False)
    assert outcome.status == "complete" and outcome.path == out and outcome.error is None
    assert trajectory.status(trajectory.read(out)) == "complete"


def test_a_refused_scene_raises_or_is_a_marked_file(tmp_path):
    scene = load_scene(CLUSTER)
    with pytest.raises(UnstableScene):
        run_to_file(scene, tmp_path / "a.nc")
    assert not (tmp_path / "a.nc").exists()
    outcome = run_to_file(scene, tmp_path / "b.nc", keep_failures=True)
    refused = trajectory.read(tmp_path / "b.nc")
    assert outcome.status.startswith("REFUSED") and trajectory.status(refused) == outcome.status
    assert trajectory.scene(refused)["groups"]["fluid"]["mass"] == 0.05


@pytest.mark.parametrize("keep", [False, True])
def test_a_blow_up_keeps_the_frames_before_it(tmp_path, keep):
    """A frame every step: when the run blows up, the frames after the first still wait for
    their chunk, and they are written too."""
    out = tmp_path / "r.nc"
    every_step = {**CLUSTER, "output_interval": CLUSTER["time_step"]}
    outcome = run_to_file(load_scene(every_step), out, check_stability=False, progress=False,
                          keep_failures=keep)
    assert isinstance(outcome.error, BlowUp) and outcome.status.startswith("FAILED")
    assert outcome.path == (out if keep else out.with_suffix(".failed.nc"))
    assert out.exists() == keep
    partial = trajectory.read(outcome.path)
    assert trajectory.status(partial) == outcome.status and partial.sizes["time"] >= 1
    assert partial.sizes["time"] == outcome.frames > 1

"""time_step: auto: the step chosen meets its error budget, measured here again, not assumed."""

import numpy as np
import pytest
from conftest import points_scene, proximity, random_fluid

from mifluid import Simulation
from mifluid.engine.timestep import (
    REFERENCE,
    SHARE,
    NoStepWithinBudget,
    observables,
    relative_errors,
)


def auto_scene(**settings):
    x, _, side = random_fluid(150, 2, seed=5)
    scene = points_scene(x, box=([0, 0], [side, side]), periodic=[True, True], duration=0.2,
                         interactions={"p": proximity(z=1.0)})
    scene["groups"]["fluid"]["velocity_noise"] = 0.3
    scene.update({"time_step": "auto", "time_step_probe": 0.2, "output_interval": 0.02,
                  **settings})
    return scene


def probe(scene, step):
    sim = Simulation.from_dict({**scene, "time_step": step}, check_stability=False)
    return observables(sim.run(output_interval=0.01, progress=False), sim.system)


@pytest.mark.parametrize("budget", [0.02, 0.002])
def test_the_step_chosen_is_within_its_budget(budget):
    scene = auto_scene(time_step_error=budget)
    sim = Simulation.from_dict(scene)
    choice = sim.step_choice
    T = sim.T
    assert T == choice.time_step <= SHARE * choice.stable_limit
    assert 0.02 / T == pytest.approx(round(0.02 / T), abs=1e-9)     # frames stay even
    errors = relative_errors(probe(scene, T), probe(scene, T / REFERENCE))
    assert max(errors.values()) == pytest.approx(choice.error, rel=1e-9, abs=1e-15)
    assert choice.error <= budget


def test_a_tighter_budget_gives_a_smaller_step_and_the_result_says_so():
    loose = Simulation.from_dict(auto_scene(time_step_error=0.05))
    tight = Simulation.from_dict(auto_scene(time_step_error=2e-3))
    assert tight.T < loose.T
    ds = tight.run(progress=False)
    assert ds.attrs["time_step_choice"] == "auto"
    assert ds.attrs["time_step"] == tight.T
    assert ds.attrs["time_step_error_measured"] <= ds.attrs["time_step_error_budget"] == 2e-3
    assert "granular temperature of fluid" in ds.attrs["time_step_observable_errors"]
    assert np.allclose(np.diff(ds.time.values), 0.02)


def test_an_impossible_budget_is_refused_with_every_step_tried():
    with pytest.raises(NoStepWithinBudget, match="no step within the error budget 1e-15"):
        Simulation.from_dict(auto_scene(time_step_error=1e-15, time_step_probe=0.05))


def test_check_prints_what_auto_measured(tmp_path, capsys):
    """`mifluid check` on a scene with time_step: auto (issue 43, item 9): the step and the
    errors it was chosen by, as the result file records them."""
    import yaml

    from mifluid.apps.cli import main
    path = tmp_path / "auto.yaml"
    path.write_text(yaml.safe_dump(auto_scene(time_step_error=0.02)))
    assert main(["check", str(path)]) == 0
    text = capsys.readouterr().out
    assert "time_step: auto chose" in text and "against the same 0.2 s at T/4, within 0.02" in text


def test_a_held_flow_s_probe_measures_the_power_put_in():
    """The held flow's work rate Δ work_in / Δt is an observable (in a steady held flow, the
    power the fluid dissipates); a scene that nothing drives has none."""
    still = auto_scene()
    assert "power put in" not in probe(still, 0.002)
    held = {**still, "forcing": {"flow": {"groups": ["fluid"], "axis": "x", "velocity": 0.2}}}
    sim = Simulation.from_dict({**held, "time_step": 0.002}, check_stability=False)
    ds = sim.run(output_interval=0.01, progress=False)
    rate = (ds["work_in"].values[-1] - ds["work_in"].values[0]) / (
        ds["time"].values[-1] - ds["time"].values[0])
    assert rate > 0
    assert observables(ds, sim.system)["power put in"] == pytest.approx(rate)

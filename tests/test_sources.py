"""Sources: emission schedule, jet geometry, recoil and momentum balance, outflow, output."""

import copy

import numpy as np
import pytest

from mifluid.analysis.criteria import dissipation, feedback, momentum_balance
from mifluid.constants import EXCHANGES
from mifluid.engine.simulation import Simulation
from mifluid.scene import SceneError, load_scene

T = 1e-3
M_JET = 0.01          # kg per emitted mass
U = 2.0               # m/s jet speed
RATE = 100.0          # masses per second

ROCKET = {
    "dimension": 2, "time_step": T, "duration": 0.5, "output_interval": 0.01,
    "box": {"lower": [-5, -5], "upper": [5, 5]},
    "groups": {
        "rocket": {"mass": 0.5, "place": {"type": "ring", "center": [0, 0], "radius": 0.05,
                                          "count": 4}},
        "exhaust": {"mass": M_JET, "place": {"type": "reserve", "count": 60}},
    },
    "interactions": {
        "frame": {"type": "linear", "between": [["rocket", "rocket"]], "within": 0.2,
                  "k": 50.0, "z": 0.1},
        "exhaust_pressure": {"type": "visco_elastic_buffer", "between": [["exhaust", "exhaust"]],
                             "k": 0.5, "de0": 0.02, "z": 0.05, "dv0": 0.02},
    },
    "sources": {
        "nozzle": {"group": "exhaust", "object": "rocket", "position": [-0.06, 0],
                   "direction": [-1, 0], "speed": U, "rate": RATE},
    },
}


def scene(changes=(), base=ROCKET):
    return load_scene(copy.deepcopy(base), list(changes))


def test_rocket_recoil_and_momentum_balance():
    """No force between exhaust and rocket: each emission changes the rocket's velocity by
    −m u / M exactly, and the total momentum grows only by the momentum the emitted masses
    had as part of the rocket, Σ_k m v_rocket(t_k) = −(m² u / M) N (N − 1) / 2."""
    sim = Simulation(scene())
    ds = sim.run()
    N = int(ds.source_emitted[0, -1])
    assert N == int(0.5 * RATE) + 1
    M = 4 * 0.5
    rocket = ds.group.values == 0
    v_rocket = ds.vx.values[rocket, -1]
    assert np.allclose(v_rocket, N * M_JET * U / M, rtol=1e-9)     # pushed forward (+x)
    assert float(ds.source_impulse_x[0, -1]) == pytest.approx(N * M_JET * U, rel=1e-12)
    expected = -(M_JET ** 2 * U / M) * N * (N - 1) / 2 * -1         # jet to −x: rocket to +x
    assert float(ds.momentum_x[-1]) == pytest.approx(expected, rel=1e-6)
    assert abs(float(ds.momentum_y[-1])) < 1e-12
    # the mean recoil force is rate × m u
    t, impulse = ds.time.values, ds.source_impulse_x.isel(sources=0).values
    assert np.polyfit(t, impulse, 1)[0] == pytest.approx(RATE * M_JET * U, rel=0.02)


def test_emission_schedule_and_missing_values():
    sim = Simulation(scene(["duration=0.1", "sources.nozzle.start=0.0205"]))
    ds = sim.run()
    exhaust = ds.group.values == 1
    created = ds.time_created.values[exhaust]
    emitted = np.isfinite(created)
    # mass q at start + q / rate, rounded up to a whole step
    expected = np.ceil((0.0205 + np.arange(emitted.sum()) / RATE) / T - 1e-9) * T
    assert np.allclose(created[emitted], expected)
    assert emitted.sum() == int((0.1 - 0.0205) * RATE) + 1
    x = ds.x.values[exhaust]
    for k, t in enumerate(ds.time.values):
        exists = emitted & (created <= t + 1e-12)
        assert np.all(np.isfinite(x[exists, k])) and np.all(np.isnan(x[~exists, k]))
    assert np.all(np.isnan(ds.time_removed.values))
    assert ds.time_created.attrs["units"] == "s" and ds.source_impulse_x.attrs["units"] == "N s"


def test_jet_from_a_moving_turning_object():
    """A source on a driven object that moves at V and turns: an emitted mass leaves with
    V + u R(θ) d from the turned offset."""
    base = copy.deepcopy(ROCKET)
    base["groups"]["rocket"].update(motion="driven", path={
        "type": "swing", "pivot": [0.0, -1.0], "amplitude": 0.5, "frequency": 0.5})
    base["interactions"] = {}
    sim = Simulation(scene(["duration=0.3"], base))
    while sim.step_index < 200:
        sim.step(1)
    new = np.flatnonzero(sim.time_created == sim.time)
    assert len(new) == 1
    i = new[0]
    rocket = np.flatnonzero(sim.system.group == 0)
    theta = 0.5 * np.sin(2 * np.pi * 0.5 * sim.time)
    turn = np.array([[np.cos(theta), -np.sin(theta)], [np.sin(theta), np.cos(theta)]])
    anchor = rocket[np.argmin(np.linalg.norm(sim.system.positions[rocket] - [-0.06, 0], axis=1))]
    v_anchor = sim.velocities[anchor]
    assert np.linalg.norm(v_anchor) > 0.1
    assert np.allclose(sim.velocities[i], v_anchor + U * turn @ [-1.0, 0.0], atol=1e-9)
    offset = np.array([-0.06, 0]) - sim.system.positions[anchor]
    assert np.allclose(sim.positions[i], sim.positions[anchor] + turn @ offset, atol=1e-9)


def test_spread_and_nozzle_width():
    changes = ["sources.nozzle.spread=40 deg", "sources.nozzle.width=0.02", "duration=0.3",
               "interactions.exhaust_pressure=null", "groups.rocket.motion=fixed"]
    sim = Simulation(scene(changes))
    sim.step(300)
    exhaust = np.flatnonzero(np.isfinite(sim.time_created) & (sim.system.group == 1))
    v = sim.velocities[exhaust]
    angle = np.degrees(np.arctan2(v[:, 1], -v[:, 0]))
    assert np.allclose(np.linalg.norm(v, axis=1), U)
    assert np.abs(angle).max() <= 20 and np.abs(angle).max() > 15
    assert abs(np.mean(angle)) < 5
    start = sim.positions[exhaust] - v * (sim.time - sim.time_created[exhaust])[:, None]
    across = start[:, 1]
    assert np.abs(across).max() <= 0.01 + 1e-12 and np.abs(across).max() > 0.007


def test_outflow_removes_masses_and_their_energy():
    changes = ["box.lower=[-0.5, -0.5]", "box.upper=[0.5, 0.5]", "box.outflow=remove",
               "groups.rocket.motion=fixed"]
    ds = Simulation(scene(changes)).run()
    exhaust = ds.group.values == 1
    removed = np.isfinite(ds.time_removed.values)
    assert removed.sum() > 10 and np.all(exhaust[removed])
    for i in np.flatnonzero(removed)[:5]:
        after = ds.time.values > ds.time_removed.values[i] + 1e-12
        assert np.all(np.isnan(ds.x.values[i, after]))
        travelled = (ds.time_removed.values[i] - ds.time_created.values[i]) * U
        assert 0.44 - 0.1 < travelled < 0.44 + 32 * T * U + 0.1   # left 0.44 m away, within a check
    # every mass emitted after t = 0 brings ½ m u² in (the first is part of the initial state);
    # what left the box is not counted as dissipated
    later = int(ds.source_emitted[0, -1]) - 1
    assert float(ds.work_in[-1]) == pytest.approx(0.5 * M_JET * U ** 2 * later, rel=1e-12)
    assert float(ds.energy_out[-1]) > 0
    assert dissipation(ds).value < 0.2


def test_results_do_not_depend_on_recording_with_sources_and_outflow():
    changes = ["box.lower=[-0.5, -0.5]", "box.upper=[0.5, 0.5]", "box.outflow=remove",
               "duration=0.4"]
    a = Simulation(scene(changes + ["output_interval=0.007"])).run()
    b = Simulation(scene(changes + ["output_interval=0.1"])).run()
    assert np.array_equal(a.restart_position_x.values, b.restart_position_x.values,
                          equal_nan=True)         # the last step's state (not a frame of b's)
    assert np.array_equal(a.time_removed.values, b.time_removed.values, equal_nan=True)


@pytest.mark.parametrize("change, where, message", [
    ("groups.exhaust.place.count=10", "groups.exhaust.place.count", "emit 51 masses"),
    ("sources.nozzle.group=rocket", "sources.nozzle.group", "must name a reserve group"),
    ("sources.nozzle.object=exhaust", "sources.nozzle.object", "not a reserve"),
    ("sources.nozzle.direction=[0, 0]", "sources.nozzle.direction", "zero vector"),
    ("interactions.frame.between=[[rocket, exhaust]]", "interactions.frame.between[0]",
     "cannot join a reserve"),
])
def test_source_mistakes_are_named(change, where, message):
    with pytest.raises(SceneError) as error:
        scene([change])
    assert where in str(error.value) and message in str(error.value)


def test_reserve_without_source_is_refused():
    base = copy.deepcopy(ROCKET)
    base["groups"]["spare"] = {"mass": 0.01, "place": {"type": "reserve", "count": 3}}
    with pytest.raises(SceneError, match="no source emits this reserve group"):
        load_scene(base)


@pytest.mark.parametrize("motion", ["free", "fixed"])
def test_momentum_balance_with_fluid_walls_gravity_and_outflow(motion):
    """Every way momentum reaches the free masses is booked: the residual is round-off, for a
    source on a free object (recoil) and on a fixed one (the mass emitted at t = 0 is part
    of the initial momentum)."""
    base = copy.deepcopy(ROCKET)
    base["groups"]["rocket"]["motion"] = motion
    base["box"].update(lower=[-0.6, -0.6], upper=[0.6, 0.6], outflow="remove")
    base["groups"]["medium"] = {"mass": 0.02, "velocity_noise": 0.05, "place": {
        "type": "random", "lower": [-0.5, -0.5], "upper": [0.5, 0.5], "count": 150}}
    base["groups"]["wall"] = {"mass": 1.0, "motion": "fixed", "place": {
        "type": "lattice", "lower": [-0.6, -0.6], "upper": [0.6, -0.6], "spacing": 0.03}}
    base["groups"]["rocket"]["gravity"] = [0.0, -1.0] if motion == "free" else None
    base["interactions"]["contact"] = {
        "type": "visco_elastic_buffer", "k": 2.0, "de0": 0.06, "z": 0.1, "dv0": 0.06,
        "between": [["medium", "medium"], ["medium", "exhaust"], ["medium", "rocket"],
                    ["exhaust", "rocket"], ["medium", "wall"], ["exhaust", "wall"],
                    ["rocket", "wall"]]}
    ds = Simulation(scene(["duration=0.55"], base)).run()
    verdict = momentum_balance(ds)
    assert verdict.passed and verdict.value < 1e-9
    exchanged = {name: verdict.details[f"exchange_{name}_N_s"]
                 for name in ("held", "gravity", "sources", "outflow")}
    assert all(value > 0 for name, value in exchanged.items()
               if name != "gravity" or motion == "free"), exchanged
    # the check can fail: without the recoil the jet's momentum is unaccounted for
    broken = ds.copy(deep=True)
    broken["momentum_exchange_x"].values[EXCHANGES.index("sources")] += ds.source_impulse_x.isel(sources=0).values
    assert not momentum_balance(broken).passed


def test_feedback_of_a_free_object():
    """A free rocket pushed by its exhaust through a medium departs from its path in vacuum;
    the same run against itself shows no feedback."""
    base = copy.deepcopy(ROCKET)
    base["groups"]["medium"] = {"mass": 0.05, "place": {
        "type": "lattice", "lower": [0.1, -0.3], "upper": [0.7, 0.3], "spacing": 0.04}}
    base["interactions"]["contact"] = {"type": "visco_elastic_buffer", "k": 2.0, "de0": 0.06,
                                       "z": 0.5, "dv0": 0.06, "between": [["medium", "rocket"]]}
    longer = ["duration=1.0", "groups.exhaust.place.count=101"]
    coupled = Simulation(scene(longer, base)).run()
    vacuum = Simulation(scene(longer + ["interactions.contact=null"], base)).run()
    verdict = feedback(coupled, vacuum, "rocket")
    assert verdict.passed and verdict.details["centre_final_m"][0] < \
        verdict.details["reference_centre_final_m"][0]
    assert not feedback(coupled, coupled, "rocket").passed

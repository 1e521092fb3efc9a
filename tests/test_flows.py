"""Flows a scene sets up: a held mean velocity (``forcing``: the flow is held, its momentum and
work booked) and an initial double shear layer (``initial_flow``)."""

import numpy as np
import pytest
from conftest import points_scene, proximity

from mifluid import SceneError, Simulation, load_scene
from mifluid.constants import EXCHANGES

U = 0.3   # m/s, held along x


def forced(interactions=None, integrator="cordis", periodic=(True, True), axis="x",
           group="fluid", motion="free", extra=None, seed=0):
    """A periodic 2D gas of 60 masses at random speeds, held at mean vx = U, and a fixed mass."""
    rng = np.random.default_rng(seed)
    positions = rng.uniform(0.0, 1.0, (60, 2))
    scene = points_scene(positions, interactions=interactions, box=([0.0, 0.0], [1.0, 1.0]),
                         periodic=periodic, duration=0.5, motion=motion,
                         extra_groups={"post": {"mass": 1.0, "motion": "fixed", "place": {
                             "type": "points", "positions": [[0.5, 0.5]]}}})
    scene["groups"]["fluid"]["velocity_noise"] = 0.2 if motion == "free" else 0.0
    scene["integrator"] = integrator
    scene["forcing"] = {"drive": {"groups": [group], "axis": axis, "velocity": U}, **(extra or {})}
    return scene


def mean_vx(ds):
    fluid = ds["group"].values == 0
    return ds["vx"].values[fluid].mean(axis=0)        # equal masses: the mass-weighted mean


@pytest.mark.parametrize("integrator", ["cordis", "verlet", "exponential_viscous"])
def test_the_mean_velocity_is_held_after_every_step(integrator):
    ds = Simulation.from_dict(forced({"v": proximity(groups=("fluid", "post"))},
                                     integrator)).run(progress=False)
    assert abs(mean_vx(ds)[0] - U) > 0.05            # the noise starts it elsewhere
    assert mean_vx(ds)[1:] == pytest.approx(U, abs=1e-12)


def test_groups_held_together_keep_their_joint_mean_not_each_their_own():
    scene = forced()
    scene["groups"]["dye"] = {"mass": 0.1, "place": {"type": "points", "positions": [[0.2, 0.2]]},
                              "velocity": [1.0, 0.0]}
    scene["forcing"]["drive"]["groups"] = ["fluid", "dye"]
    ds = Simulation.from_dict(scene).run(progress=False)
    free = ds["group"].values != 1                        # fluid and dye, not the post
    mass = ds["mass"].values[free]
    joint = (mass[:, None] * ds["vx"].values[free]).sum(axis=0) / mass.sum()
    assert joint[1:] == pytest.approx(U, abs=1e-12)
    assert abs(mean_vx(ds)[-1] - U) > 1e-3              # the fluid alone is not held at U


def test_a_free_gas_gains_exactly_the_work_of_the_forcing():
    """No interactions: ΔKE = Σ m Δ (v + Δ/2) booked in ``work_in``, to round-off."""
    ds = Simulation.from_dict(forced()).run(progress=False)
    gained = ds.kinetic_energy.values - ds.kinetic_energy.values[0]
    assert ds.work_in.values[-1] != 0.0
    assert gained == pytest.approx(ds.work_in.values, rel=1e-9, abs=1e-12)


def test_momentum_given_is_booked_as_the_forcing_exchange():
    """ΔP of the free masses = Σ of the exchanges; the held mass's share and the forcing's."""
    ds = Simulation.from_dict(forced({"v": proximity(groups=("fluid", "post"))})).run(progress=False)
    exchange = ds.momentum_exchange_x
    forcing = exchange.isel(exchange=EXCHANGES.index("forcing")).values
    held = exchange.isel(exchange=EXCHANGES.index("held")).values
    assert abs(forcing[-1]) > 0.0 and abs(held[-1]) > 0.0    # the post takes momentum, U holds
    change = ds.free_momentum_x.values - ds.free_momentum_x.values[0]
    assert change == pytest.approx(exchange.sum("exchange").values, abs=1e-12)


def test_a_dissipative_fluid_never_gains_more_than_the_work_put_in():
    """Viscous and elastic pairs: E(t) − E(0) = work in − dissipated ≤ work in."""
    fluid = {"v": proximity("visco_elastic_buffer", de0=0.1, dv0=0.1),
             "p": proximity(groups=("fluid", "post"))}
    ds = Simulation.from_dict(forced(fluid)).run(progress=False)
    energy = ds.kinetic_energy.values + ds.potential_energy.values
    assert np.all(energy - energy[0] <= ds.work_in.values + 1e-9)
    assert ds.work_in.values[-1] > 0.0


def test_forcing_is_checked_where_it_is_written():
    with pytest.raises(SceneError, match=r"forcing\.drive\.axis: must be a periodic axis"):
        load_scene(forced(periodic=(False, True)))
    with pytest.raises(SceneError, match=r"forcing\.drive\.groups\[0\]: only a free group"):
        load_scene(forced(motion="fixed"))
    with pytest.raises(SceneError, match=r"forcing\.drive\.groups\[0\]: undefined group 'air'"):
        load_scene(forced(group="air"))
    with pytest.raises(SceneError, match=r"forcing\.drive\.axis: a 2D scene has no axis 'z'"):
        load_scene(forced(axis="z"))
    with pytest.raises(SceneError, match=r"forcing\.again\.groups\[0\]: group 'fluid' is "
                                         r"already held along x"):
        load_scene(forced(extra={"again": {"groups": ["fluid"], "axis": "x", "velocity": 0.1}}))
    with pytest.raises(SceneError, match=r"forcing\.drive\.velocity: .*velocity"):
        load_scene(forced(extra={}) | {"forcing": {"drive": {"groups": ["fluid"], "axis": "x",
                                                              "velocity": "3 m"}}})


def banded():
    """The gas held at U in the band 0.4 ≤ y < 0.6 (a jet's strip) and at rest below and above
    it: three forcings along x, each in its own region."""
    def band(lower, upper, velocity):
        return {"groups": ["fluid"], "axis": "x", "velocity": velocity,
                "region": {"lower": [0.0, lower], "upper": [1.0, upper]}}
    scene = forced()
    scene["forcing"] = {"jet": band(0.4, 0.6, U), "below": band(0.0, 0.4, 0.0),
                        "above": band(0.6, 1.0, 0.0)}
    return scene


def test_a_region_holds_the_mean_of_the_masses_inside_it_and_moves_no_other():
    """Held along x, a mass stays in its band (y does not change with the forcing): after every
    step the masses in the band have mean vx = U, the others mean 0; momentum and work booked."""
    ds = Simulation.from_dict(banded()).run(progress=False)
    fluid = ds["group"].values == 0
    y, vx = ds["y"].values[fluid], ds["vx"].values[fluid]
    in_band = (y >= 0.4) & (y < 0.6)
    for t in range(1, ds.sizes["time"]):
        assert vx[in_band[:, t], t].mean() == pytest.approx(U, abs=1e-12)
        assert vx[~in_band[:, t], t].mean() == pytest.approx(0.0, abs=1e-12)
    change = ds.free_momentum_x.values - ds.free_momentum_x.values[0]
    assert change == pytest.approx(ds.momentum_exchange_x.sum("exchange").values, abs=1e-12)
    gained = ds.kinetic_energy.values - ds.kinetic_energy.values[0]
    assert gained == pytest.approx(ds.work_in.values, rel=1e-9, abs=1e-12)


def test_a_region_is_checked_where_it_is_written():
    scene = banded()
    scene["forcing"]["below"]["region"]["upper"] = [1.0, 0.5]
    with pytest.raises(SceneError, match=r"forcing\.below\.groups\[0\]: group 'fluid' is already "
                                         r"held along x in a region that overlaps this one"):
        load_scene(scene)
    scene = banded()
    scene["forcing"]["above"]["region"]["upper"] = [1.0, 1.2]
    with pytest.raises(SceneError, match=r"forcing\.above\.region: axis y: needs box\.lower ≤ "
                                         r"lower < upper ≤ box\.upper \(0 ≤ 0\.6 < 1\.2 ≤ 1 m\)"):
        load_scene(scene)
    scene = banded()
    scene["forcing"]["all"] = {"groups": ["fluid"], "axis": "x", "velocity": 0.0}
    with pytest.raises(SceneError, match=r"forcing\.all\.groups\[0\]: group 'fluid' is already "
                                         r"held along x$"):
        load_scene(scene)
    scene = banded()
    scene["forcing"]["across"] = {"groups": ["fluid"], "axis": "y", "velocity": 0.0}
    load_scene(scene)                                   # another axis: allowed


def layered(**changes):
    flow = {"type": "double_shear_layer", "groups": ["fluid"], "lower": 0.25, "upper": 0.75,
            "difference": 0.2, "thickness": 0.1, "seed": 0.05, "wavelength": 1.0, **changes}
    rng = np.random.default_rng(1)
    scene = points_scene(rng.uniform(0.0, 1.0, (400, 2)), box=([0.0, 0.0], [1.0, 1.0]),
                         periodic=(True, True))
    scene["initial_flow"] = flow
    return scene


def test_the_double_shear_layer_is_the_tanh_profile_and_its_seed():
    sim = Simulation.from_dict(layered())
    x, y = sim.positions.T
    u, v = sim.velocities.T
    expected_u = 0.1 * (np.tanh(2 * (y - 0.25) / 0.1) - np.tanh(2 * (y - 0.75) / 0.1) - 1)
    expected_v = 0.01 * np.sin(2 * np.pi * x) * (np.exp(-((y - 0.25) / 0.1) ** 2)
                                                 - np.exp(-((y - 0.75) / 0.1) ** 2))
    assert u == pytest.approx(expected_u, abs=1e-15) and v == pytest.approx(expected_v, abs=1e-15)
    assert u[(y > 0.4) & (y < 0.6)] == pytest.approx(0.1, abs=1e-3)      # +ΔU/2 between
    assert u[(y < 0.1) | (y > 0.9)] == pytest.approx(-0.1, abs=1e-3)     # −ΔU/2 outside


def test_the_initial_flow_is_checked_where_it_is_written():
    with pytest.raises(SceneError, match=r"initial_flow\.groups\[0\]: undefined group 'air'"):
        load_scene(layered(groups=["air"]))
    with pytest.raises(SceneError, match=r"initial_flow\.upper: must be above lower"):
        load_scene(layered(upper=0.2))
    with pytest.raises(SceneError, match=r"initial_flow\.wavelength: a seed needs its wavelength"):
        load_scene(layered(wavelength=None))


def refreshed(refresh, region=None, n=2000, duration=0.5, seed=3):
    """A periodic 2D ideal gas of ``n`` masses of 0.05 kg at rest but for 0.2 m/s of noise,
    refreshed toward U along x (no interactions: only the band changes a velocity)."""
    rng = np.random.default_rng(seed)
    scene = points_scene(rng.uniform(0.0, 1.0, (n, 2)), box=([0.0, 0.0], [1.0, 1.0]),
                         periodic=(True, True), mass=0.05, duration=duration)
    scene["groups"]["fluid"]["velocity_noise"] = 0.2
    scene["forcing"] = {"band": {"groups": ["fluid"], "axis": "x", "velocity": U,
                                 "refresh": refresh, "region": region}}
    return scene


def test_a_refreshing_band_leaves_the_held_velocity_at_the_set_temperature():
    """The exact Ornstein-Uhlenbeck step: after 10 τ the gas has mean (U, 0) and kT / m per axis
    (equipartition at the band's temperature, not the 0.2 m/s it started with), and its
    energy and momentum changes are the work and the exchange booked, to round-off."""
    kT = 1e-4                                            # J: σ_v = √(kT / m) = 0.0447 m/s
    ds = Simulation.from_dict(refreshed({"time": 0.02, "temperature": kT})).run(progress=False)
    late = ds.sizes["time"] // 2
    vx, vy = ds["vx"].values[:, late:], ds["vy"].values[:, late:]
    samples = vx.size                                    # frames 0.05 s = 2.5 τ apart
    assert vx.mean() == pytest.approx(U, abs=4 * np.sqrt(kT / 0.05 / samples))
    assert vy.mean() == pytest.approx(0.0, abs=4 * np.sqrt(kT / 0.05 / samples))
    for v in (vx, vy):
        assert v.var() == pytest.approx(kT / 0.05, rel=4 * np.sqrt(2 / samples))
    gained = ds.kinetic_energy.values - ds.kinetic_energy.values[0]
    assert gained == pytest.approx(ds.work_in.values, rel=1e-9, abs=1e-12)
    change = ds.free_momentum_x.values - ds.free_momentum_x.values[0]
    assert change == pytest.approx(ds.momentum_exchange_x.sum("exchange").values, rel=1e-12,
                                   abs=1e-12)
    again = Simulation.from_dict(refreshed({"time": 0.02, "temperature": kT})).run(progress=False)
    assert np.array_equal(again["vx"].values, ds["vx"].values)      # counter-based draws
    other = refreshed({"time": 0.02, "temperature": kT})
    other["seed"] = 4
    assert not np.array_equal(Simulation.from_dict(other).run(progress=False)["vx"].values,
                              ds["vx"].values)


def test_a_refreshing_band_changes_only_the_masses_inside_it():
    """A cold band of τ ≪ T along x (0.4 ≤ y < 0.6): a mass inside it at the end of a step
    leaves it at exactly (U, 0) (its last move redone at that velocity, which may leave it just
    outside), then keeps it; a mass that never came near keeps its own velocity."""
    scene = refreshed({"time": 1e-5}, region={"lower": [0.0, 0.4], "upper": [1.0, 0.6]},
                      n=300, duration=0.5)
    scene["groups"]["fluid"]["velocity_noise"] = 1.0
    ds = Simulation.from_dict(scene).run(progress=False)
    y, vx, vy = ds["y"].values, ds["vx"].values, ds["vy"].values
    inside = (y >= 0.4) & (y < 0.6)
    assert vx[:, 1:][inside[:, 1:]] == pytest.approx(U, abs=1e-15)
    assert np.all(vy[:, 1:][inside[:, 1:]] == 0)
    refreshed_now = (np.abs(vx - U) < 1e-15) & (vy == 0)
    assert refreshed_now[:, -1].sum() > inside[:, 0].sum() > 0     # masses come in, none leave
    assert np.all(refreshed_now[refreshed_now[:, 1], 1:])
    far = np.all((y < 0.39) | (y >= 0.61), axis=1)
    assert far.sum() > 100 and np.array_equal(vx[far, -1], vx[far, 0])
    assert np.array_equal(vy[far, -1], vy[far, 0])


def test_a_refreshing_band_is_checked_and_may_lie_inside_a_held_region():
    scene = refreshed({"time": 0.0})
    with pytest.raises(SceneError, match=r"forcing\.band\.refresh\.time: must be > 0"):
        load_scene(scene)
    scene = refreshed({"time": 0.1, "temperature": -1e-5})
    with pytest.raises(SceneError, match=r"forcing\.band\.refresh\.temperature: must be >= 0"):
        load_scene(scene)
    scene = refreshed({"time": 0.1}, region={"lower": [0.0, 0.4], "upper": [1.0, 0.6]})
    scene["forcing"]["flow"] = {"groups": ["fluid"], "axis": "x", "velocity": U}
    load_scene(scene)                                   # the whole gas held, a band refreshed

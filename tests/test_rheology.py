"""The flow curve: the profile, rate and stress read from a forced shear, validated on a
synthetic Newtonian cell with a known answer; the Herschel-Bulkley fit on known curves; and
the measurement itself on E3's fluid."""

import numpy as np
import pytest
import xarray as xr

from mifluid.study import rheology
from mifluid.study.regime import characterize, outside

SIDE = 0.8


def newtonian_cell(rate, mu, n=4000, frames=40, seed=0):
    """A fake result of :func:`rheology.shear_cell` for a Newtonian fluid of dynamic viscosity
    ``mu`` (kg/s in 2D): u' = ∓rate in the gaps, linear through each band (a uniform body force
    there), and the work put in at the power that shear dissipates, L ∫ mu u'² dy."""
    y = np.linspace(0, SIDE, 80_001)
    half = rheology.BAND_SHARE * SIDE / 2
    slope = np.where(np.abs(y - SIDE / 4) < half, -rate * (y - SIDE / 4) / half,
                     np.where(np.abs(y - 3 * SIDE / 4) < half, rate * (y - 3 * SIDE / 4) / half,
                              np.where((y > SIDE / 4) & (y < 3 * SIDE / 4), -rate, rate)))
    u = np.concatenate([[0.0], np.cumsum((slope[1:] + slope[:-1]) / 2 * np.diff(y))])
    u -= u.mean()
    power = SIDE * np.trapezoid(mu * slope ** 2, y)
    rng = np.random.default_rng(seed)
    py = rng.uniform(0, SIDE, (n, frames))
    times = np.linspace(0, 80, frames)
    return xr.Dataset({"y": (("particle", "time"), py),
                       "vx": (("particle", "time"), np.interp(py, y, u)),
                       "work_in": (("time",), power * times)}, coords={"time": times})


def test_a_newtonian_cells_rate_and_stress_are_recovered():
    rate, mu, density = 0.3, 0.02, 31.25
    point = rheology.shear_point(newtonian_cell(rate, mu), SIDE, density, 0.04)
    assert point["shear_rate_1_s"] == pytest.approx(rate, rel=0.01)
    assert point["stress_n_m"] == pytest.approx(mu * rate, rel=0.02)
    assert point["nu_m2_s"] == pytest.approx(mu / density, rel=0.03)
    assert point["profile_r2"] > 0.999 and point["stress_stderr_n_m"] < 1e-3 * mu * rate


def test_the_power_a_thermal_cell_loses_at_rest_is_taken_out():
    """Holding a band's mean velocity in a thermal fluid also takes out the thermostat's random
    momentum: a power independent of U, measured with the bands at rest and subtracted."""
    rate, mu, density, loss = 0.3, 0.02, 31.25, -1e-3
    ds = newtonian_cell(rate, mu)
    ds["work_in"] = ds["work_in"] + loss * ds["time"]
    biased = rheology.shear_point(ds, SIDE, density, 0.04)
    point = rheology.shear_point(ds, SIDE, density, 0.04, rest_power=loss, rest_power_stderr=1e-6)
    assert point["stress_n_m"] == pytest.approx(mu * rate, rel=0.02)
    assert biased["stress_n_m"] < 0.5 * mu * rate
    assert point["stress_stderr_n_m"] > biased["stress_stderr_n_m"]


def test_only_a_fluid_with_a_temperature_is_thermal():
    from mifluid.scene import load_scene
    scene = "config/scenes/e3_driven.yaml"
    assert not rheology.thermal(load_scene(scene), "fluid")
    assert rheology.thermal(load_scene(scene, ["interactions.viscous.temperature=1e-5 J"]),
                            "fluid")


def test_a_plug_is_not_a_simple_shear():
    """Masses that do not shear in the gaps (a plug moving with a band) give a poor fit."""
    ds = newtonian_cell(0.3, 0.02)
    y = ds["y"].values
    ds["vx"] = (("particle", "time"), np.where(np.abs(y - 0.45) < 0.1, 0.05, ds["vx"].values))
    assert rheology.shear_point(ds, SIDE, 31.25, 0.04)["profile_r2"] < 0.95


def test_the_stress_weight_is_one_in_the_gaps_and_zero_at_the_bands_middles():
    phi = rheology.stress_weight(np.array([SIDE / 4, 3 * SIDE / 4, SIDE / 2, 0.0, SIDE / 4 + 0.02]),
                                 SIDE)
    assert phi.tolist() == pytest.approx([0, 0, 1, 1, 0.5])


def test_the_fit_finds_a_yield_stress_only_where_there_is_one():
    rates = np.geomspace(0.03, 1.0, 6)
    rng = np.random.default_rng(1)
    errors = np.full(6, 1e-4)
    newtonian = rheology.fit_flow_curve(rates, 0.02 * rates + rng.normal(0, 1e-4, 6), errors)
    assert not newtonian["has_yield_stress"]
    assert newtonian["flow_index"] == pytest.approx(1.0, abs=0.1)
    bingham = rheology.fit_flow_curve(rates, 3e-3 + 0.006 * rates + rng.normal(0, 1e-4, 6), errors)
    assert bingham["has_yield_stress"]
    assert abs(bingham["yield_stress_n_m"] - 3e-3) < 3 * bingham["yield_stress_stderr_n_m"]
    nu = rheology.apparent_viscosity(bingham, 0.5, 31.25)
    assert nu == pytest.approx((3e-3 + 0.006 * 0.5) / (31.25 * 0.5), rel=0.05)


def test_a_resolved_yield_stress_puts_a_regime_outside():
    regime = {"reynolds": 100.0, "mach": 0.2, "resolution": 20, "flow_times": 40,
              "has_yield_stress": True, "yield_stress_n_m": 3e-3, "yield_stress_stderr_n_m": 1e-4}
    target = {"reynolds": [47, None], "mach": 0.3}
    assert any("yield stress" in reason for reason in outside(regime, target))
    assert outside({**regime, "has_yield_stress": False}, target) == []


def test_the_forced_shear_of_e3s_fluid_shears_it():
    """A short forced shear of E3's fluid: the bands drive a linear profile in the gaps, the
    forcing puts energy in, and the measured rate is near the nominal one (slip at the bands
    only lowers it)."""
    points = rheology.measure_flow_curve("config/scenes/e3_driven.yaml", "fluid", [0.5],
                                         particles=200, duration=8.0, threads=1)
    point = points[0]
    assert 0.3 * 0.5 < point["shear_rate_1_s"] <= 1.05 * 0.5
    assert point["stress_n_m"] > 3 * point["stress_stderr_n_m"] > 0
    assert point["profile_r2"] > 0.8


@pytest.mark.slow
def test_the_flow_curves_viscosity_is_the_shear_waves_at_the_same_shear_rate():
    """E3's fluid at U / L = 0.125 /s (E3_driven's flow, L 0.4 m, U 0.05 m/s): the steady shear
    at that rate and the shear wave whose largest shear rate it is agree within 30 %, and the
    fluid thins: ν at four times the rate is lower by a third or more."""
    scene = "config/scenes/e3_driven.yaml"
    regime = characterize(scene, "fluid", 0.4, 0.05, particles=600, threads=1, flow_curve=[1, 4])
    slow, fast = regime["flow_curve"]
    assert slow["nu_m2_s"] == pytest.approx(regime["nu_m2_s"], rel=0.3)
    assert fast["nu_m2_s"] < 0.67 * slow["nu_m2_s"]
    assert regime["reynolds"] == pytest.approx(0.05 * 0.4 / regime["nu_flow_m2_s"])


@pytest.mark.parametrize("yield_stress", [2e-3, 0.0])
def test_the_error_of_re_from_the_fit_is_the_scatter_of_re_over_noisy_flow_curves(
        yield_stress):
    """A flow curve σ = σ_y + 0.01 γ̇^0.8 N/m sampled at 0.25-4 × U / L with 5 % errors: Re
    from each of 400 noisy realisations scatters as the first-order error that the fit gives
    (within 20 %) where the yield stress is clear of its bound σ_y ≥ 0; at the bound (σ_y = 0,
    a liquid) the bound narrows the scatter and the first-order error is the larger one."""
    from mifluid.study.regime import reynolds_stderr
    speed, length, density = 0.09, 0.8, 31.25
    rates = np.array([0.25, 0.5, 1, 2, 4]) * speed / length
    exact = yield_stress + 0.01 * rates ** 0.8
    rng = np.random.default_rng(7)

    def fitted(stresses):
        """(the fit, Re at U / L from it) of one realisation."""
        fit = rheology.fit_flow_curve(rates, stresses, 0.05 * exact)
        return fit, speed * length / rheology.apparent_viscosity(fit, speed / length, density)

    samples = [fitted(exact * (1 + rng.normal(0, 0.05, len(rates))))[1] for _ in range(400)]
    scatter = np.std(samples, ddof=1)
    fit, reynolds = fitted(exact)
    error = reynolds_stderr(fit, speed / length, reynolds)
    if yield_stress:
        assert error == pytest.approx(scatter, rel=0.2)
    else:
        assert scatter < error < 2 * scatter


def test_flow_curves_of_one_fluid_pool_into_one_fit_and_two_fluids_do_not():
    """Three regimes each with five points of σ = 0.01 γ̇^0.8 N/m about its own U / L, 5 %
    noise: the pooled fit gives each regime's Re within three of its errors and χ² per degree of
    freedom near 1; with one regime's fluid 1.5 times as viscous, χ²/dof far above 1 and Re's
    error widened by √(χ²/dof)."""
    from mifluid.study.regime import pooled_flow_curve, pooled_reynolds
    length, density = 0.8, 31.25
    rng = np.random.default_rng(3)

    def regime(speed, consistency=0.01):
        rates = np.array([0.25, 0.5, 1, 2, 4]) * speed / length
        exact = consistency * rates ** 0.8
        stresses = exact * (1 + rng.normal(0, 0.05, len(rates)))
        return {"speed_m_s": speed, "length_m": length, "flow_curve": [
            {"shear_rate_1_s": r, "stress_n_m": s, "stress_stderr_n_m": 0.05 * e,
             "nu_m2_s": s / (density * r)} for r, s, e in zip(rates, stresses, exact)]}

    one = [regime(u) for u in (0.03, 0.06, 0.09)]
    pooled = pooled_flow_curve(one)
    assert pooled["points"] == 15 and pooled["mass_density"] == pytest.approx(density)
    assert 0.3 < pooled["chi2_dof"] < 2.5
    for r in one:
        rate = r["speed_m_s"] / length
        exact = r["speed_m_s"] * length * density * rate / (0.01 * rate ** 0.8)
        reynolds, error, measured = pooled_reynolds(r, pooled)
        assert measured and abs(reynolds - exact) < 3 * error < 0.1 * exact
    two = pooled_flow_curve(one[:1] + [regime(0.06, 0.015)] + one[2:])
    assert two["chi2_dof"] > 10
    error = pooled_reynolds(one[0], two)[1]        # the Birge ratio widens the error
    assert error == pytest.approx(np.sqrt(two["chi2_dof"]) * pooled_reynolds(
        one[0], {**two, "chi2_dof": 1.0})[1])
    assert pooled_flow_curve([{"flow_curve": one[0]["flow_curve"][:3]}]) is None
    assert np.isnan(pooled_reynolds(one[0], None)[0])
    assert pooled_reynolds({}, pooled)[2] is False                 # a regime with no U / L
    wake = {**one[0], "by_phenomenon": {"von_karman": {"speed_m_s": one[0]["speed_m_s"] * 1.1,
                                                       "length_m": one[0]["length_m"] * 0.9}}}
    assert np.array(pooled_reynolds(wake, pooled, "von_karman")[:2]) == pytest.approx(
        0.99 * np.array(pooled_reynolds(one[0], pooled)[:2]))     # at the wake's own U and D
    assert pooled_reynolds(wake, pooled)[0] == pooled_reynolds(one[0], pooled)[0]

"""Phenomenon criteria validated on synthetic results with a known answer.

Every flow is sampled as scattered particles (a few thousand per frame) in the
engine's trajectory layout; controls without the phenomenon must fail.
"""

import sys

import numpy as np
import pytest
from matplotlib.path import Path
from synthetic import lamb_oseen, trajectory_dataset

from mifluid.analysis import criteria, signals

# ---- curls and laminar: a Lamb-Oseen vortex whose particles turn with the flow ------------
GAMMA, RC, STREAM = 0.5, 0.08, (0.1, -0.05)


def turning_vortex(frames, dt=0.02, n=4000, seed=0):
    """Particles on circles around a drifting Lamb-Oseen centre, at angular speed u_θ(r)/r."""
    rng = np.random.default_rng(seed)
    t = np.arange(frames) * dt
    cx, cy = 0.4 + STREAM[0] * t, 0.5 + STREAM[1] * t
    r = 0.45 * np.sqrt(rng.random(n))
    angular = GAMMA / (2 * np.pi * r ** 2) * (1 - np.exp(-r ** 2 / RC ** 2))
    angle = rng.uniform(0, 2 * np.pi, n)[:, None] + angular[:, None] * t
    x, y = cx + r[:, None] * np.cos(angle), cy + r[:, None] * np.sin(angle)
    u, v = lamb_oseen(x, y, cx, cy, GAMMA, RC)
    return trajectory_dataset(x, y, u + STREAM[0], v + STREAM[1], t), r, angular


def uniform_flow(frames, noise=0.0, n=4000, seed=0):
    rng = np.random.default_rng(seed)
    t = np.arange(frames) * 0.02
    x = np.mod(rng.random((n, 1)) + STREAM[0] * t, 1.0)
    y = np.mod(rng.random((n, 1)) + STREAM[1] * t, 1.0)
    return trajectory_dataset(x, y, STREAM[0] + rng.normal(0, noise, x.shape),
                              STREAM[1] + rng.normal(0, noise, x.shape), t)


def test_curls_turn_as_many_times_as_the_particles_of_the_vortex():
    ds, r, angular = turning_vortex(frames=51)
    verdict = criteria.curls(ds)
    assert verdict.passed and verdict.details["track_duration_s"] == pytest.approx(1.0)
    inside = r < verdict.details["track_radius_m"]
    expected = np.median(angular[inside]) * 1.0 / (2 * np.pi)      # about 1.5 turns
    assert verdict.value == pytest.approx(expected, rel=0.03)
    assert not criteria.laminar(ds).passed


def test_a_vortex_that_turns_less_than_once_is_not_a_curl():
    ds, _, _ = turning_vortex(frames=16)          # 0.3 s: about 0.45 turns
    verdict = criteria.curls(ds)
    assert not verdict.passed and 0.3 < verdict.value < 0.6
    assert "no core's particles turn" in verdict.reason


@pytest.mark.parametrize("noise", [0.0, 0.05])
def test_uniform_flow_has_no_curl_and_is_laminar(noise):
    ds = uniform_flow(frames=10, noise=noise)
    assert not criteria.curls(ds).passed
    laminar = criteria.laminar(ds)
    assert laminar.passed and laminar.value == 0


def test_laminar_looks_only_before_the_perturbation():
    ds, _, _ = turning_vortex(frames=11)
    assert criteria.laminar(ds, until=0.0).details["frames"] == 0
    assert not criteria.laminar(ds, until=0.1).passed


# ---- Kelvin-Helmholtz: tanh layer, growing mode, Stuart vortices -------------------------
DU, DW, Y0 = 1.0, 0.1, 0.5
K = 0.889 / DW                  # the most unstable wavenumber of the tanh layer
WAVELENGTH = 2 * np.pi / K
LX = 2 * WAVELENGTH
SIGMA = 0.190 * DU / DW         # its growth rate


def layer_dataset(velocity, labels, frames, dt=0.1, n=4000, seed=0, noise=0.0):
    """Particles at fixed scattered positions in a box periodic in x, labelled lower/upper."""
    rng = np.random.default_rng(seed)
    x = np.repeat(rng.random((n, 1)) * LX, frames, axis=1)
    y = np.repeat(rng.random((n, 1)), frames, axis=1)
    times = np.arange(frames) * dt
    u, v = velocity(x, y, times[None, :])
    u = u + rng.normal(0, noise, u.shape)
    v = v + rng.normal(0, noise, v.shape)
    return trajectory_dataset(x, y, u, v, times, upper=(LX, 1.0), periodic=(True, False),
                              group=labels(x[:, 0], y[:, 0]), names=("lower", "upper"))


def flat_interface(x, y):
    return (y > Y0).astype(int)


def folded_interface(x, y, fold=2.0, amplitude=0.1):
    """Upper = above the curve (s + (fold/K) sin Ks, Y0 + a sin Ks): multi-valued when fold > 1."""
    s = np.linspace(0, LX, 2001)
    curve = np.stack([s + fold / K * np.sin(K * s), Y0 + amplitude * np.sin(K * s)], axis=1)
    polygon = np.concatenate([curve, [[LX, 2.0], [0.0, 2.0]]])
    return Path(polygon).contains_points(np.stack([x, y], axis=1)).astype(int)


def stuart(rho):
    """Stuart's cat's-eye vortices (rho = 0: the tanh layer), cores at x = 0, λ, ... on y = Y0."""
    def velocity(x, y, t):
        X, Y = K * x, K * (y - Y0)
        d = np.cosh(Y) - rho * np.cos(X)
        return 0.5 * DU * np.sinh(Y) / d, -0.5 * DU * rho * np.sin(X) / d
    return velocity


def growing_mode(a0=1e-3, saturation=0.2):
    """tanh layer plus the mode ψ = (a/K) cos Kx e^(−K|y−Y0|) of logistic amplitude a(t)."""
    def velocity(x, y, t):
        a = saturation / (1 + (saturation / a0 - 1) * np.exp(-SIGMA * t))
        decay = np.exp(-K * np.abs(y - Y0))
        u = 0.5 * DU * np.tanh(2 * (y - Y0) / DW) - a * np.cos(K * x) * np.sign(y - Y0) * decay
        return u, a * np.sin(K * x) * decay
    return velocity


@pytest.mark.parametrize("seed", [0, 1])
def test_growth_rate_and_wavelength_of_a_growing_mode(seed):
    ds = layer_dataset(growing_mode(), flat_interface, frames=41, seed=seed, noise=0.002)
    verdict = criteria.kelvin_helmholtz(ds)
    details = verdict.details
    assert details["growth_rate_s-1"] == pytest.approx(SIGMA, rel=0.10)
    assert details["wavelength_m"] == pytest.approx(WAVELENGTH, rel=1e-6)
    assert details["delta_u_m_s"] == pytest.approx(DU, rel=0.02)
    # kernel smoothing widens the layer a little: δω measured within 20 %
    assert details["vorticity_thickness_m"] == pytest.approx(DW, rel=0.2)
    assert not verdict.passed            # a flat interface does not overturn


def test_the_layer_is_set_in_its_regime_when_the_fluid_is_measured():
    ds = layer_dataset(growing_mode(), flat_interface, frames=11, seed=0, noise=0.002)
    details = criteria.kelvin_helmholtz(ds, viscosity=2e-3, sound_speed=0.2).details
    assert details["reynolds_delta"] == pytest.approx(
        details["delta_u_m_s"] * details["vorticity_thickness_m"] / 2e-3)
    assert details["convective_mach"] == pytest.approx(details["delta_u_m_s"] / 0.4)
    assert details["wavelength_over_theory"] == pytest.approx(
        details["wavelength_m"] / (2 * np.pi * details["vorticity_thickness_m"] / 0.889))
    unmeasured = criteria.kelvin_helmholtz(ds).details
    assert unmeasured["reynolds_delta"] is None and unmeasured["convective_mach"] is None


def test_roll_up_needs_both_an_overturned_interface_and_a_row_of_cores():
    rolled = criteria.kelvin_helmholtz(layer_dataset(stuart(0.5), folded_interface, frames=3))
    assert rolled.passed and rolled.details["interface_cores_max"] == 2
    flat = criteria.kelvin_helmholtz(layer_dataset(stuart(0.5), flat_interface, frames=3))
    assert not flat.passed and "never overturns" in flat.reason
    assert flat.details["interface_cores_max"] == 2
    shear = criteria.kelvin_helmholtz(layer_dataset(stuart(0.0), flat_interface, frames=3))
    assert not shear.passed and shear.details["interface_cores_max"] == 0


def test_an_overturn_short_against_the_wavelength_is_no_billow(monkeypatch):
    """The folded interface overturns over 17 % of its wavelength: a billow at the threshold of
    10 %, none if a billow had to fold over 20 %."""
    from mifluid.analysis.criteria import shear
    rolled = layer_dataset(stuart(0.5), folded_interface, frames=3)
    verdict = criteria.kelvin_helmholtz(rolled)
    ratio = verdict.details["overturn_width_m"] / verdict.details["wavelength_m"]
    assert verdict.passed and 0.1 < ratio < 0.2
    monkeypatch.setattr(shear, "KH_OVERTURN_FRACTION", 0.2)
    verdict = criteria.kelvin_helmholtz(rolled)
    assert not verdict.passed and "no billow" in verdict.reason


def test_a_straight_slug_of_jet_does_not_overturn():
    """Columns through a finite jet cross its two edges; those beside it none: not an overturn."""
    slug = lambda x, y: ((x < LX / 2) & (np.abs(y - Y0) < 0.1)).astype(int)
    verdict = criteria.kelvin_helmholtz(layer_dataset(stuart(0.0), slug, frames=3))
    assert verdict.details["overturn_width_m"] == 0.0 and not verdict.passed


def test_interface_crossings_ignore_mixing_noise():
    column = np.array([0.0, 0.1, 0.4, 0.6, 0.4, 0.6, 0.9, 1.0, 0.3, 0.2, 0.8])[:, None]
    assert criteria.interface_crossings(column)[0] == 3       # 0→1, 1→0, 0→1
    assert criteria.longest_run(np.array([1, 0, 0, 1, 1], bool), periodic=True) == 3
    assert criteria.longest_run(np.array([1, 0, 0, 1, 1], bool), periodic=False) == 2


# ---- Von Kármán street: point vortices advected at a known speed -------------------------
U, D = 1.0, 0.2
SPACING = 4.3 * D                # vortex spacing a along a row
ROW_GAP = 0.281 * SPACING        # von Kármán's stable ratio h/a
CONVECTION = 0.85 * U
CYLINDER = (0.5, 0.75)
BOX = (3.0, 1.5)
SHEDDING = CONVECTION / SPACING  # frequency at a fixed probe


def street_velocity(x, y, t, circulation=0.9):
    u, v = np.full(np.broadcast(x, t).shape, U), np.zeros(np.broadcast(x, t).shape)
    for side, sign, shift in ((1, -1, 0.0), (-1, 1, 0.5)):
        for n in range(-1, int(BOX[0] / SPACING) + 3):
            xv = CYLINDER[0] + D + np.mod(CONVECTION * t + shift * SPACING, SPACING) + (n - 1) * SPACING
            present = (xv > CYLINDER[0] + D) & (xv < BOX[0] + SPACING)
            du, dv = lamb_oseen(x, y, xv, CYLINDER[1] + side * ROW_GAP / 2, sign * circulation, 0.07)
            u, v = u + np.where(present, du, 0.0), v + np.where(present, dv, 0.0)
    return u, v


def wake_dataset(velocity, lift_amplitude, frames=101, dt=0.1, n=5000, seed=0,
                 lift_frequency=SHEDDING):
    rng = np.random.default_rng(seed)
    times = np.arange(frames) * dt
    x, y = rng.random((n, frames)) * BOX[0], rng.random((n, frames)) * BOX[1]
    solid = np.hypot(x - CYLINDER[0], y - CYLINDER[1]) < D / 2
    x[solid], y[solid] = np.nan, np.nan            # particles that do not exist in this frame
    u, v = velocity(x, y, times[None, :])
    angle = np.linspace(0, 2 * np.pi, 12, endpoint=False)
    ox = np.repeat((CYLINDER[0] + D / 2 * np.cos(angle))[:, None], frames, axis=1)
    oy = np.repeat((CYLINDER[1] + D / 2 * np.sin(angle))[:, None], frames, axis=1)
    force = np.zeros((frames, 2, 2))
    force[:, 1, 1] = lift_amplitude * np.sin(2 * np.pi * lift_frequency * times)
    group = np.r_[np.zeros(n), np.ones(12)]
    return trajectory_dataset(np.r_[x, ox], np.r_[y, oy], np.r_[u, 0 * ox], np.r_[v, 0 * oy],
                              times, upper=BOX, group=group, motion=group,
                              names=("fluid", "cylinder"), group_force=force)


def test_strouhal_number_of_a_karman_street():
    verdict = criteria.von_karman(wake_dataset(street_velocity, 0.3), "cylinder",
                                   diameter=D, flow_speed=U)
    expected = SHEDDING * D / U
    assert verdict.passed and verdict.value == pytest.approx(expected, rel=0.02)
    details = verdict.details
    assert details["arrangement"].startswith("classical")
    assert details["probe_strouhal_stderr"] < 0.02 * expected
    assert abs(details["probe_frequency_hz"] - SHEDDING) < 3 * details["probe_frequency_stderr_hz"]
    assert details["lift_strouhal"] == pytest.approx(expected, rel=0.02)


def test_the_classical_strouhal_curves():
    """Williamson (1988) and Roshko (1954) at Re = 100, and NaN outside their ranges."""
    from mifluid.analysis.criteria.wake import strouhal_roshko, strouhal_williamson
    assert strouhal_williamson(100) == pytest.approx(-0.033265 + 0.1816 + 0.016)
    assert strouhal_roshko(100) == pytest.approx(0.212 * (1 - 0.212))
    assert np.isnan(strouhal_williamson([30, 200])).all() and np.isnan(strouhal_roshko(160))


def test_the_blockage_is_the_diameter_over_the_width_of_the_flow():
    verdict = criteria.von_karman(wake_dataset(street_velocity, 0.3), "cylinder",
                                   diameter=D, flow_speed=U)
    ds = wake_dataset(street_velocity, 0.3)
    y = ds["y"].values[ds["group"].values == 0, 0]
    # across the measured flow direction, which is the x axis to the noise
    assert verdict.details["blockage"] == pytest.approx(D / (np.nanmax(y) - np.nanmin(y)), rel=1e-3)
    assert verdict.details["blockage"] == pytest.approx(D / BOX[1], rel=0.01)   # between walls


def test_a_street_passes_every_check_of_one_shed_by_the_body():
    verdict = criteria.von_karman(wake_dataset(street_velocity, 0.3), "cylinder",
                                   diameter=D, flow_speed=U)
    details = verdict.details
    assert all(details[f"check_{name}"] for name in
               ("rows", "convection", "steady", "frequency", "mirrored", "lift"))
    assert "check_strouhal" not in details and details["street_frame_fraction"] > 0.5
    assert details["convection_U"] == pytest.approx(CONVECTION / U, rel=0.02)
    assert details["core_track_convection_U"] == pytest.approx(CONVECTION / U, rel=0.02)
    assert details["flow_steadiness"] < 0.02
    for side in ("left", "right"):
        assert details[f"probe_{side}_frequency_hz"] == pytest.approx(SHEDDING, rel=0.02)


# A street that forms: each vortex is born at the body's rear at rest and with no circulation,
# and both grow over τ0 = 1.5 D / U_c (s(τ) = D/2 + U_c (τ − τ0 (1 − e^(−τ/τ0))), Γ(τ) ∝
# (1 − e^(−τ/τ0)) e^(−τ/τd)) while the vortex decays over τd = 10 D / U_c: its circulation
# peaks at τ = 2.04 τ0, 2.26 D behind the centre, where it moves at 0.87 U_c, and further on
# at up to U_c (the formation region of Bloor 1964 and Gerrard 1966).
FORMATION_TIME, DECAY_TIME = 1.5 * D / CONVECTION, 10 * D / CONVECTION


def forming_street(x, y, t, circulation=0.9):
    u, v = np.full(np.broadcast(x, t).shape, U), np.zeros(np.broadcast(x, t).shape)
    period = 1 / SHEDDING
    for side, sign, shift in ((1, -1, 0.0), (-1, 1, 0.5)):
        for n in range(-int(BOX[0] / SPACING) - 6, int(10 / period) + 2):
            age = np.maximum(t - (n + shift) * period, 0.0)
            s = D / 2 + CONVECTION * (age - FORMATION_TIME * (1 - np.exp(-age / FORMATION_TIME)))
            strength = (circulation * (1 - np.exp(-age / FORMATION_TIME))
                        * np.exp(-age / DECAY_TIME))
            present = (age > 0) & (CYLINDER[0] + s < BOX[0] + SPACING)
            du, dv = lamb_oseen(x, y, CYLINDER[0] + s, CYLINDER[1] + side * ROW_GAP / 2,
                                sign * strength, 0.07)
            u, v = u + np.where(present, du, 0.0), v + np.where(present, dv, 0.0)
    return u, v


def test_a_forming_street_travels_at_its_speed_beyond_the_formation_region():
    """The street's phase speed is read from where the shedding's amplitude on the axis peaks
    on: between the 0.87 U_c its vortices have there and U_c."""
    verdict = criteria.von_karman(wake_dataset(forming_street, 0.3), "cylinder", diameter=D,
                                  flow_speed=U)
    details = verdict.details
    assert verdict.passed, verdict.reason
    assert 0.865 * CONVECTION / U <= details["convection_U"] <= CONVECTION / U
    assert 1.5 < details["formation_length_D"] < 3.0


def test_cores_the_detector_misses_do_not_slow_the_street():
    """Downstream cores missed in three frames of four (a thermal wake's weak cores flicker):
    the tracks break, the slow ones near the body make the tracks' median, and the phase
    speed, read on the field, does not move."""
    ds = wake_dataset(forming_street, 0.3)
    wake_module = sys.modules["mifluid.analysis.criteria.wake"]
    geometry = wake_module.wake(ds, "cylinder", D, U)
    field, cores, _ = wake_module.wake_field(ds, geometry)
    rng = np.random.default_rng(0)
    flickering = [[c for c in frame if c.x - CYLINDER[0] < 3 * D or rng.random() < 0.25]
                  for frame in cores]
    whole, missed = (criteria.von_karman(ds, "cylinder", diameter=D, flow_speed=U,
                                         field=field, cores=found).details
                     for found in (cores, flickering))
    assert missed["convection_U"] == whole["convection_U"]
    assert missed["core_track_convection_U"] < 0.85 * whole["core_track_convection_U"]


def test_rows_seen_in_a_minority_of_the_frames_are_not_a_street():
    """The street's cores kept in 2 frames of 5 after formation (a pattern seen now and then,
    as thermal noise makes one): only the rows check fails, and the fraction is reported."""
    ds = wake_dataset(street_velocity, 0.3)
    wake_module = sys.modules["mifluid.analysis.criteria.wake"]
    geometry = wake_module.wake(ds, "cylinder", D, U)
    field, cores, _ = wake_module.wake_field(ds, geometry)
    seldom = [frame if k % 5 < 2 else [] for k, frame in enumerate(cores)]
    verdict = criteria.von_karman(ds, "cylinder", diameter=D, flow_speed=U, field=field,
                                  cores=seldom)
    failed = [key for key, passed in verdict.details.items()
              if key.startswith("check_") and not passed]
    assert failed == ["check_rows"] and not verdict.passed
    assert verdict.details["street_frame_fraction"] == pytest.approx(0.4, abs=0.03)
    assert "at least 50 %" in verdict.reason


def test_an_unsteady_incoming_flow_fails_though_the_bulk_speed_is_held():
    """The flow 1-3 D ahead of the body swings by ±30 % while the rest makes up for it, so
    that the mean over all the fluid (what a held flow holds) stays put: the steadiness
    check, read on the incoming flow, fails, and only it."""
    def swinging_inflow(x, y, t):
        u, v = street_velocity(x, y, t)
        ahead = x < CYLINDER[0] - D
        share = (CYLINDER[0] - D) / BOX[0]
        swing = 0.3 * U * np.sin(2 * np.pi * t / 2.0)
        return u + np.where(ahead, swing, -swing * share / (1 - share)), v
    ds = wake_dataset(swinging_inflow, 0.3)
    verdict = criteria.von_karman(ds, "cylinder", diameter=D, flow_speed=U)
    failed = [key for key, passed in verdict.details.items()
              if key.startswith("check_") and not passed]
    assert failed == ["check_steady"] and not verdict.passed
    assert verdict.details["flow_steadiness"] == pytest.approx(0.3, rel=0.15)
    liquid = ds["group"].values == 0
    bulk = np.nanmean(np.where(np.isnan(ds["x"].values[liquid]), np.nan,
                               ds["vx"].values[liquid]), axis=0)
    assert np.ptp(bulk) / 2 < 0.02 * U                        # the bulk speed is steady


def test_a_street_whose_lift_oscillates_at_another_frequency_is_not_the_bodys():
    """The probes see a street the obstacle does not feel (E3_street's second seed at Re 84:
    probes at St 0.165, lift at 0.215): only the lift check fails. Behind a fixed body a lift
    without a frequency (no variation, or noise) fails too; behind a driven one it contradicts
    nothing."""
    verdict = criteria.von_karman(
        wake_dataset(street_velocity, 0.3, lift_frequency=1.3 * SHEDDING), "cylinder",
        diameter=D, flow_speed=U)
    failed = [key for key, passed in verdict.details.items()
              if key.startswith("check_") and not passed]
    assert failed == ["check_lift"] and not verdict.passed
    assert verdict.details["lift_frequency_hz"] == pytest.approx(1.3 * SHEDDING, rel=0.02)
    assert "lift does not oscillate at it" in verdict.reason
    quiet = wake_dataset(street_velocity, 0.0)
    noisy = wake_dataset(street_velocity, 0.0)
    noisy["group_force_y"] = noisy["group_force_y"] + np.random.default_rng(1).normal(
        0, 0.1, noisy["group_force_y"].shape)
    for ds in (quiet, noisy):
        verdict = criteria.von_karman(ds, "cylinder", diameter=D, flow_speed=U)
        assert verdict.details["body_fixed"] and not verdict.details["lift_valid"]
        assert not verdict.passed and not verdict.details["check_lift"]
        driven = ds.assign(motion=ds["motion"].where(ds["motion"] != 1, 2))
        verdict = criteria.von_karman(driven, "cylinder", diameter=D, flow_speed=U)
        assert verdict.passed and verdict.details["check_lift"]
        assert not verdict.details["body_fixed"]


def test_the_lift_amplitude_the_check_can_see_is_found_by_injection():
    """detection_amplitude on signals of known noise: in white noise σ over N samples a
    sinusoid is a frequency (its windowed peak 10× the mean) from A ≈ √(36 / (0.6 N)) σ,
    falling as 1 / √N; a stronger peak elsewhere must be outgrown; a weaker sinusoid at the
    frequency that the signal already carries does not change it (it is the noise's); the
    sinusoid alone needs none. Behind the synthetic street, a lift below the amplitude found in
    its noise fails the lift check and one above it passes."""
    from mifluid.analysis.criteria.wake import detection_amplitude
    rng = np.random.default_rng(3)
    frequency = 0.0129

    def seen(samples, extra=0.0):
        times = np.arange(samples) * 4.0
        target = signals.dominant_frequency(times, np.sin(2 * np.pi * frequency * times))
        return detection_amplitude(times, rng.normal(0, 1, samples) + extra * np.sin(
            2 * np.pi * (4 * frequency if extra > 0 else frequency) * times), target)
    short, long = seen(300), seen(1200)
    assert 0.3 < short < 0.65 and long / short == pytest.approx(0.5, abs=0.1)
    assert seen(300, extra=3.0) > 2.5                      # a 3σ peak at 4 f
    times = np.arange(300) * 4.0
    target = signals.dominant_frequency(times, np.sin(2 * np.pi * frequency * times))
    noise = np.random.default_rng(4).normal(0, 1, 300)
    alone = detection_amplitude(times, noise, target)
    carried = detection_amplitude(times, noise + 0.5 * alone * np.sin(
        2 * np.pi * frequency * times + 1.0), target)
    assert carried == pytest.approx(alone, rel=0.05)       # the noise's, not what is left
    times = np.arange(300) * 4.0
    assert detection_amplitude(times, np.sin(2 * np.pi * frequency * times),
                               signals.dominant_frequency(times, np.sin(
                                   2 * np.pi * frequency * times))) == 0.0

    noisy = wake_dataset(street_velocity, 0.0)
    noise = np.random.default_rng(1).normal(0, 0.1, noisy["group_force_y"].shape)
    verdict = criteria.von_karman(noisy.assign(group_force_y=noisy["group_force_y"] + noise),
                                  "cylinder", diameter=D, flow_speed=U)
    needed = verdict.details["lift_detection_amplitude_N"]
    assert 0.02 < needed < 0.2 and "would be seen in its noise" in verdict.reason
    for factor, felt in ((0.3, False), (3.0, True)):
        ds = wake_dataset(street_velocity, factor * needed)
        ds = ds.assign(group_force_y=ds["group_force_y"] + noise)
        verdict = criteria.von_karman(ds, "cylinder", diameter=D, flow_speed=U)
        assert verdict.details["check_lift"] is felt


def test_the_inflow_disturbance_is_the_transverse_velocity_ahead_of_the_obstacle():
    """A uniform flow whose transverse velocity swings by A = 0.2 U everywhere (what a wake that
    came round a periodic box brings): the probe 2 D ahead reads A / √2 / U."""
    def swinging(x, y, t):
        shape = np.broadcast(x, t).shape
        return np.full(shape, U), np.broadcast_to(0.2 * U * np.sin(2 * np.pi * SHEDDING * t), shape)
    verdict = criteria.von_karman(wake_dataset(swinging, 0.0, frames=161), "cylinder",
                                  diameter=D, flow_speed=U)
    assert verdict.details["inflow_transverse_rms_U"] == pytest.approx(0.2 / np.sqrt(2), rel=0.03)
    assert not verdict.passed                              # no rows: no street


def standing_eddies(x, y, t):
    """A uniform flow past the cylinder with a steady pair of attached eddies behind it (a
    low-Reynolds-number wake, no shedding)."""
    shape = np.broadcast(x, t).shape
    u, v = np.full(shape, U), np.zeros(shape)
    for side, sign in ((1, -1), (-1, 1)):
        du, dv = lamb_oseen(x, y, CYLINDER[0] + 0.9 * D, CYLINDER[1] + side * 0.35 * D,
                            sign * 0.3, 0.05)
        u, v = u + du, v + dv
    return u, v


def reversed_street(x, y, t):
    u, v = street_velocity(x, y, t)
    return 2 * U - u, -v                     # every vortex turned the other way


def decaying_street(x, y, t, seed=0):
    """The street in a flow that slows to half its speed over the record, with probe noise."""
    factor = 1.0 - 0.5 * np.asarray(t) / 10.0
    u, v = street_velocity(x, y, t)
    noise = np.random.default_rng(seed).normal(0.0, 0.02 * U, np.broadcast(x, t).shape)
    return factor * u, factor * v + noise


def poiseuille(x, y, t):
    shape = np.broadcast(x, t).shape
    return U * (1 - ((y - BOX[1] / 2) / (BOX[1] / 2)) ** 2) * np.ones(shape), np.zeros(shape)


@pytest.mark.parametrize("flow", [standing_eddies, reversed_street, decaying_street, poiseuille])
@pytest.mark.parametrize("seed", [0, 1])
def test_flows_that_are_not_a_shed_street_give_no_street(flow, seed):
    verdict = criteria.von_karman(wake_dataset(flow, 0.0, seed=seed), "cylinder", diameter=D)
    assert not verdict.passed
    if flow is reversed_street:
        assert verdict.details["reversed_street_frames"] > 0 and "reversed" in verdict.reason
    if flow is decaying_street:
        assert not verdict.details["check_steady"] and "not steady" in verdict.reason
    if flow in (standing_eddies, poiseuille):
        assert verdict.details["street_frames"] == 0


def uniform_stream(x, y, t):
    return np.full(np.broadcast(x, t).shape, U), np.zeros(np.broadcast(x, t).shape)


def test_uniform_flow_past_an_obstacle_has_no_street():
    verdict = criteria.von_karman(wake_dataset(uniform_stream, 0.0, frames=41), "cylinder")
    assert not verdict.passed and np.isnan(verdict.value)
    assert verdict.details["street_frames"] == 0
    assert not verdict.details["check_frequency"] and "does not vary" in verdict.reason
    assert verdict.details["flow_speed_m_s"] == pytest.approx(U)
    assert verdict.details["diameter_m"] == pytest.approx(D)   # no scene: no contact band
    # the fluid is drawn outside the disc of diameter D: D as the fluid sees it, to a bin
    assert verdict.details["seen_diameter_m"] == pytest.approx(D, rel=0.01)


# ---- the street in a thermal fluid: E3_street's resolution and noise --------------------------
# 20 particles across D as in E3_street (45,000 in the box), and velocities scattered by σ so
# that the vorticity noise at the particles' smoothing is E3_street's at Re 79: 1.85 U / D
# (σ = 0.20 U there and here). The street's vortices carry 1.2 U D, the U D / (4 St) a body
# sheds (analysis.thresholds, WAKE_VORTICITY_NOISE).
THERMAL_PARTICLES = 45_000
THERMAL_NOISE = 1.85


def thermal(flow, noise=THERMAL_NOISE, n=THERMAL_PARTICLES, seed=0):
    """``flow`` with each particle's velocity scattered by a Gaussian σ per component, drawn
    anew in each frame, σ such that the vorticity noise at the default smoothing is ``noise``
    U / D."""
    from mifluid.analysis.fields import SMOOTHING_PER_SPACING, thermal_vorticity_noise
    density = n / (BOX[0] * BOX[1])
    smoothing = SMOOTHING_PER_SPACING / np.sqrt(density)
    sigma = noise * U / D / thermal_vorticity_noise(1.0, density, smoothing)   # σ_ω ∝ σ
    rng = np.random.default_rng(seed + 100)

    def scattered(x, y, t):
        u, v = flow(x, y, t)
        return u + rng.normal(0.0, sigma, u.shape), v + rng.normal(0.0, sigma, v.shape)
    return scattered


def thermal_street(x, y, t):
    return street_velocity(x, y, t, circulation=1.2 * U * D)


def test_a_street_in_thermal_noise_is_read_on_a_field_smoothed_to_the_noise(monkeypatch):
    """At the particles' own smoothing the noise breaks the rows up; smoothed until the noise
    is U / D, the street passes with the cores' true speed."""
    wake_module = sys.modules["mifluid.analysis.criteria.wake"]   # criteria.wake: the function
    ds = wake_dataset(thermal(thermal_street), 0.3, frames=71, n=THERMAL_PARTICLES)
    verdict = criteria.von_karman(ds, "cylinder", diameter=D, flow_speed=U)
    details = verdict.details
    assert verdict.passed, verdict.reason
    assert details["vorticity_noise_s-1"] == pytest.approx(U / D, rel=1e-9)
    assert details["convection_U"] == pytest.approx(CONVECTION / U, rel=0.05)
    monkeypatch.setattr(wake_module, "WAKE_VORTICITY_NOISE", np.inf)
    kept = criteria.von_karman(ds, "cylinder", diameter=D, flow_speed=U).details
    assert kept["vorticity_noise_s-1"] == pytest.approx(THERMAL_NOISE * U / D, rel=0.1)
    assert kept["field_smoothing_m"] < details["field_smoothing_m"]
    assert kept["street_frames"] < details["street_frames"] / 4


def test_the_judge_keeps_the_field_the_wake_was_read_on():
    """The workflow's judge writes, for the figures, the field the street was read on."""
    from mifluid.analysis.fields import default_smoothing
    from mifluid.io import trajectory
    from mifluid.study.phenomena import judge_run
    ds = trajectory.mark(wake_dataset(thermal(thermal_street, n=5000), 0.3, frames=41), "complete")
    record, field = judge_run(ds, {"obstacle": "cylinder", "diameter": D})
    (street,) = [v for v in record["verdicts"] if v["phenomenon"] == "von_karman"]
    smoothing = street["details"]["field_smoothing_m"]
    assert field.attrs["smoothing_length"] == smoothing
    assert smoothing > default_smoothing(np.stack([ds["x"].values[:, 0], ds["y"].values[:, 0]],
                                                  axis=1), (0.0, 0.0), BOX)


def test_thermal_noise_alone_makes_no_street():
    verdict = criteria.von_karman(wake_dataset(thermal(uniform_stream), 0.0, frames=71,
                                               n=THERMAL_PARTICLES), "cylinder", diameter=D)
    assert not verdict.passed and verdict.details["street_frames"] == 0


@pytest.mark.slow
@pytest.mark.parametrize("flow", [standing_eddies, reversed_street, poiseuille])
def test_thermal_noise_makes_no_street_of_flows_that_are_not_one(flow):
    verdict = criteria.von_karman(wake_dataset(thermal(flow), 0.0, frames=71,
                                               n=THERMAL_PARTICLES), "cylinder", diameter=D)
    assert not verdict.passed and verdict.details["street_frames"] == 0
    if flow is reversed_street:
        assert verdict.details["reversed_street_frames"] > 0


def closed_wake(length):
    """A steady wake whose axis velocity U (1 − 2 e^(−s'/λ)) turns positive ``length`` D
    behind the cylinder's rear (s' the distance from it, λ = length D / ln 2), fading across
    the axis over D / 2; the uniform stream U elsewhere."""
    decay = length * D / np.log(2.0)

    def velocity(x, y, t):
        rear = x - (CYLINDER[0] + D / 2)
        deficit = np.where(rear > 0, 2 * np.exp(-np.maximum(rear, 0) / decay), 0.0)
        u = U * (1 - deficit * np.exp(-((y - CYLINDER[1]) / (0.5 * D)) ** 2))
        return u + 0 * t, np.zeros(np.broadcast(x, t).shape)
    return velocity


@pytest.mark.parametrize("length", [0.4, 0.8, 2.0, 3.0])
def test_the_closed_wake_s_length_is_measured(length):
    """Within 10 %: the kernel average (support 0.4 D here) smooths the deficit across the
    axis and so shortens the wake, by 3-7 % on these."""
    verdict = criteria.von_karman(wake_dataset(closed_wake(length), 0.0, frames=21), "cylinder",
                                  diameter=D, flow_speed=U)
    assert not verdict.passed
    assert verdict.details["recirculation_length_D"] == pytest.approx(length, rel=0.1)


def test_a_closed_wake_is_measured_when_the_flow_at_the_rear_is_at_rest():
    """A no-slip body: the mean axis velocity is about 0 at the rear (here +0.001 U, the
    noise's sign), reversed behind it and positive again 1.3 D from the centre: L_r 0.8 D,
    in the particles' wake and in the lattice Boltzmann box's alike (the particles' read 0)."""
    from mifluid.analysis.criteria.wake import recirculation_length
    from mifluid.study.lattice_boltzmann import _axis_recirculation

    def axis(s):                                       # s: D from the centre
        return np.where(s > 0.58, 0.1 * (s - 1.3), 0.001)
    behind = np.linspace(0.5, 3.0, 26)
    assert recirculation_length(behind, np.array([axis(behind)] * 2)) == pytest.approx(0.8)
    assert recirculation_length(behind, np.abs(axis(behind))[None]) == 0.0
    lattice = np.ones((40, 8))                         # D = 10 cells, the centre at x = 0
    lattice[:, 3:5] = axis((np.arange(40) + 0.5) / 10)[:, None]
    assert _axis_recirculation(lattice, (0.0, 4.0), 5.0) == pytest.approx(8.0)
    lattice[:, 3:5] = np.where(np.arange(40) > 6, -0.01, 0.001)[:, None]   # reversed to the end
    assert np.isnan(_axis_recirculation(lattice, (0.0, 4.0), 5.0))


def test_no_closed_wake_behind_an_obstacle_in_a_uniform_stream_and_the_classical_values():
    from mifluid.analysis.criteria.wake import drag_dennis_chang, wake_length_dennis_chang
    verdict = criteria.von_karman(wake_dataset(uniform_stream, 0.0, frames=21), "cylinder", diameter=D,
                                  flow_speed=U)
    assert verdict.details["recirculation_length_D"] == 0.0
    assert wake_length_dennis_chang([20, 40]) == pytest.approx([0.94, 2.345])
    assert drag_dennis_chang([10, 20, 40]) == pytest.approx([2.846, 2.045, 1.522])
    assert 2.045 > drag_dennis_chang(30) > 1.522 and np.isnan(drag_dennis_chang(50))
    assert np.isnan(wake_length_dennis_chang(5))


def test_dominant_frequency_of_noise_is_not_significant():
    rng = np.random.default_rng(4)
    times = np.arange(200) * 0.05
    for seed in range(20):
        noise = np.random.default_rng(seed).normal(size=200)
        found = signals.dominant_frequency(times, noise)
        assert not found.valid
    tone = signals.dominant_frequency(times, np.sin(2 * np.pi * 1.37 * times) + rng.normal(0, 0.3, 200))
    assert tone.valid and tone.frequency == pytest.approx(1.37, abs=3 * tone.stderr)


# ---- shock: a density front of known speed -----------------------------------------------
def front_dataset(speed, x0=0.3, n=3000, frames=21, dt=0.1, length=2.0, height=0.5, seed=0):
    """A gas twice as dense behind a front at x0 + speed t: particles appear as it advances."""
    rng = np.random.default_rng(seed)
    times = np.arange(frames) * dt
    extra = int(1.2 * n * (x0 + speed * times[-1]) / length) + 50
    x = np.full((n + extra, frames), np.nan)
    y = x.copy()
    for t, time in enumerate(times):
        front = x0 + speed * time
        behind = rng.poisson(n * front / length)
        x[:n, t], y[:n, t] = rng.random(n) * length, rng.random(n) * height
        x[n:n + behind, t], y[n:n + behind, t] = rng.random(behind) * front, rng.random(behind) * height
    still = np.where(np.isfinite(x), 0.0, np.nan)
    return trajectory_dataset(x, y, still, still, times, upper=(length, height))


def test_shock_front_speed():
    verdict = criteria.shock(front_dataset(0.5))
    assert verdict.passed and verdict.value == pytest.approx(0.5, rel=0.05)
    assert abs(verdict.value - 0.5) < 3 * verdict.details["speed_stderr_m_s"]


def test_a_standing_density_step_or_a_uniform_gas_is_no_shock():
    standing = criteria.shock(front_dataset(0.0))
    assert not standing.passed and "does not travel" in standing.reason
    uniform = criteria.shock(front_dataset(0.0, x0=0.0))
    assert not uniform.passed and uniform.details["frames_with_front"] == 0


# ---- dissipation -------------------------------------------------------------------------
def energy_dataset(kinetic, potential, work, mass=0.05):
    """One free mass with the given kinetic energy, plus elastic energy and work series."""
    frames = len(kinetic)
    x = np.zeros((1, frames))
    speed = np.sqrt(2 * np.asarray(kinetic)[None, :] / mass)
    return trajectory_dataset(x, x, speed, x, np.arange(frames) * 0.1, mass=mass, energies={
        "kinetic_energy": kinetic, "potential_energy": potential, "work_in": work})


def test_dissipation_counts_the_work_of_driven_masses():
    t = np.arange(11) * 0.1
    decaying = criteria.dissipation(energy_dataset(np.exp(-2 * t), 0 * t, 0 * t))
    assert decaying.passed and decaying.value == pytest.approx(1 - np.exp(-2.0))
    assert decaying.details["kinetic_decay_rate_s-1"] == pytest.approx(2.0)
    # energy constant while a driven mass does 1 J of work: all of it dissipated
    driven = criteria.dissipation(energy_dataset(np.ones(11), np.zeros(11), t))
    assert driven.passed and driven.value == pytest.approx(0.5)
    # energy exchanged between kinetic and elastic, nothing lost
    kept = criteria.dissipation(energy_dataset(np.cos(t) ** 2, np.sin(t) ** 2, 0 * t))
    assert not kept.passed and kept.value == pytest.approx(0.0, abs=1e-12)


def test_a_run_without_viscosity_loses_less_than_one_percent(example_scene):
    """The measured basis of DISSIPATION_FRACTION: the buffer gas of the example scene alone."""
    import yaml

    from mifluid import Simulation
    scene = yaml.safe_load(example_scene.read_text())
    del scene["interactions"]["viscous"]
    sim = Simulation.from_dict(scene, ["duration=0.5 s"])
    verdict = criteria.dissipation(sim.run(progress=False))
    assert abs(verdict.value) < 0.01 and not verdict.passed


def test_a_run_with_viscosity_dissipates(example_scene):
    """A closed box with no driven masses: nothing is put in, and the words say what the
    budget books (the energy it had, and none put in)."""
    from mifluid import Simulation
    sim = Simulation.from_yaml(example_scene, ["duration=0.5 s"])
    ds = sim.run(progress=False)
    verdict = criteria.dissipation(ds)
    assert verdict.passed and verdict.details["energy_put_in_J"] == 0.0
    initial = float(ds.kinetic_energy[0] + ds.potential_energy[0])
    assert verdict.details["energy_initial_J"] == pytest.approx(initial, rel=1e-12)
    assert verdict.details["energy_supplied_J"] == pytest.approx(initial, rel=1e-12)
    assert f"initial {initial:.3g} J + put in 0 J" in verdict.reason


def test_the_kinetic_energy_of_driven_masses_is_not_counted(scenes):
    """A paddle swinging through the fluid: its own kinetic energy is not energy put in."""
    from mifluid import Simulation
    ds = Simulation.from_yaml(scenes / "grid_and_paddle.yaml").run(progress=False)
    verdict = criteria.dissipation(ds)
    assert 0.0 <= verdict.value <= 1.0
    assert verdict.details["energy_supplied_J"] > ds["potential_energy"].values[0]


# ---- rows --------------------------------------------------------------------------------
def test_verdict_rows_are_plain_json():
    verdict = criteria.Verdict("x", True, np.float64(np.nan), "m", "why", {"a": np.arange(2),
                                                                          "b": np.float32(1.5)})
    row = verdict.row()
    assert row["value"] is None and row["details"] == '{"a": [0, 1], "b": 1.5}'
    assert verdict.to_json()["details"] == {"a": [0, 1], "b": 1.5}


# ---- two-way forces ----------------------------------------------------------------------
def test_two_way_force_is_the_mean_drag_with_its_block_error():
    rng = np.random.default_rng(3)
    for mean_drag, expected in ((0.5, True), (0.0, False)):
        ds = wake_dataset(lambda x, y, t: (np.full(np.broadcast(x, t).shape, U),
                                           np.zeros(np.broadcast(x, t).shape)), 0.0, frames=41)
        force = ds["group_force_x"].values.copy()
        force[1] = mean_drag + rng.normal(0, 0.1, force.shape[1])      # along the flow, +x
        ds["group_force_x"] = (("groups", "time"), force)
        verdict = criteria.two_way_force(ds, "cylinder")
        assert verdict.passed == expected
        assert verdict.value == pytest.approx(mean_drag, abs=4 * verdict.details["drag_stderr_N"])
    ds["group_force_x"] = 0 * ds["group_force_x"]            # an obstacle the fluid passes through
    assert not criteria.two_way_force(ds, "cylinder").passed


def test_analyze_builds_the_obstacle_s_wake_once_for_the_street_and_the_drag(monkeypatch):
    """One pass over every mass and frame for the wake's geometry (``wake``), shared by
    Von Kármán and the drag; the drag it gives is the one the criterion gives alone."""
    ds = wake_dataset(street_velocity, 0.3)
    force = ds["group_force_x"].values.copy()
    force[1] = 0.5
    ds["group_force_x"] = (("groups", "time"), force)
    wake_module = sys.modules["mifluid.analysis.criteria.wake"]
    build, built = wake_module.wake, []

    def counted(ds, obstacle, *args):
        built.append(obstacle)
        return build(ds, obstacle, *args)
    monkeypatch.setattr(wake_module, "wake", counted)
    monkeypatch.setattr(criteria, "wake", counted)
    found = {v.phenomenon: v for v in criteria.analyze(ds, obstacle="cylinder", diameter=D)}
    assert built == ["cylinder"]
    monkeypatch.undo()
    alone = criteria.two_way_force(ds, "cylinder", D)
    assert found["two_way_force"].details == alone.details
    assert found["von_karman"].details["diameter_m"] == alone.details["diameter_m"]


def test_the_drag_is_averaged_once_the_wake_has_formed_or_over_the_second_half():
    """The wake forms at 5 D / U = 1 s: a drag of 5 N before it is left out, and the mean is
    taken over every frame after it (0.3 N until 4 s, 0.7 N after), not over the second half
    alone; a run too short for the wake to form before its middle keeps its second half."""
    def drag_of(frames, drag):
        ds = wake_dataset(lambda x, y, t: (np.full(np.broadcast(x, t).shape, U),
                                           np.zeros(np.broadcast(x, t).shape)), 0.0,
                          frames=frames)
        force = ds["group_force_x"].values.copy()
        force[1] = drag(ds["time"].values)
        ds["group_force_x"] = (("groups", "time"), force)
        return criteria.two_way_force(ds, "cylinder")

    def steps(t):
        return np.where(t < 1.0 - 1e-9, 5.0, np.where(t < 4.0 - 1e-9, 0.3, 0.7))
    verdict = drag_of(81, steps)                 # 0 to 8 s
    assert verdict.details["averaged_from_s"] == pytest.approx(1.0)
    assert verdict.value == pytest.approx((30 * 0.3 + 41 * 0.7) / 71)
    short = drag_of(15, lambda t: np.where(t < 0.7 - 1e-9, 5.0, 0.7))    # 0 to 1.4 s
    assert short.details["averaged_from_s"] == pytest.approx(0.7)
    assert short.value == pytest.approx(0.7)


def test_the_fluid_pushes_back_harder_on_a_faster_obstacle(scenes):
    from mifluid import Simulation
    drags = []
    for speed in (0.2, 0.4):
        sim = Simulation.from_yaml(scenes / "e5_moved_obstacle.yaml",
                                   [f"groups.obstacle.path.velocity=[{speed}, 0]", "duration=1.5 s"])
        verdict = criteria.two_way_force(sim.run(progress=False), "obstacle")
        assert verdict.passed
        drags.append(verdict.value)
    assert drags[1] > 2 * drags[0]          # faster than linear in the speed


@pytest.mark.parametrize("n", [2, 3, 40])
def test_the_least_squares_line_is_scipy_s(n):
    """signals.line_fit gives what scipy.stats.linregress gives, to round-off (1 − r² loses
    digits where the points lie near a line); the criteria no longer load scipy.stats."""
    from scipy import signal, special, stats
    rng = np.random.default_rng(n)
    x = np.sort(rng.uniform(0.0, 5.0, n))
    y = 0.3 - 1.7 * x + rng.normal(0.0, 0.2, n)
    found, expected = signals.line_fit(x, y), stats.linregress(x, y)
    for key in ("slope", "intercept", "stderr", "rvalue"):
        assert getattr(found, key) == pytest.approx(getattr(expected, key), rel=1e-9, abs=1e-15)
    assert signals.line_fit(x, np.full(n, 2.0)).rvalue == 0.0
    assert np.allclose(signals.detrended(y), signal.detrend(y), rtol=0, atol=1e-12)
    assert special.chdtri(n + 2, 0.05) == pytest.approx(stats.chi2.ppf(0.95, n + 2), rel=1e-12)


def test_the_fluid_inside_a_body_and_its_flow_through_are_reported():
    """The synthetic wake's fluid is drawn outside the cylinder: none inside. The same wake with
    its particles also drawn inside the ring (a sieve) counts them, and their mean velocity
    along the flow is the synthetic street's there, after formation (t >= 5 D / U)."""
    sealed = criteria.von_karman(wake_dataset(street_velocity, 0.3), "cylinder", diameter=D,
                                 flow_speed=U).details
    assert sealed["fluid_inside_body"] == 0 and np.isnan(sealed["flow_through_body_U"])
    ds = wake_dataset(street_velocity, 0.3)
    fluid = ds["group"].values == 0
    rng = np.random.default_rng(3)
    x, y = ds["x"].values.copy(), ds["y"].values.copy()
    refill = fluid[:, None] & np.isnan(x)
    r, angle = 0.5 * D * np.sqrt(rng.random(refill.sum())), 2 * np.pi * rng.random(refill.sum())
    x[refill], y[refill] = CYLINDER[0] + r * np.cos(angle), CYLINDER[1] + r * np.sin(angle)
    u, v = street_velocity(x, y, ds["time"].values[None, :])
    sieve = ds.assign(x=(("trajectory", "time"), x), y=(("trajectory", "time"), y),
                      vx=(("trajectory", "time"), np.where(fluid[:, None], u, 0.0)),
                      vy=(("trajectory", "time"), np.where(fluid[:, None], v, 0.0)))
    leaky = criteria.von_karman(sieve, "cylinder", diameter=D, flow_speed=U).details
    formed = ds["time"].values >= 5 * D / U
    assert leaky["fluid_inside_body"] == pytest.approx(refill[:, formed].sum(axis=0).mean())
    assert leaky["flow_through_body_U"] == pytest.approx(      # along the measured direction
        u[:, formed][refill[:, formed]].mean() / U, rel=1e-4)
    assert leaky["fluid_inside_body"] > 30 and leaky["flow_through_body_U"] > 0.5


def test_the_body_s_diameter_is_where_the_fluid_s_density_reaches_half_the_bulk():
    """Fluid kept out of a disc of radius 1.2 R about a ring of radius R (a contact band of
    0.2 R): D = 2.4 R. Fluid inside the ring but for the band 0.8-1.2 R (a sieve): the same
    D, the outer edge of the depleted annulus. Fluid everywhere: none (NaN)."""
    from mifluid.analysis.criteria.wake import seen_diameter
    rng = np.random.default_rng(4)
    radius, n, frames = 0.5, 40_000, 3
    angle = np.linspace(0, 2 * np.pi, 30, endpoint=False)
    bx = np.repeat((radius * np.cos(angle))[:, None], frames, axis=1)
    by = np.repeat((radius * np.sin(angle))[:, None], frames, axis=1)
    x, y = rng.uniform(-3, 3, (n, frames)), rng.uniform(-3, 3, (n, frames))
    r = np.hypot(x, y)
    centre = np.zeros((frames, 2))
    solid = np.where(r < 1.2 * radius, np.nan, x), np.where(r < 1.2 * radius, np.nan, y)
    assert seen_diameter(*solid, bx, by, centre) == pytest.approx(2.4 * radius, rel=0.01)
    band = (r > 0.8 * radius) & (r < 1.2 * radius)
    sieve = np.where(band, np.nan, x), np.where(band, np.nan, y)
    assert seen_diameter(*sieve, bx, by, centre) == pytest.approx(2.4 * radius, rel=0.01)
    assert np.isnan(seen_diameter(x, y, bx, by, centre))


def test_the_halves_of_the_probe_s_record_show_a_shedding_that_drifts():
    """A street whose frequency rises by 10 % halfway through its record after formation: St
    of the second half over the first's is 1.1; a stationary street's halves agree."""
    middle = 1.0 + (20.0 - 1.0) / 2                    # formation at 5 D / U = 1 s, 20 s long

    def rising(x, y, t):
        return street_velocity(x, y, np.where(t < middle, t, middle + 1.1 * (t - middle)))
    for velocity, drift in ((street_velocity, 0.0), (rising, 0.1)):
        details = criteria.von_karman(wake_dataset(velocity, 0.3, frames=201), "cylinder",
                                      diameter=D, flow_speed=U).details
        assert details["probe_half_drift"] == pytest.approx(drift, abs=0.015)
        assert details["probe_first_half_strouhal"] == pytest.approx(SHEDDING * D / U, rel=0.015)

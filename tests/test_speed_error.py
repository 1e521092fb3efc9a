"""The speed-and-accuracy study's measurements: stability against the theory, hard cases end
cleanly, and what a scene does not use costs nothing."""

import numpy as np
import pytest

from mifluid.engine.kernels import engine_kernels
from mifluid.engine.simulation import Simulation
from mifluid.study import accuracy
from mifluid.study.bench import benchmark_scene


def test_the_measured_oscillator_stability_matches_the_theory_away_from_its_boundary():
    checked = 0
    for k_prime in np.linspace(0.2, 4.2, 6):
        for z_prime in np.linspace(0.1, 2.3, 6):
            margin = min(abs(4 - k_prime - 2 * z_prime), abs(2 - z_prime))
            if margin < 0.15:
                continue
            theory = z_prime < 2 and k_prime + 2 * z_prime < 4
            assert accuracy.oscillator_stable("cordis", k_prime, z_prime) == theory, \
                (k_prime, z_prime)
            checked += 1
    assert checked > 20


@pytest.mark.parametrize("contacts", [4, 8])
def test_a_crowded_mass_goes_unstable_where_the_theory_says(contacts):
    assert accuracy.crowd_limit("cordis", contacts) == pytest.approx(4 / contacts, rel=0.05)


def test_hard_cases_run_stably_or_stop_cleanly_never_storing_garbage():
    for name, scene, overrides in accuracy.hard_cases():
        status, message, ds = accuracy.run_case(scene, overrides)
        assert status in ("stable", "refused", "stopped"), name
        if status != "stable":
            assert message and ("step" in message or "stable" in message), (name, message)
        if ds is not None:
            exists = np.isfinite(ds.x.values) | ~(ds.time_created.values[:, None] <=
                                                  ds.time.values[None, :] + 1e-12)
            exists |= ds.time_removed.values[:, None] <= ds.time.values[None, :]
            assert exists.all(), name                 # finite wherever a mass exists


def test_an_interaction_kind_a_scene_does_not_use_costs_nothing_and_no_compile():
    """A fluid without viscous pairs runs the same kernel as one with them (compiling each
    combination of kinds multiplied the kernels to compile), and its viscous list is empty,
    so the kernel's viscous loop never runs."""
    scene, _ = benchmark_scene(500)
    full = Simulation.from_dict(scene, check_stability=False)
    assert full._forces_kernel is engine_kernels(2)[0]
    fluid = scene["interactions"]["fluid"]
    scene["interactions"] = {"fluid": {"type": "buffer", "between": fluid["between"],
                                       "k": fluid["k"], "de0": fluid["de0"]},
                             "unused": {"type": "linear", "between": fluid["between"],
                                        "within": 1e-9, "k": 1.0, "z": 0.0}}
    elastic = Simulation.from_dict(scene, check_stability=False)
    assert len(elastic.system.links.i) == 0
    assert elastic._forces_kernel is full._forces_kernel
    elastic.step(3)
    full.step(3)
    assert elastic._lists.nnbr.sum() > 0 and elastic._lists.nvnbr.sum() == 0
    assert full._lists.nvnbr.sum() > 0


def test_outputs_are_decimated_as_the_scene_asks():
    scene, _ = benchmark_scene(200)
    scene.update(duration=0.2, output_interval=0.02)
    ds = Simulation.from_dict(scene, check_stability=False).run(progress=False)
    assert ds.sizes["time"] == 11
    assert np.allclose(np.diff(ds.time.values), 21 / 1050)   # 0.02 s rounded to whole steps


def test_granular_temperature_is_the_variance_about_the_local_mean():
    """Synthetic cases with known answers: thermal noise of variance σ² per axis about a
    uniform flow gives σ²; a noiseless linear shear u = γ̇ y gives the within-cell variance
    (γ̇ h)² / 12 / D of the profile (cells of side h); a uniform flow gives 0."""
    from mifluid.analysis.fields import granular_temperature
    rng = np.random.default_rng(3)
    x = rng.random((40_000, 2)) * [2.0, 1.0]
    sigma, shear, cell = 0.02, 0.5, 0.1
    flow = np.column_stack([0.3 + 0 * x[:, 1], np.zeros(len(x))])
    noisy = flow + rng.normal(0.0, sigma, x.shape)
    assert granular_temperature(x, noisy, [0, 0], [2, 1], cell) == pytest.approx(sigma ** 2,
                                                                                 rel=0.03)
    sheared = np.column_stack([shear * x[:, 1], np.zeros(len(x))])
    assert granular_temperature(x, sheared, [0, 0], [2, 1], cell) == pytest.approx(
        (shear * cell) ** 2 / 12 / 2, rel=0.05)
    assert granular_temperature(x, flow, [0, 0], [2, 1], cell) == pytest.approx(0.0, abs=1e-20)
    frames = granular_temperature(np.stack([x, x]), np.stack([noisy, np.full_like(x, np.nan)]),
                                  [0, 0], [2, 1], cell)
    assert frames[0] == pytest.approx(sigma ** 2, rel=0.03) and np.isnan(frames[1])


def test_the_wake_at_a_step_is_what_the_criteria_read_from_that_run():
    """``wake_at_step`` runs the scene at the step asked and reports the wake criterion's St, the
    drag's C_d and the medium's temperature of that run: here a small box of E3_street's
    thermal fluid, too short to shed (no St), whose temperature the thermostat keeps."""
    from mifluid.analysis.criteria.wake import two_way_force
    from mifluid.scene import load_scene
    small = load_scene("config/scenes/e3_street.yaml", [
        "box.upper=[2.4, 1.2]", "groups.fluid.place.upper=[2.4, 1.2]",
        "groups.fluid.place.holes=[{type: disc, center: [0.6, 0.6], radius: 0.41}]",
        "groups.obstacle.place.center=[0.6, 0.6]", "duration=6", "output_interval=0.5"])
    wake = accuracy.wake_at_step(small, 1 / 50, "obstacle", "fluid")
    ds = Simulation(load_scene(small, ["time_step=1/50"])).run(progress=False)
    assert wake["drag_coefficient"] == two_way_force(ds, "obstacle").details["drag_coefficient"]
    assert not wake["street"] and not wake["probe_valid"]
    # equipartition: kT / m = 2e-4 m²/s² per axis, less the share 1/9 that the means over
    # cells of three spacings (about 9 masses) take out, within the 20 % of a short run
    assert wake["granular_temperature"] == pytest.approx(2 * 1e-5 / 0.05 * (1 - 1 / 9), rel=0.2)
    assert wake["state"] == "liquid"

"""The flow regime: the sound-wave fit on synthetic waves, the targets, and the command."""

import fcntl
import json
import math
import os
import pty
import struct
import subprocess
import sys
import termios

import numpy as np
import pytest
from synthetic import velocity_mode

from mifluid.analysis.criteria import Verdict
from mifluid.analysis.viscosity import sound_wave_speed
from mifluid.apps.cli import main
from mifluid.scene import load_scene
from mifluid.study.regime import (
    BOUNDS,
    DEFINITIONS,
    MATCH_TOLERANCE,
    MATCH_TRIES,
    RANGE_KNOBS,
    SAME_REYNOLDS,
    judged_numbers,
    match_regime,
    outside,
    outside_each,
)

K = 2 * np.pi          # unit box


def longitudinal(amplitude, frames=120):
    """A sound wave vx = a(t) sin(k x + 0.3) in the unit box (:func:`synthetic.velocity_mode`)."""
    return velocity_mode(amplitude, "x", frames=frames, phase=0.3)


@pytest.mark.parametrize("speed, gamma", [(0.2, 0.1), (0.5, 0.8), (0.3, 0.02)])
def test_a_damped_sound_wave_gives_its_speed(speed, gamma):
    omega = np.sqrt((speed * K) ** 2 - gamma ** 2)
    wave = lambda t: 0.05 * np.exp(-gamma * t) * (np.cos(omega * t) - gamma / omega * np.sin(omega * t))
    verdict = sound_wave_speed(longitudinal(wave))
    assert verdict.passed and verdict.value == pytest.approx(speed, rel=0.02)
    assert verdict.details["decay_rate_s-1"] == pytest.approx(gamma, rel=0.05, abs=0.01)


def test_a_wave_that_only_decays_carries_no_sound():
    verdict = sound_wave_speed(longitudinal(lambda t: 0.05 * np.exp(-0.5 * t)))
    assert not verdict.passed and np.isnan(verdict.value) and "no sound" in verdict.reason


def test_less_than_a_period_is_not_a_sound_speed():
    omega = 0.6 * K * 0.1        # a third of a period in 6 s
    verdict = sound_wave_speed(longitudinal(lambda t: 0.05 * np.cos(omega * t)))
    assert not verdict.passed and "less than one period" in verdict.reason


REGIME = {"reynolds": 80.0, "mach": 0.25, "resolution": 12.0, "flow_times": 30.0}


def test_each_phenomenon_s_numbers_come_from_its_own_speed_and_length():
    """Measured at the target's U 0.1 m/s and L 0.4 m (ν 5e-4 m²/s, c 0.4 m/s, spacing 0.04 m,
    120 s): a street's Re, Ma, resolution and flow times on the wake's measured free stream
    and D, a K-H layer's on its measured ΔU and δω (Re_δ), curls' on the target's."""
    measured = {"reynolds": 80.0, "reynolds_lower_bound": float("nan"), "mach": 0.25,
                "resolution": 10.0, "flow_times": 30.0, "speed_m_s": 0.1, "length_m": 0.4}
    street = judged_numbers(measured, "von_karman", {"flow_speed_m_s": 0.08, "diameter_m": 0.5})
    assert street["reynolds"] == pytest.approx(0.08 * 0.5 / 5e-4)
    assert (street["mach"], street["resolution"]) == (pytest.approx(0.2), pytest.approx(12.5))
    assert street["flow_times"] == pytest.approx(120 * 0.08 / 0.5)
    layer = judged_numbers(measured, "kelvin_helmholtz",
                           {"delta_u_m_s": 0.1, "vorticity_thickness_m": 0.1})
    assert layer["reynolds"] == pytest.approx(20.0) and layer["resolution"] == pytest.approx(2.5)
    assert "δω" in layer["definition"]
    before = judged_numbers(measured, "von_karman")           # before the run: the target's
    assert before["reynolds"] == 80.0 and "before the run" in before["definition"]
    assert judged_numbers(measured, "curls", {"delta_u_m_s": 9.0})["reynolds"] == 80.0
    judged = outside_each(measured, ["von_karman", "kelvin_helmholtz"],
                          {"kelvin_helmholtz": {"delta_u_m_s": 0.1, "vorticity_thickness_m": 0.1}})
    assert judged["von_karman"]["outside"] == ["30 flow times L / U, fewer than 35"]
    assert judged["kelvin_helmholtz"]["outside"][:2] == ["Re = 20 below 30",
                                                        "2.5 particles across L, fewer than 10"]


def test_every_bounded_phenomenon_has_one_definition_and_bounds():
    assert set(DEFINITIONS) == set(BOUNDS) >= {"von_karman", "kelvin_helmholtz", "curls"}


def test_a_regime_inside_its_target_has_no_reason():
    assert outside(REGIME, {"reynolds": [47, None], "mach": 0.3, "resolution": 10,
                            "flow_times": 25}) == []


@pytest.mark.parametrize("target, reason", [
    ({"reynolds": [100, None]}, "Re = 80 below 100"),
    ({"reynolds": [None, 47]}, "Re = 80 above 47"),
    ({"mach": 0.2}, "Ma = 0.25 above 0.2"),
    ({"resolution": 20}, "12 particles across L, fewer than 20"),
    ({"flow_times": 50}, "30 flow times L / U, fewer than 50"),
])
def test_each_target_bound_names_the_value_that_misses_it(target, reason):
    assert outside(REGIME, target) == [reason]


def test_a_fluid_without_sound_has_no_mach_number():
    assert outside({**REGIME, "mach": float("nan")}, {"mach": 0.3}) == [
        "no sound speed (a fluid without pressure): Mach undefined"]


def test_an_unmeasured_viscosity_leaves_the_reynolds_number_unknown():
    assert outside({**REGIME, "reynolds": float("nan")}, {"reynolds": [47, None]}) == [
        "Re unknown (the viscosity was not measured)"]


def test_a_shear_wave_that_did_not_decay_bounds_the_reynolds_number_from_below():
    bounded = {**REGIME, "reynolds": float("nan"), "reynolds_lower_bound": 190.0}
    assert outside(bounded, {"reynolds": [100, None]}) == []
    assert outside(bounded, {"reynolds": [300, None]}) == [
        "Re ≳ 190 (the shear wave did not decay), not known to reach 300"]
    assert outside(bounded, {"reynolds": [47, 1000]}) == [
        "Re ≳ 190 (the shear wave did not decay), not known to be below 1000"]


def test_characterize_measures_a_scene_s_fluid(scenes, tmp_path, capsys):
    """E3's pressurised fluid: a sound speed near lattice theory's 0.18-0.24 m/s, a viscosity,
    and Re, Ma, resolution and length from them."""
    prefix = tmp_path / "e3"
    assert main(["characterize", str(scenes / "e3_pressure.yaml"), "--group", "fluid",
                 "--length", "0.4 m", "--speed", "0.05 m/s", "--particles", "400",
                 "-o", str(prefix)]) == 0
    regime = json.loads((tmp_path / "e3.json").read_text())
    assert 0.12 < regime["sound_speed_m_s"] < 0.3
    assert regime["nu_m2_s"] > 0
    assert regime["reynolds"] == pytest.approx(0.05 * 0.4 / regime["nu_m2_s"])
    assert regime["mach"] == pytest.approx(0.05 / regime["sound_speed_m_s"])
    assert regime["resolution"] == pytest.approx(10.0)          # 0.4 m at 4 cm spacing
    assert regime["flow_times"] == pytest.approx(8.0 * 0.05 / 0.4)
    assert "Re = " in capsys.readouterr().out


def test_characterize_takes_re_from_the_flow_curve(scenes, tmp_path, capsys, monkeypatch):
    """With --flow-curve, ν at U / L comes from the Herschel-Bulkley fit of the flow curve
    (here a Bingham law with a known yield stress in place of the forced shears, and fake wave
    runs) and gives Re;
    the wave's Re stays beside it, and the resolved yield stress puts the regime outside."""
    calls, cells = [], []
    waves = {"measure_viscosity": Verdict("viscosity", True, 1.5e-3, "m²/s", "a fake wave"),
             "measure_sound_speed": Verdict("sound_speed", True, 0.19, "m/s", "a fake wave")}
    for name, verdict in waves.items():
        monkeypatch.setattr(f"mifluid.study.regime.{name}",
                            lambda *args, verdict=verdict, **options: (verdict, None))

    def bingham(scene, group, rates, **options):
        calls.append(rates)
        cells.append((options["particles"], options["duration"]))
        return [{"nominal_rate_1_s": r, "shear_rate_1_s": r, "stress_n_m": 2e-3 + 0.01 * r,
                 "stress_stderr_n_m": 1e-5, "nu_m2_s": (2e-3 + 0.01 * r) / (31.25 * r),
                 "profile_r2": 0.99} for r in rates]
    monkeypatch.setattr("mifluid.study.regime.measure_flow_curve", bingham)
    assert main(["characterize", str(scenes / "e3_pressure.yaml"), "--group", "fluid",
                 "--length", "0.4 m", "--speed", "0.05 m/s", "--particles", "400",
                 "--flow-curve", "0.5", "1", "2", "4", "-o", str(tmp_path / "e3")]) == 0
    assert calls == [pytest.approx([0.0625, 0.125, 0.25, 0.5])]       # × U / L = 0.125 /s
    regime = json.loads((tmp_path / "e3.json").read_text())
    assert regime["yield_stress_n_m"] == pytest.approx(2e-3, rel=1e-3) and regime["has_yield_stress"]
    assert regime["nu_flow_m2_s"] == pytest.approx((2e-3 + 0.01 * 0.125) / (31.25 * 0.125), rel=1e-3)
    assert regime["reynolds"] == pytest.approx(0.05 * 0.4 / regime["nu_flow_m2_s"])
    assert regime["reynolds_wave"] == pytest.approx(0.05 * 0.4 / 1.5e-3)
    assert regime["nu_flow_resolved"] is True            # U / L among the resolved rates
    assert 0 < regime["reynolds_stderr"] < 0.01 * regime["reynolds"]   # points to 0.3 %
    assert any("yield stress" in r for r in outside(regime, {"reynolds": [1, None]}))
    out = capsys.readouterr().out
    assert "yield stress 0.002" in out and "(resolved)" in out and "nu at U / L" in out
    assert f"Re = {regime['reynolds']:.3g} ± " in out
    assert cells == [(400, 80.0)]                          # the default cell
    assert main(["characterize", str(scenes / "e3_pressure.yaml"), "--group", "fluid",
                 "--length", "0.4 m", "--speed", "0.05 m/s", "--particles", "400",
                 "--flow-curve", "0.5", "1", "2", "4", "--flow-curve-cell", "1600", "640 s",
                 "-o", str(tmp_path / "e3")]) == 0
    assert cells[1] == (1600, 640.0)


@pytest.mark.parametrize("cell, message", [
    (["10", "80 s"], "must be at least 16, got 10"),
    (["1600", "5 kg"], "unit 'kg' is a mass, not a time"),
    (["1600", "0 s"], "must be positive, got '0 s'")])
def test_characterize_names_a_bad_flow_curve_cell(scenes, capsys, cell, message):
    with pytest.raises(SystemExit) as stopped:
        main(["characterize", str(scenes / "e3_pressure.yaml"), "--group", "fluid",
              "--length", "0.4 m", "--speed", "0.05 m/s", "--flow-curve-cell", *cell])
    assert stopped.value.code == 2
    assert f"error: argument --flow-curve-cell: {message}" in capsys.readouterr().err


def test_characterize_names_a_missing_group(scenes, capsys):
    assert main(["characterize", str(scenes / "e3_pressure.yaml"), "--group", "air",
                 "--length", "0.4 m", "--speed", "0.05 m/s"]) == 2
    assert "no group 'air'" in capsys.readouterr().err


@pytest.mark.parametrize("option, value, message", [
    ("--length", "0 m", "argument --length: must be positive, got '0 m'"),
    ("--speed", "-1 m/s", "argument --speed: must be positive, got '-1 m/s'"),
    ("--particles", "3", "argument --particles: must be at least 16, got 3"),
    ("--flow-curve", "0", "argument --flow-curve: must be positive, got '0'")])
def test_characterize_names_a_bad_option(scenes, capsys, option, value, message):
    words = {"--length": "0.4 m", "--speed": "0.05 m/s", "--particles": "400", option: value}
    argv = ["characterize", str(scenes / "e3_pressure.yaml"), "--group", "fluid"]
    with pytest.raises(SystemExit) as stopped:
        main(argv + [w for pair in words.items() for w in pair])
    assert stopped.value.code == 2
    assert capsys.readouterr().err.endswith(f"error: {message}\n")


# The matched regime: a simplified model's z and k re-chosen to keep its parent's ν and c.
# The measure is a law with a known answer; the interactions are those of E3's fluid.

def _law(nu, c):
    """A measure whose ν and c are functions of the scene's viscous z and pressure k."""
    def measure(scene):
        z = scene["interactions"]["viscous"]["z"] if "viscous" in scene["interactions"] else 0.0
        k = scene["interactions"]["pressure"]["k"] if "pressure" in scene["interactions"] else 0.0
        return {"nu_m2_s": nu(z), "sound_speed_m_s": c(k), "reynolds": 1.0, "mach": 1.0}
    return measure


PARENT = {"nu_m2_s": 2e-3, "sound_speed_m_s": 0.2}


def test_match_reaches_a_parent_s_viscosity_and_sound_speed(scenes):
    # ν = 1e-4 z^0.8 + 1e-4 (z = 5: 4.8e-4) and c = 0.3 √k (k = 0.15: 0.116)
    measure = _law(lambda z: 1e-4 * z ** 0.8 + 1e-4, lambda k: 0.3 * math.sqrt(k))
    regime = match_regime(scenes / "e3_driven.yaml", "fluid", 0.4, 0.05, PARENT, measure=measure)
    assert regime["nu_m2_s"] == pytest.approx(2e-3, rel=MATCH_TOLERANCE)
    assert regime["sound_speed_m_s"] == pytest.approx(0.2, rel=MATCH_TOLERANCE)
    match = regime["match"]
    assert match["interactions"] == {"z": ["viscous"], "k": ["pressure"]}   # not the obstacle's
    assert len(match["tries"]) <= MATCH_TRIES + 1
    z = 5.0 * match["scales"]["z"]
    assert f"interactions.viscous.z={z!r}" in match["overrides"]
    assert match["status"]["ν"].startswith("kept") and match["status"]["c"].startswith("kept")


def test_match_by_the_viscous_range_reaches_a_viscosity_that_z_does_not_move(scenes):
    """A refined thermal fluid: ν at U / L ∝ dv0^3.2 whatever z (1e-3 m²/s at the scene's
    3.5 cm), c = 0.5 √k (0.19 m/s); RANGE_KNOBS re-chooses dv0 (and k), never z, to keep the
    parent's ν at U / L."""
    def measure(scene):
        dv0 = scene["interactions"]["viscous"]["dv0"]
        k = scene["interactions"]["pressure"]["k"]
        return {"nu_m2_s": 5e-3, "nu_flow_m2_s": 1e-3 * (dv0 / 0.035) ** 3.2,
                "sound_speed_m_s": 0.5 * math.sqrt(k), "reynolds": 1.0, "mach": 1.0}
    parent = {**PARENT, "nu_flow_m2_s": 2e-3}
    regime = match_regime(scenes / "e3_driven.yaml", "fluid", 0.4, 0.05, parent,
                          measure=measure, knobs=RANGE_KNOBS)
    assert regime["nu_flow_m2_s"] == pytest.approx(2e-3, rel=MATCH_TOLERANCE)
    match = regime["match"]
    assert match["interactions"]["dv0"] == ["viscous"]
    dv0 = 0.035 * match["scales"]["dv0"]
    assert dv0 == pytest.approx(0.035 * 2 ** (1 / 3.2), rel=MATCH_TOLERANCE)
    assert f"interactions.viscous.dv0={dv0!r}" in match["overrides"]
    assert not any(".z=" in override for override in match["overrides"])
    status = match["status"]["ν at U / L"]
    assert status.startswith("kept") and "(dv0 ×" in status
    assert [t["nu_flow_m2_s"] for t in match["tries"]][0] == pytest.approx(1e-3)


def test_match_keeps_the_viscosity_at_u_over_l_within_the_tolerance_of_one_reynolds(scenes):
    """ν at U / L ∝ dv0^3.4: the first step (power 3 assumed) lands 9.8 % above the parent,
    within MATCH_TOLERANCE but not within SAME_REYNOLDS: the match steps again, as Re needs."""
    def measure(scene):
        dv0 = scene["interactions"]["viscous"]["dv0"]
        return {"nu_m2_s": 5e-3, "nu_flow_m2_s": 1e-3 * (dv0 / 0.035) ** 3.4,
                "sound_speed_m_s": 0.2, "reynolds": 1.0, "mach": 1.0}
    parent = {**PARENT, "nu_flow_m2_s": 2e-3}
    regime = match_regime(scenes / "e3_driven.yaml", "fluid", 0.4, 0.05, parent,
                          measure=measure, knobs=RANGE_KNOBS)
    tries = [t["nu_flow_m2_s"] for t in regime["match"]["tries"]]
    assert tries[1] == pytest.approx(2e-3 * 2 ** (0.4 / 3))             # +9.8 %
    assert len(tries) == 3
    assert regime["nu_flow_m2_s"] == pytest.approx(2e-3, rel=SAME_REYNOLDS)


def test_match_reads_each_try_s_viscosity_on_the_whole_flow_curve(scenes, monkeypatch):
    """The default measure: every try measures the flow curve at all its rates (ν at U / L from
    its fit, as Re is), and the kept try's curve is not measured again."""
    from mifluid.study import regime as regime_module
    calls = []

    def waves(scene, *args, **options):
        return {"nu_m2_s": 5e-3, "sound_speed_m_s": 0.2, "reynolds": 1.0, "mach": 1.0}

    def flow_curve(regime, scene, factors, **options):
        calls.append(list(factors))
        dv0 = scene["interactions"]["viscous"]["dv0"]
        return {**regime, "nu_flow_m2_s": 1e-3 * (dv0 / 0.035) ** 3.0}
    monkeypatch.setattr(regime_module, "characterize", waves)
    monkeypatch.setattr(regime_module, "with_flow_curve", flow_curve)
    parent = {**PARENT, "nu_flow_m2_s": 2e-3}
    regime = match_regime(scenes / "e3_driven.yaml", "fluid", 0.4, 0.05, parent,
                          knobs=RANGE_KNOBS, flow_curve=[0.5, 1, 2, 4])
    assert regime["nu_flow_m2_s"] == pytest.approx(2e-3)
    assert calls == [[0.5, 1, 2, 4]] * len(regime["match"]["tries"]) == [[0.5, 1, 2, 4]] * 2


def test_match_says_when_the_viscosity_does_not_follow_z(scenes):
    measure = _law(lambda z: 1.2e-3 + 1e-6 * z, lambda k: 0.2 * (k / 0.15) ** 0.5)
    regime = match_regime(scenes / "e3_driven.yaml", "fluid", 0.4, 0.05, PARENT, measure=measure)
    status = regime["match"]["status"]
    assert status["c"] == "kept: c 0.2 against the parent's 0.2"
    assert status["ν"].startswith("not kept: ν 0.0012") and "does not follow z" in status["ν"]
    assert len(regime["match"]["tries"]) == 2        # one step of z, then left alone


def test_match_says_what_a_model_without_pressure_cannot_keep(scenes):
    measure = _law(lambda z: 1e-4 * z, lambda k: float("nan"))      # z = 5: 5e-4, a quarter
    regime = match_regime(scenes / "e3_driven.yaml", "fluid", 0.4, 0.05, PARENT, measure=measure)
    assert regime["match"]["status"]["c"] == "no c in this model (parent 0.2): it cannot be kept"
    assert regime["match"]["status"]["ν"].startswith("kept")      # not the first try
    assert regime["nu_m2_s"] == pytest.approx(2e-3, rel=MATCH_TOLERANCE)
    assert regime["match"]["overrides"] == ["interactions.viscous.z=20.0"]


def test_match_keeps_the_nearest_try_whose_waves_were_measured(scenes):
    # ν ∝ z, but the wave run fails (no ν) beyond z = 8: the step to z = 20 is not kept
    measure = _law(lambda z: 1e-4 * z if z < 8 else float("nan"), lambda k: 0.2)
    regime = match_regime(scenes / "e3_driven.yaml", "fluid", 0.4, 0.05, PARENT, measure=measure)
    assert regime["nu_m2_s"] == pytest.approx(5e-4)                 # the model's own, z = 5
    assert regime["match"]["overrides"] == []
    assert regime["match"]["status"]["ν"].startswith("not kept: ν 0.0005")


def test_match_says_when_no_interaction_has_the_parameter(scenes):
    measure = _law(lambda z: 1e-3, lambda k: 0.2)
    scene = load_scene(scenes / "e3_driven.yaml", ["interactions.viscous=null"])
    regime = match_regime(scene, "fluid", 0.4, 0.05, PARENT, measure=measure)
    assert regime["match"]["status"]["ν"] == ("not kept: ν 0.001 against the parent's 0.002; no "
                                              "interaction of the fluid has a z to re-choose")
    assert regime["match"]["overrides"] == [] and len(regime["match"]["tries"]) == 1


@pytest.mark.parametrize("content, message", [
    (None, "cannot read it"), ("{", "not JSON"), ('{"nu_m2_s": 1}', "not a mifluid characterize output (it needs nu_m2_s and")])
def test_characterize_names_a_bad_parent_regime(scenes, tmp_path, capsys, content, message):
    parent = tmp_path / "parent.json"
    if content is not None:
        parent.write_text(content)
    assert main(["characterize", str(scenes / "e3_pressure.yaml"), "--group", "fluid",
                 "--length", "0.4 m", "--speed", "0.05 m/s", "--match", str(parent)]) == 2
    error = capsys.readouterr().err
    assert error.startswith(f"error: --match {parent}: {message}") and "Traceback" not in error


def test_characterize_bounds_the_reynolds_number_of_a_fluid_that_does_not_damp(scenes, tmp_path):
    # the E2 jets without their viscous pairs: free particles, a shear wave that never decays
    assert main(["characterize", str(scenes / "e2_jets.yaml"), "--group", "upper", "--length",
                 "0.075 m", "--speed", "0.4 m/s", "--particles", "200", "--threads", "1",
                 "--set", "interactions.viscous=null", "-o", str(tmp_path / "free")]) == 0
    regime = json.loads((tmp_path / "free.json").read_text())
    assert math.isnan(regime["nu_m2_s"]) and math.isnan(regime["reynolds"])
    assert regime["reynolds_lower_bound"] == pytest.approx(
        0.4 * 0.075 / regime["nu_upper_bound_m2_s"])


def stderr_on_a_terminal(words, columns=100):
    """What ``python -m mifluid WORDS`` writes to stderr when stderr is a terminal (a
    pseudo-terminal of ``columns`` columns: tqdm draws nothing on one of width 0)."""
    terminal, stderr = pty.openpty()
    fcntl.ioctl(stderr, termios.TIOCSWINSZ, struct.pack("HHHH", 24, columns, 0, 0))
    process = subprocess.Popen([sys.executable, "-m", "mifluid", *words],
                               stdout=subprocess.DEVNULL, stderr=stderr)
    os.close(stderr)
    written = b""
    while True:
        try:
            chunk = os.read(terminal, 4096)
        except OSError:                       # the other end closed
            break
        if not chunk:
            break
        written += chunk
    os.close(terminal)
    assert process.wait(timeout=300) == 0
    return written.decode()


def test_characterize_shows_its_progress_on_a_terminal(scenes, tmp_path):
    """A bar for each of its runs (the shear wave and the sound wave), none in a pipe."""
    words = ["characterize", str(scenes / "e3_pressure.yaml"), "--group", "fluid", "--length",
             "0.4 m", "--speed", "0.05 m/s", "--particles", "300", "--shear-duration", "2 s"]
    shown = stderr_on_a_terminal([*words, "-o", str(tmp_path / "shown")])
    assert shown.count("100%|") >= 2 and "step/s" in shown
    piped = subprocess.run([sys.executable, "-m", "mifluid", *words, "-o", str(tmp_path / "p")],
                           capture_output=True, text=True, timeout=300, check=True)
    assert "step/s" not in piped.stderr


def test_a_viscosity_at_a_rate_below_the_resolved_stresses_is_called_an_extrapolation(
        monkeypatch):
    """A flow curve whose two slowest points have stresses within two errors of zero: ν at
    U / L among them comes from the fit but is flagged, and the method says so."""
    from mifluid.study.regime import resolved_rates, with_flow_curve

    def noisy(scene, group, rates, **options):
        return [{"nominal_rate_1_s": r, "shear_rate_1_s": r, "stress_n_m": 0.02 * r,
                 "stress_stderr_n_m": 1e-3 if r < 0.07 else 1e-5, "nu_m2_s": 0.02 / 31.25,
                 "profile_r2": 0.99} for r in rates]
    monkeypatch.setattr("mifluid.study.regime.measure_flow_curve", noisy)
    regime = {"group": "fluid", "length_m": 0.4, "speed_m_s": 0.01, "reynolds": 3.0}
    found = with_flow_curve(regime, "config/scenes/e3_pressure.yaml", [1, 2, 4, 8, 16])
    assert resolved_rates(found["flow_curve"]) == pytest.approx((0.1, 0.4))   # > 2 errors
    assert found["nu_flow_resolved"] is False
    assert "U / L 0.025 1/s outside the rates whose stress is resolved (0.1-0.4 1/s)" \
        in found["nu_flow_method"]
    inside = with_flow_curve({**regime, "speed_m_s": 0.04}, "config/scenes/e3_pressure.yaml",
                             [1, 2, 4, 8])
    assert inside["nu_flow_resolved"] is True and "extrapolation" not in inside["nu_flow_method"]
    assert inside["reynolds_stderr"] > 0                   # Re from the fit has an error
    nearest = with_flow_curve(regime, "config/scenes/e3_pressure.yaml", [1, 2])  # no fit
    assert nearest["nu_flow_method"].startswith("flow curve's point")
    assert np.isnan(nearest["reynolds_stderr"])         # Re from a point has no fit's error
    assert resolved_rates([]) is None

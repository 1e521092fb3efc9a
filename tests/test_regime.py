"""The flow regime: the sound-wave fit on synthetic waves, the targets, and the command."""

import json

import numpy as np
import pytest
from synthetic import velocity_mode

from mifluid.analysis.viscosity import sound_wave_speed
from mifluid.apps.cli import main
from mifluid.study.regime import outside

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


def test_characterize_names_a_missing_group(scenes, capsys):
    assert main(["characterize", str(scenes / "e3_pressure.yaml"), "--group", "air",
                 "--length", "0.4 m", "--speed", "0.05 m/s"]) == 2
    assert "no group 'air'" in capsys.readouterr().err


@pytest.mark.parametrize("option, value, message", [
    ("--length", "0 m", "--length must be positive"), ("--speed", "-1 m/s", "--speed must be positive"),
    ("--particles", "3", "--particles must be at least 16")])
def test_characterize_names_a_bad_option(scenes, capsys, option, value, message):
    words = {"--length": "0.4 m", "--speed": "0.05 m/s", "--particles": "400", option: value}
    argv = ["characterize", str(scenes / "e3_pressure.yaml"), "--group", "fluid"]
    assert main(argv + [w for pair in words.items() for w in pair]) == 2
    assert message in capsys.readouterr().err

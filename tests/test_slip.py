"""The slip at a wall made like the obstacle: the reading of a plane Couette cell validated on
synthetic profiles with a known slip, the cell as a scene, bad walls refused before anything
runs, and the measurement on E3's fluid (a wall without damping slips more)."""

import json

import numpy as np
import pytest
import xarray as xr

from mifluid.apps.cli import main
from mifluid.scene import load_scene
from mifluid.study import slip

SIDE, CONTACT, SPACING, DENSITY = 0.8, 0.05, 0.04, 31.25
GAP = SIDE / 2 - 0.1 * SIDE / 2 - CONTACT          # the band: a tenth of the side


def couette_result(slip_velocity, rate, pull=0.004, n=4000, frames=40, seed=0):
    """A fake :func:`slip.couette_cell` result: the fluid's vx = u_s + γ̇ s at distance s from
    the wall's surface (both sides of the wall at y = 0), a held band beyond the gap, noise,
    and the wall pulled along x by ``pull`` N."""
    rng = np.random.default_rng(seed)
    y = rng.uniform(CONTACT, SIDE - CONTACT, (n, frames))
    s = np.minimum(y, SIDE - y) - CONTACT
    vx = np.where(s <= GAP, slip_velocity + rate * s, slip_velocity + rate * GAP)
    vx += rng.normal(0, 1e-4, vx.shape)
    walls = 20
    y = np.vstack([y, np.zeros((walls, frames))])
    vx = np.vstack([vx, np.zeros((walls, frames))])
    group = np.r_[np.zeros(n, np.int32), np.ones(walls, np.int32)]
    times = np.linspace(0, 120, frames)
    return xr.Dataset({"y": (("trajectory", "time"), y), "vx": (("trajectory", "time"), vx),
                       "group": (("trajectory",), group, {"flag_meanings": "fluid wall"}),
                       "group_force_x": (("groups", "time"),
                                         np.vstack([-np.full(frames, pull), np.full(frames, pull)]))},
                      coords={"time": times})


@pytest.mark.parametrize("slip_velocity, rate", [(0.02, 0.05), (0.0, 0.2), (0.001, 1.0)])
def test_a_known_slip_is_read_back(slip_velocity, rate):
    speed = slip_velocity + rate * GAP
    point = slip.slip_point(couette_result(slip_velocity, rate), SIDE, CONTACT, SPACING, speed,
                            DENSITY)
    assert point["wall_shear_rate_1_s"] == pytest.approx(rate, rel=0.01)
    assert point["slip_velocity_m_s"] == pytest.approx(slip_velocity, abs=2e-4)
    assert point["slip_length_m"] == pytest.approx(slip_velocity / rate, abs=2e-4 / rate)
    assert point["slip_fraction"] == pytest.approx(slip_velocity / speed, abs=2e-4 / speed)
    assert point["slip_profile_r2"] > 0.99
    assert point["wall_stress_n_m"] == pytest.approx(0.004 / (2 * SIDE))
    assert point["wall_nu_m2_s"] == pytest.approx(0.004 / (2 * SIDE) / (DENSITY * rate), rel=0.01)


def test_a_plug_slides_at_the_whole_speed():
    """Masses that do not shear (a solid sliding over the wall) slip at the band's speed."""
    point = slip.slip_point(couette_result(0.03, 0.0), SIDE, CONTACT, SPACING, 0.03, DENSITY)
    assert point["slip_fraction"] == pytest.approx(1.0, abs=0.01)
    assert abs(point["slip_length_m"]) > 10 * SIDE


def test_the_cell_is_a_wall_made_like_the_obstacle():
    scene = load_scene("config/scenes/e3_driven.yaml")
    cell = slip.couette_cell(scene, "fluid", "obstacle", 0.5)
    checked = load_scene(cell)                   # a valid scene
    side = checked["box"]["upper"][0]
    wall = np.array(cell["groups"]["wall"]["place"]["positions"])
    chord = 2 * 0.15 * np.sin(np.pi / 24)        # the ring's: radius 15 cm, 24 masses
    assert side / len(wall) == pytest.approx(chord, rel=0.05) and np.all(wall[:, 1] == 0)
    assert cell["groups"]["wall"]["motion"] == "fixed"
    joined = [entry for entry in cell["interactions"].values()
              if entry["between"] == [["fluid", "wall"]]]
    assert [entry["type"] for entry in joined] == ["visco_elastic_buffer"]
    assert joined[0]["de0"] == scene["interactions"]["obstacle"]["de0"]
    band = cell["forcing"]["band"]
    gap = side / 2 - 0.1 * side / 2 - 0.05
    assert band["velocity"] == pytest.approx(0.5 * gap)
    assert band["region"]["lower"][1] + band["region"]["upper"][1] == pytest.approx(side)
    holes = cell["groups"]["fluid"]["place"]["holes"]
    assert [h["upper"][1] for h in holes] == pytest.approx([0.05, side])


@pytest.mark.parametrize("wall, message", [
    ("fluid", "a slip wall is made like a fixed group; the scene's fixed groups: obstacle"),
    ("air", "the scene's fixed groups: obstacle")])
def test_characterize_refuses_a_bad_wall_before_the_waves(wall, message, capsys, monkeypatch):
    def no_wave(*args, **options):
        raise AssertionError("a wave ran before the wall was checked")
    monkeypatch.setattr("mifluid.study.regime.measure_viscosity", no_wave)
    assert main(["characterize", "config/scenes/e3_driven.yaml", "--group", "fluid",
                 "--length", "0.4 m", "--speed", "0.05 m/s", "--slip", wall]) == 2
    err = capsys.readouterr().err
    assert message in err and "Traceback" not in err


def test_a_wall_needs_a_proximity_threshold_to_the_fluid():
    scene = load_scene("config/scenes/e3_driven.yaml", ["interactions.obstacle=null"])
    with pytest.raises(slip.UsageError, match="no interaction with a proximity threshold"):
        slip.check_wall(scene, "fluid", "obstacle")


def test_characterize_reports_the_slip(capsys, monkeypatch, tmp_path):
    """characterize --slip measures at U / L and states the slip length in L."""
    calls = []

    def fake(scene, group, wall, rate, **options):
        calls.append((group, wall, rate))
        return {"slip_wall": wall, "slip_wall_spacing_m": 0.04, "slip_contact_m": 0.05,
                "wall_shear_rate_1_s": 0.05, "slip_length_m": 0.2, "slip_length_stderr_m": 0.01,
                "slip_fraction": 0.4, "slip_profile_r2": 0.99}
    monkeypatch.setattr("mifluid.study.regime.measure_slip", fake)
    assert main(["characterize", "config/scenes/e3_driven.yaml", "--group", "fluid",
                 "--length", "0.4 m", "--speed", "0.05 m/s", "--particles", "200",
                 "--shear-duration", "2 s", "--slip", "obstacle", "-o", str(tmp_path / "r")]) == 0
    assert calls == [("fluid", "obstacle", pytest.approx(0.125))]
    assert json.loads((tmp_path / "r.json").read_text())["slip_length_l"] == pytest.approx(0.5)
    assert "slip length 0.2 ± 0.01 m (0.5 L), sliding at 40%" in capsys.readouterr().out


def test_a_wall_without_damping_lets_e3s_fluid_slide():
    """E3's fluid sheared at 1 /s past a wall made like E3_driven's cylinder: with the
    obstacle's damping (z = 1 N·s/m) the fluid slides at a fraction of the speed; with almost
    none (z = 0.01) it slides several times faster (measured: 0.16 against 0.65 of U)."""
    points = {}
    for z in (1.0, 0.01):
        scene = load_scene("config/scenes/e3_driven.yaml",
                           ["time_step=1/500 s", f"interactions.obstacle.z={z}"])
        points[z] = slip.measure_slip(scene, "fluid", "obstacle", 1.0, duration=60.0, threads=1)
    damped, free = points[1.0], points[0.01]
    assert damped["slip_profile_r2"] > 0.95 and free["slip_profile_r2"] > 0.95
    assert 0 < damped["slip_fraction"] < 0.5
    assert free["slip_fraction"] > 2 * damped["slip_fraction"]
    assert free["slip_length_m"] > damped["slip_length_m"] + 3 * (
        free["slip_length_stderr_m"] + damped["slip_length_stderr_m"])


def test_a_random_fluid_keeps_its_density_beside_the_wall():
    scene = load_scene("config/scenes/e3_driven.yaml", [
        "groups.fluid.place={type: random, lower: [0, 0], upper: [3.2, 1.6], count: 3200}"])
    place = slip.couette_cell(scene, "fluid", "obstacle", 0.5)["groups"]["fluid"]["place"]
    area = np.prod(np.subtract(place["upper"], place["lower"]))
    assert place["lower"][1] == pytest.approx(0.05)
    assert place["count"] / area == pytest.approx(3200 / (3.2 * 1.6), rel=0.01)

"""The phyxel surface: its modes against the impulse response, stability, zones of influence,
the refinement of stored results and the images."""


import numpy as np
import pytest

from mifluid.engine.simulation import Simulation
from mifluid.io.conventions import TIME_UNITS
from mifluid.jit import numba
from mifluid.refine.phyxels import (
    PRESETS,
    comet_tail,
    impulse_modes,
    modes,
    refine,
    resting_zone,
    surface_for,
)
from mifluid.refine.render import image, record_scale


@pytest.mark.parametrize("preset", ["rain", "smoke"])
def test_the_impulse_response_has_the_computed_modes(preset):
    for row in impulse_modes(preset):
        assert row["frequency_measured"] == pytest.approx(row["frequency_computed"], rel=1e-6,
                                                          abs=1e-6)
        assert row["decay_measured"] == pytest.approx(row["decay_computed"], rel=1e-6)
    zeta = modes(PRESETS[preset], 240, 240)["zeta"]
    assert np.all(zeta < 1) if preset == "rain" else np.all(zeta >= 1)


def test_slow_modes_match_the_continuous_oscillator():
    """Where ω0 T is small the scheme's mode is the damped oscillator's: ω0 √(1 − ζ²), ζ ω0."""
    p = PRESETS["liquid"]
    computed = modes(p, 240, 240)
    slow = computed["omega0"] * p.step < 0.05
    assert slow.sum() > 10
    omega0, zeta = computed["omega0"][slow], computed["zeta"][slow]
    assert np.allclose(computed["frequency"][slow], omega0 * np.sqrt(1 - zeta ** 2), rtol=1e-3)
    assert np.allclose(computed["decay"][slow], zeta * omega0, rtol=0.05)


def test_every_preset_is_stable_and_a_stiff_surface_is_refused():
    for preset in PRESETS:
        surface_for([0, 0], [1, 1], resolution=20, preset=preset)
    with pytest.raises(ValueError, match="K' \\+ 2 Z'"):
        surface_for([0, 0], [1, 1], resolution=20, preset="rain", step=0.05)
    with pytest.raises(ValueError, match="unknown surface preset"):
        surface_for([0, 0], [1, 1], preset="fog")


def test_a_resting_particle_makes_a_growing_disc_and_a_moving_one_a_tail():
    """The zone of influence (paper §4.3) of a particle at rest expands to a steady disc; a
    moving particle drags a comet's tail that is longer the faster it goes."""
    (times, areas, peaks), surface = resting_zone("smoke")
    assert areas[5] < areas[20] < areas[-1] and areas[-1] == pytest.approx(areas[-20], rel=0.02)
    assert areas[-1] > 1.5 * np.pi * surface.parameters.footprint ** 2   # beyond the footprint
    lengths = [comet_tail("smoke", speed) for speed in (0.2, 0.5, 1.0)]
    assert lengths[0] < lengths[1] < lengths[2]


def test_surface_steps_do_not_depend_on_the_thread_count():
    results = []
    for threads in (1, 2):
        numba.set_num_threads(threads)
        surface = surface_for([0, 0], [1, 1], resolution=64, preset="rain")
        rng = np.random.default_rng(3)
        for _ in range(30):
            surface.advance(rng.random((20, 2)))
        results.append(surface.u.copy())
    numba.set_num_threads(numba.config.NUMBA_NUM_THREADS)
    assert np.array_equal(results[0], results[1])


BLOB = {"dimension": 2, "time_step": 1 / 1050, "duration": 0.3, "output_interval": 0.02,
        "box": {"lower": [0, 0], "upper": [1, 1]},
        "groups": {"smoke": {"mass": 0.05, "velocity": [0.3, 0.0], "place": {
            "type": "lattice", "lower": [0.1, 0.1], "upper": [0.4, 0.4], "spacing": 0.03}}},
        "interactions": {"viscous": {"type": "viscous", "between": [["smoke", "smoke"]],
                                     "z": 5.0, "dv0": 0.035}}}


def test_refining_a_stored_result():
    ds = Simulation.from_dict(BLOB).run(progress=False)
    presence = refine(ds, preset="smoke", resolution=60, rate=100.0)
    assert presence.presence.dims == ("time", "y", "x")
    assert presence.presence.attrs["units"] == "m" and presence.attrs["Conventions"] == "CF-1.11"
    assert presence.x.attrs["units"] == "m" and presence.time.attrs["units"] == TIME_UNITS
    interval = float(np.median(np.diff(ds.time.values)))          # frames about as often
    assert presence.time.values[0] == 0 and abs(presence.time.values[-1] - 0.3) <= 0.01 + 1e-9
    assert np.median(np.diff(presence.time.values)) == pytest.approx(interval, abs=0.005)
    last = presence.presence.values[-1]
    assert last.max() > 0.3 * PRESETS["smoke"].d_b and np.all(np.isfinite(last))
    # deformed where the particles are, at rest where there are none
    xs, ys = ds.x.values[:, -1], ds.y.values[:, -1]
    inside = (presence.x.values[None, :] > xs.min()) & (presence.x.values[None, :] < xs.max()) & \
        (presence.y.values[:, None] > ys.min()) & (presence.y.values[:, None] < ys.max())
    far = (presence.y.values[:, None] > ys.max() + 0.2) | (presence.y.values[:, None] < ys.min() - 0.2)
    far = np.broadcast_to(far, last.shape)
    assert last[inside].mean() > 10 * np.abs(last[far]).max(initial=0) if far.any() else True
    picture = image(last, record_scale(presence.presence.values), oversample=2)
    assert picture.shape == (2 * last.shape[0], 2 * last.shape[1], 3)
    light = picture[::-1, :, 0][::2, ::2]                 # back to (y, x) at the phyxels
    assert picture.dtype == np.uint8 and light[inside].mean() > 100 and light[far].max() < 10


def test_particles_are_interpolated_the_short_way_across_a_periodic_edge():
    from mifluid.geometry import Box
    from mifluid.refine.phyxels import interpolated
    xy = np.array([[[0.95, 0.5], [0.05, 0.5]]])            # one mass, two frames, crossing x = 1
    box = Box(np.array([0.0, 0.0]), np.array([1.0, 1.0]), np.array([True, False]))
    here = interpolated(xy, np.array([0.0, 1.0]), 0.5, box)
    assert here[0] == pytest.approx([0.0, 0.5]) or here[0] == pytest.approx([1.0, 0.5])


def test_the_numpy_baseline_of_the_benchmark_computes_the_same_surface():
    from mifluid.study.bench import numpy_surface_step
    a = surface_for([0, 0], [1, 1], resolution=40, preset="rain")
    b = surface_for([0, 0], [1, 1], resolution=40, preset="rain")
    points = np.random.default_rng(1).random((30, 2))
    for _ in range(25):
        a.advance(points)
        numpy_surface_step(b, points)
    assert np.allclose(a.u, b.u, rtol=1e-9, atol=1e-15) and np.abs(a.u).max() > 1e-5


def test_refining_alongside_the_simulation_equals_refining_its_stored_steps():
    """Alongside: particles interpolated between the simulation's own steps; stored: between
    output frames. With a frame every step the two are the same surface."""
    from mifluid.refine.phyxels import refine_alongside
    scene = dict(BLOB, duration=0.1, output_interval=1 / 1050)
    stored = refine(Simulation.from_dict(scene).run(progress=False), preset="rain",
                    resolution=40, output_interval=0.01)
    surface = surface_for([0, 0], [1, 1], resolution=40, preset="rain")
    times, frames = refine_alongside(Simulation.from_dict(scene), surface, 0.1)
    assert np.allclose(times, stored.time.values)
    assert np.allclose(frames, stored.presence.values, rtol=1e-5, atol=1e-9)
    assert frames[-1].max() > 1e-5


def test_refine_and_render_commands(tmp_path, capsys):
    from mifluid import write_netcdf
    from mifluid.apps import cli
    result = tmp_path / "blob.nc"
    dataset = Simulation.from_dict(dict(BLOB, duration=0.2)).run(progress=False)
    dataset.attrs["run_status"] = "complete"
    write_netcdf(dataset, result)
    presence = tmp_path / "blob.presence.nc"
    assert cli.main(["refine", str(result), "-o", str(presence), "--preset", "smoke",
                     "--resolution", "50"]) == 0
    for name in ("frame.png", "movie.mp4", "movie.gif"):
        assert cli.main(["render", str(presence), "-o", str(tmp_path / name)]) == 0
        assert (tmp_path / name).stat().st_size > 1000
    capsys.readouterr()
    assert cli.main(["render", str(presence), "-o", str(tmp_path / "frame.jpg")]) == 2
    assert cli.main(["refine", str(result), "-o", str(tmp_path / "x.nc"), "--preset", "fog"]) == 2
    errors = capsys.readouterr().err
    assert "write .png" in errors and "unknown surface preset 'fog'" in errors
    assert "Traceback" not in errors and not (tmp_path / "x.nc").exists()


def _carried(x0, y, frames, speed=0.1):
    """Tracks (mass, frame, 2) of masses carried along x at ``speed`` per frame across the
    periodic unit box."""
    t = np.arange(frames)
    x = (np.asarray(x0)[:, None] + speed * t[None, :]) % 1.0
    return np.stack([x, np.broadcast_to(np.asarray(y)[:, None], x.shape)], axis=-1)


def test_a_smoke_wire_marks_a_mass_from_the_wire_until_it_wraps():
    from mifluid.geometry import Box
    from mifluid.refine.phyxels import smoke_wire
    box = Box(np.array([0.0, 0.0]), np.array([1.0, 1.0]), np.array([True, False]))
    xy = _carried([0.05, 0.05], [0.3, 0.8], 20)           # the second passes above the wire
    smoke = smoke_wire(xy, box, 0.5, (0.2, 0.6))
    marked = np.flatnonzero(np.isfinite(smoke[0, :, 0]))
    assert marked.tolist() == [5, 6, 7, 8, 9, 15, 16, 17, 18, 19]     # crossed at 0.5, wrapped
    assert np.array_equal(smoke[0, marked], xy[0, marked])
    assert np.all(np.isnan(smoke[1]))


def test_a_smoke_wire_makes_a_continuous_streak():
    """In a uniform flow, once every mass has been carried round, the smoke is exactly the
    strip from the wire to the box's end within the wire's span: no gaps, nothing upstream."""
    from mifluid.geometry import Box
    from mifluid.refine.phyxels import smoke_wire
    box = Box(np.array([0.0, 0.0]), np.array([1.0, 1.0]), np.array([True, True]))
    x0, y0 = np.meshgrid(np.linspace(0, 1, 40, endpoint=False) + 0.0123,
                         np.linspace(0, 1, 40, endpoint=False))
    xy = _carried(x0.ravel(), y0.ravel(), 25, speed=0.07)
    smoke = smoke_wire(xy, box, 0.3, (0.25, 0.55))
    for frame in (16, 24):
        x, y = xy[:, frame, 0], xy[:, frame, 1]
        expected = (x > 0.3) & (y >= 0.25) & (y <= 0.55)
        assert np.array_equal(np.isfinite(smoke[:, frame, 0]), expected)


def test_refining_with_a_smoke_wire_renders_only_what_crossed_it(tmp_path, capsys):
    """The blob (x 0.1-0.4 m) moves 9 cm across a wire at x = 0.35 m: the surface is pressed
    downstream of the wire, not where the rest of the blob still is (beyond the surface's own
    spread through its neighbour links, 5 phyxels); a wire outside the box is named."""
    from mifluid.apps import cli
    ds = Simulation.from_dict(BLOB).run(progress=False)
    presence = refine(ds, preset="smoke", resolution=60, rate=100.0, wire=(0.35, (0.0, 1.0)))
    last = presence.presence.values[-1]
    x = np.broadcast_to(presence.x.values[None, :], last.shape)
    band = (presence.y.values[:, None] > 0.15) & (presence.y.values[:, None] < 0.35)
    upstream, downstream = band & (x > 0.12) & (x < 0.27), band & (x > 0.38) & (x < 0.45)
    assert last[downstream].mean() > 0.3 * PRESETS["smoke"].d_b
    assert np.abs(last[upstream]).max() < 0.05 * last[downstream].mean()
    assert presence.attrs["smoke_wire_x"] == 0.35
    result = tmp_path / "blob.nc"
    from mifluid import write_netcdf
    dataset = ds.copy()
    dataset.attrs["run_status"] = "complete"
    write_netcdf(dataset, result)
    assert cli.main(["refine", str(result), "-o", str(tmp_path / "w.nc"), "--smoke-wire",
                     "2 m", "0 m", "1 m"]) == 2
    err = capsys.readouterr().err
    assert "the smoke wire x = 2 m" in err and "must lie in the box (0 to 1 m)" in err
    assert not (tmp_path / "w.nc").exists()

"""The phyxel surface: its modes against the impulse response, stability, zones of influence,
the refinement of stored results and the images."""

from dataclasses import replace

import numba
import numpy as np
import pytest

from mifluid.phyxels import (PRESETS, mode_shape, modes, refine, surface_for, tail_length,
                             zone_of_influence)
from mifluid.render import image, record_scale
from mifluid.simulation import Simulation

MODES = [(0, 0), (1, 0), (3, 2), (7, 5)]


def impulse_response(preset, nx=8, ny=6, steps=200):
    """Kick one phyxel (u(0) = 1 mm, at rest) of a free surface; the record (steps, ny, nx)."""
    surface = surface_for([0, 0], [nx * 0.01, ny * 0.01], resolution=max(nx, ny), preset=preset)
    assert surface.shape == (ny, nx)
    surface.u[2, 3] = surface.s[2, 3] = 1e-3          # moved in the last step: an impulse
    record = [surface.u.copy()]
    empty = np.zeros((0, 2))
    for _ in range(steps):
        surface.advance(empty)
        record.append(surface.u.copy())
    return surface, np.array(record)


def fitted_root(series):
    """The root μ of the two-term recurrence a(n+1) = c1 a(n) + c2 a(n−1) fitted to a series."""
    design = np.c_[series[1:-1], series[:-2]]
    (c1, c2), *_ = np.linalg.lstsq(design, series[2:], rcond=None)
    roots = np.roots([1.0, -c1, -c2])
    root = roots[np.argmax(np.abs(roots))]
    return root if root.imag >= 0 else np.conj(root)


@pytest.mark.parametrize("preset", ["rain", "smoke"])
def test_the_impulse_response_has_the_computed_modes(preset):
    surface, record = impulse_response(preset)
    ny, nx = surface.shape
    computed = modes(surface.parameters, nx, ny)
    T = surface.parameters.step
    for p, q in MODES:
        shape = mode_shape(nx, ny, p, q)
        amplitude = np.tensordot(record, shape, axes=([1, 2], [0, 1])) / np.sum(shape ** 2)
        root = fitted_root(amplitude[:60])
        assert np.angle(root) / T == pytest.approx(computed["frequency"][q, p], rel=1e-6, abs=1e-6)
        assert -np.log(abs(root)) / T == pytest.approx(computed["decay"][q, p], rel=1e-6)
    zeta = computed["zeta"]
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
    surface = surface_for([0, 0], [1, 1], resolution=100, preset="smoke")
    epsilon = 0.02 * surface.parameters.d_b
    areas, peaks = [], []
    for _ in range(200):
        surface.advance(np.array([[0.5, 0.5]]))
        area, peak = zone_of_influence(surface.u, surface.spacing, epsilon)
        areas.append(area)
        peaks.append(peak)
    assert areas[5] < areas[20] < areas[-1] and areas[-1] == pytest.approx(areas[-20], rel=0.02)
    footprint_area = np.pi * surface.parameters.footprint ** 2
    assert areas[-1] > 1.5 * footprint_area                    # spread beyond the footprint
    lengths = []
    for speed in (0.2, 0.5, 1.0):
        surface = surface_for([0, 0], [2, 1], resolution=200, preset="smoke")
        position = np.array([0.2, 0.5])
        for _ in range(120):
            position = position + [speed * surface.parameters.step, 0]
            surface.advance(position[None])
        lengths.append(tail_length(surface.u, surface, position, [1, 0], epsilon))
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
    assert presence.x.attrs["units"] == "m" and presence.time.attrs["units"] == "s"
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
    from mifluid.phyxels import interpolated
    xy = np.array([[[0.95, 0.5], [0.05, 0.5]]])            # one mass, two frames, crossing x = 1
    here = interpolated(xy, np.array([0.0, 1.0]), 0.5, np.array([1.0, 0.0]), np.array([0.0, 0.0]))
    assert here[0] == pytest.approx([0.0, 0.5]) or here[0] == pytest.approx([1.0, 0.5])

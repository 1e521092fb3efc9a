"""Vortex detection validated on synthetic flows with a known answer, before any simulation.

A Lamb-Oseen vortex u_θ = Γ/(2πr) (1 − exp(−r²/r_c²)) in a uniform stream, sampled
on a grid and as scattered particles, must give its centre, radius and
circulation; flows without a vortex must give none.
"""

import pathlib

import numpy as np
import pytest
import synthetic

from mifluid.analysis.fields import velocity_field
from mifluid.analysis.vortices import field_cores, find_cores, q_criterion

GAMMA, RC, CENTRE, STREAM = 0.5, 0.08, (0.43, 0.56), (0.1, -0.05)
R_MAX = 1.1209 * RC          # radius of maximum tangential velocity of a Lamb-Oseen vortex


def lamb_oseen(x, y):
    u, v = synthetic.lamb_oseen(x, y, CENTRE[0], CENTRE[1], GAMMA, RC)
    return STREAM[0] + u, STREAM[1] + v


def particles_dataset(n, velocity, seed=0, frames=1):
    """n particles scattered anew in each frame of the unit box."""
    return synthetic.scattered(lambda x, y, t: velocity(x, y), n, frames,
                               np.arange(frames) * 0.1, seed=seed)


def grid(n=100):
    x = (np.arange(n) + 0.5) / n
    return x, x.copy()


def check_lamb_oseen(cores, tolerance):
    assert len(cores) == 1
    core = cores[0]
    assert core.sign == 1 and core.peak_gamma1 > 0.9
    assert np.hypot(core.x - CENTRE[0], core.y - CENTRE[1]) < tolerance * RC
    assert core.radius == pytest.approx(R_MAX, rel=tolerance)
    # circle of 2 R_MAX holds 1 − exp(−(2 · 1.1209)²) = 99.3 % of the circulation
    assert core.circulation == pytest.approx(GAMMA * (1 - np.exp(-(2 * R_MAX / RC) ** 2)),
                                             rel=tolerance)


def test_lamb_oseen_on_a_grid():
    x, y = grid()
    u, v = lamb_oseen(*np.meshgrid(x, y))
    check_lamb_oseen(find_cores(u, v, x, y), tolerance=0.05)


def test_lamb_oseen_from_scattered_particles():
    ds = particles_dataset(4000, lamb_oseen, seed=3)
    field = velocity_field(ds)
    frame = field.isel(time=0)
    check_lamb_oseen(field_cores(field, 0), tolerance=0.05)
    X, Y = np.meshgrid(field.x.values, field.y.values)
    r = np.hypot(X - CENTRE[0], Y - CENTRE[1])
    omega = frame.vorticity.values
    # mean vorticity within r_c/2: Γ/(π r_c²) (1 − e^(−1/4)) / (1/4), lowered a little by smoothing
    expected = GAMMA / (np.pi * RC ** 2) * (1 - np.exp(-0.25)) / 0.25
    assert omega[r < RC / 2].mean() == pytest.approx(expected, rel=0.1)
    # Stokes: the area integral of ω equals the circulation around the same disc
    cell = float(field.x[1] - field.x[0]) * float(field.y[1] - field.y[0])
    assert np.nansum(omega[r < 2 * R_MAX]) * cell == pytest.approx(
        GAMMA * (1 - np.exp(-(2 * R_MAX / RC) ** 2)), rel=0.02)


def test_q_criterion_is_positive_in_the_core_only():
    x, y = grid()
    X, Y = np.meshgrid(x, y)
    q = q_criterion(*lamb_oseen(X, Y), x[1] - x[0], y[1] - y[0])
    r = np.hypot(X - CENTRE[0], Y - CENTRE[1])
    assert np.all(q[r < 0.5 * RC] > 0) and np.all(q[(r > 2 * RC) & (r < 0.3)] < 0)


CONTROLS = {
    "uniform flow": lambda x, y: (np.full_like(x, 0.3), np.full_like(x, -0.1)),
    "solid-body translation": lambda x, y: (np.full_like(x, -0.2), np.full_like(x, 0.2)),
    "uniform flow with noise": lambda x, y: (
        0.3 + np.random.default_rng(5).normal(0, 0.05, x.shape),
        np.random.default_rng(6).normal(0, 0.05, x.shape)),
}


@pytest.mark.parametrize("name", CONTROLS)
def test_controls_give_no_core(name):
    ds = particles_dataset(4000, CONTROLS[name], seed=1, frames=5)
    field = velocity_field(ds)
    found = [field_cores(field, t) for t in range(field.sizes["time"])]
    assert sum(len(c) for c in found) == 0


SHEAR_DU, SHEAR_THICKNESS = 0.2, 0.1       # m/s, m: a tanh layer with δω = 0.1 m at y = 1/2


def shear_flow(kind, noise, seed):
    """Velocity fields without any vortex: a tanh mixing layer with a 2 % seed (periodic in x),
    a Poiseuille and a Couette channel between walls at y = 0.1 and 0.9 m; ``noise``: the
    velocity noise per particle, as a fraction of the velocity difference."""
    rng = np.random.default_rng(seed + 100)
    scale = SHEAR_DU

    def velocity(x, y, t):
        if kind == "tanh layer":
            u = 0.5 * SHEAR_DU * np.tanh(2 * (y - 0.5) / SHEAR_THICKNESS)
            v = 0.02 * SHEAR_DU * np.sin(2 * np.pi * x) * np.exp(-((y - 0.5) / SHEAR_THICKNESS) ** 2)
        elif kind == "Poiseuille channel":
            u, v = SHEAR_DU * (1 - ((y - 0.5) / 0.4) ** 2), np.zeros_like(x)
        else:                                            # Couette: the walls move at ±ΔU/2
            u, v = SHEAR_DU * (y - 0.5) / 0.8, np.zeros_like(x)
        return (u + noise * scale * rng.standard_normal(x.shape),
                v + noise * scale * rng.standard_normal(x.shape))

    lower = (0.0, 0.0) if kind == "tanh layer" else (0.0, 0.1)
    upper = (1.0, 1.0) if kind == "tanh layer" else (1.0, 0.9)
    return synthetic.scattered(velocity, 4000, 8, np.arange(8) * 0.1, lower=lower, upper=upper,
                               periodic=(True, False), seed=seed)


@pytest.mark.parametrize("kind", ["tanh layer", "Poiseuille channel", "Couette channel"])
@pytest.mark.parametrize("noise", [0.0, 0.005])
@pytest.mark.parametrize("seed", [0, 1, 2])
def test_shear_without_a_vortex_gives_no_core(kind, noise, seed):
    """Plain shear has |Γ2| ≈ 0.626 on the window, just under 2/π: sampling noise makes Γ2
    regions of it, which the rotation-dominance test must reject (8 frames each)."""
    field = velocity_field(shear_flow(kind, noise, seed))
    assert sum(len(field_cores(field, t)) for t in range(field.sizes["time"])) == 0


def test_rotation_dominance_separates_a_vortex_from_shear():
    """A Lamb-Oseen core's rotation dominates its strain far above the threshold; plain shear
    stays at 1 (exact on a grid)."""
    from mifluid.analysis.vortices import ROTATION_DOMINANCE, rotation_and_strain
    core = find_cores(*lamb_oseen(*np.meshgrid(*grid(200))), *grid(200))[0]
    assert core.rotation_dominance > 4 * ROTATION_DOMINANCE
    x, y = np.meshgrid(*grid(50))
    rotation, strain = rotation_and_strain(np.tanh(5 * (y - 0.5)), np.zeros_like(x), 0.02, 0.02)
    assert np.allclose(rotation, strain)


def test_fields_of_an_engine_result_in_a_periodic_box():
    from mifluid import Simulation
    example = pathlib.Path(__file__).resolve().parents[1] / "config" / "scenes" / "example.yaml"
    sim = Simulation.from_yaml(example,
                               ["duration=20/1050 s", "output_interval=10/1050 s"])
    field = velocity_field(sim.run(progress=False))
    assert field.u.dims == ("time", "y", "x") and field.vorticity.attrs["units"] == "s-1"
    assert bool(field.u.notnull().all())           # periodic: no empty nodes at the edges
    first = field.isel(time=0)
    # upper half moves at +0.2 m/s, lower at −0.2 m/s: ω = −du/dy < 0 at y = 0.5 and > 0 at y = 0
    middle = first.vorticity.sel(y=0.5, method="nearest").mean()
    edge = first.vorticity.isel(y=0).mean()
    assert middle < -1.0 and edge > 1.0
    assert float(first.u.sel(y=0.75, method="nearest").mean()) == pytest.approx(0.2, rel=0.05)


def test_tracking_and_winding_of_particles_around_an_advected_vortex():
    from mifluid.analysis.vortices import track_cores, winding_turns
    # particles turning around a centre that drifts at STREAM; solid-body core, ω = 4π rad/s
    frames, dt, omega = 30, 0.025, 4 * np.pi
    t = np.arange(frames) * dt
    cx, cy = CENTRE[0] + STREAM[0] * t, CENTRE[1] + STREAM[1] * t
    rng = np.random.default_rng(2)
    r, phase = rng.uniform(0.005, 0.05, 200), rng.uniform(0, 2 * np.pi, 200)
    x = cx + r[:, None] * np.cos(phase[:, None] + omega * t)
    y = cy + r[:, None] * np.sin(phase[:, None] + omega * t)
    turns = winding_turns(x, y, cx, cy)
    assert turns == pytest.approx(np.full(200, omega * t[-1] / (2 * np.pi)), rel=1e-9)
    # a uniform translation past the same centre does not turn
    assert np.abs(winding_turns(x[:, :1] + STREAM[0] * 3 * t, y[:, :1] + 0 * t, cx, cy)).max() < 0.5

    # cores detected frame by frame on the advected Lamb-Oseen field form one track
    xg, yg = grid()
    X, Y = np.meshgrid(xg, yg)
    per_frame = []
    for k in range(5):
        shift = np.array(STREAM) * k * 0.2
        u, v = lamb_oseen(X - shift[0], Y - shift[1])
        per_frame.append(find_cores(u, v, xg, yg))
    tracks = track_cores(per_frame)
    assert len(tracks) == 1 and len(tracks[0]) == 5
    assert tracks[0][-1][1].x - tracks[0][0][1].x == pytest.approx(STREAM[0] * 0.8, abs=0.01)


def test_a_core_across_a_periodic_edge_is_one_core():
    """A vortex centred 2 cm from the edge of a box periodic in x: one core, centre wrapped."""
    centre = (0.02, 0.5)

    def wrapped(x, y, t=None):
        dx = x - centre[0] - np.rint(x - centre[0])     # nearest image in the unit period
        return synthetic.lamb_oseen(dx, y, 0.0, centre[1], GAMMA, RC)

    x, y = grid()
    u, v = wrapped(*np.meshgrid(x, y))
    for periodic, expected in (((True, False), 1), ((False, False), 2)):
        cores = find_cores(u, v, x, y, periodic=periodic)
        assert len(cores) == expected              # cut in two halves when the edge is open
    (core,) = find_cores(u, v, x, y, periodic=(True, False))
    assert abs(core.x - centre[0] - np.rint(core.x - centre[0])) < 0.05 * RC
    assert core.circulation == pytest.approx(GAMMA * (1 - np.exp(-(2 * R_MAX / RC) ** 2)), rel=0.05)
    ds = synthetic.scattered(wrapped, 4000, 1, [0.0], periodic=(True, False))
    (core,) = field_cores(velocity_field(ds), 0)
    assert abs(core.x - centre[0] - np.rint(core.x - centre[0])) < 0.05 * RC


def test_the_smoothing_length_comes_from_the_area_the_particles_occupy():
    """Empty parts of the box (beyond walls, holes) do not widen the kernel; a uniform fill
    gives exactly 1.3 sqrt(box area / N)."""
    from mifluid.analysis.fields import SMOOTHING_PER_SPACING, default_smoothing
    rng = np.random.default_rng(3)
    full = rng.random((4000, 2))
    assert default_smoothing(full, (0, 0), (1, 1)) == SMOOTHING_PER_SPACING * np.sqrt(1 / 4000)
    half = full * [1.0, 0.5]                          # the same count in the lower half
    assert default_smoothing(half, (0, 0), (1, 1)) == pytest.approx(
        SMOOTHING_PER_SPACING * np.sqrt(0.5 / 4000), rel=0.05)


def test_the_vorticity_noise_constant_is_the_kernels_central_difference():
    """c² = (∫K_x² + ∫K_y²) / (∫W)² at h = 1, K_x the central difference of W over h/2."""
    from mifluid.analysis.fields import VORTICITY_NOISE_CONSTANT
    g = np.linspace(-3.0, 3.0, 1201)
    x, y = np.meshgrid(g, g)
    area = (g[1] - g[0]) ** 2

    def kernel(x, y):
        q = np.hypot(x, y)
        return np.where(q < 2.0, (1.0 - 0.5 * q) ** 4 * (1.0 + 2.0 * q), 0.0)

    step = 0.5
    difference = (kernel(x + step, y) - kernel(x - step, y)) / (2 * step)
    constant = np.sqrt(2 * np.sum(difference ** 2) * area) / (np.sum(kernel(x, y)) * area)
    assert constant == pytest.approx(VORTICITY_NOISE_CONSTANT, abs=5e-4)


@pytest.mark.parametrize("widening", [1.0, 2.0])
def test_thermal_noise_gives_the_vorticity_noise_the_formula_says(widening):
    """Velocities scattered by σ about rest, at random places: the gridded vorticity's
    standard deviation is c σ / (√n h²) within 5 % (the formula leaves out the scatter of the
    Shepard sum's denominator, 1-2 % here), at the default smoothing and twice it."""
    from mifluid.analysis.fields import default_smoothing, thermal_vorticity_noise
    rng = np.random.default_rng(0)
    n, frames, side, sigma = 20_000, 3, 2.0, 0.1
    x, y = rng.random((n, frames)) * side, rng.random((n, frames)) * side
    ds = synthetic.trajectory_dataset(x, y, rng.normal(0, sigma, (n, frames)),
                                      rng.normal(0, sigma, (n, frames)), np.arange(frames),
                                      upper=(side, side), periodic=(True, True))
    h = widening * default_smoothing(np.stack([x[:, 0], y[:, 0]], 1), (0, 0), (side, side))
    measured = float(velocity_field(ds, smoothing=h).vorticity.std())
    assert measured == pytest.approx(thermal_vorticity_noise(sigma ** 2, n / side ** 2, h),
                                     rel=0.05)


def brute_force_average(px, py, values, gx, gy, period, h):
    """The kernel average of :func:`kernel_average` over every particle-node pair, numpy."""
    dx = px[None, None, :] - gx[None, :, None]
    dy = py[None, None, :] - gy[:, None, None]
    for d, p in ((dx, period[0]), (dy, period[1])):
        if p:
            d -= p * np.rint(d / p)
    q = np.sqrt(dx * dx + dy * dy) / h
    weight = np.where(q < 2.0, (1.0 - 0.5 * q) ** 4 * (1.0 + 2.0 * q), 0.0)
    total = weight.sum(axis=-1)
    with np.errstate(invalid="ignore"):
        return np.where(total[..., None] > 0, weight @ values / total[..., None], np.nan)


@pytest.mark.parametrize("period", [(0.0, 0.0), (1.0, 0.0), (1.0, 0.6), (0.25, 0.6)],
                         ids=["open", "periodic_x", "periodic", "kernel_wider_than_box"])
def test_kernel_average_is_the_sum_over_every_particle(period):
    """Against every pair: open axes (particles beyond the grid count within 2h), periodic
    ones (the nearest image; a kernel wider than half the box takes each node once)."""
    from mifluid.analysis.grid_kernels import kernel_average
    rng = np.random.default_rng(3)
    lx, ly = period[0] or 1.0, period[1] or 0.6
    px = rng.uniform(-0.1, lx + 0.1 if period[0] else 0.7, 400)    # none near x = 1 if open
    py = rng.uniform(-0.1, ly + 0.1, 400)
    values = rng.normal(size=(400, 3))
    px[7], values[11, 2] = np.nan, np.inf                 # skipped
    gx = (np.arange(25) + 0.5) * lx / 25
    gy = (np.arange(15) + 0.5) * ly / 15
    h = 0.07
    found = kernel_average(px, py, values, gx, gy, np.array(period), h)
    usable = np.isfinite(px) & np.all(np.isfinite(values), axis=1)
    expected = brute_force_average(px[usable], py[usable], values[usable], gx, gy, period, h)
    assert np.array_equal(np.isnan(found), np.isnan(expected))
    assert np.nanmax(np.abs(found - expected)) < 1e-12
    assert np.isnan(found).any() == (period[0] == 0.0)      # the open grid's empty end


def gamma_by_definition(u, v, dx, dy, window, periodic):
    """Γ1 and Γ2 node by node, as Graftieaux et al. define them: over the window's n offsets M
    of P (x, then y), Γ1 = Σ (X_PM × U_M) / (|X_PM| |U_M|) / n and Γ2 the same with U_M − Ũ_P,
    Ũ_P the window's mean (its offsets, then P); wrapped on a periodic axis, NaN off an open
    one."""
    ny, nx = u.shape
    offsets = [(a, b) for a in range(-window, window + 1) for b in range(-window, window + 1)
               if (a, b) != (0, 0)]

    def value(grid, row, column):
        if not (periodic[1] or 0 <= row < ny) or not (periodic[0] or 0 <= column < nx):
            return np.nan
        return grid[row % ny, column % nx]

    g1, g2 = np.empty((ny, nx)), np.empty((ny, nx))
    for j in range(ny):
        for i in range(nx):
            window_u = [value(u, j + b, i + a) for a, b in offsets]
            window_v = [value(v, j + b, i + a) for a, b in offsets]
            mean_u, mean_v = 0.0, 0.0
            for us, vs in zip(window_u, window_v):
                mean_u, mean_v = mean_u + us, mean_v + vs
            count = len(offsets) + 1
            mean_u, mean_v = (mean_u + u[j, i]) / count, (mean_v + v[j, i]) / count
            sum1, sum2 = 0.0, 0.0
            for (a, b), us, vs in zip(offsets, window_u, window_v):
                px, py = a * dx, b * dy
                distance = np.sqrt(px * px + py * py)
                with np.errstate(invalid="ignore", divide="ignore"):
                    sum1 += (px * vs - py * us) / (distance * np.sqrt(us * us + vs * vs))
                    ru, rv = us - mean_u, vs - mean_v
                    sum2 += (px * rv - py * ru) / (distance * np.sqrt(ru * ru + rv * rv))
            g1[j, i], g2[j, i] = sum1 / len(offsets), sum2 / len(offsets)
    return g1, g2


@pytest.mark.parametrize("periodic", [(False, False), (True, False), (False, True), (True, True)])
@pytest.mark.parametrize("shape, window", [((9, 12), 2), ((4, 3), 2), ((6, 7), 1)],
                         ids=["grid", "window_wider_than_grid", "window_1"])
def test_gamma_functions_are_their_definition_bit_for_bit(periodic, shape, window):
    """The vectorised Γ kernel gives the definition's numbers exactly (the same operations in
    the same order at every node), missing data, still nodes and periodic edges included."""
    from mifluid.analysis.grid_kernels import gamma_kernel
    rng = np.random.default_rng(5)
    u, v = rng.normal(size=shape), rng.normal(size=shape)
    u[rng.random(shape) < 0.1] = np.nan
    u[0, 0] = v[0, 0] = 0.0                            # a still node: 0 / 0 where it is M
    found = gamma_kernel(u, v, 0.04, 0.05, window, *periodic)
    expected = gamma_by_definition(u, v, 0.04, 0.05, window, periodic)
    for got, wanted in zip(found, expected):
        assert np.array_equal(got, wanted, equal_nan=True)
        assert np.array_equal(np.nan_to_num(got).view(np.uint64),
                              np.nan_to_num(wanted).view(np.uint64))

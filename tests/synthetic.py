"""Synthetic results in the engine's NetCDF layout, for validating the criteria."""

import numpy as np
import xarray as xr


def trajectory_dataset(x, y, vx, vy, times, lower=(0.0, 0.0), upper=(1.0, 1.0),
                       periodic=(False, False), group=None, names=("fluid",), motion=None,
                       mass=0.05, energies=None, group_force=None, scene=None):
    """A 2D trajectory Dataset like :func:`mifluid.io.trajectory.to_dataset` makes.

    ``x, y, vx, vy``: (particles, frames); ``group``: group index per particle
    (default 0); ``motion``: 0 free / 1 fixed / 2 driven per particle;
    ``energies``: dict of kinetic_energy, potential_energy, work_in series;
    ``group_force``: (frames, groups, 2) N.
    """
    n, frames = np.shape(x)
    group = np.zeros(n, np.int32) if group is None else np.asarray(group, np.int32)
    motion = np.zeros(n, np.int32) if motion is None else np.asarray(motion, np.int32)
    dims = ("trajectory", "time")
    data = {"x": (dims, np.asarray(x, float), {"units": "m"}),
            "y": (dims, np.asarray(y, float), {"units": "m"}),
            "vx": (dims, np.asarray(vx, float), {"units": "m s-1"}),
            "vy": (dims, np.asarray(vy, float), {"units": "m s-1"}),
            "group": (("trajectory",), group, {"flag_meanings": " ".join(names)}),
            "motion": (("trajectory",), motion, {"flag_meanings": "free fixed driven"}),
            "mass": (("trajectory",), np.full(n, mass), {"units": "kg"})}
    if energies is None:
        kinetic = 0.5 * mass * np.nansum(np.asarray(vx) ** 2 + np.asarray(vy) ** 2, axis=0)
        energies = {"kinetic_energy": kinetic, "potential_energy": np.zeros(frames),
                    "work_in": np.zeros(frames)}
    for name, values in energies.items():
        data[name] = (("time",), np.asarray(values, float), {"units": "J"})
    coords = {"time": ("time", np.asarray(times, float), {"units": "s"})}
    if group_force is not None:
        coords["group_name"] = ("groups", np.array(names, dtype=str))
        data["group_force_x"] = (("groups", "time"), group_force[..., 0].T, {"units": "N"})
        data["group_force_y"] = (("groups", "time"), group_force[..., 1].T, {"units": "N"})
    attrs = {"box_lower": list(lower), "box_upper": list(upper),
             "box_periodic": [int(p) for p in periodic], "dimension": 2}
    if scene is not None:
        import yaml
        attrs["scene"] = yaml.safe_dump(scene)
    return xr.Dataset(data, coords=coords, attrs=attrs)


def scattered(velocity, n, frames, times, lower=(0.0, 0.0), upper=(1.0, 1.0), seed=0, **options):
    """Particles drawn uniformly anew in every frame, with velocity(x, y, t) -> (u, v)."""
    rng = np.random.default_rng(seed)
    lower, upper = np.asarray(lower, float), np.asarray(upper, float)
    x = lower[0] + rng.random((n, frames)) * (upper[0] - lower[0])
    y = lower[1] + rng.random((n, frames)) * (upper[1] - lower[1])
    u, v = velocity(x, y, np.asarray(times)[None, :])
    return trajectory_dataset(x, y, u, v, times, lower, upper, **options)


def lamb_oseen(x, y, cx, cy, circulation, core):
    """Velocity of a Lamb-Oseen vortex u_θ = Γ/(2πr) (1 − exp(−r²/r_c²)) centred at (cx, cy)."""
    dx, dy = x - cx, y - cy
    r2 = dx * dx + dy * dy
    with np.errstate(invalid="ignore", divide="ignore"):
        factor = np.where(r2 > 0, circulation / (2 * np.pi * r2) * (1 - np.exp(-r2 / core ** 2)), 0.0)
    return -factor * dy, factor * dx


def velocity_mode(amplitude, along, n=3000, frames=60, dt=0.05, phase=0.4, seed=0):
    """Particles at fixed random positions in the unit periodic box with
    vx = a(t) sin(2π q + phase) plus noise, q the coordinate ``along`` ("x": a sound wave,
    "y": a shear wave)."""
    rng = np.random.default_rng(seed)
    times = np.arange(frames) * dt
    x = np.repeat(rng.random((n, 1)), frames, axis=1)
    y = np.repeat(rng.random((n, 1)), frames, axis=1)
    q = x if along == "x" else y
    vx = amplitude(times)[None, :] * np.sin(2 * np.pi * q + phase) + rng.normal(0, 1e-3, (n, frames))
    return trajectory_dataset(x, y, vx, 0 * vx, times, periodic=(True, True))

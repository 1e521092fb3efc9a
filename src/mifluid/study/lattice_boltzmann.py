"""The incompressible answer of a wake by lattice Boltzmann: the Navier-Stokes reference a
particle wake is judged against (DESIGN §8), validated first on the 2D benchmarks of Schäfer &
Turek (1996).

The solver is lbmpy (of the pystencils project), not a hand-written one: it generates
vectorised C kernels for the CPU from a symbolic method (here D2Q9 with the two-relaxation-time
collision, its magic parameter 3/16, which puts a bounce-back wall half-way for any viscosity),
and has what a wake needs: an interpolated no-slip wall (Bouzidi, Firdaouss & Lallemand 2001)
for a curved body, a velocity inflow, an extrapolation outflow that lets sound waves leave the
box (a fixed-density one reflected them: C_d rang by ± 0.15 at Re 20), periodic sides and force
models for a body force, and the force on a body by momentum exchange. pylbm, the other library
named for it, has no interpolated wall.

Units: the lattice spacing dx = D / cells per diameter, the lattice speed of the largest inflow
velocity ``lattice_speed`` (its Mach number √3 times it), so dt = lattice_speed dx / U and the
lattice viscosity ν dt / dx².
"""

from dataclasses import dataclass, field

import numpy as np

from ..analysis.criteria.wake import reversed_flow_end

# Schäfer & Turek (1996), table 4: the channel, the body, the fluid and the published ranges of
# the reference results (lower and upper bounds).
CHANNEL = dict(length=2.2, height=0.41, diameter=0.1, centre=(0.2, 0.2), viscosity=1e-3)
BENCHMARKS = {
    "2D-1": {"max_inflow": 0.3, "steady": True,
             "ranges": {"drag_coefficient": (5.57, 5.59), "lift_coefficient": (0.0104, 0.0110),
                        "recirculation_length_m": (0.0842, 0.0852)}},
    "2D-2": {"max_inflow": 1.5, "steady": False,
             "ranges": {"strouhal": (0.295, 0.305), "drag_coefficient_max": (3.22, 3.24),
                        "lift_coefficient_max": (0.99, 1.01)}},
}


@dataclass
class ChannelFlow:
    """A Schäfer-Turek run: its ``case``, resolution (cells per diameter), lattice speed, cells,
    steps and wall time (s), and the benchmark's quantities (``results``)."""
    case: str
    cells_per_diameter: int
    lattice_speed: float
    cells: tuple
    steps: int
    seconds: float
    results: dict = field(default_factory=dict)

    def within(self):
        """Each published quantity: (value, its range, whether inside)."""
        return {name: (self.results[name], bounds, bounds[0] <= self.results[name] <= bounds[1])
                for name, bounds in BENCHMARKS[self.case]["ranges"].items()}


def _lbmpy():
    """lbmpy's pieces, with lbmpy 2.0's force on a boundary with link data (the interpolated
    wall's q) mended: it took a 2D link (x, y, dir, q) for a 3D one (x, y, z, dir)."""
    from lbmpy.advanced_streaming import utility

    def collect(self, pdf_arr, index_list):
        axes = [a for a in ("x", "y", "z") if a in index_list.dtype.names]
        return np.array([self.read_pdf(pdf_arr, tuple(link[a] for a in axes), link["dir"])
                         for link in index_list])
    utility.AccessPdfValues.collect_from_index_list = collect
    import lbmpy
    return lbmpy


def cylinder_wall(centre, radius, name="body"):
    """The no-slip wall of a disc of ``centre`` and ``radius`` (lattice units, the domain's
    corner at 0): lbmpy's interpolated bounce-back, each link's wall distance q the fraction of
    the link from the fluid cell's centre to the circle; and the mask of its cells."""
    from lbmpy.boundaries import NoSlipLinearBouzidi
    cx, cy = centre

    def distances(boundary_data, **_):
        links = boundary_data.index_array
        px = links["x"] + boundary_data.offset[0] + 0.5 - cx
        py = links["y"] + boundary_data.offset[1] + 0.5 - cy
        c = boundary_data.link_offsets()[:, :2].astype(float)
        a = np.sum(c * c, axis=1)
        b = 2 * (px * c[:, 0] + py * c[:, 1])
        gap = px * px + py * py - radius * radius
        links["q"] = np.clip((-b - np.sqrt(np.maximum(b * b - 4 * a * gap, 0.0))) / (2 * a),
                             1e-6, 1.0)

    def inside(x, y):
        return (x - cx) ** 2 + (y - cy) ** 2 < radius ** 2
    return NoSlipLinearBouzidi(name, init_wall_distance=distances), inside


def schafer_turek(case, cells_per_diameter=40, lattice_speed=0.025, seconds=8.0):
    """Schäfer & Turek's test ``case`` ("2D-1": Re 20, steady; "2D-2": Re 100, periodic) at
    ``cells_per_diameter`` and the inflow's largest lattice speed ``lattice_speed``, for
    ``seconds`` of physical time (the second half sampled every 0.01 s).

    The channel 2.2 m × 0.41 m, walls no-slip, a parabolic inflow of largest speed U_m (0.3 or
    1.5 m/s; mean Ū = 2 U_m / 3) and an extrapolation outflow, the disc D = 0.1 m at (0.2,
    0.2) m, ν = 10⁻³ m²/s, the flow started from the inflow's profile everywhere. Results:
    C_d = 2 F_x / (ρ Ū² D), C_l = 2 F_y / (ρ Ū² D); for 2D-1 their means and the
    recirculation length L_a (m) on the axis behind the disc, for 2D-2 their largest values and
    St = f D / Ū from the lift's upward zero crossings."""
    import time

    _lbmpy()
    from lbmpy.boundaries import UBB, ExtrapolationOutflow, NoSlip
    from lbmpy.enums import Method
    from lbmpy.lbstep import LatticeBoltzmannStep
    from lbmpy.relaxationrates import (relaxation_rate_from_lattice_viscosity,
                                       relaxation_rate_from_magic_number)
    from pystencils.slicing import slice_from_direction

    spec = BENCHMARKS[case]
    dx = CHANNEL["diameter"] / cells_per_diameter
    nx = int(round(CHANNEL["length"] / dx))
    ny = int(round(CHANNEL["height"] / dx))
    dt = lattice_speed * dx / spec["max_inflow"]
    omega = relaxation_rate_from_lattice_viscosity(CHANNEL["viscosity"] * dt / dx ** 2)
    step = LatticeBoltzmannStep(
        domain_size=(nx, ny), method=Method.TRT, optimization={"openmp": 1},
        relaxation_rates=[omega, relaxation_rate_from_magic_number(omega, 3 / 16)])
    profile = (np.arange(ny) + 0.5) / ny                    # y / H at the cells' centres

    def inflow(boundary_data, **_):
        links = boundary_data.index_array
        y = (links["y"] + boundary_data.offset[1] + 0.5) / ny
        links["vel_0"] = 4 * lattice_speed * y * (1 - y)
        links["vel_1"] = 0.0
    walls = step.boundary_handling
    walls.set_boundary(UBB(inflow, dim=2), slice_from_direction("W", 2))
    walls.set_boundary(ExtrapolationOutflow((1, 0), step.method), slice_from_direction("E", 2))
    for side in ("N", "S"):
        walls.set_boundary(NoSlip("channel"), slice_from_direction(side, 2))
    centre = tuple(c / dx for c in CHANNEL["centre"])
    radius = 0.5 * cells_per_diameter
    body, inside = cylinder_wall(centre, radius)
    walls.set_boundary(body, mask_callback=inside)
    for block in step.data_handling.iterate(ghost_layers=False):
        block[step.velocity_data_name][..., 0] = 4 * lattice_speed * profile * (1 - profile)
    step.set_pdf_fields_from_macroscopic_values()

    mean_speed = 2 / 3 * lattice_speed
    scale = 2 / (mean_speed ** 2 * 2 * radius)              # force (lattice) -> coefficient
    every = max(1, int(round(0.01 / dt)))
    steps = every * int(round(seconds / (every * dt)))
    started = time.perf_counter()
    times, drag, lift = [], [], []
    for done in range(every, steps + 1, every):
        step.run(every)
        force = walls.force_on_boundary(body)
        times.append(done * dt)
        drag.append(force[0] * scale)
        lift.append(force[1] * scale)
    times, drag, lift = map(np.asarray, (times, drag, lift))
    late = times > seconds / 2
    flow = ChannelFlow(case, cells_per_diameter, lattice_speed, (nx, ny), steps,
                       time.perf_counter() - started)
    if spec["steady"]:
        flow.results = {"drag_coefficient": float(drag[late].mean()),
                        "lift_coefficient": float(lift[late].mean()),
                        "recirculation_length_m": dx * _axis_recirculation(
                            np.asarray(step.velocity[:, :])[..., 0], centre, radius),
                        "drag_unsteadiness": float(drag[late].std())}
    else:
        frequency = _zero_crossing_frequency(times[late], lift[late])
        flow.results = {"strouhal": frequency * CHANNEL["diameter"] / (2 / 3 * spec["max_inflow"]),
                        "drag_coefficient_max": float(drag[late].max()),
                        "lift_coefficient_max": float(lift[late].max())}
    return flow


def _axis_recirculation(streamwise, centre, radius):
    """The closed wake's length (lattice units) behind a disc in a streamwise velocity field
    (cells, cells): along the axis y = centre (between the two rows about it), from its rear
    point to where the first reversed flow behind it ends, read as the particles' wake is
    (:func:`~mifluid.analysis.criteria.wake.reversed_flow_end`); 0 if it never reverses."""
    below = int(np.floor(centre[1] - 0.5))
    weight = centre[1] - 0.5 - below
    axis = (1 - weight) * streamwise[:, below] + weight * streamwise[:, below + 1]
    x = np.arange(axis.size) + 0.5
    rear = centre[0] + radius
    behind = x > rear
    end = reversed_flow_end(x[behind] - rear, axis[behind])
    return 0.0 if end is None else end


def _zero_crossing_frequency(times, values):
    """The mean frequency (Hz) of the upward zero crossings of ``values`` about its mean at
    ``times`` (s), each crossing interpolated."""
    centred = values - values.mean()
    up = np.flatnonzero((centred[:-1] < 0) & (centred[1:] >= 0))
    if up.size < 2:
        return float("nan")
    crossing = times[up] - centred[up] * (times[up + 1] - times[up]) / (centred[up + 1] - centred[up])
    return float((up.size - 1) / (crossing[-1] - crossing[0]))


@dataclass
class Box:
    """A wake's box for :func:`periodic_wake`: ``length`` and ``height`` (m, periodic both
    ways), the body's ``centre`` (m) and ``diameter`` as the fluid sees it (m), the held bulk
    velocity ``speed`` U (m/s along x: the fluid's mean velocity, held as the particle run's
    forcing holds it) and ``bands``: refreshing bands ((x from, x to) in m, relaxation time τ in
    s, velocity V in m/s), across the whole box, inside which the velocity relaxes to (V, 0)."""
    length: float
    height: float
    centre: tuple
    diameter: float
    speed: float
    bands: tuple = ()


def _smoothed(velocity):
    """``velocity`` (cells, cells, 2) filtered by [1, 2, 1] / 4 along each periodic axis: a
    band's force read from it cannot feed the grid-scale mode (alternating from cell to cell),
    which a force from the raw velocity drove to a blow-up in a periodic box with no body."""
    for axis in (0, 1):
        velocity = 0.5 * velocity + 0.25 * (np.roll(velocity, 1, axis)
                                             + np.roll(velocity, -1, axis))
    return velocity


def periodic_wake(box, reynolds, cells_per_diameter=20, lattice_speed=0.05, flow_times=150.0,
                  ramp_flow_times=5.0, samples_per_flow_time=8, on_sample=None):
    """The incompressible wake of ``box`` (:class:`Box`) at Re = U D / ν = ``reynolds``.

    D2Q9 TRT, the body an interpolated no-slip wall, periodic sides. The held bulk velocity is a
    uniform body force ρ [(U(t) − ū) / n + I], renewed every n = 5 steps (ū the fluid's mean
    velocity; I += 0.2 (U(t) − ū) / n, the integral part, carries the body's drag), U(t) rising
    linearly from 0 to U over ``ramp_flow_times`` D / U (an impulsive start rang the closed
    box's sound waves); each band is a force ρ (V − S u) / τ toward (V, 0), V rising with U, S
    the [1, 2, 1] filter of :func:`_smoothed` (Guo's force model). A small transverse bump
    behind the body starts the shedding a deterministic solver would otherwise wait for. The
    run lasts ``flow_times`` D / U; its second half is sampled ``samples_per_flow_time`` times
    per D / U, each sample handed to ``on_sample(t, velocity, coefficients)`` if given: the
    time (s), the velocity at the cells' centres (nx, ny, 2, m/s; zero in the body) and
    (C_d, C_l) then.

    Returns a dict: St = f D / U of the lift and of the transverse velocity 2 D behind the body
    on its axis (``probe_strouhal``, the particle judge's probe); NaN without shedding (a lift
    whose amplitude over the last third of the samples is below 10⁻³ max(1, C_d) or below 0.8
    of the first third's: a transient that decays); C_d = 2 F_x / (ρ U² D) (mean), the lift's
    amplitude C_l = √2 × its standard deviation, the closed wake L_r / D on the axis behind the
    body in the time-mean flow (0 if none), the held mean velocity over U, and the run's
    resolution, lattice speed, cells, steps and wall time (s)."""
    import time

    import pystencils as ps
    _lbmpy()
    from lbmpy.enums import ForceModel, Method
    from lbmpy.lbstep import LatticeBoltzmannStep
    from lbmpy.relaxationrates import (relaxation_rate_from_lattice_viscosity,
                                       relaxation_rate_from_magic_number)

    dx = box.diameter / cells_per_diameter
    nx, ny = int(round(box.length / dx)), int(round(box.height / dx))
    dt = lattice_speed * dx / box.speed
    omega = relaxation_rate_from_lattice_viscosity(lattice_speed * cells_per_diameter / reynolds)
    data = ps.create_data_handling((nx, ny), periodicity=(True, True), default_ghost_layers=1)
    data.add_array("force", values_per_cell=2)
    data.fill("force", 0.0, ghost_layers=True)
    force = data.fields["force"]
    step = LatticeBoltzmannStep(
        data_handling=data, method=Method.TRT, optimization={"openmp": 1},
        relaxation_rates=[omega, relaxation_rate_from_magic_number(omega, 3 / 16)],
        force=(force.center(0), force.center(1)), force_model=ForceModel.GUO)
    centre = (box.centre[0] / dx, box.centre[1] / dx)
    radius = 0.5 * cells_per_diameter
    body, inside = cylinder_wall(centre, radius)
    step.boundary_handling.set_boundary(body, mask_callback=inside)
    x, y = np.meshgrid(np.arange(nx) + 0.5, np.arange(ny) + 0.5, indexing="ij")
    fluid = ~inside(x, y)
    bands = [(fluid & (x * dx >= start) & (x * dx < end), relax / dt, speed / box.speed)
             for (start, end), relax, speed in box.bands]
    bump = np.exp(-((x - centre[0] - 3 * radius) ** 2 + (y - centre[1] - radius) ** 2)
                  / (2 * radius ** 2))
    for block in data.iterate(ghost_layers=False):
        block[step.velocity_data_name][..., 1] = np.where(fluid, 0.1 * lattice_speed * bump, 0.0)
    step.set_pdf_fields_from_macroscopic_values()

    weights = np.array([float(w) for w in step.method.weights])
    chunk = 5
    flow_time = cells_per_diameter / lattice_speed            # D / U in steps
    every = max(chunk, int(round(flow_time / samples_per_flow_time / chunk)) * chunk)
    steps = int(round(flow_times * flow_time / every)) * every
    ramp = ramp_flow_times * flow_time
    scale = 2 / (lattice_speed ** 2 * 2 * radius)
    started = time.perf_counter()
    times, drag, lift, mean_flow, held, probe = [], [], [], np.zeros((nx, ny)), [], []
    probe_x = int(centre[0] + 2 * cells_per_diameter) % nx      # 2 D behind, on the axis
    probe_y = [int(np.floor(centre[1] - 0.5)), int(np.floor(centre[1] - 0.5)) + 1]
    held_force = 0.0
    for done in range(chunk, steps + 1, chunk):
        velocity = np.asarray(step.velocity[:, :])
        mean = velocity[..., 0][fluid].mean()
        if not np.isfinite(mean):
            raise FloatingPointError(f"the lattice Boltzmann wake blew up before step "
                                     f"{done - chunk} of {steps} (Re {reynolds}, "
                                     f"{cells_per_diameter} cells across D, lattice speed "
                                     f"{lattice_speed})")
        target = lattice_speed * min(1.0, done / ramp)
        held_force += 0.2 * (target - mean) / chunk
        push = np.zeros((nx, ny, 2))
        push[..., 0] = np.where(fluid, (target - mean) / chunk + held_force, 0.0)
        smooth = _smoothed(velocity) if bands else None
        for region, relax, ratio in bands:
            push[..., 0] += np.where(region, (ratio * target - smooth[..., 0]) / relax, 0.0)
            push[..., 1] -= np.where(region, smooth[..., 1] / relax, 0.0)
        for block in data.iterate(ghost_layers=False):
            density = np.asarray(block[step.density_data_name])
            block["force"][...] = push * density[..., None]
            # the interpolated wall does not conserve mass (the box's mean density fell by
            # 0.4 % in 80 D / U at Re 96): what it lost is given back at rest, w_i (1 - ρ̄) to
            # each population (lbmpy stores f_i - w_i)
            block[step.pdf_array_name][fluid] += weights * (1.0 - density[fluid].mean())
        step.run(chunk)
        if done % every == 0 and done > steps / 2:
            loads = step.boundary_handling.force_on_boundary(body)
            times.append(done)
            drag.append(loads[0] * scale)
            lift.append(loads[1] * scale)
            mean_flow += velocity[..., 0]
            held.append(mean / lattice_speed)
            current = np.array(step.velocity[:, :])
            probe.append(current[probe_x, probe_y, 1].mean())
            if on_sample is not None:
                on_sample(done * dt, current * (box.speed / lattice_speed), (drag[-1], lift[-1]))
    times, drag, lift = map(np.asarray, (times, drag, lift))
    amplitude = float(np.sqrt(2) * lift.std())
    first, _, last = (np.sqrt(2) * part.std() for part in np.array_split(lift, 3))
    # shedding: a lift that lasts (a start's transient decays: at Re 11 in E3_driven's box it
    # fell from 0.005 to 0.0015 over 150 D / U, 3.4 times in all)
    shedding = last > 1e-3 * max(1.0, abs(float(drag.mean()))) and last >= 0.8 * first
    frequency = _zero_crossing_frequency(times * dt, lift) if shedding else np.nan
    probed = _zero_crossing_frequency(times * dt, np.asarray(probe)) if shedding else np.nan
    return {"strouhal": frequency * box.diameter / box.speed,
            "probe_strouhal": probed * box.diameter / box.speed,
            "drag_coefficient": float(drag.mean()), "lift_amplitude": amplitude,
            "wake_length_d": _axis_recirculation(mean_flow / len(held), centre, radius)
            / cells_per_diameter,
            "held_speed_over_u": float(np.mean(held)), "reynolds": float(reynolds),
            "cells_per_diameter": cells_per_diameter, "lattice_speed": lattice_speed,
            "cells": [nx, ny], "steps": int(steps), "seconds": time.perf_counter() - started}


def onset_reynolds(sheds, low, high, tolerance=0.02):
    """Where a wake starts to shed, bracketed by bisection: ``sheds(Re)`` says whether the
    wake at Re sheds (:func:`periodic_wake`: a lift that lasts), ``low`` must not and ``high``
    must. Halves the bracket until (above − below) / above ≤ ``tolerance``. Returns (the
    largest Re found steady, the smallest found shedding); raises ValueError when an end of
    the bracket does not hold (the onset is then outside it)."""
    if not sheds(high):
        raise ValueError(f"the wake does not shed at Re {high:g}: no onset below it")
    if sheds(low):
        raise ValueError(f"the wake sheds at Re {low:g} already: the onset is below it")
    while (high - low) / high > tolerance:
        middle = 0.5 * (low + high)
        if sheds(middle):
            high = middle
        else:
            low = middle
    return low, high


def wake_box(scene, obstacle, diameter):
    """The :class:`Box` of a particle scene's wake past the fixed group ``obstacle``, whose
    diameter as the fluid sees it is ``diameter`` (m); a ValueError says why a scene has none.

    The same box is a 2D box periodic both ways whose fluid's mean velocity is held along x (a
    forcing entry without a region), the body at the obstacle's centre, and each forcing entry
    with a region and a refresh a band across the box, relaxing to its velocity in its time."""
    if scene["dimension"] != 2:
        raise ValueError("the scene is 3D; the same-box solver is 2D")
    box = scene["box"]
    if not all(box["periodic"]):
        raise ValueError("the box is not periodic both ways (walls or open sides)")
    lower, upper = np.asarray(box["lower"], float), np.asarray(box["upper"], float)
    forcing = scene.get("forcing") or {}
    held = [entry for entry in forcing.values() if entry["region"] is None]
    if len(held) != 1 or held[0]["axis"] != "x" or held[0].get("refresh"):
        raise ValueError("no single held bulk velocity along x (forcing without a region)")
    bands = []
    for name, entry in forcing.items():
        if entry["region"] is None:
            continue
        start, end = entry["region"]["lower"], entry["region"]["upper"]
        if entry["axis"] != "x" or not entry.get("refresh") \
                or start[1] > lower[1] or end[1] < upper[1]:
            raise ValueError(f"forcing.{name}: only a band across the box relaxing x "
                             "velocities (with a refresh) has a same-box counterpart")
        bands.append(((float(start[0] - lower[0]), float(end[0] - lower[0])),
                      float(entry["refresh"]["time"]),
                      float(entry["velocity"])))
    if obstacle not in scene["groups"]:
        raise ValueError(f"no obstacle group {obstacle!r}")
    group, place = scene["groups"][obstacle], scene["groups"][obstacle]["place"]
    if place["type"] == "ring":
        centre = place["center"]
    elif place["type"] == "lattice" and place.get("within"):
        centre = place["within"]["center"]
    elif place["type"] == "cut" and [r["type"] for r in place["regions"]] == ["disc"]:
        centre = place["regions"][0]["center"]
    else:
        raise ValueError(f"groups.{obstacle}: not a ring, a lattice within a disc or a cut "
                         "of one disc")
    if group.get("motion") != "fixed":
        raise ValueError(f"groups.{obstacle}: not fixed")
    centre = np.asarray(centre, float) - lower
    return Box(float(upper[0] - lower[0]), float(upper[1] - lower[1]), tuple(centre.tolist()),
               float(diameter), float(held[0]["velocity"]), tuple(bands))

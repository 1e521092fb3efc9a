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
                        "recirculation_length_m": _recirculation(step, centre, radius) * dx,
                        "drag_unsteadiness": float(drag[late].std())}
    else:
        frequency = _zero_crossing_frequency(times[late], lift[late])
        flow.results = {"strouhal": frequency * CHANNEL["diameter"] / (2 / 3 * spec["max_inflow"]),
                        "drag_coefficient_max": float(drag[late].max()),
                        "lift_coefficient_max": float(lift[late].max())}
    return flow


def _recirculation(step, centre, radius):
    """The closed wake's length behind the disc (lattice units): from its rear point along the
    axis y = centre to where the streamwise velocity turns positive again (interpolated)."""
    velocity = np.asarray(step.velocity[:, :])[..., 0]
    below = int(np.floor(centre[1] - 0.5))
    weight = centre[1] - 0.5 - below
    axis = (1 - weight) * velocity[:, below] + weight * velocity[:, below + 1]
    x = np.arange(axis.size) + 0.5
    rear = centre[0] + radius
    backward = np.flatnonzero((x > rear) & (axis < 0))
    if backward.size == 0:
        return 0.0
    k = backward.max()
    return float(x[k] - axis[k] * (x[k + 1] - x[k]) / (axis[k + 1] - axis[k]) - rear)


def _zero_crossing_frequency(times, values):
    """The mean frequency (Hz) of the upward zero crossings of ``values`` about its mean at
    ``times`` (s), each crossing interpolated."""
    centred = values - values.mean()
    up = np.flatnonzero((centred[:-1] < 0) & (centred[1:] >= 0))
    if up.size < 2:
        return float("nan")
    crossing = times[up] - centred[up] * (times[up + 1] - times[up]) / (centred[up + 1] - centred[up])
    return float((up.size - 1) / (crossing[-1] - crossing[0]))

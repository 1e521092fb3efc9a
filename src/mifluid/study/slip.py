"""The slip of a scene's fluid at a wall made like its obstacle: a plane Couette flow.

An obstacle's masses push the fluid only along the line between the two centres, so the flow
tangent to its surface is resisted by the surface's roughness alone (and the obstacle pairs'
damping): a body that slips sheds later and weaker than a no-slip one. The cell measures it.

The fluid of one group (as :func:`.waves.fluid_sample` places it) fills a periodic square box
of side L but for a wall along x at y = 0 (≡ L), with the scene's interactions between the fluid
and the obstacle, made like the obstacle:

- a ring or a lattice: one row of fixed masses as far apart as the obstacle's (a ring's
  2πR / count, a lattice's spacing) and no fluid within the contact distance d of the row (the
  largest proximity threshold between the two: the obstacle's surface as the wake criterion
  takes it, D = extent + 2d);
- cut from the fluid (a ``cut`` placement, after the scene's ``settle``): the fluid of the cell
  settled for as long, and its masses within d of y = 0 frozen, a slab 2d thick whose surface
  is d from its middle (the fluid sees no deeper into a body than d).

A band of width b = L / 10 at y = L/2 is held at U along x (scene
``forcing`` with a region), so that each side of it shears across a gap g = L/2 − b/2 − d at
the nominal rate U / g. In a steady plane Couette flow the shear stress is uniform across the
gap whatever the fluid's rheology, so the profile is linear where the fluid is uniform; from
the second half of the run (momentum diffuses across the gap in g² / ν):

- the profile u(s), the mean vx against the distance s from the wall's surface (both gaps
  folded onto one), in bins half a spacing wide;
- its line fitted over the middle 70 % of the gap: u(s) = u_s + γ̇ s, with u_s the slip
  velocity at the surface and γ̇ the shear rate;
- the slip length b = u_s / γ̇ (m; the distance behind the surface at which the line reaches
  0, Navier's slip length: 0 for no slip, ∞ for a plug sliding over the wall) and the slip
  fraction u_s / U; their errors from the scatter over four blocks of the second half.
"""

import math

import numpy as np

from ..analysis.criteria.wake import contact_distance
from ..engine import BlowUp, Simulation, UnstableScene
from ..errors import UsageError
from ..io import trajectory
from ..scene import load_scene
from .rheology import (
    BAND_SHARE,
    BLOCKS,
    GAP_MIDDLE,
    fitted_line,
    mass_density,
    velocity_profile,
)
from .waves import fluid_sample, group_density

SLIP_DURATION = 120.0     # s of sheared flow (E3's fluid across a 0.3 m gap: g²/ν ~ 50 s)


def wall_spacing(scene, wall):
    """The distance (m) between neighbouring masses on the surface of group ``wall``: a ring's
    chord 2R sin(π / count), a lattice's spacing, the mean spacing of the fluid it is cut from."""
    place = scene["groups"][wall]["place"]
    if place["type"] == "ring":
        return 2 * place["radius"] * math.sin(math.pi / place["count"])
    if place["type"] == "lattice":
        return place["spacing"]
    if place["type"] == "cut":
        return group_density(scene, place["group"]) ** -0.5
    raise UsageError(f"--slip {wall}: a slip wall is made like a ring, a lattice or a cut "
                     f"obstacle; groups.{wall}.place is a {place['type']} placement")


def gap_width(side, contact):
    """The gap g = L/2 − b/2 − d (m) between the wall's surface and the driven band's edge, in
    a cell of side L with the wall's contact distance d (b = ``BAND_SHARE`` L)."""
    return side / 2 - BAND_SHARE * side / 2 - contact


def check_wall(scene, group, wall):
    """Raise a UsageError unless group ``wall`` of ``scene`` (validated) can make a slip wall
    for ``group``'s fluid: fixed, placed as a ring, a lattice or a cut, and joined to the fluid
    by an interaction with a proximity threshold; return that contact distance (m)."""
    fixed = [name for name, entry in scene["groups"].items() if entry["motion"] == "fixed"]
    if wall not in fixed:
        raise UsageError(f"--slip {wall}: a slip wall is made like a fixed group; the scene's "
                         f"fixed groups: {', '.join(fixed) or 'none'}")
    wall_spacing(scene, wall)
    contact = contact_distance(scene, wall, [group])
    if contact <= 0:
        raise UsageError(f"--slip {wall}: no interaction with a proximity threshold joins "
                         f"groups {group!r} and {wall!r}")
    return contact


def couette_cell(scene, group, wall, rate, particles=400, duration=SLIP_DURATION):
    """The scene dict of a plane Couette flow of ``group``'s fluid at the nominal shear
    ``rate`` (1/s) past a wall made like group ``wall`` (see the module docstring)."""
    scene = load_scene(scene)
    contact = check_wall(scene, group, wall)
    sample = fluid_sample(scene, group, particles, duration=duration, kind="slip")
    side = sample["box"]["upper"][0]
    count = max(1, round(side / wall_spacing(scene, wall)))
    band, gap = BAND_SHARE * side, gap_width(side, contact)
    if gap <= 0:
        raise UsageError(f"a box of {particles} masses ({side:.3g} m) leaves no gap beside "
                         f"the wall; ask for more particles")
    speed = rate * gap
    place = sample["groups"]["fluid"]["place"]
    slab = [{"type": "box", "lower": [0.0, 0.0], "upper": [side, contact]},
            {"type": "box", "lower": [0.0, side - contact], "upper": [side, side]}]
    if scene["groups"][wall]["place"]["type"] == "cut":
        sample["settle"] = scene["settle"]
        wall_place = {"type": "cut", "group": "fluid", "regions": slab}
    else:
        if place["type"] == "lattice":
            place["holes"] = slab
        else:                          # random: the same density in the strip left
            place.update(lower=[0.0, contact], upper=[side, side - contact],
                         count=int(round(place["count"] * (side - 2 * contact) / side)))
        wall_place = {"type": "points",
                      "positions": [[(i + 0.5) * side / count, 0.0] for i in range(count)]}
    sample["groups"]["wall"] = {"mass": scene["groups"][wall]["mass"], "motion": "fixed",
                                "place": wall_place}
    sample["interactions"].update({
        f"wall_{name}": {**entry, "between": [["fluid", "wall"]]}
        for name, entry in scene["interactions"].items()
        if any(set(pair) == {group, wall} for pair in entry["between"])})
    sample["forcing"] = {"band": {"groups": ["fluid"], "axis": "x", "velocity": speed,
                                  "region": {"lower": [0.0, (side - band) / 2],
                                             "upper": [side, (side + band) / 2]}}}
    made = (f"the fluid settled {scene['settle']:.3g} s, frozen within {contact:.3g} m"
            if wall_place["type"] == "cut" else
            f"{count} masses {side / count:.3g} m apart, surface {contact:.3g} m from them")
    sample["description"] = (f"plane Couette flow of group {group} at {rate:.3g} 1/s past a "
                             f"wall made like group {wall} ({made}; band at {speed:.3g} m/s)")
    return sample


def wall_profile(y, vx, side, contact, bins):
    """The mean vx (m/s) against the distance s (m) from the wall's surface, both gaps folded
    onto one: (s at the centres of ``bins`` bins over the half box, u; NaN in an empty bin),
    from positions y (m) and velocities of any shape."""
    y = np.asarray(y) % side
    centres, profile = velocity_profile(np.minimum(y, side - y), vx, side / 2, bins)
    return centres - contact, profile


def slip_fit(distance, profile, gap):
    """The line u = u_s + γ̇ s over the middle ``GAP_MIDDLE`` of the gap (s in [0, gap], m):
    (u_s in m/s, γ̇ in 1/s, the fit's r²)."""
    chosen = ((distance >= gap * (1 - GAP_MIDDLE) / 2) & (distance <= gap * (1 + GAP_MIDDLE) / 2)
              & np.isfinite(profile))
    rate, velocity, r2 = fitted_line(distance[chosen], profile[chosen])
    return float(velocity), float(rate), float(r2)


def slip_point(ds, side, contact, spacing, speed, mass_density):
    """The slip of a :func:`couette_cell` run (box ``side``, wall ``contact`` distance and the
    fluid's mean ``spacing`` in m, the band's ``speed`` in m/s, the fluid's ``mass_density`` in
    kg/m²): a dict of the slip velocity u_s (m/s), the shear rate γ̇ (1/s), the slip length
    b = u_s / γ̇ (m; inf where the fluid does not shear: a plug) and the slip fraction u_s / U,
    each with its standard error over ``BLOCKS`` blocks of the second half, the profile's r²,
    and the wall's shear stress τ = F_x / 2L (N/m: the fluid's pull on the wall's masses along
    x, over its two faces) with the viscosity it gives, ν = τ / (ρ γ̇) (m²/s: a cross-check of
    the flow curve's at that rate)."""
    times = ds["time"].values
    late = np.flatnonzero(times >= times[-1] / 2)
    bins = max(8, int(round(side / spacing)))
    gap = gap_width(side, contact)
    fluid = trajectory.group_mask(ds, ["fluid"])
    y, vx = ds["y"].values[fluid], ds["vx"].values[fluid]

    def fit(frames):
        distance, profile = wall_profile(y[:, frames], vx[:, frames], side, contact, bins)
        return slip_fit(distance, profile, gap)

    pull = ds["group_force_x"].values[trajectory.group_index(ds, "wall")]
    stress = float(np.mean(pull[late])) / (2 * side)
    velocity, rate, r2 = fit(late)
    block_frames = np.array_split(late, BLOCKS)
    blocks = [fit(frames) for frames in block_frames]

    def length(u, g):
        return u / g if g > 0 else math.inf

    def stderr(values):
        values = np.asarray(values, float)
        return float(np.std(values, ddof=1) / np.sqrt(len(values))) \
            if np.all(np.isfinite(values)) else math.inf

    return {"slip_velocity_m_s": velocity, "slip_velocity_stderr_m_s": stderr([b[0] for b in blocks]),
            "wall_shear_rate_1_s": rate, "slip_length_m": length(velocity, rate),
            "slip_length_stderr_m": stderr([length(u, g) for u, g, _ in blocks]),
            "slip_fraction": velocity / speed,
            "slip_fraction_stderr": stderr([b[0] / speed for b in blocks]),
            "slip_profile_r2": r2, "wall_stress_n_m": stress,
            "wall_stress_stderr_n_m": stderr([np.mean(pull[frames]) / (2 * side)
                                              for frames in block_frames]),
            "wall_nu_m2_s": stress / (mass_density * rate) if rate > 0 else math.inf}


def measure_slip(scene, group, wall, rate, particles=400, duration=SLIP_DURATION, threads=None,
                 progress=False):
    """The slip of ``group``'s fluid in ``scene`` past a wall made like group ``wall`` at the
    nominal shear ``rate`` (1/s): :func:`slip_point` with the cell's geometry (``wall_*``), or
    its ``slip_failed`` reason where the run was refused or blew up."""
    scene = load_scene(scene)
    cell = couette_cell(scene, group, wall, rate, particles, duration)
    side = cell["box"]["upper"][0]
    contact = contact_distance(scene, wall, [group])
    speed = cell["forcing"]["band"]["velocity"]
    row = cell["groups"]["wall"]["place"].get("positions")       # a row wall's masses
    geometry = {"slip_wall": wall, "slip_nominal_rate_1_s": float(rate),
                "slip_wall_spacing_m": side / len(row) if row else wall_spacing(scene, wall),
                "slip_contact_m": contact, "slip_gap_m": gap_width(side, contact),
                "slip_band_speed_m_s": speed, "slip_duration_s": duration}
    try:
        ds = Simulation.from_dict(cell, threads=threads).run(progress=progress)
    except (UnstableScene, BlowUp) as error:
        return {**geometry, "slip_failed": str(error)}
    spacing = group_density(scene, group) ** -0.5
    return {**geometry, **slip_point(ds, side, contact, spacing, speed,
                                     mass_density(scene, group))}

"""From a validated scene to the arrays of the model: masses (MAT) and interactions (LIA).

Proximity interactions become per-pair-of-groups tables; linear links become
explicit pairs. Paths of driven groups become functions of time.
"""

from dataclasses import dataclass, field

import numpy as np

from ..constants import AXES, MOTION_CODES
from ..geometry import Box, minimum_image, wrap_positions
from ..scene import PROXIMITY_TYPES
from .neighbours import pairs_within


@dataclass
class Held:
    """A held mean velocity: the free ``members`` inside the box ``lower``..``upper`` (m; ±inf:
    everywhere) kept at a mass-weighted mean ``velocity`` (m/s) along ``axis``; with a
    ``refresh_time`` τ (s; 0: none) each of them relaxes to it instead, at temperature
    ``refresh_kT`` (J)."""
    members: np.ndarray
    axis: int
    velocity: float
    lower: np.ndarray
    upper: np.ndarray
    refresh_time: float = 0.0
    refresh_kT: float = 0.0


@dataclass
class PairTable:
    """Proximity parameters per ordered pair of groups, flattened as ``g1 * G + g2``.

    0 where a part is absent: k (N/m), de0 (m), z (N·s/m), dv0 (m), the temperature kT (J)
    of the viscous part's random force.
    """
    ngroups: int
    k: np.ndarray
    de0: np.ndarray
    z: np.ndarray
    dv0: np.ndarray
    kT: np.ndarray

    @property
    def sigma(self):
        """The random force's amplitude σ = √(2 z kT) per pair of groups (N s^½)."""
        return np.sqrt(2.0 * self.z * self.kT)

    @property
    def cutoff(self):
        return float(np.max(np.maximum(self.de0, self.dv0), initial=0.0))

    def merged(self):
        """(each group's class, the table over the classes): groups with the same parameters
        with every group (a dye, the two sides of a layer: the same fluid under two names) are
        one class, so that the kernels of a fluid that differs only by its groups' names read
        no groups (a table of one class: every pair alike). Each pair keeps its parameters: table[g, h] =
        table[class g, class h]."""
        size = self.ngroups
        rows = np.stack([getattr(self, key).reshape(size, size)
                         for key in ("k", "de0", "z", "dv0", "kT")], axis=-1)
        first = []                     # the first group of each class
        classes = np.zeros(size, np.int64)
        for g in range(size):
            alike = [c for c, f in enumerate(first) if np.array_equal(rows[g], rows[f])]
            classes[g] = alike[0] if alike else len(first)
            if not alike:
                first.append(g)
        chosen = np.ix_(first, first)
        return classes, PairTable(len(first), **{
            key: getattr(self, key).reshape(size, size)[chosen].ravel()
            for key in ("k", "de0", "z", "dv0", "kT")})


@dataclass
class Links:
    """Linear visco-elastic links (A.1) as pairs ``(i, j)`` with k (N/m), z (N·s/m), d0 (m)."""
    i: np.ndarray
    j: np.ndarray
    k: np.ndarray
    z: np.ndarray
    d0: np.ndarray
    made: dict = field(default_factory=dict)    # links each linear interaction made at t = 0

    def per_mass(self, n):
        """CSR view for gathering: every link listed under both its masses.

        Returns ``start, other, k, z, d0`` with the links of mass ``m`` at
        ``start[m]:start[m + 1]``, ordered by link index (deterministic).
        """
        owner = np.concatenate([self.i, self.j])
        other = np.concatenate([self.j, self.i])
        order = np.argsort(owner, kind="stable")
        start = np.zeros(n + 1, np.int64)
        np.add.at(start, owner + 1, 1)
        start = np.cumsum(start)
        twice = lambda a: np.concatenate([a, a])[order]
        return start, other[order].astype(np.int64), twice(self.k), twice(self.z), twice(self.d0)


@dataclass
class System:
    """Everything the engine needs, as plain arrays (SI units)."""
    dimension: int
    time_step: float
    box: Box
    group_names: list
    group: np.ndarray          # (N,) int64 index into group_names
    mass: np.ndarray           # (N,) kg
    motion: np.ndarray         # (N,) int8: FREE, FIXED, DRIVEN
    positions: np.ndarray      # (N, D) m
    velocities: np.ndarray     # (N, D) m/s
    pairs: PairTable
    links: Links
    paths: dict = field(default_factory=dict)   # group index -> (mass indices, path dict)
    gravity: np.ndarray = None                  # (N, D) m/s², body-force acceleration per mass
    active: np.ndarray = None                   # (N,) bool: False for a source's reserve
    forcing: list = field(default_factory=list)  # one :class:`Held` per forcing

    @property
    def n(self):
        return len(self.mass)


def place_masses(place, dimension, rng):
    """Initial positions (M, D) of one group's masses from its ``place`` entry, without the
    masses that fall in its ``holes`` or outside its ``within`` disc."""
    positions = _place_all(place, dimension, rng)
    if place.get("within"):
        positions = positions[inside(positions, {"type": "disc", **place["within"]})]
    for hole in place.get("holes", []):
        positions = positions[~inside(positions, hole)]
    return positions


def inside(positions, region):
    """Which of ``positions`` (M, D) lie in ``region``: a disc (ball) |x − c| < r or a box
    lower ≤ x ≤ upper (m)."""
    if region["type"] == "disc":
        offset = positions - np.asarray(region["center"])
        return np.sum(offset ** 2, axis=1) < region["radius"] ** 2
    return np.all((positions >= region["lower"]) & (positions <= region["upper"]), axis=1)


def _place_all(place, dimension, rng):
    kind = place["type"]
    if kind == "points":
        return np.asarray(place["positions"], float).reshape(-1, dimension)
    if kind == "random":
        lower, upper = np.asarray(place["lower"]), np.asarray(place["upper"])
        return lower + rng.random((place["count"], dimension)) * (upper - lower)
    if kind == "ring":
        angle = 2 * np.pi * np.arange(place["count"]) / place["count"]
        ring = np.zeros((place["count"], dimension))
        ring[:, 0], ring[:, 1] = np.cos(angle), np.sin(angle)
        return np.asarray(place["center"]) + place["radius"] * ring
    lower, upper, spacing = np.asarray(place["lower"]), np.asarray(place["upper"]), place["spacing"]
    step = spacing * np.ones(dimension)
    if place["arrangement"] == "hex":          # triangular rows; in 3D hcp (ABAB) layers
        step[1] *= np.sqrt(3) / 2
        if dimension == 3:
            step[2] *= np.sqrt(2 / 3)
    counts = np.floor((upper - lower) / step + 1e-9).astype(int) + 1
    axes = [lower[a] + step[a] * np.arange(counts[a]) for a in range(dimension)]
    grid = np.stack(np.meshgrid(*axes, indexing="ij"), axis=-1).reshape(-1, dimension)
    if place["arrangement"] == "hex":
        row = np.round((grid[:, 1] - lower[1]) / step[1]).astype(int)
        grid[:, 0] += 0.5 * spacing * (row % 2)
        if dimension == 3:
            layer = np.round((grid[:, 2] - lower[2]) / step[2]).astype(int)
            grid[:, :2] += 0.5 * spacing * np.array([1.0, 1 / np.sqrt(3)]) * (layer % 2)[:, None]
        grid = grid[np.all(grid <= upper + 1e-12, axis=1)]
    if place["jitter"] > 0:
        grid = grid + rng.uniform(-place["jitter"], place["jitter"], grid.shape)
    return grid


def build_system(scene, settled=None):
    """Arrays of masses and interactions for a validated scene. ``settled``: {group: (positions
    (M, D) m, velocities (M, D) m/s)} where a group's masses start instead of its placement
    (:mod:`.settle`), the group's velocity added and no velocity noise. A cut group takes the
    masses of its group inside its regions, at its own velocity and noise."""
    dim = scene["dimension"]
    rng = np.random.default_rng(scene["seed"])
    names = list(scene["groups"])
    placed = _cut_groups(scene, _placed_groups(scene, rng, settled or {}), rng)
    parts, paths = [], {}
    offset = 0
    for g, name in enumerate(names):
        spec = scene["groups"][name]
        pos, vel = placed[name]
        if spec["motion"] != "free":
            vel[:] = 0.0
        parts.append((pos, vel, g, spec))
        if spec["motion"] == "driven":
            paths[g] = (np.arange(offset, offset + len(pos)), spec["path"])
        offset += len(pos)
    positions = np.concatenate([p[0] for p in parts])
    velocities = np.concatenate([p[1] for p in parts])
    box = Box(np.asarray(scene["box"]["lower"], float), np.asarray(scene["box"]["upper"], float),
              np.asarray(scene["box"]["periodic"], bool))
    positions = wrap_positions(positions, box)
    sizes = [len(p[0]) for p in parts]
    group = np.repeat(np.arange(len(names)), sizes).astype(np.int64)
    system = System(
        dimension=dim, time_step=scene["time_step"], box=box, group_names=names, group=group,
        mass=np.repeat([p[3]["mass"] for p in parts], sizes).astype(float),
        motion=np.repeat([MOTION_CODES[p[3]["motion"]] for p in parts], sizes).astype(np.int8),
        positions=positions, velocities=velocities,
        pairs=pair_table(scene, names), links=None, paths=paths,
        gravity=np.repeat([np.asarray(p[3]["gravity"] or [0.0] * dim, float) for p in parts],
                          sizes, axis=0).reshape(-1, dim),
        active=np.repeat([p[3]["place"]["type"] != "reserve" for p in parts], sizes))
    if scene["initial_flow"] is not None:
        flow = scene["initial_flow"]
        chosen = np.isin(group, [names.index(name) for name in flow["groups"]])
        velocities[chosen] += double_shear_layer(positions[chosen], flow)
    system.links = make_links(scene, system)
    everywhere = (np.full(scene["dimension"], -np.inf), np.full(scene["dimension"], np.inf))
    system.forcing = [
        Held(np.flatnonzero(np.isin(group, [names.index(g) for g in f["groups"]])),
             AXES.index(f["axis"]), f["velocity"],
             *(everywhere if f["region"] is None else
               (np.asarray(f["region"]["lower"], float), np.asarray(f["region"]["upper"], float))),
             *((0.0, 0.0) if f["refresh"] is None else
               (f["refresh"]["time"], f["refresh"]["temperature"])))
        for f in scene["forcing"].values()]
    return system


def _placed_groups(scene, rng, settled):
    """{group: (positions, velocities)} of every group but the cut ones, in the scene's order
    (the random draws of placements and velocity noise in that order)."""
    placed = {}
    for name, spec in scene["groups"].items():
        place = spec["place"]
        if place["type"] == "cut":
            continue
        if name in settled:
            pos, vel = (np.array(a, float) for a in settled[name])
        elif place["type"] == "reserve":           # parked where its first source emits
            park = next(s["position"] for s in scene["sources"].values() if s["group"] == name)
            pos = np.tile(np.asarray(park, float), (place["count"], 1))
            vel = np.zeros_like(pos)
        else:
            pos = place_masses(place, scene["dimension"], rng)
            vel = np.zeros_like(pos)
        vel += np.asarray(spec["velocity"], float)
        if spec["velocity_noise"] > 0 and name not in settled:
            vel += rng.normal(0.0, spec["velocity_noise"], vel.shape)
        placed[name] = (pos, vel)
    return placed


def _cut_groups(scene, placed, rng):
    """``placed`` with each cut group's masses taken from its group: those inside its regions,
    at the cut group's velocity and noise."""
    for name, spec in scene["groups"].items():
        if spec["place"]["type"] != "cut":
            continue
        pos, vel = placed[spec["place"]["group"]]
        taken = np.zeros(len(pos), bool)
        for region in spec["place"]["regions"]:
            taken |= inside(pos, region)
        placed[spec["place"]["group"]] = (pos[~taken], vel[~taken])
        vel = np.broadcast_to(np.asarray(spec["velocity"], float), pos[taken].shape).copy()
        if spec["velocity_noise"] > 0:
            vel += rng.normal(0.0, spec["velocity_noise"], vel.shape)
        placed[name] = (pos[taken], vel)
    return placed


def double_shear_layer(positions, flow):
    """Velocities (M, D) m/s of the scene's ``double_shear_layer`` initial flow at ``positions``:
    vx = (ΔU/2) [tanh(2 (y − y1)/δω) − tanh(2 (y − y2)/δω) − 1],
    vy = ε ΔU sin(2π x/λ) [e^(−((y − y1)/δω)²) − e^(−((y − y2)/δω)²)]."""
    x, y = positions[:, 0], positions[:, 1]
    du, thickness = flow["difference"], flow["thickness"]
    y1, y2 = flow["lower"], flow["upper"]
    out = np.zeros_like(positions)
    out[:, 0] = 0.5 * du * (np.tanh(2 * (y - y1) / thickness) - np.tanh(2 * (y - y2) / thickness)
                            - 1.0)
    if flow["seed"] > 0:
        out[:, 1] = flow["seed"] * du * np.sin(2 * np.pi * x / flow["wavelength"]) * (
            np.exp(-((y - y1) / thickness) ** 2) - np.exp(-((y - y2) / thickness) ** 2))
    return out


def group_loads(positions, forces, masses, group, ngroups, box, active):
    """Total force (G, D) N and torque (G, 3) N·m about the centre of mass of each group.

    τ = Σ (x_i − c) × F_i over the group's active masses; separations from the
    group's first mass are nearest periodic images, so a group may straddle
    a periodic edge (it must be shorter than half the period).
    """
    dim = positions.shape[1]
    force = np.zeros((ngroups, dim))
    np.add.at(force, group, forces)
    torque = np.zeros((ngroups, 3))
    for g in range(ngroups):
        members = np.flatnonzero((group == g) & active)
        if len(members) == 0:
            continue
        relative = minimum_image(positions[members] - positions[members[0]], box.wrap, box.inv_wrap)
        weights = masses[members] / masses[members].sum()
        arm = relative - weights @ relative
        arm3 = np.zeros((len(members), 3))
        f3 = np.zeros((len(members), 3))
        arm3[:, :dim], f3[:, :dim] = arm, forces[members]
        torque[g] = np.cross(arm3, f3).sum(axis=0)
    return force, torque


def pair_table(scene, names):
    """The proximity parameter tables of a scene (symmetric in the two groups)."""
    ng = len(names)
    table = {key: np.zeros(ng * ng) for key in ("k", "de0", "z", "dv0", "kT")}
    for interaction in scene["interactions"].values():
        parts = PROXIMITY_TYPES.get(interaction["type"], ())
        for a, b in interaction["between"]:
            for p in {names.index(a) * ng + names.index(b), names.index(b) * ng + names.index(a)}:
                if "elastic" in parts:
                    table["k"][p], table["de0"][p] = interaction["k"], interaction["de0"]
                if "viscous" in parts:
                    table["z"][p], table["dv0"][p] = interaction["z"], interaction["dv0"]
                    table["kT"][p] = interaction["temperature"]
    return PairTable(ng, **table)


def make_links(scene, system):
    """Linear links between masses of the named groups closer than ``within`` at t = 0."""
    columns = {key: [] for key in ("i", "j", "k", "z", "d0")}
    made = {}
    for name, interaction in scene["interactions"].items():
        if interaction["type"] != "linear":
            continue
        i, j, r = pairs_within(system.positions, system.box, interaction["within"], system.active)
        names = system.group_names
        wanted = {(names.index(a), names.index(b)) for a, b in interaction["between"]}
        wanted |= {(b, a) for a, b in wanted}
        keep = np.array([(gi, gj) in wanted for gi, gj in zip(system.group[i], system.group[j])],
                        bool)
        i, j, r = i[keep], j[keep], r[keep]
        made[name] = len(i)
        d0 = r if interaction["d0"] == "auto" else np.full(len(i), interaction["d0"])
        for key, value in (("i", i), ("j", j), ("k", np.full(len(i), interaction["k"])),
                           ("z", np.full(len(i), interaction["z"])), ("d0", d0)):
            columns[key].append(value)
    if not columns["i"]:
        return Links(*(np.zeros(0, np.int64),) * 2, *(np.zeros(0),) * 3)
    joined = {key: np.concatenate(value) for key, value in columns.items()}
    return Links(joined["i"].astype(np.int64), joined["j"].astype(np.int64), joined["k"],
                 joined["z"], joined["d0"], made)

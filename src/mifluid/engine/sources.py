"""Particle sources and outflow: masses that appear and disappear during a run.

A source emits the dormant masses of a reserve group. Its q-th mass appears
at step n_q = ⌈(start + q / rate) / T⌉ at

    p = X_a + R(θ) o + w u,        v = v_a + speed R(θ) R(φ) d,

X_a, v_a the position and backward-difference velocity of the anchor (the
object's mass nearest to the source at t = 0), o the source's offset from it
and d its direction at t = 0, θ the object's turn since t = 0 (2D: the turn
of the line from the anchor to the object's farthest mass; 3D: none), φ a
uniform random angle within ± spread / 2 (3D: a uniform cone), u uniform
across the nozzle of width w (3D: a disc). The object carries the fuel: its
free masses all get Δv = −m v_jet / M (v_jet = v − v_a, M the object's free
mass), so the emission creates no momentum relative to the object; the recoil
impulse −m v_jet is recorded whatever the object's motion. A source stops
when its object is removed.

With ``box.outflow: remove`` a free mass beyond an open side of the box is
removed (dormant from then on) at the first multiple of ``REMOVAL_EVERY``
steps: a fixed cadence, so the result does not depend on how the run is
chunked.
"""

import math
from dataclasses import dataclass

import numpy as np

from ..constants import DORMANT, FREE
from ..geometry import minimum_image, wrap_positions

REMOVAL_EVERY = 32


@dataclass
class Source:
    """One source and its running state (see the module docstring)."""
    name: str
    pool: list                 # the reserve's dormant masses still to emit (shared per group)
    anchor: int                # mass the source rides on, or −1 (fixed in space)
    turner: int                # mass whose bearing from the anchor gives the turn, or −1
    bearing: float             # that bearing at t = 0 (rad)
    offset: np.ndarray         # position − X_anchor(0) (or the position itself), m
    direction: np.ndarray      # unit vector at t = 0
    speed: float               # m/s
    rate: float                # 1/s
    spread: float              # rad
    width: float               # m
    start: float               # s
    stop: float                # s
    recoil_members: np.ndarray  # free masses of the object (the recoil spreads over them)
    rng: np.random.Generator
    emitted: int = 0
    impulse: np.ndarray = None  # cumulative recoil impulse on the object, N s

    def due_step(self, T):
        """Step at which the next mass is emitted (None when done or out of masses)."""
        time = self.start + self.emitted / self.rate
        if time > self.stop or not self.pool:
            return None
        return int(math.ceil(time / T - 1e-9))


def make_sources(scene, system):
    """The sources of a scene, with their reserve pools, in the scene's order."""
    names = system.group_names
    pools = {}
    sources = []
    X = system.positions
    for index, (name, spec) in enumerate(scene["sources"].items()):
        group = names.index(spec["group"])
        pool = pools.setdefault(group, list(np.flatnonzero(system.group == group)))
        position = np.asarray(spec["position"], float)
        anchor = turner = -1
        bearing = 0.0
        members = np.zeros(0, np.int64)
        if spec["object"] is not None:
            on = np.flatnonzero(system.group == names.index(spec["object"]))
            distance = np.linalg.norm(_separation(X[on], position, system.box), axis=1)
            anchor = int(on[np.argmin(distance)])
            position = _separation(position[None], X[anchor], system.box)[0]
            lever = np.linalg.norm(_separation(X[on], X[anchor], system.box), axis=1)
            if system.dimension == 2 and lever.max() > 0:
                turner = int(on[np.argmax(lever)])
                bearing = _bearing(X, anchor, turner, system.box)
            members = on[system.motion[on] == FREE]
        direction = np.asarray(spec["direction"], float)
        sources.append(Source(
            name=name, pool=pool, anchor=anchor, turner=turner, bearing=bearing, offset=position,
            direction=direction / np.linalg.norm(direction), speed=spec["speed"],
            rate=spec["rate"], spread=spec["spread"], width=spec["width"], start=spec["start"],
            stop=np.inf if spec["stop"] is None else spec["stop"], recoil_members=members,
            rng=np.random.default_rng([scene["seed"], 7919, index]),
            impulse=np.zeros(system.dimension)))
    return sources


def steps_to_next_emission(sources, step, T):
    """Steps from ``step`` to the next emission of any source (None if there is none)."""
    due = [s.due_step(T) for s in sources]
    due = [d for d in due if d is not None]
    return max(min(due) - step, 1) if due else None


def emit_due(sources, step, X, S, motion, active, mass, box, T, created, momentum):
    """Emit every mass due at or before ``step`` (state arrays and ``created``, the time each
    mass appeared, changed in place). ``momentum`` (D,) gains the momentum the free masses
    gain: m (v_a + v_jet), less the recoil −m v_jet where the object is free.

    Returns the energy put in (J): the emitted masses' kinetic energy plus the
    change of the objects' kinetic energy by the recoil.
    """
    energy = 0.0
    for source in sources:
        if source.anchor >= 0 and not active[source.anchor]:
            source.stop = min(source.stop, step * T)       # its object left the box
        while (due := source.due_step(T)) is not None and due <= step:
            i, put_in = _emit_one(source, X, S, motion, active, mass, box, T, momentum)
            created[i] = step * T
            energy += put_in
    return energy


def _emit_one(source, X, S, motion, active, mass, box, T, momentum):
    """Emit the next mass of the pool; returns its index and the energy put in (J)."""
    dim = X.shape[1]
    i = source.pool.pop(0)
    turn = _turn(source, X, box)
    offset, direction = turn @ source.offset, turn @ source.direction
    base = X[source.anchor] if source.anchor >= 0 else np.zeros(dim)
    carried = S[source.anchor] / T if source.anchor >= 0 else np.zeros(dim)
    jet = source.speed * _spread(direction, source.spread, source.rng)
    across = _nozzle(direction, source.width, source.rng)
    X[i] = wrap_positions((base + offset + across)[None], box)[0]
    S[i] = (carried + jet) * T
    motion[i], active[i] = FREE, True
    energy = 0.5 * mass[i] * float(np.sum((carried + jet) ** 2))
    source.impulse -= mass[i] * jet
    momentum += mass[i] * (carried + jet)
    members = source.recoil_members
    if len(members):
        momentum -= mass[i] * jet
        kick = -mass[i] * jet / mass[members].sum()
        before = 0.5 * np.sum(mass[members, None] * (S[members] / T) ** 2)
        S[members] += kick * T
        energy += 0.5 * np.sum(mass[members, None] * (S[members] / T) ** 2) - before
    source.emitted += 1
    return i, float(energy)


def remove_leaving(X, S, motion, active, mass, box, T, momentum):
    """Make the free masses beyond an open side of the box dormant; returns their indices and
    kinetic energy (J), and takes their momentum off ``momentum`` (D,)."""
    open_axes = ~box.periodic
    outside = np.any(((X < box.lower) | (X > box.upper))[:, open_axes], axis=1)
    leaving = np.flatnonzero(outside & active & (motion == FREE))
    energy = 0.5 * float(np.sum(mass[leaving, None] * (S[leaving] / T) ** 2))
    momentum -= np.sum(mass[leaving, None] * S[leaving], axis=0) / T
    motion[leaving], active[leaving] = DORMANT, False
    S[leaving] = 0.0
    return leaving, energy


def _turn(source, X, box):
    """Rotation matrix of the object's turn since t = 0 (identity without a turner)."""
    dim = X.shape[1]
    if source.turner < 0:
        return np.eye(dim)
    angle = _bearing(X, source.anchor, source.turner, box) - source.bearing
    c, s = math.cos(angle), math.sin(angle)
    return np.array([[c, -s], [s, c]])


def _spread(direction, spread, rng):
    """``direction`` turned by a random angle: uniform in ± spread/2 (2D), a uniform cone (3D)."""
    if spread == 0.0:
        return direction
    if len(direction) == 2:
        angle = rng.uniform(-0.5 * spread, 0.5 * spread)
        c, s = math.cos(angle), math.sin(angle)
        return np.array([c * direction[0] - s * direction[1], s * direction[0] + c * direction[1]])
    e1, e2 = _perpendiculars(direction)
    cos_polar = rng.uniform(math.cos(0.5 * spread), 1.0)
    azimuth = rng.uniform(0.0, 2 * math.pi)
    sin_polar = math.sqrt(1.0 - cos_polar ** 2)
    return cos_polar * direction + sin_polar * (math.cos(azimuth) * e1 + math.sin(azimuth) * e2)


def _nozzle(direction, width, rng):
    """A uniform random point across the nozzle: a segment (2D) or disc (3D) of ``width``."""
    if width == 0.0:
        return np.zeros(len(direction))
    if len(direction) == 2:
        return rng.uniform(-0.5, 0.5) * width * np.array([-direction[1], direction[0]])
    e1, e2 = _perpendiculars(direction)
    radius, angle = 0.5 * width * math.sqrt(rng.random()), rng.uniform(0.0, 2 * math.pi)
    return radius * (math.cos(angle) * e1 + math.sin(angle) * e2)


def _perpendiculars(direction):
    helper = np.eye(3)[np.argmin(np.abs(direction))]
    e1 = np.cross(direction, helper)
    e1 /= np.linalg.norm(e1)
    return e1, np.cross(direction, e1)


def _separation(points, origin, box):
    return minimum_image(np.atleast_2d(points) - origin, box.wrap, box.inv_wrap)


def _bearing(X, anchor, turner, box):
    d = _separation(X[turner][None], X[anchor], box)[0]
    return math.atan2(d[1], d[0])


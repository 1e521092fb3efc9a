"""Scene files: YAML → validated, normalised scene dict (SI units, defaults filled).

Every mistake is reported with its place (``file:line: key.path: message``)
before anything runs. ``load_scene(path, overrides)`` applies command-line
overrides such as ``interactions.viscous.z=2.5`` to the raw YAML first.
"""

import copy
import math
import os
import pathlib
import typing

import yaml

from ..constants import AXES
from ..errors import MifluidError
from ..memory import too_large
from .schema import (
    Context,
    Either,
    Flags,
    Named,
    Quantity,
    Record,
    Scalar,
    Sequence,
    Tagged,
    Vector,
    reference_markdown,
)

PROXIMITY_TYPES = {"buffer": ("elastic",), "viscous": ("viscous",),
                   "visco_elastic_buffer": ("elastic", "viscous")}


class Scene(dict):
    """A validated, normalised scene (SI units, defaults filled in)."""


class SceneError(MifluidError, ValueError):
    """A scene with mistakes; ``str()`` lists each with its place."""

    def __init__(self, problems, source="scene"):
        self.problems = problems
        self.source = source
        super().__init__("\n".join(f"{place}: {message}" for place, message in problems))


def _length(doc, default=None, positive=True):
    if default is None:
        return Quantity("length", doc, minimum=0.0, exclusive=positive)
    return Quantity("length", doc, default=default, minimum=0.0, exclusive=positive)


_SHAPE = Tagged({
    "disc": Record({"center": Vector("length", "centre of the disc"),
                    "radius": _length("radius of the disc")}, "a disc (2D) or ball (3D)"),
    "box": Record({"lower": Vector("length", "lower corner of the box"),
                   "upper": Vector("length", "upper corner of the box")}, "a box")},
    "a region of space")
_HOLES = Sequence(_SHAPE, "regions left empty, e.g. where an obstacle stands", default=[])
_REGION = {"lower": Vector("length", "lower corner of the region"),
           "upper": Vector("length", "upper corner of the region"),
           "holes": _HOLES,
           "within": Record({"center": Vector("length", "centre of the disc"),
                             "radius": _length("radius of the disc")},
                            "keep only the masses inside this disc (2D) or ball (3D), e.g. a solid "
                            "body cut from the fluid's own lattice", default=None)}

PLACEMENT = Tagged({
    "lattice": Record({**_REGION,
                       "spacing": _length("distance between neighbouring masses"),
                       "arrangement": Scalar(str, "square or hexagonal (triangular in 2D) lattice",
                                             default="square", choices=["square", "hex"]),
                       "jitter": Quantity("length", "uniform random displacement added to each site, "
                                          "at most this far on each axis", default=0.0, minimum=0.0)}),
    "random": Record({**_REGION, "count": Scalar(int, "number of masses, uniform in the region",
                                                 minimum=1)}),
    "points": Record({"positions": Sequence(Vector("length"), "one position per mass", min_items=1)}),
    "reserve": Record({"count": Scalar(int, "number of masses that sources may emit", minimum=1)},
                      "dormant masses that take no part until a source emits them (each at "
                      "most once: the count must cover the whole run)"),
    "cut": Record({"group": Scalar(str, "the group the masses are taken from (placed by any "
                                   "placement but reserve or cut)"),
                   "regions": Sequence(_SHAPE, "where: the masses of `group` inside any of "
                                       "these", min_items=1)},
                  "masses taken from another group where it lies at t = 0, after the scene's "
                  "`settle`: e.g. a solid body cut from the equilibrated fluid"),
    "ring": Record({"center": Vector("length", "centre of the ring"),
                    "radius": _length("radius of the ring"),
                    "count": Scalar(int, "number of masses, evenly spaced (2D: a circle; "
                                    "3D: a circle in the x-y plane)", minimum=1)}),
}, "where the group's masses start")

PATH = Tagged({
    "line": Record({"velocity": Vector("velocity", "constant velocity: X(t) = X(0) + v t")}),
    "circle": Record({"radius": _length("radius R"),
                      "frequency": Quantity("frequency", "turns per second f", minimum=0.0, exclusive=True),
                      "phase": Quantity("angle", "starting angle φ", default=0.0)},
                     "X(t) = X(0) + R (cos(2πft+φ) − cos φ, sin(2πft+φ) − sin φ) in the x-y plane"),
    "oscillation": Record({"amplitude": Vector("length", "amplitude vector A"),
                           "frequency": Quantity("frequency", "f", minimum=0.0, exclusive=True)},
                          "X(t) = X(0) + A sin(2πft)"),
    "swing": Record({"pivot": Vector("length", "the fixed point c it turns about"),
                     "amplitude": Quantity("angle", "largest angle A"),
                     "frequency": Quantity("frequency", "f", minimum=0.0, exclusive=True)},
                    "rotation by θ(t) = A sin(2πft) about the pivot, in the x-y plane"),
    "gesture": Record({"file": Scalar(str, "CSV with the header t,x,y[,angle] or NetCDF with "
                                           "those variables (s, m, m, rad), relative to the scene"),
                       "interpolation": Scalar(str, "samples joined by a natural cubic spline, or "
                                               "by straight lines (as mifluid play records)",
                                               default="cubic", choices=["cubic", "linear"])},
                      "a recorded motion: the group moves by p(t) − p(0) and turns by "
                      "angle(t) − angle(0) about its centroid"),
}, "prescribed motion of a driven group (every mass of it moves rigidly)")

GROUP = Record({
    "mass": Quantity("mass", "mass m of each mass of the group", minimum=0.0, exclusive=True),
    "motion": Scalar(str, "free (Newton's law), fixed (never moves) or driven (follows `path`)",
                     default="free", choices=["free", "fixed", "driven"]),
    "place": PLACEMENT,
    "velocity": Vector("velocity", "initial velocity of every mass (free groups)", default=None),
    "velocity_noise": Quantity("velocity", "standard deviation of a Gaussian velocity added per "
                               "mass and axis", default=0.0, minimum=0.0),
    "path": Tagged(PATH.variants, PATH.doc, default=None),
    "gravity": Vector("acceleration", "uniform acceleration g of a free group's masses (a body "
                      "force m g, e.g. [0, -9.81 m/s^2]); not along a periodic axis", default=None),
})

_BETWEEN = Sequence(Sequence(Scalar(str), min_items=2), "pairs of group names `[a, b]` the "
                    "interaction acts between (a may equal b)", min_items=1)
_K = Quantity("stiffness", "stiffness k", minimum=0.0)
_Z = Quantity("damping", "viscosity z", minimum=0.0)
_DE0 = _length("elastic threshold de0: repulsion k (de0 − r) while r < de0")
_DV0 = _length("viscous threshold dv0: damping −z dr/dt while r < dv0")
_TEMPERATURE = Quantity("energy", "temperature kT of the medium (J; 0: none): each pair within "
                        "dv0 also gets a random force σ ξ / √T along it, σ² = 2 z kT (DPD's "
                        "fluctuation-dissipation pair), which agitates the medium until each "
                        "free mass's velocity fluctuates by √(kT / m) per axis: a liquid or gas "
                        "instead of a soft solid at rest", default=0.0, minimum=0.0)

INTERACTION = Tagged({
    "buffer": Record({"between": _BETWEEN, "k": _K, "de0": _DE0},
                     "thresholded elastic (A.2)"),
    "viscous": Record({"between": _BETWEEN, "z": _Z, "dv0": _DV0, "temperature": _TEMPERATURE},
                      "thresholded viscous (A.3)"),
    "visco_elastic_buffer": Record({"between": _BETWEEN, "k": _K, "de0": _DE0, "z": _Z, "dv0": _DV0,
                                    "temperature": _TEMPERATURE},
                                   "A.2 and A.3 in parallel (A.4)"),
    "linear": Record({
        "between": _BETWEEN,
        "within": _length("link every pair of the named groups closer than this at t = 0"),
        "k": _K, "z": _Z,
        "d0": Either([Scalar(str, choices=["auto"]), _length("", positive=False)],
                     "rest length; auto: the initial distance of each pair", default="auto"),
    }, "linear visco-elastic links (A.1), F = (−k (r − d0) − z dr/dt) u12"),
}, "an interaction between groups")

SOURCE = Record({
    "group": Scalar(str, "the reserve group (place type reserve) whose masses it emits"),
    "object": Scalar(str, "the group it is mounted on: it moves and, in 2D, turns with that group "
                 "(its mass nearest to `position` and, for the turn, the one farthest from it); "
                 "a free group receives the recoil −m v_jet per emitted mass; none: fixed in space",
                 default=None),
    "position": Vector("length", "where it emits at t = 0"),
    "direction": Vector("number", "direction of the jet at t = 0 (normalised)"),
    "speed": Quantity("velocity", "speed of the emitted masses relative to the source",
                      minimum=0.0, exclusive=True),
    "rate": Quantity("frequency", "masses emitted per second (mass q at start + q / rate, "
                     "rounded up to a whole step)", minimum=0.0, exclusive=True),
    "spread": Quantity("angle", "full opening angle of the jet: each mass's direction is "
                       "turned by a uniform random angle within ± spread / 2 (3D: a cone)",
                       default=0.0, minimum=0.0),
    "width": Quantity("length", "width of the nozzle: each mass starts at a uniform random "
                      "point of a segment (3D: a disc) of this width across the jet",
                      default=0.0, minimum=0.0),
    "start": Quantity("time", "first emission", default=0.0, minimum=0.0),
    "stop": Quantity("time", "no emission after this time (default: the end of the run)",
                     default=None, minimum=0.0),
}, "emits masses of a reserve group as a jet")

FORCING = Record({
    "groups": Sequence(Scalar(str), "the free groups whose joint mean velocity is held (a fluid "
                       "and its marker particles, say)", min_items=1),
    "axis": Scalar(str, "the periodic axis along which it is held", choices=["x", "y", "z"]),
    "velocity": Quantity("velocity", "the held mass-weighted mean velocity U along the axis"),
    "region": Record({"lower": Vector("length", "lower corner of the region"),
                      "upper": Vector("length", "upper corner of the region")},
                     "held only in this box: the mean is that of the groups' masses inside it "
                     "at the end of the step, and only they are moved (a band of body force: "
                     "a jet held along its strip, a medium held at rest beside it)",
                     default=None),
    "refresh": Record({
        "time": Quantity("time", "relaxation time τ of each member's velocity", minimum=0.0,
                         exclusive=True),
        "temperature": Quantity("energy", "kT of the velocities it leaves (J): the medium's "
                                "own temperature, 0 for none", default=0.0, minimum=0.0)},
        "instead of the uniform change, each free member inside the region forgets its "
        "velocity: an exact Ornstein-Uhlenbeck step v' = V + e^(−T/τ) (v − V) + "
        "√(1 − e^(−2T/τ)) √(kT/m) ξ toward V (U along the axis, 0 across), ξ a unit "
        "Gaussian per mass, axis and step (counter-based): a band where the flow comes back "
        "uniform at its temperature, so the wake of a periodic box's obstacle does not come "
        "round to it (Rapaport & Clementi 1986 refreshed their inflow so); it may lie inside "
        "another forcing's region", default=None),
}, "holds the mean velocity of groups along a periodic axis: after every step each free mass "
   "of them gets the same velocity change U − Ū (a uniform body force, like a pressure "
   "gradient adjusted every step); its work is energy put in and its momentum the exchange "
   "'forcing'")

INITIAL_FLOW = Tagged({
    "double_shear_layer": Record({
        "groups": Sequence(Scalar(str), "the free groups that take the flow", min_items=1),
        "lower": _length("height y1 of the lower layer", positive=False),
        "upper": _length("height y2 of the upper layer (y1 < y2)", positive=False),
        "difference": Quantity("velocity", "velocity difference ΔU across each layer: vx = +ΔU/2 "
                               "between the layers, −ΔU/2 outside them"),
        "thickness": _length("vorticity thickness δω of each layer"),
        "seed": Quantity("number", "amplitude ε of the seed, a fraction of ΔU", default=0.0,
                         minimum=0.0),
        "wavelength": Quantity("length", "wavelength λ of the seed (along x)", default=None,
                               minimum=0.0, exclusive=True),
    }, "vx = (ΔU/2) [tanh(2 (y − y1)/δω) − tanh(2 (y − y2)/δω) − 1] and the seed "
       "vy = ε ΔU sin(2π x/λ) [e^(−((y − y1)/δω)²) − e^(−((y − y2)/δω)²)], added to the groups' "
       "velocities at t = 0: two tanh shear layers that fit a box periodic in y"),
}, "an initial velocity field added to groups' velocities")

SCENE = Record({
    "name": Scalar(str, "short name (default: the file name)", default=None),
    "description": Scalar(str, "what the scene shows", default=""),
    "dimension": Scalar(int, "2 or 3", choices=[2, 3]),
    "time_step": Either([Quantity("time", minimum=0.0, exclusive=True),
                         Scalar(str, choices=["auto"])],
                        "integration step T, or auto: the largest step, a whole fraction of "
                        "output_interval, whose probe agrees with the probe at T/4 within "
                        "time_step_error (kinetic and potential energy, each free group's "
                        "granular temperature, the force on each held group; "
                        "mifluid.engine.timestep)"),
    "time_step_error": Quantity("number", "with time_step: auto, the largest relative error "
                                "allowed against the step T/4", default=0.02, minimum=0.0,
                                exclusive=True),
    "time_step_probe": Quantity("time", "with time_step: auto, the simulated time of each "
                                "probe (at most the duration)", default=1.0, minimum=0.0,
                                exclusive=True),
    "integrator": Scalar(str, "cordis: the paper's X(n+1) = 2 X(n) − X(n−1) + T² F(n)/m with "
                         "backward-difference velocities; verlet: velocity Verlet with a "
                         "predicted velocity (DPD-VV); exponential_viscous: cordis with each "
                         "mass's damping integrated exponentially (no viscous step limit, momentum "
                         "conserved only as T → 0, no temperature); verlet supports neither "
                         "sources nor gravity",
                         default="cordis", choices=["cordis", "verlet", "exponential_viscous"]),
    "duration": Quantity("time", "simulated time", minimum=0.0, exclusive=True),
    "output_interval": Quantity("time", "time between stored frames (rounded to whole steps)",
                                minimum=0.0, exclusive=True),
    "seed": Scalar(int, "seed of every random choice (placement jitter, noise)", default=0, minimum=0),
    "settle": Quantity("time", "before t = 0, the scene's placed groups run this long at rest "
                       "with their interactions (no forcing, sources, paths, initial flow or "
                       "group velocities; cut groups still part of the group they are cut "
                       "from, driven ones held): the free masses start where they settled, with "
                       "the velocities they settled to plus their group's velocity "
                       "(mifluid.engine.settle)", default=0.0, minimum=0.0),
    "box": Record({
        "lower": Vector("length", "lower corner"),
        "upper": Vector("length", "upper corner"),
        "periodic": Flags("per axis: periodic (wraps) or open (masses may leave)", default=None),
        "outflow": Scalar(str, "a free mass that leaves the box across an open side is kept, "
                          "or removed (its values are missing from then on)", default="keep",
                          choices=["keep", "remove"]),
    }, "the simulation domain"),
    "groups": Named(GROUP, "the kinds of masses", min_items=1),
    "interactions": Named(INTERACTION, "the interactions (LIA)", default={}),
    "sources": Named(SOURCE, "particle sources", default={}),
    "forcing": Named(FORCING, "held mean velocities that drive a flow along a periodic axis",
                     default={}),
    "initial_flow": Tagged(INITIAL_FLOW.variants, INITIAL_FLOW.doc, default=None),
})


MOST_YAML_NODES = 1_000_000   # a scene's document, its aliases expanded (a real one: < 10⁴)
MOST_STEPS = 1e12             # time steps in one run


def _marks(node, path="", marks=None, seen=None):
    """Map each key path of a composed YAML node to its 1-based line number. A node reached
    again through an alias is not walked again (its lines are those of its anchor; the
    alias's own path resolves to the alias's key)."""
    marks = {} if marks is None else marks
    seen = set() if seen is None else seen
    marks.setdefault(path, node.start_mark.line + 1)
    if id(node) in seen:
        return marks
    seen.add(id(node))
    if isinstance(node, yaml.MappingNode):
        for key, value in node.value:
            child = f"{path}.{key.value}" if path else str(key.value)
            marks[child] = key.start_mark.line + 1
            _marks(value, child, marks, seen)
    elif isinstance(node, yaml.SequenceNode):
        for index, value in enumerate(node.value):
            _marks(value, f"{path}[{index}]", marks, seen)
    return marks


def _document_problems(node, label):
    """What PyYAML accepts but a scene must not have: a key given twice in one mapping (YAML
    keeps the last silently), and aliases that expand the document beyond
    :data:`MOST_YAML_NODES` nodes (nested anchors, "billion laughs"). Each node is visited
    once: the expanded size is summed over shared nodes without expanding them."""
    problems, sizes = [], {}

    def size(n):
        if id(n) in sizes:
            return sizes[id(n)]
        sizes[id(n)] = 1                     # a recursive alias counts once
        children = ([part for pair in n.value for part in pair]
                    if isinstance(n, yaml.MappingNode) else
                    n.value if isinstance(n, yaml.SequenceNode) else [])
        if isinstance(n, yaml.MappingNode):
            first = {}
            for key, _ in n.value:
                line = key.start_mark.line + 1
                if isinstance(key, yaml.ScalarNode) and key.value in first:
                    problems.append((f"{label}:{line}", f"key {key.value!r} is given twice "
                                     f"(also on line {first[key.value]}); YAML would keep the "
                                     f"last without a word"))
                first.setdefault(key.value, line)
        sizes[id(n)] = min(1 + sum(size(c) for c in children), 10 * MOST_YAML_NODES)
        return sizes[id(n)]

    if size(node) > MOST_YAML_NODES:
        problems.append((label, f"the document expands to more than {MOST_YAML_NODES:,} YAML "
                         f"nodes through its anchors and aliases: refused (a scene needs "
                         f"thousands)"))
    return problems


def _place(path, marks, source):
    """Where the nearest enclosing path was set: its line in the file, or the ``--set``
    option that set it."""
    probe = path
    while probe:
        if probe in marks:
            mark = marks[probe]
            return mark if isinstance(mark, str) else f"{source}:{mark}"
        probe = probe.rsplit(".", 1)[0] if "." in probe else (probe.split("[")[0] if "[" in probe else "")
    return source


def apply_override(raw, assignment):
    """Apply ``a.b.c=VALUE`` (VALUE read as YAML) to the raw scene dict, in place.

    ``a.b.c=null`` removes the entry (an interaction, an optional key)."""
    if "=" not in assignment:
        raise SceneError([("--set", f"{assignment!r} is not KEY=VALUE")])
    key, text = assignment.split("=", 1)
    parts = key.strip().split(".")
    target = raw
    for depth, part in enumerate(parts[:-1]):
        if not isinstance(target, dict) or part not in target:
            where = ".".join(parts[:depth + 1])
            raise SceneError([(f"--set {key}", f"{where!r} is not in the scene")])
        target = target[part]
    if not isinstance(target, dict):
        raise SceneError([(f"--set {key}", f"{'.'.join(parts[:-1])!r} is not a mapping")])
    try:
        value = yaml.safe_load(text)
    except yaml.YAMLError as error:
        raise SceneError([(f"--set {key}", f"{text!r} is not a YAML value: "
                                           f"{getattr(error, 'problem', None) or error}")]) from None
    if value is None:
        if parts[-1] not in target:
            raise SceneError([(f"--set {key}", f"{key!r} is not in the scene: nothing to remove")])
        del target[parts[-1]]
    else:
        target[parts[-1]] = value


def load_scene(source: "str | os.PathLike | dict", overrides: "typing.Sequence[str]" = ()) -> "Scene":
    """Read, override and validate a scene from a YAML path or a dict."""
    marks: dict = {}
    if isinstance(source, dict):
        raw, name, label = copy.deepcopy(source), "scene", "scene"
    else:
        path = pathlib.Path(source)
        label = str(path)
        try:
            text = path.read_text(encoding="utf-8")
        except OSError as error:
            raise SceneError([(label, f"cannot read the scene: {error.strerror}")]) from None
        except UnicodeDecodeError:
            raise SceneError([(label, "not a text file (a scene is YAML in UTF-8)")]) from None
        try:
            node = yaml.compose(text)
            problems = _document_problems(node, label) if node is not None else []
            if problems:
                raise SceneError(problems)
            raw = yaml.safe_load(text)
        except RecursionError:
            raise SceneError([(label, "nested too deeply to be a scene")]) from None
        except yaml.YAMLError as error:
            mark = getattr(error, "problem_mark", None)
            place = f"{label}:{mark.line + 1}" if mark else label
            raise SceneError([(place, f"not valid YAML: {getattr(error, 'problem', error)}")]) from None
        marks = _marks(node) if node is not None else {}
        name = path.stem
    if not isinstance(raw, dict):
        raise SceneError([(label, "a scene must be a YAML mapping")])
    for assignment in overrides:
        apply_override(raw, assignment)
        key = assignment.split("=", 1)[0].strip()
        for path in [p for p in marks if p.startswith(key + ".") or p.startswith(key + "[")]:
            del marks[path]                     # replaced with the option's value
        marks[key] = f"--set {assignment.strip()}"
    base = pathlib.Path(source).parent if not isinstance(source, dict) else pathlib.Path.cwd()
    scene = validate_scene(raw, label, marks, base)
    if scene["name"] is None:
        scene["name"] = name
    return scene


def validate_scene(raw, label="scene", marks=None, base=None):
    """Check a raw scene dict; return it normalised or raise :class:`SceneError`.

    ``base``: the folder that relative file names (gestures) start from
    (default: the working directory)."""
    marks = marks or {}
    ctx = Context()
    ctx.base = pathlib.Path.cwd() if base is None else pathlib.Path(base)
    if raw.get("dimension") in (2, 3):
        ctx.dimension = raw["dimension"]
    scene = SCENE.validate(raw, "", ctx)
    if not ctx.problems:
        _check_meaning(scene, ctx)
    if ctx.problems:
        raise SceneError([(f"{_place(path, marks, label)}: {path}", message)
                          for path, message in ctx.problems], label)
    return Scene(scene)


def _check_meaning(scene, ctx):
    """Checks across fields: group names, box size, paths of driven groups."""
    box = scene["box"]
    if box["periodic"] is None:
        box["periodic"] = [False] * scene["dimension"]
    for axis, (lo, hi) in enumerate(zip(box["lower"], box["upper"])):
        if hi <= lo:
            ctx.problem(f"box.upper[{axis}]", f"must be above box.lower[{axis}] = {lo:g} m, got {hi:g} m")
    auto = scene["time_step"] == "auto"
    if not auto and scene["output_interval"] < scene["time_step"]:
        ctx.problem("output_interval", "must be at least one time step")
    steps = 0 if auto else scene["duration"] / scene["time_step"]
    if not steps <= MOST_STEPS:
        ctx.problem("duration", f"duration / time_step = {steps:.3g} steps, more than "
                    f"{MOST_STEPS:.0e} (about a day at 10⁷ steps/s): check the units")
    if scene["settle"] and auto:
        ctx.problem("settle", "settling needs a time step (time_step: auto would settle the "
                    "fluid anew at each probe's step)")
    for name, group in scene["groups"].items():
        here = f"groups.{name}"
        if group["motion"] == "driven" and group["path"] is None:
            ctx.problem(f"{here}.path", "a driven group needs a path")
        if group["motion"] != "driven" and group["path"] is not None:
            ctx.problem(f"{here}.path", f"only a driven group has a path (motion is {group['motion']})")
        if group["path"] is not None and group["path"]["type"] == "gesture":
            _check_gesture(group["path"], f"{here}.path.file", ctx)
        if group["velocity"] is None:
            group["velocity"] = [0.0] * scene["dimension"]
        if group["gravity"] is not None:
            if group["motion"] != "free":
                ctx.problem(f"{here}.gravity", f"only a free group falls (motion is {group['motion']})")
            for axis, (g, periodic) in enumerate(zip(group["gravity"], box["periodic"])):
                if g != 0 and periodic:
                    ctx.problem(f"{here}.gravity[{axis}]", "gravity along a periodic axis has no "
                                "potential energy; make the axis open")
        place = group["place"]
        if place["type"] in ("lattice", "random"):
            for axis, (lo, hi) in enumerate(zip(place["lower"], place["upper"])):
                if hi < lo:
                    ctx.problem(f"{here}.place.upper[{axis}]", f"must not be below lower[{axis}]")
        if place["type"] == "ring" and scene["dimension"] not in (2, 3):
            ctx.problem(f"{here}.place", "a ring needs 2 or 3 dimensions")
        if place["type"] == "cut":
            source = scene["groups"].get(place["group"])
            if source is None or source["place"]["type"] in ("cut", "reserve"):
                placed = [other for other, entry in scene["groups"].items()
                          if entry["place"]["type"] not in ("cut", "reserve")]
                ctx.problem(f"{here}.place.group", f"must name a group placed by a lattice, "
                            f"random, points or ring placement; such groups: "
                            f"{', '.join(placed) or 'none'}")
    _check_size(scene, ctx)
    for name, interaction in scene["interactions"].items():
        for index, pair in enumerate(interaction["between"]):
            if len(pair) != 2:
                ctx.problem(f"interactions.{name}.between[{index}]", f"must name two groups, got {pair!r}")
            for group in pair:
                if group not in scene["groups"]:
                    ctx.problem(f"interactions.{name}.between[{index}]",
                                f"undefined group {group!r}; groups are {', '.join(scene['groups'])}")
    _check_forcing(scene, ctx)
    _check_initial_flow(scene, ctx)
    if scene["integrator"] == "verlet":
        if scene["sources"]:
            ctx.problem("integrator", "verlet does not support sources (use cordis or "
                        "exponential_viscous)")
        if any(group["gravity"] is not None for group in scene["groups"].values()):
            ctx.problem("integrator", "verlet does not support gravity (use cordis or "
                        "exponential_viscous)")
    if scene["integrator"] == "exponential_viscous":
        for name, entry in scene["interactions"].items():
            if entry.get("temperature"):
                # its gain φ(x) = (1 − e^−x) / x would scale the random impulse as well as the
                # damping: the fluid would hold about 2 tanh(x/2) / x of the temperature asked
                ctx.problem(f"interactions.{name}.temperature", "exponential_viscous does not "
                            "integrate a random force consistently with its damping (the "
                            "temperature it holds would be off); use cordis or verlet")
    if not ctx.problems:
        _check_overlaps(scene, ctx)
        _check_periodic_box(scene, ctx)
        _check_sources(scene, ctx)


def _check_free_groups(scene, names, where, ctx):
    """Each of ``names`` (listed at ``where``) is a free group of the scene."""
    for index, name in enumerate(names):
        group = scene["groups"].get(name)
        if group is None:
            ctx.problem(f"{where}[{index}]", f"undefined group {name!r}; groups are "
                        f"{', '.join(scene['groups'])}")
        elif group["motion"] != "free":
            ctx.problem(f"{where}[{index}]", f"only a free group takes part (motion is "
                        f"{group['motion']})")


def _check_forcing(scene, ctx):
    """A forcing holds free groups along a periodic axis of the scene, in a region inside the
    box or everywhere; a group is held along an axis once, or in regions that do not overlap
    (a refreshing band may lie in any)."""
    held = {}                             # (group, axis) → the regions it is held in so far
    box = scene["box"]
    for name, forcing in scene["forcing"].items():
        here = f"forcing.{name}"
        axis = AXES.index(forcing["axis"])
        if axis >= scene["dimension"]:
            ctx.problem(f"{here}.axis", f"a {scene['dimension']}D scene has no axis "
                        f"{forcing['axis']!r}")
        elif not box["periodic"][axis]:
            ctx.problem(f"{here}.axis", f"must be a periodic axis of the box (box.periodic[{axis}] "
                        "is false): a held mean flow along an open axis leaves the box")
        region = forcing["region"]
        if region is not None:
            for a, (lo, hi) in enumerate(zip(region["lower"], region["upper"])):
                if not box["lower"][a] <= lo < hi <= box["upper"][a]:
                    ctx.problem(f"{here}.region", f"axis {AXES[a]}: needs box.lower ≤ lower < "
                                f"upper ≤ box.upper ({box['lower'][a]:g} ≤ {lo:g} < {hi:g} ≤ "
                                f"{box['upper'][a]:g} m)")
        _check_free_groups(scene, forcing["groups"], f"{here}.groups", ctx)
        if forcing["refresh"] is not None:
            continue                      # a band that forgets velocities holds no mean
        for index, member in enumerate(forcing["groups"]):
            regions = held.setdefault((member, axis), [])
            if any(_overlap(region, other) for other in regions):
                ctx.problem(f"{here}.groups[{index}]", f"group {member!r} is already held along "
                            f"{forcing['axis']}" + (" in a region that overlaps this one"
                                                    if region and all(regions) else ""))
            regions.append(region)


def _overlap(region, other):
    """Whether two forcing regions (None: the whole box) share a volume."""
    if region is None or other is None:
        return True
    return all(lo < other_hi and other_lo < hi for lo, hi, other_lo, other_hi in
               zip(region["lower"], region["upper"], other["lower"], other["upper"]))


def _check_initial_flow(scene, ctx):
    """The initial flow names free groups; its layers are ordered; a seed has a wavelength."""
    flow = scene["initial_flow"]
    if flow is None:
        return
    _check_free_groups(scene, flow["groups"], "initial_flow.groups", ctx)
    if flow["upper"] <= flow["lower"]:
        ctx.problem("initial_flow.upper", f"must be above lower = {flow['lower']:g} m")
    if flow["seed"] > 0 and flow["wavelength"] is None:
        ctx.problem("initial_flow.wavelength", "a seed needs its wavelength")


def _check_overlaps(scene, ctx):
    """Two proximity interactions of the same kind on one pair of groups are ambiguous."""
    seen = {}
    for name, interaction in scene["interactions"].items():
        for part in PROXIMITY_TYPES.get(interaction["type"], ()):
            for pair in interaction["between"]:
                key = (part, frozenset(pair))
                if key in seen:
                    ctx.problem(f"interactions.{name}.between",
                                f"groups {pair[0]}–{pair[1]} already have a {part} part "
                                f"from interactions.{seen[key]}")
                seen[key] = name


def _check_sources(scene, ctx):
    """Sources emit reserve groups of free masses, from existing groups, within the reserve."""
    groups = scene["groups"]
    reserves = {name for name, group in groups.items() if group["place"]["type"] == "reserve"}
    emitted = dict.fromkeys(reserves, 0)
    for name, source in scene["sources"].items():
        here = f"sources.{name}"
        if source["group"] not in reserves:
            ctx.problem(f"{here}.group", f"must name a reserve group (place type reserve); "
                        f"reserve groups: {', '.join(sorted(reserves)) or 'none'}")
        else:
            stop = scene["duration"] if source["stop"] is None else min(source["stop"],
                                                                        scene["duration"])
            if stop >= source["start"]:
                emitted[source["group"]] += int(math.floor((stop - source["start"]) * source["rate"]
                                                           + 1e-9)) + 1
        if source["object"] is not None and (source["object"] not in groups
                                             or source["object"] in reserves):
            ctx.problem(f"{here}.object", f"must name a group that is not a reserve; groups: "
                        f"{', '.join(sorted(set(groups) - reserves))}")
        if not any(source["direction"]):
            ctx.problem(f"{here}.direction", "must not be the zero vector")
    for name in sorted(reserves):
        if groups[name]["motion"] != "free":
            ctx.problem(f"groups.{name}.motion", "a reserve group's masses are free once emitted")
        count = groups[name]["place"]["count"]
        if emitted[name] == 0:
            ctx.problem(f"groups.{name}.place", "no source emits this reserve group")
        elif emitted[name] > count:
            ctx.problem(f"groups.{name}.place.count", f"the sources emit {emitted[name]} masses "
                        f"of this group during the run, the reserve holds {count}")
    for name, interaction in scene["interactions"].items():
        if interaction["type"] == "linear":
            for index, pair in enumerate(interaction["between"]):
                if set(pair) & reserves:
                    ctx.problem(f"interactions.{name}.between[{index}]", "linear links are made "
                                "at t = 0 and cannot join a reserve group's masses")


BYTES_PER_MASS = 2048         # state, neighbour list and cells of one mass (about)


def placed_count(place, dimension):
    """How many masses a placement makes (a lattice: its sites, holes and ``within`` not
    subtracted); None where a value it needs is missing (an invalid value, named elsewhere)."""
    needed = {"points": ["positions"], "lattice": ["lower", "upper", "spacing", "arrangement"]}
    if any(place.get(key) is None for key in needed.get(place["type"], ["count"])):
        return None
    if place["type"] == "points":
        return len(place["positions"])
    if place["type"] != "lattice":
        return place["count"]
    steps = [place["spacing"]] * dimension
    if place["arrangement"] == "hex":
        steps[1] *= math.sqrt(3) / 2
        if dimension == 3:
            steps[2] *= math.sqrt(2 / 3)
    return math.prod(math.floor((hi - lo) / step + 1e-9) + 1
                     for lo, hi, step in zip(place["lower"], place["upper"], steps))


def frame_steps(interval, time_step):
    """The steps between stored frames: the output interval (s) in whole time steps (s), at
    least one; a run's frames are at the steps that are multiples of it."""
    return max(1, int(round(interval / time_step)))


def frame_schedule(scene):
    """How a scene's frames fall: (steps between frames, the interval they make in s, a note
    when that is not the interval asked, else None)."""
    every = frame_steps(scene["output_interval"], scene["time_step"])
    actual = every * scene["time_step"]
    asked = scene["output_interval"]
    note = None
    if abs(actual - asked) > 1e-9 * asked:
        other = every + 1 if asked > actual else every - 1
        note = (f"output_interval {asked:.6g} s is {asked / scene['time_step']:.6g} steps of "
                f"{scene['time_step']:.6g} s: frames every {every} steps, {actual:.6g} s"
                + (f" ({other} steps would be {other * scene['time_step']:.6g} s)" if other
                   else ""))
    return every, actual, note


def _check_size(scene, ctx):
    """Refuse a scene whose masses and frames would not fit in this machine's memory: every
    mass's state (:data:`BYTES_PER_MASS`) and its positions and velocities in every frame."""
    counts = {name: placed_count(group["place"], scene["dimension"])
              for name, group in scene["groups"].items() if group["place"] is not None}
    counts = {name: count for name, count in counts.items() if count is not None}
    if not counts:
        return
    frames = math.floor(scene["duration"] / scene["output_interval"]) + 1
    needed = sum(counts.values()) * (BYTES_PER_MASS + frames * 16 * scene["dimension"])
    largest = max(counts, key=counts.get)
    reason = too_large(needed, f"{sum(counts.values()):.3g} masses ({largest}: "
                               f"{counts[largest]:.3g}) over {frames} frames")
    if reason is not None:
        ctx.problem(f"groups.{largest}.place", reason)


def _check_gesture(path, where, ctx):
    """Resolve a gesture file against the scene's folder and read it once (the problems named)."""
    from .gestures import read_gesture
    file = ctx.base / path["file"]
    if not file.is_file():
        ctx.problem(where, f"no such gesture file: {file}")
        return
    try:
        read_gesture(file)
    except ValueError as error:
        ctx.problem(where, str(error))
        return
    path["file"] = str(file.resolve())


def proximity_cutoff(scene):
    """Largest threshold of any proximity interaction (0 if there are none), m."""
    cutoff = 0.0
    for interaction in scene["interactions"].values():
        cutoff = max(cutoff, interaction.get("de0", 0.0) if "elastic" in
                     PROXIMITY_TYPES.get(interaction["type"], ()) else 0.0,
                     interaction.get("dv0", 0.0) if "viscous" in
                     PROXIMITY_TYPES.get(interaction["type"], ()) else 0.0)
    return cutoff


def _check_periodic_box(scene, ctx):
    """A periodic axis must be at least twice the cutoff (unique minimum image)."""
    cutoff = proximity_cutoff(scene)
    box = scene["box"]
    for axis, periodic in enumerate(box["periodic"]):
        length = box["upper"][axis] - box["lower"][axis]
        if periodic and length < 2.0 * cutoff:
            ctx.problem(f"box.upper[{axis}]", f"a periodic axis must be at least twice the largest "
                        f"interaction threshold ({2 * cutoff:g} m), got {length:g} m")


def scene_reference():
    """The Markdown reference page of the scene format (docs/scenes.md)."""
    intro = ("A scene is a YAML file. Quantities are numbers in SI units or strings with a unit "
             "(`\"9 cm\"`, `\"1/1050 s\"`, `\"5 N*s/m\"`). Every key is checked before a run: an "
             "unknown key, a missing value, a wrong unit or an impossible value is reported with "
             "its line. Any value can be overridden from the command line with "
             "`--set key.path=VALUE`, and removed with `--set key.path=null`. Commented examples: "
             "`config/scenes/`.\n\n"
             "Interaction types: `buffer` (A.2, thresholded elastic), `viscous` (A.3, thresholded "
             "viscous, `dr/dt` projected: u12 · (X12(n) − X12(n−1)) / T), `visco_elastic_buffer` "
             "(A.4, both), `linear` (A.1, explicit links made at t = 0 between masses closer than "
             "`within`). Forces on mass 1, with u12 = (X1 − X2)/r; mass 2 gets the opposite.")
    return reference_markdown(SCENE, "Scene file reference", intro)

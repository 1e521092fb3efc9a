"""The minimal-model search, made systematic: every single simplification of a scene.

The paper simplifies a model until the phenomenon disappears (§1.4). Here the
simplifications of a scene are enumerated up front, each as a list of
``--set`` overrides:

- ``no_NAME``: the interaction NAME removed;
- ``linear_NAME``: a thresholded interaction (buffer, viscous, visco-elastic
  buffer) made linear: links, made at t = 0 between the masses closer than
  its largest threshold, with the same k and z (rest length de0 for an
  elastic part, else the initial distance);
- ``athermal_NAME``: the temperature of the viscous interaction NAME removed (its random
  force: the medium at zero temperature again), so that temperature is an addition searched
  like pressure;
- ``half_particles``: every free group with half as many masses (lattice
  spacing × 2^(1/D), random count / 2), the same region;
- ``no_perturbation``: the experiment's own overrides that remove its
  perturbation (e.g. the colliding mass of E2).

A model is minimal for a phenomenon when it shows it and every
simplification loses it. :func:`plan` turns the workflow configuration
into the list of runs (experiment, case, seed, overrides).
"""

import pathlib

from ..errors import InputError
from ..scene import load_scene
from .resolution import refined

THRESHOLDED = ("buffer", "viscous", "visco_elastic_buffer")
SEPARATOR = "~"          # case name of a simplification: VARIANT~SIMPLIFICATION


def linearised(name, entry):
    """Overrides turning the thresholded interaction ``name`` into linear links (which carry
    no temperature: a thermal viscous pair loses its random force with its threshold)."""
    prefix = f"interactions.{name}"
    within = max(entry.get("de0", 0.0), entry.get("dv0", 0.0))
    rest = repr(entry["de0"]) if "de0" in entry else "auto"
    removed = [f"{prefix}.{key}=null" for key in ("de0", "dv0") if key in entry]
    removed += [f"{prefix}.temperature=null"] if entry.get("temperature") else []
    return [f"{prefix}.type=linear", f"{prefix}.within={within!r}",
            f"{prefix}.k={entry.get('k', 0.0)!r}", f"{prefix}.z={entry.get('z', 0.0)!r}",
            f"{prefix}.d0={rest}"] + removed


def half_particles(scene):
    """Overrides halving the number of masses of every free group placed on a lattice or at random."""
    factor = 2.0 ** (1.0 / scene["dimension"])
    overrides = []
    for name, group in scene["groups"].items():
        place = group["place"]
        if group["motion"] != "free":
            continue
        if place["type"] == "lattice":
            overrides.append(f"groups.{name}.place.spacing={place['spacing'] * factor!r}")
        elif place["type"] == "random":
            overrides.append(f"groups.{name}.place.count={max(1, place['count'] // 2)}")
    return overrides


def simplifications(scene, perturbation=()):
    """Every single simplification of a (validated) scene: {name: [override, ...]}."""
    out = {}
    for name, entry in scene["interactions"].items():
        out[f"no_{name}"] = [f"interactions.{name}=null"]
        if entry["type"] in THRESHOLDED:
            out[f"linear_{name}"] = linearised(name, entry)
        if entry.get("temperature"):
            out[f"athermal_{name}"] = [f"interactions.{name}.temperature=null"]
    halved = half_particles(scene)
    if halved:
        out["half_particles"] = halved
    if perturbation:
        out["no_perturbation"] = list(perturbation)
    return out


def searched(variant, profile):
    """Whether a variant's simplifications run under ``profile``: its ``search`` is true or
    names the profile."""
    wanted = variant.get("search", False)
    return wanted is True or (isinstance(wanted, list) and profile in wanted)


def flattened(overrides):
    """A variant's overrides in order, its nested lists (YAML aliases of another variant's)
    spliced in place."""
    return [item for entry in overrides
            for item in (flattened(entry) if isinstance(entry, list) else [entry])]


def plan(config, root="."):
    """The runs of the workflow: a dict ``(experiment, case) -> run`` for the chosen profile.

    A run is a dict with ``scene`` (path), ``variant``, ``simplification``
    (None for a variant itself), ``overrides`` (profile, then variant, then
    simplification), ``seeds``, ``regime`` (the experiment's target regime
    updated by the variant's, None without one), ``analysis`` (the experiment's analysis
    options updated by the variant's) and ``engine`` (the variant's, else the
    profile's, else mifluid). Simplifications are enumerated
    for the variants marked ``search: true`` or whose ``search`` lists the profile.
    ``seeds`` are the profile's; a variant whose regime bounds a phenomenon runs the
    profile's ``regime_seeds`` where it has them (a verdict inside a regime is a property of
    the flow, not of one realisation) unless its ``one_seed`` says why not, and its
    simplifications too (one outside the regime costs nothing more: with
    ``search_outside_regime: false`` it is not run). A variant with ``only`` runs under the
    profiles it lists. ``only_experiments`` (a list, default every experiment) keeps those
    experiments alone. A variant with ``refine_fluid`` runs its regime group's fluid refined
    by its ``factor`` (:func:`.resolution.refined`, its overrides after the variant's).
    ``keeps``: the variant whose regime a run keeps by re-choosing its z and k (a
    simplification's variant, a refined variant's ``regime_of``; None for the others), and
    ``refine_factor`` the refinement (1 for the others).
    """
    profile = config["profiles"][config["profile"]]
    chosen = config.get("only_experiments")
    unknown = sorted(set(chosen or ()) - set(config["experiments"]))
    if unknown:
        raise InputError(f"config: only_experiments: {', '.join(unknown)} not among the "
                         f"experiments ({', '.join(config['experiments'])})")
    runs = {}
    for experiment, spec in config["experiments"].items():
        if chosen is not None and experiment not in chosen:
            continue
        base = list(spec.get("profiles", {}).get(config["profile"], []))
        for variant, entry in spec["variants"].items():
            if config["profile"] not in entry.get("only", [config["profile"]]):
                continue
            reference = entry.get("feedback", {}).get("reference")
            if reference is not None and reference not in spec["variants"]:
                raise InputError(f"config: experiments.{experiment}.variants.{variant}.feedback."
                                 f"reference: {reference!r} is not a variant of {experiment}")
            overrides = base + flattened(entry.get("overrides", []))
            regime = {**spec.get("regime", {}), **entry.get("regime", {})} or None
            refine = entry.get("refine_fluid")
            if refine is not None:
                if refine["regime_of"] not in spec["variants"]:
                    raise InputError(f"config: experiments.{experiment}.variants.{variant}."
                                     f"refine_fluid.regime_of: {refine['regime_of']!r} is not a "
                                     f"variant of {experiment}")
                overrides += refined(load_scene(pathlib.Path(root) / spec["scene"], overrides),
                                     spec["regime"]["group"], refine["factor"])
            bounded = bool((regime or {}).get("phenomena")) and "one_seed" not in entry
            common = {"experiment": experiment, "scene": spec["scene"], "variant": variant,
                      "seeds": profile.get("regime_seeds", profile["seeds"]) if bounded
                      else profile["seeds"], "regime": regime,
                      "analysis": {**spec.get("analysis", {}), **entry.get("analysis", {})},
                      "engine": entry.get("engine", profile.get("engine", "mifluid"))}
            runs[experiment, variant] = {
                **common, "simplification": None, "overrides": overrides,
                "keeps": refine["regime_of"] if refine else None,
                "refine_factor": refine["factor"] if refine else 1.0}
            if not searched(entry, config["profile"]):
                continue
            scene = load_scene(pathlib.Path(root) / spec["scene"], overrides)
            for name, extra in simplifications(scene, spec.get("perturbation", [])).items():
                runs[experiment, f"{variant}{SEPARATOR}{name}"] = {
                    **common, "simplification": name, "overrides": overrides + extra,
                    "keeps": variant, "refine_factor": 1.0}
    return runs

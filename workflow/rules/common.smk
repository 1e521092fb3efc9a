# Helpers of the workflow (no rules here): the run plan, input functions and code hashes.
import pathlib

import mifluid
from mifluid.analysis.criteria.wake import contact_distance
from mifluid.errors import InputError
from mifluid.scene import load_scene
from mifluid.study.search import plan

PROFILE = config["profiles"][config["profile"]]
RUNS = plan(config)
EXPERIMENTS = list(dict.fromkeys(e for e, _ in RUNS))   # those with a run in this profile
ENV = "../envs/mifluid.yaml"       # every rule's environment (relative to the rule files)
CONVERGENCE = PROFILE.get("convergence")   # a street against the fluid's resolution, or None
ST_SPLIT = PROFILE.get("st_split")         # which ingredient moves a street's St, or None
REYNOLDS_CURVE = PROFILE.get("reynolds_curve")   # a wake against Re, or None


def source_hash(*parts):
    """Hash of every Python file of the named mifluid subpackages and modules: a rule with it
    in its params reruns when that code changes."""
    import hashlib
    package = pathlib.Path(mifluid.__file__).parent
    digest = hashlib.sha256()
    for part in parts:
        path = package / part
        for file in sorted(path.rglob("*.py")) if path.is_dir() else [path]:
            digest.update(file.relative_to(package).as_posix().encode())
            digest.update(file.read_bytes())
    return digest.hexdigest()[:16]


# what every layer stands on: the package's root modules, the input layer, the file format
_BASE = [p.name for p in pathlib.Path(mifluid.__file__).parent.glob("*.py")] + ["scene", "io"]
ENGINE_CODE = source_hash(*_BASE, "engine")
ANALYSIS_CODE = source_hash(*_BASE, "analysis", "refine")
STUDY_CODE = source_hash(*_BASE, "engine", "analysis", "refine", "study")


def run_files(pattern, search=None):
    """Every (experiment, case, seed) of the plan in ``pattern``; search: only variants (False)
    or only simplifications (True)."""
    return [pattern.format(experiment=e, case=c, seed=s)
            for (e, c), run in RUNS.items() for s in run["seeds"]
            if search is None or (run["simplification"] is not None) == search]


def experiments_with(predicate):
    """The experiments of this profile whose config entry satisfies ``predicate``."""
    return [e for e in EXPERIMENTS if predicate(config["experiments"][e])]


def experiment_files(folder, suffix):
    """Input function: the first seed of every variant of the wildcard's experiment, as
    ``results/FOLDER/EXPERIMENT/VARIANT/seedN.SUFFIX``."""
    def files(wildcards):
        return [f"results/{folder}/{e}/{case}/seed{run['seeds'][0]}.{suffix}"
                for (e, case), run in RUNS.items()
                if e == wildcards.experiment and run["simplification"] is None]
    return files


experiment_runs = experiment_files("runs", "nc")
experiment_fields = experiment_files("fields", "nc")
experiment_criteria = experiment_files("criteria", "json")


def analysis_options(wildcards):
    """The case's analysis options (the experiment's, updated by its variant's)."""
    return RUNS[wildcards.experiment, wildcards.case]["analysis"]


def feedback_spec(wildcards):
    """The case's feedback entry (object, reference variant), or {}."""
    variant = RUNS[wildcards.experiment, wildcards.case]["variant"]
    return config["experiments"][wildcards.experiment]["variants"][variant].get("feedback", {})


def scene_file(wildcards):
    """The case's base scene: an input, so that editing it reruns the case."""
    return RUNS[wildcards.experiment, wildcards.case]["scene"]


def target_regime(wildcards):
    """The case's target regime (experiment's, updated by its variant's), or {}."""
    return RUNS[wildcards.experiment, wildcards.case]["regime"] or {}


def judge_inputs(wildcards):
    inputs = {"result": f"results/runs/{wildcards.experiment}/{wildcards.case}/"
                        f"seed{wildcards.seed}.nc"}
    if target_regime(wildcards):
        inputs["regime"] = f"results/regime/{wildcards.experiment}/{wildcards.case}.json"
    if feedback_spec(wildcards):
        inputs["reference"] = (f"results/runs/{wildcards.experiment}/"
                               f"{feedback_spec(wildcards)['reference']}/seed{wildcards.seed}.nc")
    return inputs


def parent_regime(wildcards):
    """The regime file of the variant whose regime a case must keep (a simplification's
    variant, a refined variant's ``regime_of``), or None for the other variants and a case
    without a target regime."""
    run = RUNS[wildcards.experiment, wildcards.case]
    if run["keeps"] is None or run["regime"] is None:
        return None
    return f"results/regime/{wildcards.experiment}/{run['keeps']}.json"


def simulate_inputs(wildcards):
    """The scene, and for a simplification the regime file whose re-chosen z and k it runs with."""
    inputs = {"scene": scene_file(wildcards)}
    if parent_regime(wildcards):
        inputs["regime"] = f"results/regime/{wildcards.experiment}/{wildcards.case}.json"
    return inputs


def skipped_outside_regime(wildcards):
    """The target regime a simplification is checked on before it runs (not run outside it),
    where the profile's ``search_outside_regime`` is false; else {} (it runs)."""
    run = RUNS[wildcards.experiment, wildcards.case]
    if PROFILE.get("search_outside_regime", True) or not parent_regime(wildcards):
        return {}
    return run["regime"]


def characterize_inputs(wildcards):
    inputs = {"scene": scene_file(wildcards)}
    if parent_regime(wildcards):
        inputs["parent"] = parent_regime(wildcards)
    return inputs


def characterize_command(wildcards, input, output, threads):
    """The ``mifluid characterize`` command line of a case: its scene and overrides, the first
    seed, and the group, length and speed of its target regime; a simplification re-chooses
    its z and k to keep its parent's regime (``--match``); a regime that bounds a phenomenon
    gets the profile's flow curve, and the slip at its ``wall``; a refined fluid's wave boxes
    hold refine_factor^D times the masses, so that they are as large as its parent's (the same
    wave number, the same rate), its flow-curve and slip cells 400 refine_factor^D masses (a
    profile's ``flow_curve_cell`` its particles refine_factor^D, for its duration), and
    its ν at U / L is re-chosen by its viscous range dv0."""
    run = RUNS[wildcards.experiment, wildcards.case]
    regime = run["regime"]
    match = ["--match", input.parent] if "parent" in input.keys() else []
    if match and run["refine_factor"] != 1:        # its nu follows the viscous range, not z
        match += ["--match-viscosity-by", "dv0"]
    rates = PROFILE.get("flow_curve", []) if regime.get("phenomena") else []
    volume = run["refine_factor"] ** load_scene(run["scene"])["dimension"]
    particles = round(PROFILE.get("wave_particles", 1500) * volume)
    # 400: mifluid.study.regime.CELL_PARTICLES (importing it would load the engine here)
    cells = ["--cell-particles", round(400 * volume)] if run["refine_factor"] != 1 else []
    if "flow_curve_cell" in PROFILE:
        cell = PROFILE["flow_curve_cell"]
        cells += ["--flow-curve-cell", round(cell["particles"] * volume), cell["duration"]]
    return (["characterize", run["scene"], "--group", regime["group"],
             "--length", regime["length"], "--speed", regime["speed"],
             "-o", output[0].removesuffix(".json"), "--threads", threads,
             "--particles", particles] + cells + match
            + (["--shear-duration", PROFILE["shear_duration"]] if "shear_duration" in PROFILE else [])
            + (["--flow-curve", *rates] if rates else [])
            + (["--slip", regime["wall"]] if wall_touched(run) else [])
            + [word for override in run["overrides"] + [f"seed={run['seeds'][0]}"]
               for word in ("--set", override)])


def wall_touched(run):
    """Whether a case's regime names a ``wall`` (for a phenomenon) that an interaction still
    joins to its fluid: the slip is measured there (a simplification that removed the contact,
    no_obstacle, has no wall to slip at)."""
    regime = run["regime"]
    if "wall" not in regime or not regime.get("phenomena"):
        return False
    scene = load_scene(run["scene"], run["overrides"])
    return contact_distance(scene, regime["wall"], [regime["group"]]) > 0


def refinement(wildcards):
    return config["experiments"][wildcards.experiment]["refine"]


def refine_input(wildcards):
    return (f"results/runs/{wildcards.experiment}/{refinement(wildcards)['variant']}/"
            f"seed{PROFILE['seeds'][0]}.nc")


def refine_command(wildcards, input, output):
    """The ``mifluid refine`` command line of a refinement job."""
    spec = refinement(wildcards)
    return (["refine", input[0], "-o", output[0], "--preset", wildcards.preset,
             "--resolution", spec.get("resolution", 240), "--rate", spec.get("rate", 100)]
            + (["--groups", *spec["groups"]] if "groups" in spec else [])
            + (["--smoke-wire", *spec["smoke_wire"]] if "smoke_wire" in spec else []))


def judged_wakes():
    """Every variant that claims a street or whose regime bounds one: each has a same-box
    Navier-Stokes answer (or the reason it has none); a simplification of the search has none
    (its fidelity row says so): its street is the question, not its Strouhal number."""
    cases = []
    for (experiment, case), run in RUNS.items():
        if run["simplification"] is not None:
            continue
        spec = config["experiments"][experiment]
        claims = spec["variants"][run["variant"]].get("claims", {})
        if "von_karman" in claims or "von_karman" in (run["regime"] or {}).get("phenomena", []):
            cases.append((experiment, case))
    return cases


def split_cases():
    """The cases of the profile's st_split, each once, in the order the changes name them
    (against, then case); each must be a street with a same box (:func:`judged_wakes`)."""
    cases = list(dict.fromkeys(name for item in ST_SPLIT["changes"]
                               for name in (item["against"], item["case"])))
    return checked_wakes("st_split", ST_SPLIT["experiment"], cases)


def curve_cases():
    """The cases of the profile's reynolds_curve, each a judged wake (:func:`checked_wakes`)."""
    return checked_wakes("reynolds_curve", REYNOLDS_CURVE["experiment"], REYNOLDS_CURVE["cases"])


def checked_wakes(key, experiment, cases):
    """``cases`` of ``experiment``, named by the profile's ``key``, each a wake with a same box
    in this profile (:func:`judged_wakes`); an InputError names those that are not."""
    unjudged = [c for c in cases if (experiment, c) not in judged_wakes()]
    if unjudged:
        raise InputError(f"config: profiles.{config['profile']}.{key}: "
                         f"{', '.join(unjudged)} not a judged wake of {experiment} "
                         "in this profile")
    return cases


def case_criteria(wildcards):
    """Input function: the judge's record of every seed of the wildcard's case."""
    run = RUNS[wildcards.experiment, wildcards.case]
    return [f"results/criteria/{wildcards.experiment}/{wildcards.case}/seed{s}.json"
            for s in run["seeds"]]

"""Phenomenon tests: what a model shows in a scene, as a verdict a test can assert.

The verdict of one phenomenon in one run is one of :data:`VERDICTS`:

- ``outside regime``: the case states a target regime that bounds the phenomenon
  (``phenomena`` of ``regime`` in config/config.yaml) and the fluid's measured regime
  (:func:`~mifluid.study.regime.characterize`), in the phenomenon's own numbers (Re, Ma,
  resolution, flow times from the one speed and length of
  :data:`~mifluid.study.regime.DEFINITIONS`, measured by its criterion), misses the bounds that
  phenomenon has in every experiment (:data:`~mifluid.study.regime.BOUNDS`; a yield stress
  too), or the run's own medium is a solid (a crystal or a glass,
  :func:`~mifluid.analysis.state.result_state`): every bounded phenomenon is one of a fluid;
- ``present`` / ``absent``: otherwise, whether its criterion passes;
- ``run failed``: the run blew up, was refused, or could not be analysed;
- ``not run``: a simplification of the search that is another's model (a linearised
  interaction that makes no link at t = 0 is the interaction removed), not run twice.

Over several seeds (:func:`across_seeds`) a verdict is the one word where every seed gives it,
and ``in some seeds`` where the phenomenon is present in some and absent in the others: a
property of a marginal flow, never rounded to present or absent.

The same run, regime and criteria as the workflow's simulate, characterize and judge
rules, so the verdicts recorded from a workflow run (``analysis/expected.py``) are the
ones :func:`observe` finds. For one's own scene::

    from mifluid.study.phenomena import check

    def test_my_cylinder_sheds_no_street_below_onset():
        check("config/scenes/e3_driven.yaml", {"von_karman": "outside regime"},
              analysis={"obstacle": "obstacle"},
              regime={"phenomena": ["von_karman"], "group": "fluid", "length": 0.4,
                      "speed": 0.05})
"""

import json
import pathlib
import tempfile
from dataclasses import dataclass, field

import yaml

from ..analysis.criteria import PHENOMENA, analyze, feedback, judged_field
from ..analysis.state import result_state
from ..analysis.thresholds import LINDEMANN
from ..engine.runs import run_to_file
from ..errors import InputError, MifluidError
from ..io import trajectory
from ..scene import load_scene
from .regime import characterize, outside_each
from .search import plan

VERDICTS = ("present", "absent", "in some seeds", "outside regime", "run failed", "not run")
# The states of a medium that bound every phenomenon of a fluid (a street, a roll-up, curls):
# a solid's particles keep their neighbours (mifluid.analysis.state).
SOLID_STATES = ("crystal", "glass")
WAVE_PARTICLES = 1500        # masses in the wave boxes of characterize, as its default
# what a target regime says: the fluid, its key length and speed, the wall it slips at
TARGET_KEYS = {"phenomena", "group", "length", "speed", "wall"}


@dataclass
class Observation:
    """One phenomenon's verdict in a run, with what it rests on: the criterion's value
    (``unit``) and reason, and the measured regime and why it misses the target, if it does."""
    phenomenon: str
    verdict: str
    value: float = None
    unit: str = ""
    reason: str = ""
    regime: dict = None
    outside: list = field(default_factory=list)

    def describe(self):
        """One line: the verdict, the measured value and its reason, the regime."""
        value = "" if self.value is None else f"{self.value:.4g} {self.unit}".strip() + ": "
        text = f"{self.verdict} ({value}{self.reason})"
        if self.regime is not None:
            text += (f"; Re {self.regime['reynolds']:.3g}, Ma {self.regime['mach']:.3g}, "
                     f"{self.regime['resolution']:.3g} particles across L, "
                     f"{self.regime['flow_times']:.3g} flow times")
        if self.outside:
            text += "; outside: " + "; ".join(self.outside)
        return text


# The statuses of a simplification not run (analysis/simulate.py --skip-outside): its model was
# outside its regime before it ran (every phenomenon of it "outside regime"), or a linearised
# interaction of it made no link at t = 0, so that it is another simplification's model
# ("not run").
NOT_RUN = "NOT RUN: outside its regime"
NOT_LINKED = "NOT RUN: a linearised interaction made no link"


def verdict_of(status, passed, bounded, reasons):
    """The verdict word of a run's ``status``, a criterion that ``passed`` (None: not
    analysed), whether the target regime ``bounded`` the phenomenon and the ``reasons``
    the measured regime is outside it."""
    if (bounded and reasons) or status.startswith(NOT_RUN):
        return "outside regime"
    if status.startswith(NOT_LINKED):
        return "not run"
    if status != "complete" or passed is None:
        return "run failed"
    return "present" if passed else "absent"


def across_seeds(words):
    """One verdict from the verdicts of several seeds (each one of :data:`VERDICTS`): the
    word every seed gives; ``in some seeds`` where some give present and the others absent;
    else ``outside regime`` if a seed is outside it (its medium a solid), else ``run failed``."""
    words = set(words)
    if len(words) == 1:
        return words.pop()
    if words == {"present", "absent"}:
        return "in some seeds"
    return "outside regime" if "outside regime" in words else "run failed"


def record_observations(record, phenomena, target):
    """The :class:`Observation` of each of ``phenomena`` in a judged run's ``record`` (the
    workflow's criteria JSON: status, regime with its ``outside`` reasons, verdicts) for the
    case's ``target`` regime (None: none)."""
    regime = record.get("regime")
    bounds = (target or {}).get("phenomena", [])
    observations = {}
    for phenomenon in phenomena:
        found = next((v for v in record["verdicts"] if v["phenomenon"] == phenomenon), None)
        own = (regime or {}).get("by_phenomenon", {}).get(phenomenon)   # its Re, Ma, reasons
        reasons = own["outside"] if own is not None and phenomenon in bounds else []
        word = verdict_of(record["status"], None if found is None else found["passed"],
                          phenomenon in bounds, reasons)
        observations[phenomenon] = Observation(
            phenomenon, word, None if found is None else found["value"],
            "" if found is None else found["unit"],
            found["reason"] if found is not None else
            (record["status"] if record["status"] != "complete" else "not analysed"),
            own if own is not None else regime, reasons)
    return observations


def judge_run(ds, analysis=None, regime=None, target=None, reference=None, object_group=None):
    """The workflow's criteria record of a result ``ds`` (see analysis/judge.py): its status,
    the measured ``regime`` with why it is outside ``target``, the state of its medium (2D:
    :func:`~mifluid.analysis.state.result_state` of the regime's group, or the fluid groups)
    and the verdicts (with the feedback criterion against ``reference`` for
    ``object_group``); and the gridded field judged, or, where the wake was read on a smoother
    field (:func:`~mifluid.analysis.criteria.wake.wake_field`), that one."""
    options = dict(analysis or {})
    if regime is not None:
        sound = regime["sound_speed_m_s"]
        options.update(viscosity=regime["nu_m2_s"], sound_speed=sound if sound == sound else None)
    status = trajectory.status(ds)
    verdicts, field_, medium = [], None, None
    if status == "complete":
        try:
            if trajectory.dimension(ds) == 2:
                field_ = judged_field(ds, options.get("layers"))
            found = analyze(ds, field=field_, **options)
            wake = next((v for v in found if v.phenomenon == "von_karman"), None)
            if wake is not None and field_ is not None and (
                    wake.details["field_smoothing_m"] != field_.attrs["smoothing_length"]):
                # the field the street was read on (smoothed to its thermal noise), for the figures
                field_ = judged_field(ds, options.get("layers"), wake.details["field_smoothing_m"])
            if reference is not None and trajectory.status(reference) == "complete":
                found.append(feedback(ds, reference, object_group))
            verdicts = [v.to_json() for v in found]
        except MifluidError as error:
            status = f"ANALYSIS FAILED: {error}"
        group = (regime or {}).get("group")
        if trajectory.dimension(ds) == 2 and (group is None or group in trajectory.group_names(ds)):
            medium = result_state(ds, None if group is None else [group])
    if regime is not None:
        regime = judged_regime(regime, target, verdicts, medium)
    return {"status": status, "analysis": options, "regime": regime, "medium": medium,
            "links_made": trajectory.links_made(ds), "verdicts": verdicts}, field_


def judged_regime(regime, target, verdicts, medium):
    """The measured ``regime`` with, for each phenomenon ``target`` bounds, its own numbers and
    why they miss its bounds (``by_phenomenon``: :func:`~mifluid.study.regime.outside_each` on the
    speed and length its verdict measured), a solid ``medium`` (every bounded phenomenon is one
    of a fluid) among the reasons; ``outside`` every reason, once."""
    details = {v["phenomenon"]: v["details"] for v in verdicts}
    judged = outside_each(regime, (target or {}).get("phenomena", []), details)
    if medium is not None and medium["state"] in SOLID_STATES:
        solid = (f"the medium is a {medium['state']} (Lindemann γ_L {medium['lindemann']:.2g}"
                 f" ≤ {LINDEMANN:g} from {medium['start']:.3g} s): a solid, not a fluid")
        for numbers in judged.values():
            numbers["outside"].append(solid)
    reasons = [r for numbers in judged.values() for r in numbers["outside"]]
    return {**regime, "by_phenomenon": judged, "outside": list(dict.fromkeys(reasons))}


def simulate(scene, overrides=(), seed=None, threads=None):
    """The result of ``scene`` (a path or dict) with ``overrides`` and ``seed``, as the
    workflow's simulate rule writes and reads it back (a blow-up keeps its frames, marked)."""
    words = list(overrides) + ([f"seed={seed}"] if seed is not None else [])
    with tempfile.TemporaryDirectory() as where:
        path = pathlib.Path(where) / "run.nc"
        run_to_file(load_scene(scene, words), path, threads=threads, progress=False,
                    keep_failures=True)
        return trajectory.read(path).load()


def measure_regime(scene, target, overrides=(), seed=None, threads=None,
                   particles=WAVE_PARTICLES):
    """The fluid's regime for a ``target`` (group, length, speed), as ``mifluid
    characterize`` writes it (None without a target)."""
    if target is None:
        return None
    words = list(overrides) + ([f"seed={seed}"] if seed is not None else [])
    regime = characterize(load_scene(scene, words), target["group"], target["length"],
                          target["speed"], particles=particles, threads=threads)
    return json.loads(json.dumps(regime, default=float))     # as the workflow reads it back


def observe(scene, phenomena, overrides=(), analysis=None, regime=None, seed=None,
            threads=None, particles=WAVE_PARTICLES, reference=None, object_group=None,
            measured=None):
    """Run ``scene`` and return the :class:`Observation` of each of ``phenomena``.
    ``regime``: the target (config/config.yaml's ``regime``: phenomena, group, length,
    speed, wall; each phenomenon's bounds are :data:`~mifluid.study.regime.BOUNDS`), measured
    with wave boxes of about ``particles`` masses unless ``measured`` gives the fluid's regime
    already (a ``mifluid characterize`` output); ``reference`` (a result) and
    ``object_group`` give the feedback criterion."""
    unknown = [p for p in phenomena if p not in PHENOMENA]
    if unknown:                 # named before anything runs
        raise InputError(f"unknown phenomenon {', '.join(map(repr, unknown))}; the criteria "
                         f"judge {', '.join(PHENOMENA)}")
    extra = sorted(set(regime or {}) - TARGET_KEYS)
    if extra:
        raise InputError(f"regime: {', '.join(extra)}: not a key of a target regime (its keys: "
                         f"{', '.join(sorted(TARGET_KEYS))}); a phenomenon's bounds are the "
                         f"same in every experiment (mifluid.study.regime.BOUNDS)")
    ds = simulate(scene, overrides, seed, threads)
    if measured is None:
        measured = measure_regime(scene, regime, overrides, seed, threads, particles)
    record, _ = judge_run(ds, analysis, measured, regime, reference, object_group)
    return record_observations(record, phenomena, regime)


class VerdictChanged(AssertionError):
    """A phenomenon's verdict is not the expected one; the message lists each, with the
    measured value, its reason and the regime."""


def mismatches(observations, expected, name="case"):
    """The message lines of the phenomena whose verdict is not ``expected`` (a dict
    phenomenon → verdict); ``observations`` is one run's (:func:`observe`) or a list of them,
    one per seed, judged together (:func:`across_seeds`)."""
    seeds = observations if isinstance(observations, list) else [observations]
    lines = []
    for phenomenon, wanted in expected.items():
        if wanted not in VERDICTS:
            raise InputError(f"{name}: {phenomenon}: expected verdict {wanted!r} is not one of "
                             f"{', '.join(VERDICTS)}")
        found = [seed[phenomenon] for seed in seeds]
        verdict = across_seeds(o.verdict for o in found)
        if verdict == wanted:
            continue
        if len(found) == 1:
            lines.append(f"{name}: {phenomenon}: expected {wanted}, found {found[0].describe()}")
        else:
            each = "; ".join(f"seed {k + 1} of {len(found)}: {o.describe()}"
                             for k, o in enumerate(found))
            lines.append(f"{name}: {phenomenon}: expected {wanted}, found {verdict} ({each})")
    return lines


def check(scene, expected, **options):
    """Assert that ``scene`` shows each phenomenon of ``expected`` (phenomenon → verdict):
    :func:`observe` with ``options``; raises :class:`VerdictChanged` naming every mismatch."""
    observations = observe(scene, list(expected), **options)
    lines = mismatches(observations, expected, str(scene))
    if lines:
        raise VerdictChanged("\n".join(lines))
    return observations


# ---- the config's cases and their recorded verdicts ------------------------------------------

def config_cases(config, root="."):
    """The variants of the config's profile (``config["profile"]``) as phenomenon cases: a dict
    ``(experiment, variant) -> case`` with the scene, overrides, first seed, analysis options,
    target regime, claimed phenomena and the feedback reference variant (or None); ``seeds``
    are the variant's (:func:`~mifluid.study.search.plan`)."""
    profile = config["profiles"][config["profile"]]
    cases = {}
    for (experiment, variant), run in plan(config, root).items():
        if run["simplification"] is not None:
            continue
        spec = config["experiments"][experiment]
        entry = spec["variants"][variant]
        cases[experiment, variant] = {
            "scene": str(pathlib.Path(root) / run["scene"]), "overrides": run["overrides"],
            "seeds": run["seeds"], "analysis": run["analysis"],
            "regime": run["regime"], "phenomena": list(entry.get("claims", {})),
            "particles": profile.get("wave_particles", WAVE_PARTICLES),
            "feedback": entry.get("feedback")}
    return cases


def read_expected(path, profile):
    """The recorded verdicts of ``profile`` in ``path`` (config/expected.yaml): a dict
    ``(experiment, variant) -> {phenomenon: verdict}``."""
    path = pathlib.Path(path)
    try:
        document = yaml.safe_load(path.read_text()) or {}
    except (OSError, yaml.YAMLError) as error:
        raise InputError(f"{path}: cannot read the expected verdicts: {error}") from None
    recorded = document.get(profile)
    if recorded is None:
        raise InputError(f"{path}: no verdicts recorded for the profile {profile!r}")
    expected = {}
    for experiment, variants in recorded.items():
        for variant, verdicts in variants.items():
            for phenomenon, verdict in verdicts.items():
                if verdict not in VERDICTS:
                    raise InputError(f"{path}: {profile}.{experiment}.{variant}.{phenomenon}: "
                                     f"{verdict!r} is not one of {', '.join(VERDICTS)}")
            expected[experiment, variant] = dict(verdicts)
    return expected


def expected_document(config, results, root="."):
    """The verdicts of a workflow run (``results``: its folder) for the config's profile, as
    the ``{profile: {experiment: {variant: {phenomenon: verdict}}}}`` of config/expected.yaml."""
    results = pathlib.Path(results)
    recorded = {}
    for (experiment, variant), case in config_cases(config, root).items():
        words = {p: [] for p in case["phenomena"]}
        for seed in case["seeds"]:
            path = results / "criteria" / experiment / variant / f"seed{seed}.json"
            try:
                record = json.loads(path.read_text())
            except (OSError, ValueError) as error:
                raise InputError(f"{path}: cannot read the run's criteria ({error}); run the "
                                 f"workflow's {config['profile']} profile first") from None
            found = record_observations(record, case["phenomena"], case["regime"])
            for phenomenon, observation in found.items():
                words[phenomenon].append(observation.verdict)
        recorded.setdefault(experiment, {})[variant] = {p: across_seeds(w)
                                                        for p, w in words.items()}
    return {config["profile"]: recorded}

"""The Snakemake workflow: configuration, the plan of runs, the DAG, the tables, one case end to end."""

import json
import pathlib
import shutil
import subprocess
import sys

import jsonschema
import pandas as pd
import pytest
import xarray as xr
import yaml

from mifluid.scene import load_scene
from mifluid.study.search import linearised, plan, simplifications

ROOT = pathlib.Path(__file__).resolve().parents[1]
CONFIG = yaml.safe_load((ROOT / "config" / "config.yaml").read_text())
SCHEMA = yaml.safe_load((ROOT / "config" / "config.schema.yaml").read_text())
SNAKEMAKE = [sys.executable, "-m", "snakemake"]


def test_config_follows_its_schema_and_mistakes_are_caught():
    jsonschema.validate(CONFIG, SCHEMA)
    wrong = json.loads(json.dumps(CONFIG))
    wrong["experiments"]["E1"]["variants"]["linear"]["claims"]["curl"] = False
    with pytest.raises(jsonschema.ValidationError, match="curl"):
        jsonschema.validate(wrong, SCHEMA)
    partial = json.loads(json.dumps(CONFIG))
    del partial["experiments"]["E3"]["regime"]["speed"]      # a variant may change it, not omit
    with pytest.raises(jsonschema.ValidationError, match="'speed' is a required property"):
        jsonschema.validate(partial, SCHEMA)


@pytest.mark.parametrize("profile", ["quick", "full"])
def test_every_planned_run_is_a_valid_scene(profile):
    runs = plan({**CONFIG, "profile": profile}, root=ROOT)
    left_out = set(CONFIG["experiments"]) - {e for e, _ in runs}
    # every experiment has a variant in both profiles
    assert left_out == set()
    for (experiment, case), run in runs.items():
        load_scene(ROOT / run["scene"], run["overrides"])     # raises on a bad override
    seeds = CONFIG["profiles"][profile]
    for (experiment, _), run in runs.items():   # a variant whose regime bounds a phenomenon
        variant = CONFIG["experiments"][experiment]["variants"][run["variant"]]  # and its
        bounded = ((run["regime"] or {}).get("phenomena")           # simplifications:
                   and "one_seed" not in variant)                    # regime_seeds
        assert run["seeds"] == (seeds.get("regime_seeds", seeds["seeds"]) if bounded
                                else seeds["seeds"])
    assert len(seeds.get("regime_seeds", seeds["seeds"])) >= 2   # a verdict from two seeds


def test_a_profile_can_run_some_experiments_alone():
    from mifluid.errors import InputError
    street = plan({**CONFIG, "profile": "full", "only_experiments": ["E3_street"]}, root=ROOT)
    full = plan({**CONFIG, "profile": "full"}, root=ROOT)
    assert street and set(street) == {key for key in full if key[0] == "E3_street"}
    jsonschema.validate({**CONFIG, "only_experiments": ["E3_street"]}, SCHEMA)
    with pytest.raises(InputError, match="only_experiments: E9 not among the experiments"):
        plan({**CONFIG, "only_experiments": ["E3", "E9"]}, root=ROOT)


def test_variants_and_searches_can_be_limited_to_profiles():
    quick = plan({**CONFIG, "profile": "quick"}, root=ROOT)
    full = plan({**CONFIG, "profile": "full"}, root=ROOT)
    assert ("E2_layer", "linear") in full and ("E2_layer", "linear") not in quick
    assert ("E3", "pressure_and_viscosity~no_pressure") in full
    assert not any(case.startswith("pressure_and_viscosity~") for e, case in quick if e == "E3")
    assert quick["E3_driven", "transonic"]["regime"]["speed"] == 0.15      # the variant's own
    assert quick["E3_driven", "subsonic"]["regime"]["speed"] == 0.05       # the experiment's


def test_a_variant_s_overrides_may_splice_another_s_in_order():
    """E3_street's street variants share their held flow and their cut body by YAML aliases:
    re95_solid_dt100 is re95_solid's overrides, in order, then its own step (a later one wins)."""
    full = plan({**CONFIG, "profile": "full"}, root=ROOT)
    solid = full["E3_street", "re95_solid"]["overrides"]
    assert all(isinstance(item, str) for item in solid)
    assert full["E3_street", "re95_solid_dt100"]["overrides"] == solid + ["time_step=1/100 s"]
    assert full["E3_street", "re95_ring"]["overrides"] == solid[:6]
    scene = load_scene(ROOT / "config/scenes/e3_street.yaml",
                       full["E3_street", "re95_solid_dt100"]["overrides"])
    assert scene["time_step"] == pytest.approx(0.01)
    broken = yaml.safe_load(yaml.safe_dump(CONFIG))
    broken["experiments"]["E3_street"]["variants"]["re95_ring"]["overrides"].append([3])
    with pytest.raises(jsonschema.ValidationError):
        jsonschema.validate(broken, SCHEMA)


def test_simplifications_of_a_scene():
    scene = load_scene(ROOT / "config" / "scenes" / "e2_jets.yaml")
    found = simplifications(scene, ["groups.shock.velocity=[0, 0]"])
    assert set(found) == {"no_viscous", "linear_viscous", "no_impact", "linear_impact",
                          "half_particles", "no_perturbation"}
    # the jets' lattices get sqrt(2) x the spacing; the colliding mass (points) is kept
    halved = load_scene(ROOT / "config" / "scenes" / "e2_jets.yaml", found["half_particles"])
    assert halved["groups"]["upper"]["place"]["spacing"] == pytest.approx(0.03 * 2 ** 0.5)
    linear = load_scene(ROOT / "config" / "scenes" / "e2_jets.yaml", found["linear_impact"])
    impact = linear["interactions"]["impact"]
    assert impact["type"] == "linear" and impact["within"] == pytest.approx(0.06)
    assert impact["d0"] == pytest.approx(0.06) and impact["k"] == 5.0 and impact["z"] == 1.0
    assert linearised("v", {"type": "viscous", "z": 5.0, "dv0": 0.035})[-2] == "interactions.v.d0=auto"


def test_a_thermal_viscous_pair_linearised_loses_its_temperature():
    """Linear links carry no random force: the linearised thermal pair is a valid scene; the
    temperature alone is a simplification of its own (athermal_NAME) where there is one."""
    hot = ["interactions.viscous.temperature=1e-5 J"]
    scene = load_scene(ROOT / "config" / "scenes" / "e2_layer.yaml", hot)
    found = simplifications(scene)["linear_viscous"]
    assert found[-1] == "interactions.viscous.temperature=null"
    athermal = simplifications(scene)["athermal_viscous"]       # temperature searched alone
    assert athermal == ["interactions.viscous.temperature=null"]
    cold = load_scene(ROOT / "config" / "scenes" / "e2_layer.yaml", hot + athermal)
    assert cold["interactions"]["viscous"]["temperature"] == 0.0     # the default: none
    assert "athermal_viscous" not in simplifications(load_scene(
        ROOT / "config" / "scenes" / "e2_layer.yaml"))
    linear = load_scene(ROOT / "config" / "scenes" / "e2_layer.yaml", hot + found)
    assert linear["interactions"]["viscous"]["type"] == "linear"


@pytest.mark.parametrize("profile", ["quick", "full"])
def test_the_dag_builds(profile):
    done = subprocess.run(SNAKEMAKE + ["-n", "--forceall", "--cores", "2", "--config", f"profile={profile}"],
                          cwd=ROOT, capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stderr[-2000:]
    assert "simulate" in done.stdout and "tables" in done.stdout


def test_the_workflow_passes_snakemakes_lint():
    done = subprocess.run(SNAKEMAKE + ["--lint"], cwd=ROOT, capture_output=True, text=True,
                          timeout=300)
    findings = [line for line in (done.stdout + done.stderr).splitlines()
                if line.lstrip().startswith("* ")]
    assert done.returncode == 0 and not findings, "\n".join(findings)


def test_the_cluster_profile_plans_the_same_workflow():
    done = subprocess.run(SNAKEMAKE + ["-n", "--workflow-profile", "workflow/profiles/slurm"],
                          cwd=ROOT, capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stderr[-2000:]


def test_a_config_mistake_stops_the_workflow_before_anything_runs():
    done = subprocess.run(SNAKEMAKE + ["-n", "--cores", "1", "--config", "profile=fast"],
                          cwd=ROOT, capture_output=True, text=True, timeout=300)
    assert done.returncode != 0
    assert "profile 'fast' is not one of quick, full" in done.stdout + done.stderr


SMALL = {
    "profile": "quick",
    "profiles": {"quick": {"seeds": [1], "regime_seeds": [1, 2], "threads": 1,
                           "wave_particles": 200, "shear_duration": 5}},
    "experiments": {"X": {
        "title": "the example scene, briefly",
        "scene": "config/scenes/example.yaml",
        "profiles": {"quick": ["duration=0.1 s", "output_interval=0.02 s"]},
        "regime": {"phenomena": ["curls"], "group": "upper", "length": 0.1, "speed": 0.1},
        "variants": {
            "both": {"claims": {"dissipation": True, "curls": True}, "search": True},
            "unstable": {"overrides": ["interactions.viscous.z=80"], "claims": {"dissipation": True}},
        }}},
}


def small_workflow(folder, targets):
    """Run the workflow on the SMALL config in a copy of the project in ``folder``."""
    for part in ("Snakefile", "workflow", "analysis", "config"):
        source = ROOT / part
        (shutil.copytree if source.is_dir() else shutil.copy)(source, folder / part)
    (folder / "config" / "config.yaml").write_text(yaml.safe_dump(SMALL))
    done = subprocess.run(SNAKEMAKE + ["--cores", "2", *targets], cwd=folder,
                          capture_output=True, text=True, timeout=1800)
    assert done.returncode == 0, done.stderr[-3000:]


@pytest.mark.parametrize("key, entry", [
    ("st_split", {"experiment": "X", "changes": [{"case": "unstable", "against": "both",
                                                  "ingredient": "z x 80"}]}),
    ("reynolds_curve", {"experiment": "X", "cases": ["both", "unstable"]}),
])
def test_wake_studies_of_cases_that_are_no_wakes_are_refused_before_anything_runs(tmp_path,
                                                                                  key, entry):
    """A profile's st_split or reynolds_curve naming variants with no street (no claim, no
    regime of one) stops the dry run with the variants named."""
    for part in ("Snakefile", "workflow", "analysis", "config"):
        source = ROOT / part
        (shutil.copytree if source.is_dir() else shutil.copy)(source, tmp_path / part)
    config = yaml.safe_load(yaml.safe_dump(SMALL))
    config["profiles"]["quick"][key] = entry
    (tmp_path / "config" / "config.yaml").write_text(yaml.safe_dump(config))
    done = subprocess.run(SNAKEMAKE + ["-n", "--cores", "1"], cwd=tmp_path,
                          capture_output=True, text=True, timeout=300)
    assert done.returncode != 0
    assert f"{key}: both, unstable not a judged wake of X" in done.stdout + done.stderr


def test_one_small_case_end_to_end(tmp_path):
    """Simulate, judge, tabulate and draw a two-variant experiment with its search; a refused
    scene becomes a failed row instead of stopping the workflow. (The studies of the phyxels
    and of speed against error, which take no part in the tables, are left to the slow test.)"""
    small_workflow(tmp_path, ["results/minimal_models.csv", "results/figures/X/chronogram.png",
                              "results/figures/X/vorticity.png"])
    models = pd.read_csv(tmp_path / "results" / "minimal_models.csv")
    assert list(models.columns) == ["experiment", "variant", "phenomenon", "measured", "passed",
                                    "seeds_passed", "verdict", "paper_claim", "reynolds", "mach",
                                    "resolution", "flow_times", "speed_m_s", "length_m",
                                    "nu_m2_s", "sound_speed_m_s", "nu_flow_m2_s",
                                    "yield_stress_n_m", "yield_stress_stderr_n_m", "medium_state",
                                    "bond_order", "crystalline_fraction", "lindemann",
                                    "granular_temperature_m2_s2", "judged", "agrees"]
    assert len(models) == 3
    curls = models[(models.variant == "both") & (models.phenomenon == "curls")].iloc[0]
    assert curls.judged.startswith("outside regime") and "flow times" in curls.judged
    assert pd.isna(curls.agrees) and curls.flow_times == pytest.approx(0.1 * 0.1 / 0.1)
    assert curls.verdict == "outside regime" and curls.seeds_passed.endswith("/2")  # two seeds
    assert curls.reynolds > 0 and curls.resolution > 1
    assert curls.medium_state in ("crystal", "glass", "liquid", "gas", "unknown")
    assert 0 <= curls.crystalline_fraction <= 1 and curls.granular_temperature_m2_s2 >= 0
    refused = models[models.variant == "unstable"].iloc[0]
    assert not refused.passed and pd.isna(refused.agrees) and "refused" in refused.measured
    both = models[(models.variant == "both") & (models.phenomenon == "dissipation")].iloc[0]
    assert both.passed and both.agrees and pd.isna(both.judged)      # no regime bounds it
    search = pd.read_csv(tmp_path / "results" / "minimal_search.csv")
    assert set(search.simplification) == {"no_pressure", "linear_pressure", "no_viscous",
                                          "linear_viscous", "half_particles"}
    # each simplification re-chose its z and k to keep the variant's ν and c, and ran with them
    assert set(search.phenomenon) == {"dissipation", "curls"}     # shown; claimed and bounded
    assert not search[search.phenomenon == "curls"].variant_shows.any()
    assert search[search.phenomenon == "curls"].lost.isna().all()
    kept = search[search.phenomenon == "dissipation"].set_index("simplification").regime_kept
    assert all(k.endswith("the parent has no c: nothing to keep") for k in kept)  # no sound
    # without the viscous pairs the 5 s shear wave does not decay: no ν, so none to keep
    assert kept["no_viscous"].startswith("no ν in this model") and "cannot be kept" in kept["no_viscous"]
    assert kept["linear_viscous"].startswith("kept: ν")
    for name in search.simplification:
        regime = json.loads((tmp_path / "results" / "regime" / "X" / f"both~{name}.json").read_text())
        with xr.open_dataset(tmp_path / "results" / "runs" / "X" / f"both~{name}" / "seed1.nc") as run:
            scene = yaml.safe_load(run.attrs["scene"])
        for override in regime["match"]["overrides"]:
            key, value = override.split("=")
            _, interaction, knob = key.split(".")
            assert scene["interactions"][interaction][knob] == float(value), override
    regime_map = pd.read_csv(tmp_path / "results" / "regime_map.csv")
    assert set(regime_map.case) == {"both"} | {f"both~{name}" for name in search.simplification}
    assert set(regime_map.phenomenon) == {"curls"}
    assert regime_map.set_index("case").model["both~no_viscous"] == "buffer"
    text = (tmp_path / "results" / "minimal_models.md").read_text()
    assert text.startswith("# Minimal models (quick profile)\n\n## Which ingredients each "
                           "phenomenon needs")
    assert "| curls | X both | undetermined |" in text      # the variant does not show them
    assert max(len(line) for line in text.splitlines() if line.startswith("|")) < 200
    fidelity = pd.read_csv(tmp_path / "results" / "fidelity.csv")
    curl = fidelity[(fidelity.variant == "both") & (fidelity.phenomenon == "curls")].iloc[0]
    assert curl.regime.startswith("outside") and curl.reynolds == curls.reynolds
    # one number, one value: Re and Ma of a case and phenomenon agree in every table
    mapped = regime_map[(regime_map.case == "both") & (regime_map.phenomenon == "curls")].iloc[0]
    for column in ("reynolds", "mach"):
        values = {float(table[column]) for table in (curls, curl, mapped)}
        assert len(values) == 1 or all(v != v for v in values), (column, values)
    searched = search[(search.phenomenon == "curls")].set_index("simplification")
    for name, row in searched.iterrows():
        mapped = regime_map[(regime_map.case == f"both~{name}")
                            & (regime_map.phenomenon == "curls")].iloc[0]
        assert row.reynolds == mapped.reynolds or (row.reynolds != row.reynolds
                                                   and mapped.reynolds_is_lower_bound), name
    assert curl.quantity == "tracked core's life (s)" and curl.medium_state == curls.medium_state
    for figure in ("chronogram", "vorticity"):
        assert (tmp_path / "results" / "figures" / "X" / f"{figure}.png").stat().st_size > 10_000
    assert (tmp_path / "results" / "benchmarks" / "X" / "both" / "seed1.tsv").exists()
    field = xr.open_dataset(tmp_path / "results" / "fields" / "X" / "both" / "seed1.nc")
    assert field.attrs["run_status"] == "complete" and "vorticity" in field


@pytest.mark.slow
def test_the_whole_small_workflow_with_its_studies(tmp_path):
    """``rule all`` on the SMALL config: the tables, every figure, the phyxel study and the
    speed-against-error study (the quick profile's), the report."""
    small_workflow(tmp_path, [])
    for path in ("minimal_models.md", "minimal_search.md", "phyxels/zone.png",
                 "speed_error/summary.md", "speed_error/scaling.png"):
        assert (tmp_path / "results" / path).stat().st_size > 0, path


def test_a_phenomenon_passes_in_a_majority_of_seeds():
    tables = _tables_module()
    found = lambda passed: {"status": "complete", "verdicts": [
        {"phenomenon": "curls", "passed": passed, "value": 1.2, "unit": "turns", "reason": "r"}]}
    refused = {"status": "REFUSED: unstable", "verdicts": []}
    assert tables.outcome([found(True), found(True), found(False)], "curls")[1:] == (True, "2/3")
    assert tables.outcome([found(True), found(False), refused], "curls")[1:] == (False, "1/3")
    text, passed, count = tables.outcome([refused], "curls")
    assert passed is None and count == "0/1" and text.startswith("run refused")


def _tables_module():
    return _analysis_script("tables")


def _analysis_script(name):
    import importlib.util
    spec = importlib.util.spec_from_file_location(name, ROOT / "analysis" / f"{name}.py")
    script = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(script)
    return script


def test_a_simplification_outside_its_regime_is_not_run(tmp_path):
    """With --skip-outside, a model whose matched regime misses the target is not simulated:
    its result says why and has no frames, and the judge records it outside its regime; one
    inside runs."""
    from mifluid.io import trajectory
    simulate = _analysis_script("simulate")
    target = {"phenomena": ["curls"], "group": "upper", "length": 0.1, "speed": 0.1}
    for name, reynolds in (("outside", 12.0), ("inside", 150.0)):     # curls: Re >= 100
        regime = {"reynolds": reynolds, "reynolds_lower_bound": float("nan"), "mach": 0.4,
                  "resolution": 20.0, "flow_times": 50.0, "nu_m2_s": 1e-3,
                  "sound_speed_m_s": 0.25, "speed_m_s": 0.1, "length_m": 0.1,
                  "match": {"overrides": []}}
        (tmp_path / f"{name}.json").write_text(json.dumps(regime))
        assert simulate.main([str(ROOT / "config" / "scenes" / "example.yaml"),
                              str(tmp_path / f"{name}.nc"), "--seed", "1",
                              "--matched", str(tmp_path / f"{name}.json"),
                              "--skip-outside", json.dumps(target),
                              "--set", "duration=0.02 s"]) == 0
    skipped = trajectory.read(tmp_path / "outside.nc")
    assert trajectory.status(skipped) == "NOT RUN: outside its regime: Re = 12 below 100"
    assert not trajectory.has_frames(skipped)
    assert trajectory.status(trajectory.read(tmp_path / "inside.nc")) == "complete"
    judge = _analysis_script("judge")
    assert judge.main([str(tmp_path / "outside.nc"), str(tmp_path / "outside_criteria.json"),
                       "--fields", str(tmp_path / "fields.nc"),
                       "--regime", str(tmp_path / "outside.json"),
                       "--target", json.dumps(target)]) == 0
    record = json.loads((tmp_path / "outside_criteria.json").read_text())
    assert record["regime"]["outside"] == ["Re = 12 below 100"] and record["verdicts"] == []
    # inside, but a linearised interaction that links nothing: the model without it, not run
    glue = ("interactions.glue={type: linear, between: [[upper, upper]], within: 1 mm, k: 1 N/m, "
            "z: 0 N*s/m}")
    assert simulate.main([str(ROOT / "config" / "scenes" / "example.yaml"),
                          str(tmp_path / "unlinked.nc"), "--seed", "1",
                          "--matched", str(tmp_path / "inside.json"),
                          "--skip-outside", json.dumps(target), "--set", glue]) == 0
    unlinked = trajectory.read(tmp_path / "unlinked.nc")
    assert trajectory.status(unlinked).startswith("NOT RUN: a linearised interaction made no "
                                                  "link: glue made no link at t = 0")
    assert trajectory.links_made(unlinked) == {"glue": 0}
    assert not trajectory.has_frames(unlinked)


def test_the_search_lists_a_phenomenon_only_a_simplification_shows(tmp_path):
    """A variant that does not show a claimed phenomenon is not minimal for it, and the search
    names the simplifications that show it, inside and outside the regime."""
    tables = _tables_module()
    config = {"profile": "quick", "profiles": {"quick": {"seeds": [1]}}, "experiments": {"X": {
        "scene": "config/scenes/example.yaml",
        "regime": {"phenomena": ["kelvin_helmholtz"], "group": "upper", "length": 0.4,
                   "speed": 0.1},
        "variants": {"v": {"claims": {"kelvin_helmholtz": True}, "search": True}}}}}
    runs = tables.plan(config, root=ROOT)
    shown = {"v~no_viscous": (True, 0.5), "v~linear_viscous": (True, 0.9)}
    for (_, case), run in runs.items():
        passed, mach = shown.get(case, (False, 0.5))
        numbers = {"reynolds": 80.0, "mach": mach, "resolution": 10.0, "flow_times": 30.0,
                   "outside": [] if mach <= 0.6 else [f"Ma = {mach} above 0.6"]}
        record = {"status": "complete", "regime": {
            **numbers, "nu_m2_s": 5e-4, "sound_speed_m_s": 0.2,
            "by_phenomenon": {"kelvin_helmholtz": numbers}},
            "verdicts": [{"phenomenon": "kelvin_helmholtz", "passed": passed, "value": 1.0,
                          "unit": "m", "reason": "r"}]}
        folder = tmp_path / "criteria" / "X" / case
        folder.mkdir(parents=True)
        (folder / "seed1.json").write_text(json.dumps(record))
    search = tables.search_table(config, runs, tmp_path)
    assert not search.variant_shows.any() and search.lost.isna().all()
    assert search.minimal.isna().all()
    assert tables.search_summary(search) == (
        "- **X v, kelvin_helmholtz: not shown by the variant.** Shown by its simplifications "
        "inside the regime: no_viscous; outside it (not judged): linear_viscous.\n")


def test_a_variant_run_on_one_seed_that_is_judged_inside_its_regime_says_so(tmp_path):
    """one_seed keeps a variant measured outside its regimes to the profile's seeds; were it
    inside after all (a model changed), its row says its verdict rests on one seed."""
    tables = _tables_module()
    config = {"profile": "quick", "profiles": {"quick": {"seeds": [1], "regime_seeds": [1, 2]}},
              "experiments": {"X": {
                  "scene": "config/scenes/example.yaml",
                  "regime": {"phenomena": ["curls"], "group": "upper", "length": 0.4,
                             "speed": 0.1},
                  "variants": {"v": {"claims": {"curls": True}, "one_seed": "Re 4: outside"},
                               "w": {"claims": {"curls": True}}}}}}
    runs = tables.plan(config, root=ROOT)
    assert (runs["X", "v"]["seeds"], runs["X", "w"]["seeds"]) == ([1], [1, 2])
    numbers = {"reynolds": 150.0, "mach": 0.2, "resolution": 10.0, "flow_times": 30.0,
               "outside": []}
    record = {"status": "complete", "regime": {**numbers, "by_phenomenon": {"curls": numbers}},
              "verdicts": [{"phenomenon": "curls", "passed": True, "value": 1.2,
                            "unit": "turns", "reason": "r"}]}
    for case, seeds in (("v", [1]), ("w", [1, 2])):
        folder = tmp_path / "criteria" / "X" / case
        folder.mkdir(parents=True)
        for seed in seeds:
            (folder / f"seed{seed}.json").write_text(json.dumps(record))
    models = tables.models_table(config, runs, tmp_path).set_index("variant")
    assert models.judged["v"] == "inside regime, on one seed (one_seed: Re 4: outside)"
    assert models.judged["w"] == "inside regime" and models.seeds_passed["w"] == "2/2"
    assert "**inside, one seed**" in tables.readable_models(models.reset_index())


def test_the_ingredient_grid_says_needed_not_needed_and_why_undetermined():
    tables = _tables_module()
    row = {"experiment": "E", "variant": "v", "phenomenon": "von_karman", "variant_shows": True,
           "judged": "inside regime", "seeds_passed": "0/1"}
    search = pd.DataFrame([
        {**row, "simplification": "no_viscous", "verdict": "absent", "lost": True},
        {**row, "simplification": "athermal_viscous", "verdict": "present", "lost": False,
         "seeds_passed": "1/1"},
        {**row, "simplification": "no_pressure", "verdict": "outside regime", "lost": None,
         "judged": "outside regime: no sound speed"},
        {**row, "simplification": "half_particles", "verdict": "in some seeds", "lost": None},
        {**row, "simplification": "linear_viscous", "verdict": "absent", "lost": True,
         "links_made": 0}])
    grid, notes = tables.ingredient_grid(search, {"von_karman": {"no_pressure": "needed"}})
    assert list(grid.columns) == ["phenomenon", "shown by", "viscous", "viscous: its temperature",
                                  "pressure", "all the particles", "viscous: its threshold"]
    answer, paper = grid.iloc[0], grid.iloc[1]
    assert (answer["shown by"], answer["viscous"], answer["viscous: its temperature"]) == (
        "E v", "needed", "not needed")
    assert answer["pressure"] == answer["all the particles"] == "undetermined"
    assert paper["shown by"] == "the paper" and paper["pressure"] == "needed"
    assert pd.isna(paper["viscous"])                      # the paper says nothing about it
    assert "street, E v, pressure: undetermined (v~no_pressure: no sound speed)" in notes
    assert "street, E v, all the particles: undetermined (v~half_particles: in some seeds)" in notes
    # a linearised interaction that made no link is the interaction removed: not its threshold
    assert answer["viscous: its threshold"] == "undetermined"
    assert ("street, E v, viscous: its threshold: undetermined (v~linear_viscous: it made no "
            "link at t = 0: the model without viscous, not viscous without its threshold)") in notes


def test_a_job_runs_numba_on_its_own_threads(tmp_path, monkeypatch):
    """A script started by Snakemake gets the rule's threads for numba, not every core, and
    its output goes to the rule's log."""
    import types

    from mifluid.apps import workflow
    from mifluid.jit import numba
    fake = types.SimpleNamespace(threads=1, log=[str(tmp_path / "job.log")])
    monkeypatch.setitem(sys.modules["__main__"].__dict__, "snakemake", fake)
    seen = []

    def main(argv):
        seen.append(numba.get_num_threads())
        print("ran with", argv)
        return 0
    numba.set_num_threads(numba.config.NUMBA_NUM_THREADS)
    try:
        assert workflow.run(main, lambda snakemake: ["a", 2]) == 0
    finally:
        numba.set_num_threads(numba.config.NUMBA_NUM_THREADS)
    assert seen == [1]
    assert "ran with ['a', '2']" in (tmp_path / "job.log").read_text()


def test_a_streets_fidelity_row_carries_the_slip_at_the_body():
    """The slip measured with the regime (characterize --slip) is in the street's row, in D."""
    tables = _tables_module()
    record = {"regime": {"reynolds": 11.4, "mach": 0.26, "outside": ["Re = 11.4 below 47"],
                         "slip_length_l": 1.34, "slip_fraction": 0.62},
              "verdicts": [{"phenomenon": "two_way_force", "details": {"drag_coefficient": 2.1}}]}
    verdict = {"phenomenon": "von_karman", "passed": False,
               "details": {"recirculation_length_D": 0.0, "blockage": 0.25}}
    row = tables.fidelity_row("E3_driven", "subsonic", record, verdict)
    assert (row["slip_length_d"], row["slip_fraction"]) == (1.34, 0.62)
    assert row["drag_coefficient"] == 2.1 and row["regime"].startswith("outside")
    no_wall = tables.fidelity_row("E3", "v", {**record, "regime": {"reynolds": 50.0}}, verdict)
    assert no_wall["slip_length_d"] is None


def _same_box_module():
    import importlib.util
    spec = importlib.util.spec_from_file_location("same_box", ROOT / "analysis" / "same_box.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def _criteria(tmp_path, seeds_re, diameter=0.4):
    paths = []
    for seed, re in enumerate(seeds_re, 1):
        record = {"status": "complete",
                  "regime": {"by_phenomenon": {"von_karman": {"reynolds": re}}},
                  "verdicts": [{"phenomenon": "von_karman", "passed": False,
                                "details": {"diameter_m": diameter}}]}
        paths.append(tmp_path / f"seed{seed}.json")
        paths[-1].write_text(json.dumps(record))
    return [str(p) for p in paths]


def test_a_wake_s_same_box_answer_runs_at_the_seeds_mean_re_and_is_cached(tmp_path,
                                                                            monkeypatch):
    """E3_driven's box (doubly periodic, U held) with a band: the answer at the mean Re of the
    seeds (18 and 22 -> 20), steady (no St), and a second call reads the cache, not the
    solver; a channel with walls has no same-box answer and says why."""
    pytest.importorskip("lbmpy")
    same_box = _same_box_module()
    band = ("forcing.wake={groups: [fluid], axis: x, velocity: 0.05 m/s, region: {lower: "
            "[2.4 m, 0 m], upper: [3.2 m, 1.6 m]}, refresh: {time: 4 s, temperature: 0 J}}")
    words = [str(tmp_path / "answer.json"), "--scene", "config/scenes/e3_driven.yaml",
             "--set", band, "--criteria", *_criteria(tmp_path, [18.0, 22.0]),
             "--resolutions", "20", "--flow-times", "30", "--cache", str(tmp_path / "cache")]
    assert same_box.main(words) == 0
    answer = json.loads((tmp_path / "answer.json").read_text())
    assert answer["status"] == "complete" and answer["reynolds"] == 20.0
    assert answer["box"]["bands"] == [[[2.4, 3.2], 4.0, 0.05]]
    assert answer["answer"]["cells"] == [160, 80] and answer["answer"]["strouhal"] != \
        answer["answer"]["strouhal"]
    from mifluid.study import lattice_boltzmann

    def refuse(*_, **__):
        raise AssertionError("the solver ran again")
    monkeypatch.setattr(lattice_boltzmann, "periodic_wake", refuse)
    assert same_box.main(words) == 0
    assert json.loads((tmp_path / "answer.json").read_text()) == answer
    walls = [str(tmp_path / "walls.json"), "--scene", "config/scenes/e3_pressure.yaml",
             "--criteria", *_criteria(tmp_path, [50.0])]
    assert same_box.main(walls) == 0
    none = json.loads((tmp_path / "walls.json").read_text())
    assert none == {"status": "none", "reason": "the box is not periodic both ways (walls or "
                                                "open sides)"}


def test_a_same_box_answer_brackets_its_onset_and_the_row_carries_it(tmp_path, monkeypatch):
    """--onset bisects between a steady Re and the particle runs' (where the box sheds there),
    each run cached; the fidelity row carries the bracket; a box steady at its upper end says
    why it has none. The solver is a stand-in that sheds above Re 49.5."""
    pytest.importorskip("lbmpy")
    same_box = _same_box_module()
    tables = _tables_module()
    from mifluid.study import lattice_boltzmann
    ran = []

    def solver(box, reynolds, cells, speed, flow_times):
        ran.append(reynolds)
        sheds = reynolds > 49.5
        return {"strouhal": 0.18 if sheds else float("nan"),
                "probe_strouhal": 0.18 if sheds else float("nan"), "drag_coefficient": 1.7,
                "lift_amplitude": 0.3 if sheds else 0.0, "wake_length_d": 0.0 if sheds else 2.0,
                "cells_per_diameter": cells, "reynolds": reynolds}
    monkeypatch.setattr(lattice_boltzmann, "periodic_wake", solver)
    words = [str(tmp_path / "answer.json"), "--scene", "config/scenes/e3_driven.yaml",
             "--criteria", *_criteria(tmp_path, [72.0, 74.0]), "--onset", "20", "100",
             "--flow-times", "30", "--cache", str(tmp_path / "cache")]
    assert same_box.main(words) == 0
    answer = json.loads((tmp_path / "answer.json").read_text())
    steady, shedding = answer["onset"]["bracket"]
    assert steady <= 49.5 < shedding and (shedding - steady) / shedding <= 0.02
    assert answer["onset"]["runs"][0]["reynolds"] == 73.0       # the particle runs' Re first
    assert ran.count(73.0) == 1                                   # the answer's run, cached
    record = {"regime": {"reynolds": 73.0}, "verdicts": []}
    verdict = {"phenomenon": "von_karman", "passed": True,
               "details": {"probe_strouhal": 0.225, "check_frequency": True}}
    row = tables.fidelity_row("E3_driven", "v", record, verdict, answer)
    assert (row["same_box_onset_steady_reynolds"], row["same_box_onset_shedding_reynolds"]) == (
        steady, shedding)
    assert f"starts to shed between Re {steady:.3g} and {shedding:.3g}" in row["same_box_note"]
    words[words.index("--criteria") + 1:words.index("--onset")] = _criteria(tmp_path, [11.0])
    words[words.index("--onset") + 2] = "40"
    assert same_box.main(words) == 0
    none = json.loads((tmp_path / "answer.json").read_text())["onset"]
    assert none["bracket"] is None and none["reason"] == ("the wake does not shed at Re 40: no "
                                                          "onset below it")


def test_a_same_box_answer_at_the_one_flow_curve_s_re(tmp_path, monkeypatch, capsys):
    """--reynolds-from runs the box at the case's Re of the one flow curve, not its seeds'
    mean, and says so; a case whose one curve has no Re has no answer and says why; a case
    the file does not hold is a usage error naming it. The solver is a stand-in."""
    pytest.importorskip("lbmpy")
    same_box = _same_box_module()
    from mifluid.study import lattice_boltzmann
    ran = []

    def solver(box, reynolds, cells, speed, flow_times):
        ran.append(reynolds)
        return {"strouhal": float("nan"), "probe_strouhal": float("nan"),
                "drag_coefficient": 2.0, "lift_amplitude": 0.0, "wake_length_d": 1.0,
                "cells_per_diameter": cells, "reynolds": reynolds}
    monkeypatch.setattr(lattice_boltzmann, "periodic_wake", solver)
    one_curve = tmp_path / "one_flow_curve.json"
    one_curve.write_text(json.dumps({"fit": None, "reason": "too few points", "cases": {
        "low": {"reynolds": 23.3, "reynolds_stderr": 1.8, "resolved": True},
        "none": {"reynolds": float("nan"), "reynolds_stderr": float("nan"),
                 "resolved": False}}}))
    words = [str(tmp_path / "answer.json"), "--scene", "config/scenes/e3_driven.yaml",
             "--criteria", *_criteria(tmp_path, [38.0]), "--flow-times", "30",
             "--cache", str(tmp_path / "cache"), "--reynolds-from", str(one_curve), "low"]
    assert same_box.main(words) == 0
    answer = json.loads((tmp_path / "answer.json").read_text())
    assert ran == [23.3] and answer["reynolds"] == 23.3 and answer["reynolds_seeds"] == [38.0]
    assert answer["reynolds_source"] == "the one flow curve of low, none"
    assert same_box.main(words[:-1] + ["none"]) == 0
    assert json.loads((tmp_path / "answer.json").read_text()) == {
        "status": "none", "reason": "no Re from the one flow curve: too few points"}
    with pytest.raises(SystemExit):
        same_box.main(words[:-1] + ["absent"])
    assert "--reynolds-from: no case 'absent' in" in capsys.readouterr().err


def test_a_streets_fidelity_row_carries_its_same_box_answer():
    """St over the same-box St in the row, the coarser resolution's St beside; a case with
    none says why."""
    tables = _tables_module()
    record = {"regime": {"reynolds": 82.0},
              "verdicts": [{"phenomenon": "two_way_force", "details": {"drag_coefficient": 2.1}}]}
    verdict = {"phenomenon": "von_karman", "passed": True,
               "details": {"probe_strouhal": 0.227, "blockage": 1 / 6, "check_frequency": True}}
    runs = [{"strouhal": 0.1814, "probe_strouhal": 0.1813, "drag_coefficient": 1.68,
             "lift_amplitude": 0.30, "wake_length_d": 1.57, "cells_per_diameter": 20},
            {"strouhal": 0.1818, "probe_strouhal": 0.1818, "drag_coefficient": 1.67,
             "lift_amplitude": 0.295, "wake_length_d": 1.5, "cells_per_diameter": 30}]
    answer = {"status": "complete", "reynolds": 82.0, "runs": runs, "answer": runs[-1]}
    row = tables.fidelity_row("E3_street", "re95_quick", record, verdict, answer)
    assert row["strouhal_over_same_box"] == pytest.approx(0.227 / 0.1818)
    assert row["strouhal_matches_same_box"] is False                    # 25 % above
    assert (row["same_box_strouhal_coarser"], row["same_box_cells_per_diameter"]) == (0.1813, 30)
    none = tables.fidelity_row("E3", "v", record, verdict, {"status": "none", "reason": "walls"})
    assert none["same_box_note"] == "none: walls" and none["same_box_strouhal"] is None
    # a wake whose probe has no valid frequency has no St, nor a ratio to the same box's
    unfound = {**verdict, "details": {**verdict["details"], "check_frequency": False}}
    row = tables.fidelity_row("E3_street", "re95_quick", record, unfound, answer)
    assert row["measured"] is None and row["strouhal_over_same_box"] is None


def test_the_fidelity_markdown_is_a_table_people_read():
    """Streets with St beside Williamson's and the same box's, C_d and L_r with the same box's
    in parentheses, 3 significant figures, the reasons in notes: no nan, no long line."""
    tables = _tables_module()
    record = {"regime": {"reynolds": 73.30405, "mach": 0.489347, "outside": []},
              "verdicts": [{"phenomenon": "two_way_force",
                            "details": {"drag_coefficient": 2.0751945}}]}
    verdict = {"phenomenon": "von_karman", "passed": True,
               "details": {"probe_strouhal": 0.2252877, "blockage": 1 / 6,
                           "check_frequency": True, "recirculation_length_D": 0.0,
                           "fluid_inside_body": 227.396, "flow_through_body_U": 0.0378579}}
    run = {"strouhal": 0.1764, "probe_strouhal": 0.17645, "drag_coefficient": 1.7156668,
           "lift_amplitude": 0.25, "wake_length_d": 1.7016, "cells_per_diameter": 20}
    street = tables.fidelity_row("E3_street", "re95_quick", record, verdict,
                                 {"status": "complete", "reynolds": 73.3, "runs": [run],
                                  "answer": run})
    low = {"regime": {"reynolds": 11.4, "mach": 0.26, "outside": ["Re = 11.4 below 47"]},
           "verdicts": []}
    below = tables.fidelity_row("E3_driven", "subsonic", low, {**verdict, "passed": False})
    curls = tables.fidelity_row("E1", "linear", {"regime": {"reynolds": 4.3, "outside": [
        "Re = 4.3 below 100"]}, "verdicts": []}, {"phenomenon": "curls", "passed": False,
                                                   "details": {}})
    text = tables.readable_fidelity(pd.DataFrame([street, below, curls]))
    assert ("| E3_street | re95_quick | passed | inside | 73.3 | 0.489 | 0.225 | 0.148 | 0.176 "
            "| 1.28 | 2.08 (1.72) | 0 (1.7) | 227 | 0.038 | 1 |") in text
    assert "| E1 | linear | curls | failed | outside | 4.3 |" in text
    assert "2. E3_driven subsonic, von_karman: " in text and "Re = 11.4 below 47" in text
    assert "nan" not in text
    assert max(len(line) for line in text.splitlines() if line.startswith("|")) < 200


def test_the_search_markdown_is_a_table_people_read():
    """One short row per simplification (verdict, seeds, Re and Ma to 3 figures, inside or
    outside, whether it loses the phenomenon), what it changed and measured in notes."""
    tables = _tables_module()
    rows = [{"experiment": "E3_street", "variant": "re95_quick", "phenomenon": "von_karman",
             "simplification": "no_viscous", "overrides": "interactions.viscous=null",
             "measured": "- (rows in 46 % of the frames)", "verdict": "absent",
             "seeds_passed": "0/2", "reynolds": 74.40293068873245, "mach": 0.4744648,
             "medium_state": "liquid", "judged": "inside regime", "regime_kept": "ν kept",
             "lost": True},
            {"experiment": "E3_street", "variant": "re95_quick", "phenomenon": "von_karman",
             "simplification": "half_particles", "overrides": "groups.fluid.place.spacing=0.057",
             "measured": "run not run: outside its regime", "verdict": "outside regime",
             "seeds_passed": "0/2", "reynolds": 76.434, "mach": 0.72174, "medium_state": None,
             "judged": "outside regime: Ma = 0.722 above 0.5", "regime_kept": None,
             "lost": None}]
    text = tables.readable_search(pd.DataFrame(rows))
    assert ("| E3_street | re95_quick | von_karman | no_viscous | absent | 0/2 | 74.4 | 0.474 "
            "| liquid | inside | **yes** | 1 |") in text
    assert "| half_particles | outside regime | 0/2 | 76.4 | 0.722 | – | outside | – | 2 |" in text
    assert ("2. E3_street re95_quick half_particles, von_karman: "
            "`groups.fluid.place.spacing=0.057`. run not run") in text
    assert "Ma = 0.722 above 0.5" in text and "nan" not in text and "None" not in text


def test_a_job_s_log_holds_its_command_as_one_pastes_it(tmp_path, monkeypatch):
    """The log's first line is the job's command (issue 43, item 9): this Python, the script
    (not Snakemake's temporary copy) and the arguments quoted, spaces and braces kept."""
    import shlex
    import types

    from mifluid.apps import workflow
    fake = types.SimpleNamespace(threads=1, log=[str(tmp_path / "job.log")])
    monkeypatch.setitem(sys.modules["__main__"].__dict__, "snakemake", fake)
    monkeypatch.setattr(sys.modules["__main__"], "__file__",
                        "/w/.snakemake/scripts/tmp1x_ab9.simulate.py", raising=False)
    words = ["config/scenes/e3_street.yaml", "out.nc", "--set",
             "forcing.inflow={groups: [fluid], velocity: 0.09 m/s}", "--set", "duration=450 s"]
    assert workflow.run(lambda argv: 0, lambda snakemake: words) == 0
    first = (tmp_path / "job.log").read_text().splitlines()[0]
    assert first.startswith("command: ")
    assert shlex.split(first[len("command: "):]) == [sys.executable, "analysis/simulate.py",
                                                     *words]


def test_a_wake_table_s_job_gets_the_command_line_its_parser_reads():
    """The wake tables' rules (one_flow_curve, convergence, reynolds_curve, st_split) build
    their command lines with one function, and the scripts' shared parser reads it back."""
    from types import SimpleNamespace

    from mifluid.apps import workflow
    job = SimpleNamespace(output=["results/fidelity/one_flow_curve.json"],
                          params=SimpleNamespace(results="results", experiment="E3_street",
                                                 seeds=[1, 2]))
    words = workflow.wake_table_arguments(job, "--cases", "re20_solid", "re40_solid")
    assert words == ["results/fidelity/one_flow_curve", "--results", "results",
                     "--experiment", "E3_street", "--seeds", "1", "2", "--cases",
                     "re20_solid", "re40_solid"]
    parser = workflow.wake_table_parser("a wake table")
    parser.add_argument("--cases", nargs="+", required=True)
    args = parser.parse_args(words)
    assert (args.output.with_suffix(".json"), args.seeds, args.cases) == (
        pathlib.Path("results/fidelity/one_flow_curve.json"), [1, 2], ["re20_solid", "re40_solid"])

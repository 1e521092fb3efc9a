"""The phenomenon suite's machinery (mifluid.study.phenomena, analysis/expected.py), fast: the
verdict words, the recorded verdicts against the config, a user's own phenomenon test."""

import json
import pathlib
import sys

import pytest
import yaml

from mifluid.errors import InputError
from mifluid.study.phenomena import (
    Observation,
    VerdictChanged,
    across_seeds,
    check,
    config_cases,
    expected_document,
    mismatches,
    read_expected,
    verdict_of,
)

ROOT = pathlib.Path(__file__).resolve().parents[1]
CONFIG = yaml.safe_load((ROOT / "config" / "config.yaml").read_text())
EXAMPLE = ROOT / "config" / "scenes" / "example.yaml"
SHORT = ["duration=0.3 s", "output_interval=0.05 s"]


def test_the_verdict_words():
    assert verdict_of("complete", True, False, []) == "present"
    assert verdict_of("complete", False, True, []) == "absent"             # inside its regime
    assert verdict_of("complete", True, True, ["Ma = 3 above 0.3"]) == "outside regime"
    assert verdict_of("complete", True, False, ["Ma = 3 above 0.3"]) == "present"  # not bounded
    assert verdict_of("FAILED: blew up", None, False, []) == "run failed"
    assert verdict_of("complete", None, False, []) == "run failed"         # not analysed
    # a model not run because it was outside its regime: outside, whatever the phenomenon
    assert verdict_of("NOT RUN: outside its regime: Re = 12 below 47", None, False, []) == \
        "outside regime"
    assert verdict_of("NOT RUN: a linearised interaction made no link: glue ...", None, True,
                      []) == "not run"


def test_a_verdict_over_seeds_says_when_only_some_show_it():
    assert across_seeds(["present", "present"]) == "present"
    assert across_seeds(["absent", "absent", "absent"]) == "absent"
    assert across_seeds(["present", "absent"]) == "in some seeds"        # never rounded
    assert across_seeds(["absent", "present", "present"]) == "in some seeds"
    assert across_seeds(["present", "outside regime"]) == "outside regime"  # a seed's solid
    assert across_seeds(["present", "run failed"]) == "run failed"


def test_a_changed_verdict_over_seeds_names_each_seed():
    seeds = [{"curls": Observation("curls", word, 1.0, "turns", "r")}
             for word in ("present", "absent")]
    lines = mismatches(seeds, {"curls": "present"}, "X.v")
    assert lines == ["X.v: curls: expected present, found in some seeds (seed 1 of 2: present "
                     "(1 turns: r); seed 2 of 2: absent (1 turns: r))"]
    assert mismatches(seeds, {"curls": "in some seeds"}, "X.v") == []


@pytest.mark.parametrize("profile", ["quick", "full"])
def test_every_claim_of_the_profile_has_a_recorded_verdict(profile):
    """config/expected.yaml and the config's claims agree, case by case (full: where recorded)."""
    cases = config_cases({**CONFIG, "profile": profile}, ROOT)
    try:
        expected = read_expected(ROOT / "config" / "expected.yaml", profile)
    except InputError:
        assert profile == "full", "the quick profile's verdicts must be recorded"
        pytest.skip("the full profile's verdicts are not recorded (not run on this machine)")
    assert set(expected) == set(cases)
    for key, case in cases.items():
        assert set(expected[key]) == set(case["phenomena"]), key


def test_a_wrong_verdict_word_is_named_with_its_place(tmp_path):
    path = tmp_path / "expected.yaml"
    path.write_text("quick:\n  E1:\n    thresholded: {curls: yes please}\n")
    with pytest.raises(InputError, match=r"quick\.E1\.thresholded\.curls: 'yes please' is not "
                                         r"one of present, absent, in some seeds, outside regime, run failed, not run"):
        read_expected(path, "quick")
    with pytest.raises(InputError, match=r"no verdicts recorded for the profile 'full'"):
        read_expected(path, "full")


def test_an_unknown_phenomenon_is_named_before_anything_runs(monkeypatch):
    monkeypatch.setattr("mifluid.study.phenomena.simulate",
                        lambda *args, **options: pytest.fail("the scene was run"))
    with pytest.raises(InputError, match=r"unknown phenomenon 'curl'; the criteria judge curls"):
        check(EXAMPLE, {"curl": "present"})


def test_a_users_scene_passes_and_a_changed_verdict_says_what_was_measured():
    check(EXAMPLE, {"dissipation": "present"}, overrides=SHORT)
    with pytest.raises(VerdictChanged, match=r"example\.yaml: dissipation: expected absent, found "
                                             r"present \(.* 1: .* dissipated"):
        check(EXAMPLE, {"dissipation": "absent"}, overrides=SHORT)


def test_a_phenomenon_outside_its_regime_is_not_judged():
    """Supersonic and short (a regime as mifluid characterize gives it) in a medium that is a
    solid: outside, with the reasons; the phenomena the regime does not bound are judged."""
    regime = {"phenomena": ["curls"], "group": "upper", "length": 0.5, "speed": 0.4}
    measured = {"reynolds": 40.0, "reynolds_lower_bound": float("nan"), "mach": 2.1,
                "resolution": 20.0, "flow_times": 0.24, "nu_m2_s": 5e-3, "sound_speed_m_s": 0.19,
                "speed_m_s": 0.4, "length_m": 0.5}
    found = check(EXAMPLE, {"curls": "outside regime", "dissipation": "present"},
                  overrides=SHORT, regime=regime, measured=measured)
    low, short, solid = found["curls"].outside         # the example's medium at rest: a glass
    # curls' bounds (mifluid.study.regime.BOUNDS): Re >= 100, 10 flow times, no Mach bound
    assert (low, short) == ("Re = 40 below 100", "0.24 flow times L / U, fewer than 10")
    assert solid.startswith("the medium is a glass (Lindemann") and "not a fluid" in solid
    assert found["dissipation"].outside == []
    assert "Re 40, Ma 2.1" in found["curls"].describe()
    with pytest.raises(InputError, match=r"regime: mach: not a key of a target regime .* the "
                                         r"same in every experiment"):
        check(EXAMPLE, {"curls": "absent"}, regime={**regime, "mach": 0.3}, measured=measured)


def fake_run(tmp_path, status="complete", outside=()):
    """A one-experiment config and the criteria its workflow run would leave."""
    config = {"profile": "quick", "profiles": {"quick": {"seeds": [4]}},
              "experiments": {"X": {"scene": str(EXAMPLE), "regime": {
                  "phenomena": ["curls"], "group": "upper", "length": 0.5, "speed": 0.1},
                  "variants": {"a": {"claims": {"curls": True, "dissipation": True}}}}}}
    folder = tmp_path / "results" / "criteria" / "X" / "a"
    folder.mkdir(parents=True)
    verdicts = [{"phenomenon": "curls", "passed": False, "value": 0.1, "unit": "turns",
                 "reason": "r"},
                {"phenomenon": "dissipation", "passed": True, "value": 0.5, "unit": "1",
                 "reason": "r"}]
    regime = {"reynolds": 10.0, "mach": 0.5, "resolution": 20.0, "flow_times": 9.0,
              "outside": list(outside), "by_phenomenon": {"curls": {
                  "reynolds": 10.0, "mach": 0.5, "resolution": 20.0, "flow_times": 9.0,
                  "outside": list(outside)}}}
    (folder / "seed4.json").write_text(json.dumps({"status": status, "regime": regime,
                                                   "verdicts": verdicts}))
    return config


def test_the_verdicts_recorded_from_a_workflow_run(tmp_path):
    config = fake_run(tmp_path)
    assert expected_document(config, tmp_path / "results") == {
        "quick": {"X": {"a": {"curls": "absent", "dissipation": "present"}}}}
    outside = fake_run(tmp_path / "2", outside=["Ma = 0.5 above 0.3"])
    assert expected_document(outside, tmp_path / "2" / "results")["quick"]["X"]["a"] == {
        "curls": "outside regime", "dissipation": "present"}
    with pytest.raises(InputError, match=r"seed4\.json: cannot read the run's criteria"):
        expected_document(config, tmp_path / "nowhere")


def test_the_recording_command_keeps_the_other_profiles(tmp_path, monkeypatch):
    sys.path.insert(0, str(ROOT / "analysis"))
    import expected
    config = fake_run(tmp_path)
    (tmp_path / "config").mkdir()
    (tmp_path / "config" / "config.yaml").write_text(yaml.safe_dump(config))
    output = tmp_path / "config" / "expected.yaml"
    output.write_text("full:\n  X:\n    a: {curls: present, dissipation: present}\n")
    assert expected.main(["--config", str(tmp_path / "config" / "config.yaml"), "--results",
                          str(tmp_path / "results"), "-o", str(output)]) == 0
    written = yaml.safe_load(output.read_text())
    assert written["quick"]["X"]["a"]["curls"] == "absent"
    assert written["full"]["X"]["a"]["curls"] == "present"
    assert output.read_text().startswith("# The verdicts the phenomenon suite expects")

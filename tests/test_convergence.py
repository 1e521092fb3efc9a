"""A street's numbers against the resolution: the seeds' summary and Richardson's limit read
back from synthetic sequences with a known answer, and a sequence that allows none named."""

import math

import numpy as np
import pytest

from mifluid.study.convergence import (against_same_box, case_row, extrapolated, limits,
                                       onset_against_box, onset_bracket, street_numbers)


@pytest.mark.parametrize("limit, slope, order", [(0.2, 0.5, 2.0), (0.18, 0.9, 1.0),
                                                 (0.21, -3.0, 3.0)])
def test_a_known_limit_and_order_are_read_back(limit, slope, order):
    resolutions = [20, 30, 40]
    values = [limit + slope * (1 / r) ** order for r in resolutions]
    found, p, reason = extrapolated(resolutions, values)
    assert found == pytest.approx(limit, rel=1e-9) and p == pytest.approx(order, rel=1e-6)
    assert reason == ""


@pytest.mark.parametrize("resolutions, values, why", [
    ([20, 30], [0.22, 0.21], "2 resolutions with a value; three are needed"),
    ([20, 30, 40], [0.22, 0.20, 0.21], "not monotone in the resolution"),
    ([20, 30, 40], [0.22, 0.21, math.nan], "2 resolutions with a value"),
    ([20, 30, 40], [0.30, 0.2999, 0.20], "needs an order outside 0.5-4"),
])
def test_a_sequence_that_allows_no_limit_says_why(resolutions, values, why):
    found, order, reason = extrapolated(resolutions, values)
    assert math.isnan(found) and math.isnan(order) and why in reason


def record(st, cd, drag=0.16, lift_rms=0.09, resolution=20.0, street=True, reynolds=97.0,
           wake=0.9, resolved=True, regime=None):
    return {"regime": {"resolution": resolution, "reynolds": reynolds, "mach": 0.49,
                       "nu_flow_resolved": resolved, **(regime or {})},
            "verdicts": [
                {"phenomenon": "von_karman", "passed": street,
                 "details": {"probe_strouhal": st, "lift_strouhal": st + 0.004,
                             "recirculation_length_D": wake}},
                {"phenomenon": "two_way_force", "passed": True,
                 "details": {"drag_N": drag, "drag_coefficient": cd, "lift_rms_N": lift_rms}}]}


def test_a_case_s_seeds_are_summarised_beside_its_same_box():
    records = [record(0.213, 1.61), record(0.222, 1.70), record(0.226, 1.92, street=False)]
    row = case_row("re95_solid", records, {"answer": {"probe_strouhal": 0.188,
                                                       "drag_coefficient": 1.63}})
    assert (row["seeds"], row["streets"], row["resolution"]) == (3, 2, 20.0)
    assert row["strouhal"] == pytest.approx(0.2175)             # the two streets' alone
    assert row["strouhal_deviation"] == pytest.approx(0.0063640, rel=1e-3)
    assert row["strouhal_spread"] == pytest.approx(0.0063640 / 0.2175, rel=1e-3)
    assert row["strouhal_over_same_box"] == pytest.approx(0.2175 / 0.188)
    assert row["drag_coefficient"] == pytest.approx((1.61 + 1.70 + 1.92) / 3)   # every seed's
    assert street_numbers(records[0])["lift_amplitude"] == pytest.approx(
        math.sqrt(2) * 0.09 * 1.61 / 0.16)
    assert math.isnan(case_row("x", records[:1])["strouhal_deviation"])
    assert math.isnan(case_row("x", records)["same_box_strouhal"])


def test_a_seed_s_re_ma_and_resolution_are_the_wake_s_own():
    """Where the regime judged the street at its own U and D (by_phenomenon), a seed's Re, Ma
    and resolution are those, as its same box's Re is, and Re's error scales with Re; where it
    did not, the target's."""
    own = {"reynolds": 95.0, "mach": 0.5, "resolution": 19.5, "speed_m_s": 0.09,
           "length_m": 0.78}
    regime = {"speed_m_s": 0.09, "length_m": 0.8, "reynolds_stderr": 5.0,
              "by_phenomenon": {"von_karman": own}}
    numbers = street_numbers(record(0.2, 1.6, reynolds=97.0, regime=regime))
    assert (numbers["reynolds"], numbers["mach"], numbers["resolution"]) == (95.0, 0.5, 19.5)
    assert numbers["reynolds_stderr"] == pytest.approx(5.0 * 0.78 / 0.8)
    target = street_numbers(record(0.2, 1.6, reynolds=97.0, regime={"reynolds_stderr": 5.0}))
    assert (target["reynolds"], target["reynolds_stderr"]) == (97.0, 5.0)


def test_the_convergence_table_and_figure_from_a_results_folder(tmp_path):
    """analysis/convergence.py on three resolutions whose St follows 0.2 + 8 h² exactly: the
    table gives each case and the limit 0.2 at order 2, and the figure is written."""
    import json
    import pathlib
    import subprocess
    import sys
    root = pathlib.Path(__file__).parent.parent
    cases = {"coarse": 20, "middle": 30, "fine": 40}
    for case, resolution in cases.items():
        st = 0.2 + 8 / resolution ** 2
        folder = tmp_path / "criteria" / "E3_street" / case
        folder.mkdir(parents=True)
        for seed, offset in ((1, -0.001), (2, 0.0), (3, 0.001)):
            (folder / f"seed{seed}.json").write_text(json.dumps(
                record(st + offset, 1.6 + 1 / resolution, resolution=resolution)))
    (tmp_path / "navier_stokes" / "E3_street").mkdir(parents=True)
    (tmp_path / "navier_stokes" / "E3_street" / "fine.json").write_text(json.dumps(
        {"answer": {"probe_strouhal": 0.188, "drag_coefficient": 1.63}}))
    out = tmp_path / "fidelity" / "convergence"
    out.parent.mkdir()
    done = subprocess.run([sys.executable, str(root / "analysis" / "convergence.py"), str(out),
                           "--results", str(tmp_path), "--experiment", "E3_street",
                           "--cases", "fine", "coarse", "middle", "--seeds", "1", "2", "3"],
                          capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stderr
    table = out.with_suffix(".md").read_text()
    assert "| coarse | 20 |" in table.split("| middle |")[0]          # coarsest first
    assert "| fine | 40 | 97 | 0.49 | 3/3 | 0.205 ± 0.001 |" in table
    assert "| 0.188 | 1.09 |" in table                                # its same box beside it
    assert "- strouhal: 0.2 (order p = 2)" in table
    assert "- drag_coefficient: 1.6 (order p = 1)" in table
    assert "- strouhal_over_same_box: none: 1 resolution with a value" in table  # 1 box
    assert out.with_suffix(".png").stat().st_size > 10_000


def test_st_has_no_limit_where_re_moves_with_the_resolution():
    """Cases at Re 97, 79 and 156 mix resolution and Re: St and C_d get no limit, St over
    each case's own same box one."""
    rows = []
    for resolution, reynolds, st in ((20, 97.0, 0.22), (30, 79.0, 0.21), (40, 156.0, 0.205)):
        row = case_row(f"r{resolution}", [record(st, 1.6, resolution=resolution)],
                       {"answer": {"probe_strouhal": st / (1 + 4 / resolution ** 2)}})
        row["reynolds"] = reynolds
        rows.append(row)
    found = limits(rows)
    assert found["strouhal"][2] == "Re differs between the resolutions (79-156)"
    assert math.isnan(found["drag_coefficient"][0])
    assert found["strouhal_over_same_box"][0] == pytest.approx(1.0, abs=1e-6)


def test_which_ingredient_moves_st_from_a_results_folder(tmp_path):
    """analysis/st_split.py on three cases with known St and boxes: each change of St over its
    own box is read back with the seeds' standard errors, the table and figure written."""
    import json
    import pathlib
    import subprocess
    import sys
    root = pathlib.Path(__file__).parent.parent
    cases = {"solid": (0.22, 0.19), "ring": (0.23, 0.19), "step": (0.20, 0.20)}  # (St, box)
    for case, (st, box) in cases.items():
        folder = tmp_path / "criteria" / "E3_street" / case
        folder.mkdir(parents=True)
        for seed, offset in ((1, -0.002), (2, 0.0), (3, 0.002)):
            (folder / f"seed{seed}.json").write_text(json.dumps(record(st + offset, 1.6)))
        boxes = tmp_path / "navier_stokes" / "E3_street"
        boxes.mkdir(parents=True, exist_ok=True)
        (boxes / f"{case}.json").write_text(json.dumps({"answer": {"probe_strouhal": box}}))
    out = tmp_path / "fidelity" / "st_split"
    out.parent.mkdir()
    done = subprocess.run([sys.executable, str(root / "analysis" / "st_split.py"), str(out),
                           "--results", str(tmp_path), "--experiment", "E3_street",
                           "--seeds", "1", "2", "3",
                           "--change", "ring", "solid", "the porous ring",
                           "--change", "step", "solid", "the step halved"],
                          capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stderr
    table = out.with_suffix(".md").read_text()
    error = math.hypot(0.002 / math.sqrt(3) / 0.19, 0.002 / math.sqrt(3) / 0.19)
    assert f"| the porous ring | ring | solid | {0.23 / 0.19 - 0.22 / 0.19:+.3f} |" in table
    assert f"| the step halved | step | solid | {1 - 0.22 / 0.19:+.3f} |" in table
    assert f"| {error:.2g} |" in table
    assert table.index("| solid |") < table.index("| ring |") < table.index("| step |")
    assert out.with_suffix(".png").stat().st_size > 10_000


def curve_row(reynolds, streets, seeds=3, st=0.2, cd=1.6, wake=1.0, box=None):
    """A case at ``reynolds`` with ``streets`` of ``seeds`` judged a street, St, C_d and L_r
    spread by ±1 % over the seeds, beside a same box ``box`` (its answer and onset)."""
    offsets = [-0.01, 0.0, 0.01][:seeds]
    records = [record(st * (1 + o), cd * (1 + o), street=i < streets, reynolds=reynolds,
                      wake=wake * (1 + o)) for i, o in enumerate(offsets)]
    return case_row(f"re{reynolds:g}", records, box)


def test_the_onset_is_bracketed_by_the_cases_steady_and_shedding_in_every_seed():
    rows = [curve_row(re, n) for re, n in ((97, 3), (20, 0), (60, 3), (40, 0))]
    assert onset_bracket(rows) == (40, 60, "")
    low, high, why = onset_bracket(rows + [curve_row(50, 1)])     # a case near the onset
    assert (low, high) == (40, 60) and "re50 (Re 50) a street in 1 of 3 seeds" in why
    low, high, why = onset_bracket(rows + [curve_row(80, 0)])     # no street above a street
    assert math.isnan(low) and "not monotone in Re" in why
    low, high, _ = onset_bracket([curve_row(20, 0), curve_row(40, 0)])
    assert low == 40 and math.isnan(high)


@pytest.mark.parametrize("particles, meets, why", [
    ((47.0, 50.0), True, "within 10 %"),
    ((40.0, 60.0), None, "wider than 10 %"),
    ((60.0, math.nan), False, "beyond 10 %"),        # steady at 60: the onset above 53.7
    ((math.nan, 40.0), False, "beyond 10 %"),        # a street at 40: the onset below 43.9
    ((math.nan, 50.0), None, "no case on the steady side"),
])
def test_the_onset_against_the_box_is_told_only_where_the_bracket_allows(particles, meets,
                                                                        why):
    found, reason = onset_against_box(particles, (48.3, 48.9))
    assert found is meets and why in reason
    assert onset_against_box(particles, (math.nan, math.nan))[0] is None


def test_a_case_is_judged_against_its_box_by_the_goals():
    shedding = {"answer": {"probe_strouhal": 0.2, "drag_coefficient": 1.6,
                           "wake_length_d": 1.4}}
    found = against_same_box(curve_row(97, 3, st=0.208, box=shedding))   # 4 %, spread 1 %
    assert found["kind"] == "shedding" and found["meets"] is True
    assert found["strouhal_ratio"] == pytest.approx(1.04)
    found = against_same_box(curve_row(97, 3, st=0.22, box=shedding))    # 10 % off
    assert found["meets"] is False and "St 10.0% from the box's" in found["why"]
    found = against_same_box(curve_row(97, 2, box=shedding))
    assert found["meets"] is False and "a street in 2 of 3 seeds" in found["why"]
    found = against_same_box(curve_row(97, 1, seeds=1, st=0.204, box=shedding))  # one seed
    assert found["meets"] is False and found["why"] == "no seeds' spread (one street)"
    steady = {"answer": {"probe_strouhal": math.nan, "drag_coefficient": 2.0,
                         "wake_length_d": 0.8}}
    found = against_same_box(curve_row(20, 0, cd=2.1, wake=0.84, box=steady))   # 5 % both
    assert found["kind"] == "steady" and found["meets"] is True
    assert found["drag_ratio"] == pytest.approx(1.05)
    assert found["wake_length_ratio"] == pytest.approx(1.05)
    found = against_same_box(curve_row(20, 0, cd=2.1, wake=0.6, box=steady))    # L_r 25 %
    assert found["meets"] is False and found["why"] == "L_r 25.0% from the box's"
    assert against_same_box(curve_row(20, 1, box=steady))["meets"] is False
    assert against_same_box(curve_row(20, 0))["meets"] is None                 # no box
    unmeasured = {**curve_row(20, 0, box=steady), "reynolds_resolved": False}
    found = against_same_box(unmeasured)
    assert found["meets"] is None and found["why"].startswith("Re not measured")


def test_the_reynolds_curve_table_and_figure_from_a_results_folder(tmp_path):
    """analysis/one_flow_curve.py then analysis/reynolds_curve.py on two steady and two
    shedding cases of one fluid with known numbers and boxes at their own Re and at the one
    curve's: each row's goal at each, the onset brackets and the figure."""
    import csv
    import json
    import pathlib
    import subprocess
    import sys
    root = pathlib.Path(__file__).parent.parent
    length, density = 0.8, 31.25                  # one fluid: σ = 0.01 γ̇^0.8 N/m at every U

    def flow_curve(speed):
        rates = np.array([0.25, 0.5, 1, 2, 4]) * speed / length
        return {"speed_m_s": speed, "length_m": length, "flow_curve": [
            {"shear_rate_1_s": r, "stress_n_m": 0.01 * r ** 0.8, "nu_m2_s":
             0.01 * r ** 0.8 / (density * r), "stress_stderr_n_m": 5e-4 * r ** 0.8}
            for r in rates]}

    def pooled_re(speed):                         # U L / ν(U / L) of that law
        rate = speed / length
        return speed * length * density * rate / (0.01 * rate ** 0.8)

    speeds = {"re40": 0.04, "re20": 0.02, "re60": 0.06, "re97": 0.09}
    # (own Re, street, C_d, L_r, the box at its own Re (C_d, L_r, St), at the one curve's)
    cases = {"re40": (40.0, False, 1.52, 2.2, (1.60, 2.3, math.nan), (1.52, 2.2, math.nan)),
             "re20": (20.0, False, 2.05, 0.9, (2.60, 0.94, math.nan), (2.05, 0.9, math.nan)),
             "re60": (60.0, True, 1.4, 1.5, (1.40, 1.5, 0.17), (1.4, 1.5, 0.17)),
             "re97": (97.0, True, 1.6, 1.4, (1.60, 1.4, 0.19), (1.6, 1.4, 0.2))}
    boxes = tmp_path / "navier_stokes" / "E3_street"
    boxes.mkdir(parents=True)
    for case, (re, street, cd, wake, own_box, one_box) in cases.items():
        folder = tmp_path / "criteria" / "E3_street" / case
        folder.mkdir(parents=True)
        for seed, offset in ((1, -0.002), (2, 0.0), (3, 0.002)):
            regime = flow_curve(speeds[case])
            if case == "re60":     # each seed's wake at its own U: 3 % apart, their mean 0.06
                regime["by_phenomenon"] = {"von_karman": {
                    "speed_m_s": 0.06 * (1 + 15 * offset), "length_m": length,
                    "reynolds": re, "mach": 0.49, "resolution": 20.0}}
            (folder / f"seed{seed}.json").write_text(json.dumps(record(
                0.2 + offset, cd, street=street, reynolds=re, wake=wake,
                resolved=case != "re20" or seed != 2,         # one seed's Re extrapolated
                regime=regime)))
        for name, (box_cd, box_wake, box_st) in ((case, own_box), (f"{case}.one_curve",
                                                                   one_box)):
            (boxes / f"{name}.json").write_text(json.dumps(
                {"answer": {"probe_strouhal": box_st, "drag_coefficient": box_cd,
                            "wake_length_d": box_wake},
                 "onset": {"bracket": [48.3, 48.9]} if name == "re97" else {}}))
    out = tmp_path / "fidelity" / "reynolds_curve"
    out.parent.mkdir()
    common = ["--results", str(tmp_path), "--experiment", "E3_street", "--cases", *cases]
    done = subprocess.run([sys.executable, str(root / "analysis" / "reynolds_curve.py"),
                           str(out), *common, "--seeds", "1", "2", "3"],
                          capture_output=True, text=True, timeout=120)
    assert done.returncode == 2 and "one_flow_curve.json not found" in done.stderr
    for script, words in (("one_flow_curve.py", [str(out.parent / "one_flow_curve"), *common,
                                                 "--seeds", "1", "2", "3"]),
                          ("reynolds_curve.py", [str(out), *common, "--seeds", "1", "2", "3"])):
        done = subprocess.run([sys.executable, str(root / "analysis" / script), *words],
                              capture_output=True, text=True, timeout=120)
        assert done.returncode == 0, done.stderr
    done = subprocess.run([sys.executable, str(root / "analysis" / "reynolds_curve.py"),
                           str(out), *common, "re120", "--seeds", "1"],
                          capture_output=True, text=True, timeout=120)
    assert done.returncode == 2 and "has no Re for re120: it was fitted for" in done.stderr
    one_curve = json.loads((out.parent / "one_flow_curve.json").read_text())
    assert one_curve["fit"]["points"] == 20 and one_curve["fit"]["flow_index"] == \
        pytest.approx(0.8, rel=1e-4)
    # the seeds' mean, as the own box's Re is (seed 1's alone would be 3 % low)
    assert one_curve["cases"]["re60"]["reynolds"] == pytest.approx(pooled_re(0.06), rel=1e-4)
    table = out.with_suffix(".md").read_text()
    assert table.index("| re20 |") < table.index("| re40 |") < table.index("| re60 |")
    assert (f"| re40 | 40 | {pooled_re(0.04):.3g} ± 0.8 | 0.49 | 20 | 0/3 | – | – / – | 1.52 ± "
            in table)                                              # steady: no St
    assert f"| re60 | 60 | {pooled_re(0.06):.3g} ± " in table      # the one fluid's Re
    assert "| 0.19 / 0.2 |" in table                               # re97's two boxes
    assert "the 20 points of the 4 cases' flow curves fitted as one" in table
    assert (f"on the one flow curve's Re between Re {pooled_re(0.04):.3g} (no street in any "
            f"seed) and {pooled_re(0.06):.3g}") in table
    assert ("| yes: L_r 4.3% from the box's, C_d 5.0% from the box's | yes: L_r 0.0% from "
            "the box's, C_d 0.0% from the box's |") in table       # re40, at each Re
    assert "| re20 | 20* |" in table and "| cannot tell: Re not measured" in table
    assert "\\* Re not measured: ν at U / D lies outside" in table
    assert "no: St 17.6% from the box's | no: St 17.6% from the box's |" in table    # re60
    assert "no: St 5.3% from the box's | yes: St 0.0% from the box's, spread 1.0% |" in table
    assert ("the same box between Re 48.3 and 48.9; the particles between Re 40 (no street in "
            "any seed) and 60 (a street in every seed), within 10 % of the box's: cannot "
            "tell") in table
    with open(out.with_suffix(".csv"), newline="") as handle:
        rows = {row["case"]: row for row in csv.DictReader(handle)}
    assert (rows["re97"]["meets"], rows["re97"]["one_curve_meets"]) == ("False", "True")
    assert float(rows["re97"]["one_curve_same_box_strouhal"]) == 0.2
    assert float(rows["onset"]["one_curve_onset_high"]) == pytest.approx(pooled_re(0.06))
    assert out.with_suffix(".png").stat().st_size > 10_000


def test_a_lift_check_blind_to_the_box_s_lift_cannot_tell():
    """Seeds whose every check passed but the lift's: where the box's C_l lies below the lift
    amplitude the check can see in each seed's lift (the judge's N × C_d / drag), the case
    cannot tell and bounds no end of the onset; where the box's lift would have been seen, it
    has no street. A seed that fails on its rows as well is no street either way."""
    def lift_failed(seen, reynolds=61.0, rows=True):
        found = record(0.18, 1.4, street=False, reynolds=reynolds)
        found["verdicts"][0]["details"].update(check_rows=rows, check_frequency=True,
                                               check_lift=False,
                                               lift_detection_amplitude_N=seen)
        return found
    box = {"answer": {"probe_strouhal": 0.165, "drag_coefficient": 1.4, "lift_amplitude": 0.14}}
    blind = case_row("re60", [lift_failed(0.05)] * 3, box)       # sees C_l ≥ 0.44 only
    assert street_numbers(lift_failed(0.05))["lift_detection_coefficient"] == \
        pytest.approx(0.05 * 1.4 / 0.16)
    assert blind["lift_hidden"] == 3 and blind["same_box_lift_amplitude"] == 0.14
    judged = against_same_box(blind)
    assert judged["meets"] is None and ("alone fails 3 of 3 seeds, blind to the box's C_l "
                                        "0.14: it sees 0.44 or more") in judged["why"]
    seeing = case_row("re60", [lift_failed(0.005)] * 3, box)     # sees C_l ≥ 0.044
    assert seeing["lift_hidden"] == 0 and against_same_box(seeing)["meets"] is False
    assert case_row("re60", [lift_failed(0.05, rows=False)] * 3, box)["lift_hidden"] == 0
    steady_box = {"answer": {"probe_strouhal": math.nan, "drag_coefficient": 1.9,
                             "lift_amplitude": 1e-4}}             # no shedding force to hide
    assert case_row("re40", [lift_failed(0.05)] * 3, steady_box)["lift_hidden"] == 0
    steady = case_row("re40", [record(0.0, 1.7, street=False, reynolds=44.0)] * 3, box)
    shedding = case_row("re85", [record(0.2, 1.5, reynolds=85.0)] * 3, box)
    low, high, reason = onset_bracket([steady, blind, shedding])
    assert (low, high) == (44.0, 85.0) and "re60 (Re 61) no street, the lift check blind" \
        in reason
    assert onset_bracket([steady, seeing, shedding])[:2] == (61.0, 85.0)

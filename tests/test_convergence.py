"""A street's numbers against the resolution: the seeds' summary and Richardson's limit read
back from synthetic sequences with a known answer, and a sequence that allows none named."""

import math

import pytest

from mifluid.study.convergence import case_row, extrapolated, limits, street_numbers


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


def record(st, cd, drag=0.16, lift_rms=0.09, resolution=20.0, street=True):
    return {"regime": {"resolution": resolution, "reynolds": 97.0, "mach": 0.49},
            "verdicts": [
                {"phenomenon": "von_karman", "passed": street,
                 "details": {"probe_strouhal": st, "lift_strouhal": st + 0.004,
                             "recirculation_length_D": 0.9}},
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

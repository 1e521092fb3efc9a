"""Golden regression: the stored checksums of short runs hold bit for bit on the CPU they were
recorded on, and their physics within round-off on any CPU (see golden_cases.py)."""

import json

import pytest
from golden_cases import CASES, GOLDEN_DIR, golden_file, host, run_case

RUNS = {}


def case_run(name):
    """Each case runs once for both tests."""
    if name not in RUNS:
        RUNS[name] = run_case(name)
    return RUNS[name]


@pytest.fixture(scope="module")
def recorded():
    path = golden_file(host())
    if not path.exists():
        known = ", ".join(sorted(p.stem for p in GOLDEN_DIR.glob("*.json")))
        pytest.skip(f"no golden checksums for this CPU {host()} (recorded on: {known}): "
                    "bit-for-bit results hold only on the same CPU")
    return json.loads(path.read_text())


@pytest.mark.parametrize("name", sorted(CASES))
def test_golden_run_is_unchanged(name, recorded):
    expected = recorded["cases"][name]
    found = case_run(name)
    changed = [v for v in expected["variables"]
               if found["variables"].get(v) != expected["variables"][v]]
    assert not changed, f"{name}: these stored variables changed: {changed}"
    assert found["variables"].keys() == expected["variables"].keys()
    assert (found["steps"], found["rebuilds"]) == (expected["steps"], expected["rebuilds"])
    assert len(found["verdicts"]) == len(expected["verdicts"])
    differ = [(e["phenomenon"], recorded_part(f, e), e) for f, e in
              zip(found["verdicts"], expected["verdicts"])
              if not within_round_off(recorded_part(f, e), e)]
    assert not differ, f"{name}: these verdicts changed (found, recorded): {differ}"


def recorded_part(found, expected):
    """What of a verdict was recorded: its numbers and every detail the record has (a detail
    added since, and the reason's wording, are not behaviour)."""
    part = {key: found[key] for key in expected if key not in ("reason", "details")}
    part["reason"] = expected["reason"]
    part["details"] = {key: found["details"].get(key) for key in expected.get("details", {})}
    return {key: part[key] for key in expected}


# A verdict's numbers are the analysis of the stored (bit-for-bit) variables: sums over
# particles and grid nodes, in an order that numpy, scipy and the analysis kernels choose
# (numpy's changes with its version and the CPU's vectors), so they hold to round-off.
ROUND_OFF = 1e-9


def within_round_off(found, expected):
    """Whether two records are the same, numbers within ``ROUND_OFF`` relative (1e-12 absolute
    near zero), everything else exactly."""
    if isinstance(expected, dict):
        return isinstance(found, dict) and found.keys() == expected.keys() and all(
            within_round_off(found[key], expected[key]) for key in expected)
    if isinstance(expected, list):
        return isinstance(found, list) and len(found) == len(expected) and all(
            within_round_off(f, e) for f, e in zip(found, expected))
    if isinstance(expected, float) and isinstance(found, (int, float)) and \
            not isinstance(found, bool):
        return abs(found - expected) <= ROUND_OFF * max(abs(found), abs(expected)) + 1e-12 \
            or found == expected
    return found == expected


@pytest.mark.parametrize("name", sorted(CASES))
def test_golden_physics_within_round_off(name):
    """Energies, momentum, work and mean speeds as recorded before the last change of
    summation order, within ten times the spread that a start one ulp away gives them (plus
    1e-12 relative); the verdicts the same."""
    expected = json.loads((GOLDEN_DIR / "statistics.json").read_text())["cases"][name]
    found = case_run(name)
    verdicts = {v["phenomenon"]: v["passed"] for v in found["verdicts"]}
    assert verdicts == expected["verdicts"]
    moved = {}
    for key, value in expected["statistics"].items():
        tolerance = 10 * expected["round_off_spread"][key] + 1e-12 * max(abs(value), 1.0)
        if not abs(found["statistics"][key] - value) <= tolerance:
            moved[key] = (found["statistics"][key], value, tolerance)
    assert not moved, f"{name}: moved beyond round-off (found, recorded, tolerance): {moved}"


def test_round_off_comparison_sees_a_change():
    recorded = {"value": 0.25, "details": {"cores": 3, "rate": [1.0, -2.5e-3]}}
    assert within_round_off({"value": 0.25 * (1 + 1e-12), "details": {
        "cores": 3, "rate": [1.0, -2.5e-3 * (1 - 1e-12)]}}, recorded)
    assert not within_round_off({"value": 0.25 * (1 + 1e-6), "details": recorded["details"]},
                                recorded)
    assert not within_round_off({"value": 0.25, "details": {"cores": 4, "rate": [1.0, -2.5e-3]}},
                                recorded)


def test_checksum_sees_one_bit():
    import numpy as np
    from golden_cases import checksum
    a = np.linspace(0.0, 1.0, 100)
    b = a.copy()
    b[37] = np.nextafter(b[37], 2.0)
    assert checksum(a) != checksum(b)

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
    assert [recorded_part(f, e) for f, e in zip(found["verdicts"], expected["verdicts"])] == \
        expected["verdicts"] and len(found["verdicts"]) == len(expected["verdicts"])


def recorded_part(found, expected):
    """What of a verdict was recorded: its numbers and every detail the record has (a detail
    added since, and the reason's wording, are not behaviour)."""
    part = {key: found[key] for key in expected if key not in ("reason", "details")}
    part["reason"] = expected["reason"]
    part["details"] = {key: found["details"].get(key) for key in expected.get("details", {})}
    return {key: part[key] for key in expected}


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


def test_checksum_sees_one_bit():
    import numpy as np
    from golden_cases import checksum
    a = np.linspace(0.0, 1.0, 100)
    b = a.copy()
    b[37] = np.nextafter(b[37], 2.0)
    assert checksum(a) != checksum(b)

"""Golden regression: the stored checksums of short runs hold bit for bit (see golden_cases.py)."""

import json

import pytest
from golden_cases import CASES, GOLDEN_DIR, golden_file, host, run_case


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
    found = run_case(name)
    changed = [v for v in expected["variables"]
               if found["variables"].get(v) != expected["variables"][v]]
    assert not changed, f"{name}: these stored variables changed: {changed}"
    assert found["variables"].keys() == expected["variables"].keys()
    assert (found["steps"], found["rebuilds"]) == (expected["steps"], expected["rebuilds"])
    assert found["verdicts"] == expected["verdicts"]


def test_checksum_sees_one_bit():
    import numpy as np
    from golden_cases import checksum
    a = np.linspace(0.0, 1.0, 100)
    b = a.copy()
    b[37] = np.nextafter(b[37], 2.0)
    assert checksum(a) != checksum(b)

"""Golden regression: the stored checksums of short runs hold bit for bit (see golden_cases.py)."""

import json

import pytest
from golden_cases import CASES, GOLDEN, host, run_case

RECORDED = json.loads(GOLDEN.read_text())


@pytest.mark.parametrize("name", sorted(CASES))
def test_golden_run_is_unchanged(name):
    if host() != RECORDED["host"]:
        pytest.skip(f"golden checksums were recorded on {RECORDED['host']}, this is {host()}: "
                    "bit-for-bit results hold only on the same CPU")
    expected = RECORDED["cases"][name]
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

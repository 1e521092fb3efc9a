"""The phenomenon suite: every variant of the config's profile shows, in its own regime, what
config/expected.yaml records (``pytest -m phenomena``, ``make phenomena``; one experiment:
``-k E3_driven``). The profile is ``MIFLUID_PROFILE`` (default quick). Each case runs its scene,
measures its regime and applies the criteria as the workflow does (mifluid.study.phenomena),
once per seed of the variant (two where its regime bounds a phenomenon, in quick), the verdict
the seeds' together (present in some seeds only: ``in some seeds``), and the regime numbers
the README quotes of it (docs/quoted_numbers.yaml) those of its first seed."""

import os
import pathlib

import pytest
import yaml

from mifluid.study.phenomena import (
    config_cases,
    mismatches,
    observe,
    read_expected,
    simulate,
)
from mifluid.study.quoted import agrees, read_quotes, run_quotes

ROOT = pathlib.Path(__file__).resolve().parents[1]
CONFIG = yaml.safe_load((ROOT / "config" / "config.yaml").read_text())
PROFILE = os.environ.get("MIFLUID_PROFILE", "quick")
CASES = config_cases({**CONFIG, "profile": PROFILE}, ROOT)
EXPECTED_FILE = ROOT / "config" / "expected.yaml"
QUOTES = read_quotes()           # the README's numbers (docs/quoted_numbers.yaml)

pytestmark = pytest.mark.phenomena


def threads():
    """All cores, shared among pytest-xdist's workers when it runs them side by side."""
    workers = int(os.environ.get("PYTEST_XDIST_WORKER_COUNT", "1"))
    return max(1, (os.cpu_count() or 1) // workers)


@pytest.mark.parametrize("key", sorted(CASES), ids="-".join)
def test_the_variant_shows_the_recorded_verdicts(key):
    experiment, variant = key
    case = CASES[key]
    expected = read_expected(EXPECTED_FILE, PROFILE).get(key)
    assert expected is not None, (f"{experiment}.{variant}: no verdicts recorded in "
                                  f"{EXPECTED_FILE.name}; record them with analysis/expected.py")
    assert set(expected) == set(case["phenomena"]), (
        f"{experiment}.{variant}: {EXPECTED_FILE.name} records {sorted(expected)}, the config "
        f"claims {sorted(case['phenomena'])}; record them again with analysis/expected.py")
    found = []               # every seed of the variant: the verdict is the seeds' together
    for seed in case["seeds"]:
        reference = None
        if case["feedback"] is not None:
            other = CASES[experiment, case["feedback"]["reference"]]
            reference = simulate(other["scene"], other["overrides"], seed, threads())
        found.append(observe(case["scene"], case["phenomena"], case["overrides"],
                             case["analysis"], case["regime"], seed, threads(),
                             case["particles"], reference, (case["feedback"] or {}).get("object")))
    lines = mismatches(found, expected, f"{experiment}.{variant}")
    if lines:
        pytest.fail("verdicts changed:\n" + "\n".join(lines), pytrace=False)
    quotes = run_quotes(QUOTES if PROFILE == "quick" else [], experiment, variant)
    wrong = [f"{experiment}.{variant} {phenomenon}: the README quotes {q['column']} "
             f"{q['number']} ({q['text']!r}); the first seed measured "
             f"{found[0][phenomenon].regime.get(q['column'])}"
             for phenomenon, listed in quotes.items() for q in listed
             if not agrees(q["number"], [found[0][phenomenon].regime.get(q["column"])])]
    if wrong:
        pytest.fail("README numbers changed (docs/quoted_numbers.yaml):\n" + "\n".join(wrong),
                    pytrace=False)

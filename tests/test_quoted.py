"""The README's numbers against the results (mifluid.study.quoted, docs/quoted_numbers.yaml):
each quoted passage is still in the README, and the comparison says yes, no or "not in these
results" where it should (on synthetic results with known values)."""

import json
import pathlib
import subprocess
import sys

import pytest

from mifluid.errors import InputError
from mifluid.study import quoted

ROOT = pathlib.Path(__file__).resolve().parents[1]


def test_every_quoted_passage_is_in_the_readme():
    readme = quoted.flat((ROOT / "README.md").read_text())
    quotes = quoted.read_quotes()
    assert len(quotes) >= 20
    missing = [q["text"] for q in quotes if quoted.flat(q["text"]) not in readme]
    assert not missing, ("docs/quoted_numbers.yaml quotes passages the README no longer has "
                         "(change the two together):\n" + "\n".join(missing))


def test_the_suite_checks_the_regime_numbers_of_the_quick_street():
    found = quoted.run_quotes(quoted.read_quotes(), "E3_street", "re95_quick")
    assert {q["column"] for q in found["von_karman"]} == {"reynolds", "mach"}


@pytest.mark.parametrize("number, values, expected", [
    ("73", [73.41], True), ("73", [72.1], True), ("73", [74.2], False),
    ("0.49", [0.4893], True), ("0.49", [0.5012], False),
    ("0.225", [0.2253, 0.2246], True), ("0.225", [0.2253, 0.2262], False),
    ("1.2-1.7", [1.2015, 1.6745, 1.4], True), ("1.2-1.7", [1.2015, 1.82], False),
    ("0.6-4.3", [0.4, 4.3], False),
    ("73", [], None), ("73", [float("nan"), None], None),
])
def test_a_quote_agrees_within_one_unit_of_its_last_digit(number, values, expected):
    assert quoted.agrees(number, values) is expected


@pytest.mark.parametrize("entry, message", [
    ({"text": "Re 73", "number": "73", "table": "minimal_models", "where": {}}, "missing column"),
    ({"text": "Re 73", "number": "73", "table": "tables", "where": {}, "column": "reynolds"},
     "table 'tables'"),
    ({"text": "Re 73", "number": "74", "table": "fidelity", "where": {}, "column": "reynolds"},
     "not in its text"),
    ({"text": "Re about 7", "number": "about 7", "table": "fidelity", "where": {},
      "column": "reynolds"}, "neither a number nor a range"),
    ({"text": "Re 73", "number": "73", "table": "fidelity", "where": {}, "column": "reynolds",
      "digits": 2}, "unknown digits"),
])
def test_a_wrong_quote_is_named_with_its_position(tmp_path, entry, message):
    path = tmp_path / "quotes.yaml"
    path.write_text(json.dumps([{"text": "Ma 0.5", "number": "0.5", "table": "fidelity",
                                 "where": {}, "column": "mach"}, entry]))
    with pytest.raises(InputError, match=f"quotes.yaml: quote 2: .*{message}"):
        quoted.read_quotes(path)


def synthetic_results(folder):
    """A results folder with two table rows and one judged run, values known."""
    (folder / "criteria" / "E3_street" / "re95_quick").mkdir(parents=True)
    (folder / "minimal_models.csv").write_text(
        "experiment,variant,phenomenon,reynolds,mach\n"
        "E3_street,re95_quick,von_karman,73.3,0.4893\n"
        "E3,pressure_only,von_karman,63.9,\n")
    (folder / "criteria" / "E3_street" / "re95_quick" / "seed1.json").write_text(json.dumps(
        {"verdicts": [{"phenomenon": "von_karman",
                       "details": {"street_frame_fraction": 0.8713, "formed_frames": 101}}]}))


def test_the_readme_numbers_table_says_yes_no_and_missing(tmp_path):
    synthetic_results(tmp_path)
    readme = tmp_path / "README.md"
    readme.write_text("The street (Re 73, Ma\n0.52) has rows in 87 % of the frames, St 0.2.\n")
    quotes = [
        {"text": "Re 73, Ma 0.52", "number": "73", "table": "minimal_models",
         "where": {"experiment": "E3_street", "phenomenon": "von_karman"}, "column": "reynolds"},
        {"text": "Re 73, Ma 0.52", "number": "0.52", "table": "minimal_models",
         "where": {"experiment": "E3_street", "phenomenon": "von_karman"}, "column": "mach"},
        {"text": "rows in 87 % of the frames", "number": "87", "table": "criteria",
         "where": {"experiment": "E3_street", "variant": "re95_quick",
                   "phenomenon": "von_karman"}, "column": "street_frame_fraction", "scale": 100},
        {"text": "E3 at Ma 1.2", "number": "1.2", "table": "minimal_models",
         "where": {"experiment": "E3"}, "column": "mach"},
        {"text": "St 0.2", "number": "0.2", "table": "fidelity", "where": {}, "column": "measured"},
    ]
    (tmp_path / "quotes.yaml").write_text(json.dumps(quotes))
    out = tmp_path / "readme_numbers.md"
    done = subprocess.run([sys.executable, str(ROOT / "analysis" / "readme_numbers.py"), str(out),
                           "--results", str(tmp_path), "--readme", str(readme),
                           "--quotes", str(tmp_path / "quotes.yaml")],
                          capture_output=True, text=True, check=True)
    assert "2 of 5 agree; 1 no; 1 not in the README; 1 not in these results" in done.stdout
    rows = [line.split(" | ")[-1].rstrip(" |") for line in out.read_text().splitlines()[4:]]
    assert rows == ["yes", "**no**", "yes", "**not in the README**", "not in these results"]
    assert "| Re 73, Ma 0.52 | 0.52 | 0.4893 | **no** |" in out.read_text()

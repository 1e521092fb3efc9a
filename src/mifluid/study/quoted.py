"""The numbers the README quotes from the main job's results, checked against them.

docs/quoted_numbers.yaml names each: the README passage that quotes it (``text``), the number
as written there (``number``: one value, or a range ``a-b``), and where the results hold it
(``table``: minimal_models, minimal_search, fidelity (results/NAME.csv) or criteria (the
judged run's results/criteria/EXPERIMENT/CASE/seedN.json, ``column`` a key of the verdict's
details); ``where``: the rows, column → value or list of values; ``scale``: a factor from the
result to the number as written, 100 for a percentage). A quote agrees when every value of its
rows lies within one unit of the number's last digit (a result on another CPU may round the
other way); a range when its smallest and largest values do. The rule ``readme_numbers`` writes
results/readme_numbers.md; tests/test_quoted.py checks that every passage is in the README,
and the phenomenon suite checks the quotes of its runs' regime numbers (a source checkout:
the README and the quotes are read beside the package)."""

import csv
import json
import math
import pathlib
import re

import yaml

from mifluid.errors import InputError

ROOT = pathlib.Path(__file__).resolve().parents[3]
QUOTES_FILE = ROOT / "docs" / "quoted_numbers.yaml"
TABLES = ("minimal_models", "minimal_search", "fidelity", "criteria")
KEYS = {"text", "number", "table", "where", "column", "scale", "seed"}
NUMBER = re.compile(r"^(-?\d+(?:\.\d+)?)(?:-(\d+(?:\.\d+)?))?$")


def read_quotes(path=QUOTES_FILE):
    """The quotes of ``path``, each checked for its keys (named with its position)."""
    quotes = yaml.safe_load(pathlib.Path(path).read_text()) or []
    for i, quote in enumerate(quotes):
        where = f"{pathlib.Path(path).name}: quote {i + 1}"
        missing = {"text", "number", "table", "where", "column"} - set(quote)
        extra = set(quote) - KEYS
        if missing or extra:
            raise InputError(f"{where}: " + "; ".join(
                ([f"missing {', '.join(sorted(missing))}"] if missing else [])
                + ([f"unknown {', '.join(sorted(extra))}"] if extra else [])))
        if quote["table"] not in TABLES:
            raise InputError(f"{where}: table {quote['table']!r} is not one of "
                             f"{', '.join(TABLES)}")
        if NUMBER.match(str(quote["number"])) is None:
            raise InputError(f"{where}: number {quote['number']!r} is neither a number nor "
                             f"a range a-b")
        if str(quote["number"]) not in str(quote["text"]):
            raise InputError(f"{where}: the number {quote['number']} is not in its text "
                             f"{quote['text']!r}")
    return quotes


def run_quotes(quotes, experiment, variant):
    """The quotes of one run's regime numbers (minimal_models, one experiment, variant and
    phenomenon), {phenomenon: [quote]}: those the phenomenon suite checks on its own runs."""
    found = {}
    for quote in quotes:
        where = quote["where"]
        if (quote["table"] == "minimal_models" and where.get("experiment") == experiment
                and where.get("variant") == variant and isinstance(where.get("phenomenon"), str)):
            found.setdefault(where["phenomenon"], []).append(quote)
    return found


def flat(text):
    """``text`` with every run of white space one space (the README wraps its lines)."""
    return " ".join(text.split())


def unit(written):
    """One unit of the last digit of a number as ``written``: "73" 1, "0.49" 0.01."""
    decimals = len(written.partition(".")[2])
    return 10.0 ** -decimals


def finite(values):
    """The values that are numbers (no None, no NaN)."""
    return [v for v in values if v is not None and not math.isnan(v)]


def near(value, written):
    """Whether ``value`` lies within one unit of the last digit of ``written``."""
    return abs(value - float(written)) <= unit(written) * (1 + 1e-9)


def agrees(number, values):
    """Whether result ``values`` agree with ``number`` as written (a value or a range a-b),
    each within one unit of its last digit; None where there are no values (the results do
    not hold the rows: an experiment left out by ``only_experiments``, say)."""
    values = finite(values)
    if not values:
        return None
    low, high = NUMBER.match(str(number)).groups()
    if high is None:
        return all(near(v, low) for v in values)
    return near(min(values), low) and near(max(values), high)


def matches(row, where):
    """Whether a table ``row`` (column → text) is one of the rows ``where`` names."""
    return all(row.get(column) in (wanted if isinstance(wanted, list) else [wanted])
               for column, wanted in where.items())


def number(text):
    """A table cell as a float; None where it is empty or not a number."""
    try:
        return float(text)
    except (TypeError, ValueError):
        return None


def result_values(results, quote):
    """The values of a quote's rows and column in the ``results`` folder, times its scale."""
    results = pathlib.Path(results)
    where = quote["where"]
    if quote["table"] == "criteria":
        path = (results / "criteria" / where["experiment"] / where["variant"]
                / f"seed{quote.get('seed', 1)}.json")
        if not path.is_file():
            return []
        verdicts = json.loads(path.read_text())["verdicts"]
        values = [v["details"].get(quote["column"]) for v in verdicts
                  if v["phenomenon"] == where["phenomenon"]]
    else:
        path = results / f"{quote['table']}.csv"
        if not path.is_file():
            return []
        with path.open(newline="") as file:
            values = [number(row.get(quote["column"])) for row in csv.DictReader(file)
                      if matches(row, where)]
    return [None if v is None else float(v) * quote.get("scale", 1) for v in values]


def shown(values, digits=4):
    """The values a quote was compared with, as text."""
    values = finite(values)
    if not values:
        return "no value in the results"
    if len(values) == 1:
        return f"{values[0]:.{digits}g}"
    return f"{min(values):.{digits}g} to {max(values):.{digits}g} ({len(values)} rows)"


def check_readme(readme, quotes, values_of):
    """One row per quote: (its text, its number, the values ``values_of(quote)`` gives, in the
    README, agrees); a quote whose text the ``readme`` (its text) no longer has is reported so
    rather than compared."""
    readme = flat(readme)
    rows = []
    for quote in quotes:
        values = values_of(quote)
        text = flat(quote["text"])
        rows.append((text, str(quote["number"]), shown(values), text in readme,
                     agrees(quote["number"], values)))
    return rows


VERDICT = {True: "yes", False: "**no**", None: "not in these results"}


def report(rows):
    """results/readme_numbers.md: a summary line, then a row per quote."""
    verdicts = [VERDICT[agree] if present else "**not in the README**"
                for *_, present, agree in rows]
    counts = {word: verdicts.count(word) for word in dict.fromkeys(verdicts)}
    lines = [f"The numbers the README quotes from the results (docs/quoted_numbers.yaml), each "
             f"within one unit of its last digit: {verdicts.count('yes')} of {len(rows)} agree"
             + "".join(f"; {n} {word.strip('*')}" for word, n in counts.items() if word != "yes")
             + ".", "", "| README passage | quoted | results | agrees |", "|---|---|---|---|"]
    for (text, written, values, _, _), verdict in zip(rows, verdicts):
        lines.append(f"| {text} | {written} | {values} | {verdict} |")
    return "\n".join(lines) + "\n"

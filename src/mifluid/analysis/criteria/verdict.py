"""The verdict: one criterion's result, a row of the pass/fail table; written as CSV and JSON."""

import csv
import io
import json
from dataclasses import dataclass
from dataclasses import field as dataclass_field

import numpy as np

from ...io.atomic import write_text


@dataclass
class Verdict:
    """One criterion's result: a row of the pass/fail table."""
    phenomenon: str
    passed: bool
    value: float
    unit: str
    reason: str
    details: dict = dataclass_field(default_factory=dict)

    def row(self):
        """A flat dict (``details`` as JSON) for CSV and table rows."""
        return {"phenomenon": self.phenomenon, "passed": bool(self.passed),
                "value": _plain(self.value), "unit": self.unit, "reason": self.reason,
                "details": json.dumps(_plain(self.details), sort_keys=True)}

    def to_json(self):
        return {**self.row(), "details": _plain(self.details)}


def _plain(value):
    """Numbers and containers as plain JSON values (NaN and inf as None)."""
    if isinstance(value, dict):
        return {k: _plain(v) for k, v in value.items()}
    if isinstance(value, (list, tuple, np.ndarray)):
        return [_plain(v) for v in value]
    if isinstance(value, (bool, np.bool_)):
        return bool(value)
    if isinstance(value, (int, np.integer)):
        return int(value)
    if isinstance(value, (float, np.floating)):
        return float(value) if np.isfinite(value) else None
    return value


def write_verdicts(verdicts, prefix):
    """Write verdicts as ``PREFIX.csv`` (details as JSON text) and ``PREFIX.json``, atomically."""
    rows = [v.row() for v in verdicts]
    buffer = io.StringIO()
    writer = csv.DictWriter(buffer, fieldnames=list(Verdict.__dataclass_fields__), lineterminator="\n")
    writer.writeheader()
    writer.writerows(rows)
    prefix = str(prefix)
    return (write_text(buffer.getvalue(), prefix + ".csv"),
            write_text(json.dumps([v.to_json() for v in verdicts], indent=1) + "\n", prefix + ".json"))

"""Physical quantities in scene files: a number in SI units, or a string with a unit.

``0.09``, ``"9 cm"``, ``"1/1050 s"`` and ``"5 N*s/m"`` are all accepted where the
field expects them; the value is converted to SI. A unit of the wrong kind
(``de0: 9 kg``) is an error that names the kinds of unit the field accepts.
"""

import re

from ..errors import MifluidError

# Each physical dimension with its accepted units and their factor to SI.
UNITS = {
    "length": {"m": 1.0, "cm": 1e-2, "mm": 1e-3},
    "mass": {"kg": 1.0, "g": 1e-3},
    "time": {"s": 1.0, "ms": 1e-3},
    "velocity": {"m/s": 1.0, "cm/s": 1e-2, "mm/s": 1e-3},
    "acceleration": {"m/s^2": 1.0, "m/s2": 1.0},
    "stiffness": {"N/m": 1.0, "kg/s^2": 1.0, "kg/s2": 1.0},
    "damping": {"N*s/m": 1.0, "N.s/m": 1.0, "N s/m": 1.0, "Ns/m": 1.0, "kg/s": 1.0},
    "frequency": {"Hz": 1.0, "1/s": 1.0},
    "energy": {"J": 1.0, "mJ": 1e-3, "uJ": 1e-6},
    "angle": {"rad": 1.0, "deg": 3.141592653589793 / 180.0},
    "number": {"1": 1.0},
}

SI_UNIT = {dim: next(iter(units)) for dim, units in UNITS.items()}

_NUMBER = r"[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?"
_QUANTITY = re.compile(rf"^\s*({_NUMBER})(?:\s*/\s*({_NUMBER}))?\s*(.*?)\s*$")


class UnitError(MifluidError, ValueError):
    """A value that is not a quantity of the expected dimension."""


def parse_quantity(value, dimension):
    """Return ``value`` in SI units of ``dimension`` (a key of ``UNITS``).

    Numbers (not booleans) are taken as SI already; strings are
    ``NUMBER[/NUMBER] [UNIT]``; a string without a unit is SI too.
    """
    if isinstance(value, bool):
        raise UnitError(f"expected a {dimension}, got the boolean {value!r}")
    if isinstance(value, (int, float)):
        return float(value)
    if not isinstance(value, str):
        raise UnitError(f"expected a {dimension}, got {type(value).__name__} {value!r}")
    match = _QUANTITY.match(value)
    if match is None:
        raise UnitError(f"cannot read {value!r} as a {dimension} (write e.g. '{_example(dimension)}')")
    numerator, denominator, unit = match.groups()
    number = float(numerator)
    if denominator is not None:
        if float(denominator) == 0.0:
            raise UnitError(f"division by zero in {value!r}")
        number /= float(denominator)
    if not unit:
        return number
    factors = UNITS[dimension]
    if unit not in factors:
        for other, units in UNITS.items():
            if unit in units:
                raise UnitError(f"unit {unit!r} is {_a(other)}, not {_a(dimension)}; use "
                                f"{', '.join(factors)}")
        raise UnitError(f"unknown unit {unit!r} for {_a(dimension)}; use {', '.join(factors)}")
    return number * factors[unit]


def _a(noun):
    """The noun with its indefinite article: "a time", "an energy"."""
    return ("an " if noun[0] in "aeiou" else "a ") + noun


def _example(dimension):
    return f"1.5 {SI_UNIT[dimension]}"

"""Recorded gestures: the files of ``gesture`` paths (CSV ``t,x,y[,angle]`` or NetCDF).

A gesture file is scene input: it is checked when the scene is loaded, and
``mifluid play`` writes one that :func:`read_gesture` reads back bit for bit.
"""

import pathlib

import numpy as np

from ..errors import InputError

GESTURE_COLUMNS = ("t", "x", "y", "angle")


def read_gesture(path):
    """The samples of a gesture file: dict of 1D arrays t, x, y, angle (angle 0 if absent).

    Raises InputError naming what is wrong (missing column, too few samples,
    times not increasing, non-finite values).
    """
    path = pathlib.Path(path)
    try:
        columns = _gesture_columns(path)
    except (OSError, ValueError, RuntimeError) as error:      # unreadable, damaged, not text
        reason = str(error).splitlines()[0] if str(error) else type(error).__name__
        raise InputError(f"{path}: cannot be read as a gesture ({reason})") from None
    missing = [name for name in ("t", "x", "y") if name not in columns]
    if missing:
        raise InputError(f"{path}: no column {', '.join(missing)} (needs t, x, y and optionally angle)")
    columns.setdefault("angle", np.zeros_like(columns["t"]))
    t = columns["t"]
    if len(t) < 2:
        raise InputError(f"{path}: a gesture needs at least 2 samples, got {len(t)}")
    if not all(np.all(np.isfinite(v)) for v in columns.values()):
        raise InputError(f"{path}: non-finite values")
    if not np.all(np.diff(t) > 0):
        raise InputError(f"{path}: times must increase strictly")
    return columns


def _gesture_columns(path):
    """The columns t, x, y, angle that a gesture file has (NetCDF or CSV)."""
    if path.suffix == ".nc":
        import xarray as xr
        with xr.open_dataset(path, engine="netcdf4") as ds:
            return {name: np.asarray(ds[name].values, float).ravel()
                    for name in GESTURE_COLUMNS if name in ds}
    table = np.genfromtxt(path, delimiter=",", names=True, dtype=float, encoding="utf-8")
    names = table.dtype.names or ()
    return {name: np.atleast_1d(table[name]).astype(float)
            for name in GESTURE_COLUMNS if name in names}


def write_gesture(path, t, x, y, angle=None):
    """Write a gesture CSV (t, x, y[, angle] in s, m, m, rad) that ``read_gesture`` reads back."""
    columns = [t, x, y] + ([angle] if angle is not None else [])
    header = "t,x,y" + (",angle" if angle is not None else "")
    np.savetxt(path, np.column_stack(columns), delimiter=",", header=header, comments="",
               fmt="%.17g")



"""CF-1.11 metadata of every NetCDF file mifluid writes (results, fields, presence): one place.

Simulated time is the coordinate ``time`` in ``seconds since 1970-01-01 00:00:00`` (CF asks
for a reference instant; t = 0 is the start of the run, the date means nothing). Readers in
mifluid open files with ``decode_times=False`` and see seconds; xarray users get seconds with
``xr.open_dataset(path, decode_times=False)``, or ``ds.time - ds.time[0]`` as timedeltas.
Lengths are Cartesian metres in the box: ``projection_x_coordinate`` (x),
``projection_y_coordinate`` (y) and ``height`` (z), with ``axis`` only on grid coordinates.
Names along a dimension (groups, sources, exchanges) are string label variables (CF §6.1),
not coordinate variables, which CF wants numeric.
"""

import datetime

import numpy as np

TIME_UNITS = "seconds since 1970-01-01 00:00:00"
TIME = {"standard_name": "time", "long_name": "simulated time (0 at the start of the run)",
        "units": TIME_UNITS, "calendar": "standard", "units_metadata": "leap_seconds: none",
        "axis": "T"}
STANDARD_NAMES = {"x": "projection_x_coordinate", "y": "projection_y_coordinate",
                  "z": "height"}


def time_coordinate(values):
    """The ``time`` coordinate (s since the start of the run)."""
    return (("time",), values, dict(TIME))


def position_attributes(axis, long_name=None):
    """Attributes of a Cartesian length along ``axis`` ('x', 'y' or 'z'), in m."""
    attrs = {"standard_name": STANDARD_NAMES[axis], "units": "m",
             "long_name": long_name or f"{axis} position"}
    if axis == "z":
        attrs["positive"] = "up"
    return attrs


def grid_coordinate(axis, values):
    """A grid's coordinate variable along ``axis`` (node centres, m)."""
    return (axis, values, {**position_attributes(axis), "axis": axis.upper()})


def label(dimension, names, long_name):
    """A string label variable along ``dimension`` (CF §6.1), for ``coords``."""
    return (dimension, np.array(names, dtype=str), {"long_name": long_name})


def now():
    """The time of a ``history`` line: UTC, ISO 8601 to the second."""
    return f"{datetime.datetime.now(datetime.timezone.utc):%Y-%m-%dT%H:%M:%SZ}"


def global_attributes(title, source):
    """Conventions, title, source and a creation ``history`` line."""
    return {"Conventions": "CF-1.11", "title": title, "source": source,
            "history": f"{now()} created"}


def encoding(dataset):
    """netCDF encoding: no fill value on coordinate variables (CF §2.5.1)."""
    return {name: {"_FillValue": None} for name in dataset.dims if name in dataset.variables}


FLAGS = {"flag_values": np.array([0, 1], np.int8), "flag_meanings": "false true"}


def table(frame, title, source, row="row", descriptions=None, units=None):
    """A pandas table as a CF Dataset along ``row``: each column a variable whose long name is
    its entry in ``descriptions`` (or its own name) and whose ``units`` are its entry in
    ``units`` (none: a text or a flag). A column of booleans stays boolean (xarray reads it
    back as bool); one with missing values too (True, False, None) is a CF flag: int8 0 or 1,
    -1 where missing (read back as 0., 1., NaN)."""
    import xarray as xr
    frame = frame.reset_index(drop=True)
    dataset = xr.Dataset.from_dataframe(frame.rename_axis(row))
    dataset[row].attrs["long_name"] = f"{row} of the table"
    for name in frame.columns:
        known = frame[name].dropna()
        if frame[name].dtype == object and len(known) and all(isinstance(v, (bool, np.bool_))
                                                                for v in known):
            flags = frame[name].map({True: 1, False: 0}).fillna(-1).astype(np.int8)
            dataset[name] = (row, flags.to_numpy(), dict(FLAGS))
            dataset[name].encoding["_FillValue"] = np.int8(-1)
        dataset[name].attrs["long_name"] = (descriptions or {}).get(name, name.replace("_", " "))
        if name in (units or {}):
            dataset[name].attrs["units"] = units[name]
    dataset.attrs.update(global_attributes(title, source))
    return dataset

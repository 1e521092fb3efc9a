"""Gridded velocity and vorticity (time, y, x) of one run: RESULT.nc -> OUT.nc.

As `mifluid fields`, but a run that did not complete (refused, blown up) or a
3D run gives a file without fields, marked with the run's status, so that the
workflow goes on.
"""

import argparse
import sys

import xarray as xr

from mifluid.fields import velocity_field
from mifluid.output import write_netcdf
from mifluid.phenomena import fluid_groups


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("result")
    parser.add_argument("output")
    args = parser.parse_args(argv)
    with xr.open_dataset(args.result) as ds:
        ds = ds.load()
    status = ds.attrs.get("run_status", "unknown")
    if status == "complete" and int(ds.attrs.get("dimension", 2)) == 2:
        field = velocity_field(ds, groups=fluid_groups(ds))
    else:
        field = xr.Dataset(attrs={"Conventions": "CF-1.11", "title": "no velocity field"})
    field.attrs["run_status"] = status
    write_netcdf(field, args.output)
    print(f"{args.output}: {status}")
    return 0


if __name__ == "__main__":
    sys.exit(main())

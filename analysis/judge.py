"""Judge one run with the phenomenon criteria: RESULT.nc -> OUT.json (and its field FIELDS.nc).

OUT holds the run status and one verdict per criterion that applies
(mifluid.analysis.criteria.analyze). The gridded velocity field the criteria
judge (mifluid.analysis.fields.fluid_field) is computed once and written to
FIELDS (``--fields``) for the figures; a run that did not complete, or a 3D run,
gives a field file without fields, marked with the run's status. A run that was
refused, blew up, or that a criterion cannot analyse is recorded with its status
and no verdicts, so that the tables show it as a failed case instead of stopping.
With ``--reference`` (the same scene in another fluid) and ``--object``, the
feedback criterion compares the object's motion in the two runs. With
``--regime`` (the measured regime, ``mifluid characterize``) and ``--target``
(the experiment's target regime), the fluid's viscosity and sound speed go to the
criteria (the layer's Reynolds and convective Mach numbers) and OUT records the
regime and why it is outside the target, if it is.
"""

import argparse
import json
import pathlib
import sys

import xarray as xr

from mifluid.apps import workflow
from mifluid.io import conventions, trajectory
from mifluid.io.atomic import write_netcdf, write_text
from mifluid.study.phenomena import judge_run


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("result", type=pathlib.Path)
    parser.add_argument("output", type=pathlib.Path)
    parser.add_argument("--fields", type=pathlib.Path, required=True,
                        help="where to write the gridded field the criteria judged")
    parser.add_argument("--analysis", default="{}",
                        help="JSON options of analyze: layers, obstacle, until, direction, diameter")
    parser.add_argument("--reference", type=pathlib.Path,
                        help="run of the same scene in the reference fluid (feedback)")
    parser.add_argument("--object", help="the free object's group (feedback)")
    parser.add_argument("--regime", type=pathlib.Path,
                        help="the measured regime of the run's fluid (JSON of mifluid characterize)")
    parser.add_argument("--target", default=None,
                        help="JSON of the target regime the regime is checked against")
    args = parser.parse_args(argv)
    if (args.reference is None) != (args.object is None):
        parser.error("--reference and --object go together")
    if (args.regime is None) != (args.target is None):
        parser.error("--regime and --target go together")
    regime = None if args.regime is None else json.loads(args.regime.read_text())
    target = None if args.target is None else json.loads(args.target)
    ds = trajectory.read(args.result)
    reference = None if args.reference is None else trajectory.read(args.reference)
    record, field = judge_run(ds, json.loads(args.analysis), regime, target, reference, args.object)
    if field is None:
        field = xr.Dataset(attrs=conventions.global_attributes(
            "no velocity field", ds.attrs.get("source", "mifluid")))
    write_netcdf(trajectory.mark(field, trajectory.status(ds)), args.fields)
    record = {"result": str(args.result), **record}
    write_text(json.dumps(record, indent=1) + "\n", args.output)
    print(f"{args.output}: {record['status']}, {len(record['verdicts'])} verdicts")
    return 0


def rule_arguments(snakemake):
    """The command line of a ``judge`` job."""
    words = [snakemake.input.result, snakemake.output.criteria, "--fields", snakemake.output.fields,
             "--analysis", json.dumps(snakemake.params.analysis)]
    if snakemake.params.feedback:
        words += ["--reference", snakemake.input.reference,
                  "--object", snakemake.params.feedback["object"]]
    if snakemake.params.regime:
        words += ["--regime", snakemake.input.regime, "--target",
                  json.dumps(snakemake.params.regime)]
    return words


if __name__ == "__main__":      # by hand, or by Snakemake's script: directive
    sys.exit(workflow.run(main, rule_arguments))

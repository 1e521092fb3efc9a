"""Judge one run with the phenomenon criteria: RESULT.nc -> OUT.json.

OUT holds the run status and one verdict per criterion that applies
(mifluid.phenomena.analyze). A run that was refused, blew up, or that a
criterion cannot analyse is recorded with its status and no verdicts, so that
the tables show it as a failed case instead of stopping. With ``--reference``
(the same scene in another fluid) and ``--object``, the feedback criterion
compares the object's motion in the two runs.
"""

import argparse
import json
import pathlib
import sys

import xarray as xr

from mifluid.output import write_text
from mifluid.phenomena import analyze, feedback


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("result", type=pathlib.Path)
    parser.add_argument("output", type=pathlib.Path)
    parser.add_argument("--analysis", default="{}",
                        help="JSON options of analyze: layers, obstacle, until, direction, diameter")
    parser.add_argument("--reference", type=pathlib.Path,
                        help="run of the same scene in the reference fluid (feedback)")
    parser.add_argument("--object", help="the free object's group (feedback)")
    args = parser.parse_args(argv)
    if (args.reference is None) != (args.object is None):
        parser.error("--reference and --object go together")
    options = json.loads(args.analysis)
    with xr.open_dataset(args.result) as ds:
        ds = ds.load()
    status = ds.attrs.get("run_status", "unknown")
    verdicts = []
    if status == "complete":
        try:
            found = analyze(ds, **options)
            if args.reference is not None:
                with xr.open_dataset(args.reference) as reference:
                    reference = reference.load()
                if reference.attrs.get("run_status") == "complete":
                    found.append(feedback(ds, reference, args.object))
            verdicts = [v.to_json() for v in found]
        except (ValueError, IndexError) as error:
            status = f"ANALYSIS FAILED: {error}"
    record = {"result": str(args.result), "status": status, "analysis": options,
              "verdicts": verdicts}
    write_text(json.dumps(record, indent=1) + "\n", args.output)
    print(f"{args.output}: {status}, {len(verdicts)} verdicts")
    return 0


if __name__ == "__main__":
    sys.exit(main())

"""One flow curve for the cases of one fluid (a profile's ``reynolds_curve``): the points of
every case's flow curve (each measured about its own U / D) fitted as one Herschel-Bulkley law
(mifluid.study.regime.pooled_flow_curve, with χ² per degree of freedom), and each case's wake
Re from that one fit (pooled_reynolds: at the wake's own U and D, its error widened by the
Birge ratio where the points scatter about the one law beyond their errors: the cases'
curves disagree, or one law does not hold over all their rates), the mean over the case's
seeds as its own box's Re is (each seed's wake has its own measured U and D).

Writes OUT.json (each case's flow curve read from its first seed's record: it is measured
once a case): ``fit`` (the pooled fit, or null and the ``reason``) and ``cases``, for each
case its ``reynolds``, ``reynolds_stderr`` (the seeds' mean of each) and ``resolved`` (U / D
within the rates whose stress is resolved, in every seed). The same boxes at these Re
(analysis/same_box.py --reynolds-from) and the Re curve's table (analysis/reynolds_curve.py)
read it; nothing else fits the pooled curve.

    python analysis/one_flow_curve.py results/fidelity/one_flow_curve --results results \\
        --experiment E3_street --seeds 1 2 3 --cases re20_solid re40_solid re60_solid re95_solid
"""

import json
import math
import statistics
import sys

from mifluid.apps import workflow
from mifluid.io.atomic import write_text
from mifluid.study.convergence import case_records
from mifluid.study.regime import pooled_flow_curve, pooled_reynolds


def one_flow_curve(regimes):
    """{"fit", "reason", "cases"} of {case: [regime of each seed]} (module docstring)."""
    fit = pooled_flow_curve(seeds[0] for seeds in regimes.values())
    cases = {}
    for case, seeds in regimes.items():
        found = [pooled_reynolds(regime, fit, "von_karman") for regime in seeds]
        finite = [f for f in found if math.isfinite(f[0])] or found[:1]
        cases[case] = {"reynolds": statistics.fmean(f[0] for f in finite),
                       "reynolds_stderr": statistics.fmean(f[1] for f in finite),
                       "resolved": all(f[2] for f in found)}
    return {"fit": fit, "reason": "" if fit else "fewer flow-curve points than a fit needs",
            "cases": cases}


def main(argv=None):
    parser = workflow.wake_table_parser(__doc__)
    parser.add_argument("--cases", nargs="+", required=True,
                        help="the experiment's variants of one fluid")
    args = parser.parse_args(argv)
    regimes = {case: [record.get("regime") or {} for record in
                      case_records(args.results, args.experiment, case, args.seeds)]
               for case in args.cases}
    found = one_flow_curve(regimes)
    for case, numbers in found["cases"].items():
        print(f"{case}: Re {numbers['reynolds']:.4g} ± {numbers['reynolds_stderr']:.2g}"
              + ("" if numbers["resolved"] else " (U / D outside the resolved rates)"))
    write_text(json.dumps(found, indent=1), args.output.with_suffix(".json"))
    return 0


def rule_arguments(snakemake):
    """The command line of the ``one_flow_curve`` job."""
    return workflow.wake_table_arguments(snakemake, "--cases", *snakemake.params.cases)


if __name__ == "__main__":      # by hand, or by Snakemake's script: directive
    sys.exit(workflow.run(main, rule_arguments))

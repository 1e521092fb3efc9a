"""One flow curve for the cases of one fluid (a profile's ``reynolds_curve``): the points of
every case's flow curve (each measured about its own U / D) fitted as one Herschel-Bulkley law
(mifluid.study.regime.pooled_flow_curve, with χ² per degree of freedom), and each case's wake
Re from that one fit (pooled_reynolds: at the wake's own U and D, its error widened by the
Birge ratio where the cases' curves disagree beyond their errors).

Writes OUT.json: ``fit`` (the pooled fit, or null and the ``reason``) and ``cases``, for each
case its ``reynolds``, ``reynolds_stderr`` and ``resolved`` (U / D within the rates whose stress
is resolved). The same boxes at these Re (analysis/same_box.py --reynolds-from) and the Re
curve's table (analysis/reynolds_curve.py) read it; nothing else fits the pooled curve.

    python analysis/one_flow_curve.py results/fidelity/one_flow_curve.json --results results \\
        --experiment E3_street --cases re20_solid re40_solid re60_solid re95_solid
"""

import argparse
import json
import pathlib
import sys

from mifluid.apps import workflow
from mifluid.io.atomic import write_text
from mifluid.study.convergence import case_records
from mifluid.study.regime import pooled_flow_curve, pooled_reynolds


def one_flow_curve(regimes):
    """{"fit", "reason", "cases"} of {case: regime} (module docstring)."""
    fit = pooled_flow_curve(regimes.values())
    cases = {}
    for case, regime in regimes.items():
        reynolds, stderr, resolved = pooled_reynolds(regime, fit, "von_karman")
        cases[case] = {"reynolds": reynolds, "reynolds_stderr": stderr, "resolved": resolved}
    return {"fit": fit, "reason": "" if fit else "fewer flow-curve points than a fit needs",
            "cases": cases}


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("output", type=pathlib.Path, help="the one curve and its Re (JSON)")
    parser.add_argument("--results", type=pathlib.Path, default=pathlib.Path("results"),
                        help="the workflow's results folder (criteria/)")
    parser.add_argument("--experiment", required=True)
    parser.add_argument("--cases", nargs="+", required=True,
                        help="the experiment's variants of one fluid")
    parser.add_argument("--seed", type=int, default=1,
                        help="the seed whose record holds each case's regime (every seed's "
                             "is the same: it is measured once a case)")
    args = parser.parse_args(argv)
    regimes = {case: case_records(args.results, args.experiment, case, [args.seed])[0]
               .get("regime") or {} for case in args.cases}
    found = one_flow_curve(regimes)
    for case, numbers in found["cases"].items():
        print(f"{case}: Re {numbers['reynolds']:.4g} ± {numbers['reynolds_stderr']:.2g}"
              + ("" if numbers["resolved"] else " (U / D outside the resolved rates)"))
    write_text(json.dumps(found, indent=1), args.output)
    return 0


def rule_arguments(snakemake):
    """The command line of the ``one_flow_curve`` job."""
    return [snakemake.output[0], "--results", snakemake.params.results, "--experiment",
            snakemake.params.experiment, "--cases", *snakemake.params.cases,
            "--seed", snakemake.params.seed]


if __name__ == "__main__":      # by hand, or by Snakemake's script: directive
    sys.exit(workflow.run(main, rule_arguments))

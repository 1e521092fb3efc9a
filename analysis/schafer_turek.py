"""The Navier-Stokes reference validated: Schäfer & Turek's 2D-1 (Re 20) and 2D-2 (Re 100) by
lattice Boltzmann (mifluid.study.lattice_boltzmann) at rising resolution, the lattice speed
halved with each doubling (diffusive scaling: the compressibility error falls with the
resolution's), beside the published ranges.

Writes OUT.csv (a row per case, resolution and quantity: value, range, inside) and OUT.md.

    python analysis/schafer_turek.py results/fidelity/schafer_turek --resolutions 20 40
"""

import argparse
import csv
import io
import pathlib
import sys

from mifluid.apps import workflow
from mifluid.io.atomic import write_text

# cells across D and the inflow's largest lattice speed: Ma = √3 × it
SPEEDS = {20: 0.05, 40: 0.025, 80: 0.0125}


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("output", type=pathlib.Path, help="output prefix (OUT.csv, OUT.md)")
    parser.add_argument("--resolutions", type=int, nargs="+", default=[20, 40, 80],
                        choices=sorted(SPEEDS), help="cells across D (default 20 40 80)")
    parser.add_argument("--cases", nargs="+", default=["2D-1", "2D-2"],
                        choices=["2D-1", "2D-2"], help="the benchmarks (default both)")
    args = parser.parse_args(argv)
    from mifluid.study.lattice_boltzmann import schafer_turek
    rows = []
    for case in args.cases:
        for resolution in args.resolutions:
            flow = schafer_turek(case, resolution, SPEEDS[resolution])
            print(f"{case} at {resolution} cells across D: {flow.steps} steps of "
                  f"{flow.cells[0]} x {flow.cells[1]} cells in {flow.seconds:.0f} s", flush=True)
            for name, (value, (low, high), inside) in flow.within().items():
                rows.append({"case": case, "cells_per_diameter": resolution,
                             "lattice_speed": SPEEDS[resolution], "quantity": name,
                             "value": value, "low": low, "high": high, "inside": inside,
                             "steps": flow.steps, "seconds": round(flow.seconds, 1)})
    table = args.output.with_suffix(".csv")
    text = io.StringIO()
    writer = csv.DictWriter(text, fieldnames=list(rows[0]), lineterminator="\n")
    writer.writeheader()
    writer.writerows(rows)
    write_text(text.getvalue(), table)
    lines = ["# Schäfer & Turek (1996) by lattice Boltzmann (lbmpy: D2Q9, TRT, Bouzidi walls)",
             "", "| case | cells across D | Ma | quantity | value | published range | inside |",
             "|---|---:|---:|---|---:|---|---|"]
    lines += [f"| {r['case']} | {r['cells_per_diameter']} | {3 ** 0.5 * r['lattice_speed']:.3f} | "
              f"{r['quantity']} | {r['value']:.4g} | {r['low']:g}-{r['high']:g} | "
              f"{'yes' if r['inside'] else 'no'} |" for r in rows]
    write_text("\n".join(lines) + "\n", args.output.with_suffix(".md"))
    print(f"written: {table} and {args.output.with_suffix('.md')}")
    return 0


def rule_arguments(snakemake):
    """The command line of the ``schafer_turek`` job."""
    return [str(pathlib.Path(snakemake.output[0]).with_suffix("")), "--resolutions",
            *map(str, snakemake.params.resolutions)]


if __name__ == "__main__":      # by hand, or by Snakemake's script: directive
    sys.exit(workflow.run(main, rule_arguments))

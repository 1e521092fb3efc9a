"""A street's numbers against the resolution of its fluid (mifluid.study.convergence): per case
(one resolution), St, the lift's St, C_d, C_l and the closed wake over its seeds beside its
same box's St and C_d, then St and C_d extrapolated in resolution where the sequence allows.

Writes OUT.csv (a row per case, then one per extrapolated quantity), OUT.md and OUT.png.

    python analysis/convergence.py results/fidelity/convergence --results results \\
        --experiment E3_street --cases re95_solid re95_solid_r30 re95_solid_r40 --seeds 1 2 3
"""

import csv
import io
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from mifluid.apps import workflow  # noqa: E402
from mifluid.io.atomic import write_atomically, write_text  # noqa: E402
from mifluid.io.markdown import significant  # noqa: E402
from mifluid.study.convergence import SHEDDING, limits, read_case  # noqa: E402


def markdown(experiment, rows, found):
    """The table people read: a row per resolution, then the limits."""
    lines = [f"# {experiment}: the street against the fluid's resolution", "",
             "| case | particles across D | Re | Ma | streets | St (± seeds) | lift St | C_d | "
             "C_l | L_r (D) | same box St | St / same box |",
             "|---|---:|---:|---:|---:|---|---:|---:|---:|---:|---:|---:|"]
    for row in rows:
        lines.append(
            f"| {row['case']} | {significant(row['resolution'])} | "
            f"{significant(row['reynolds'])} | {significant(row['mach'], 2)} | "
            f"{row['streets']}/{row['seeds']} | {significant(row['strouhal'])} ± "
            f"{significant(row['strouhal_deviation'], 2)} | "
            f"{significant(row['lift_strouhal'])} | {significant(row['drag_coefficient'])} | "
            f"{significant(row['lift_amplitude'])} | {significant(row['wake_length_d'])} | "
            f"{significant(row['same_box_strouhal'])} | "
            f"{significant(row['strouhal_over_same_box'])} |")
    lines += ["", "In the limit of resolution (S = S∞ + C h^p, h = 1 / resolution, through the "
              "finest three):", ""]
    for quantity, (value, order, reason) in found.items():
        lines.append(f"- {quantity}: " + (f"{significant(value)} (order p = {order:.2g})"
                                          if not reason else f"none: {reason}"))
    lines += ["", "± is the standard deviation over the seeds (St's over those judged a "
              "street); C_l the lift's amplitude "
              "(√2 × its rms); the same box: its Navier-Stokes answer at the particles' Re "
              "(analysis/same_box.py)."]
    return "\n".join(lines) + "\n"


def figure(path, experiment, rows, seeds, found):
    """St and C_d against 1 / resolution: each seed (a St of a seed with no street open), the
    mean ± deviation, the same box's answer, and the limit where there is one."""
    fig, axes = plt.subplots(1, 2, figsize=(9, 3.6), constrained_layout=True)
    for ax, quantity, label, box in ((axes[0], "strouhal", "Strouhal number f D / U",
                                      "same_box_strouhal"),
                                     (axes[1], "drag_coefficient", "drag coefficient C_d",
                                      "same_box_drag_coefficient")):
        h = np.array([1 / row["resolution"] for row in rows])
        for row, numbers in zip(rows, seeds):   # a St of no street: open, not in the mean
            for judged in (True, False):
                shown = [n[quantity] for n in numbers
                         if (n["street"] or quantity not in SHEDDING) == judged]
                ax.plot([1 / row["resolution"]] * len(shown), shown, "o", color="0.6", ms=4,
                        mfc="0.6" if judged else "none",
                        label=("a seed" if judged else "a seed with no street")
                        if shown else None)
        ax.errorbar(h, [row[quantity] for row in rows],
                    yerr=[row[f"{quantity}_deviation"] for row in rows], fmt="s-", color="C0",
                    capsize=3, label="mean ± deviation over the seeds")
        ax.plot(h, [row[box] for row in rows], "^--", color="C3",
                label="the same box (Navier-Stokes)")
        value, order, reason = found[quantity]
        if not reason:
            fine = np.linspace(0, h.max(), 50)
            slope = (rows[-1][quantity] - value) / h[-1] ** order
            ax.plot(fine, value + slope * fine ** order, ":", color="C0",
                    label=f"limit {value:.3g} (order {order:.2g})")
        ax.set(xlabel="spacing / D (1 / particles across D)", ylabel=label, xlim=(0, None))
        handles = dict(zip(*reversed(ax.get_legend_handles_labels())))   # each label once
        ax.legend(handles.values(), handles.keys(), fontsize=8)
    fig.suptitle(f"{experiment}: the street against the fluid's resolution", fontsize=10)
    write_atomically(path, lambda temporary: fig.savefig(temporary, dpi=150, format="png"))
    plt.close(fig)


def main(argv=None):
    parser = workflow.wake_table_parser(__doc__)
    parser.add_argument("--cases", nargs="+", required=True,
                        help="the experiment's variants, one per resolution")
    args = parser.parse_args(argv)
    cases = sorted((read_case(args.results, args.experiment, case, args.seeds)
                    for case in args.cases), key=lambda case: case[0]["resolution"])
    rows, seeds = [row for row, _ in cases], [numbers for _, numbers in cases]
    found = limits(rows)
    text = io.StringIO()
    writer = csv.DictWriter(text, fieldnames=list(rows[0]) + ["limit_order", "limit_reason"],
                            lineterminator="\n")
    writer.writeheader()
    writer.writerows(rows)
    for quantity, (value, order, reason) in found.items():
        writer.writerow({"case": f"limit of {quantity}", quantity: value, "limit_order": order,
                         "limit_reason": reason})
    write_text(text.getvalue(), args.output.with_suffix(".csv"))
    write_text(markdown(args.experiment, rows, found), args.output.with_suffix(".md"))
    figure(args.output.with_suffix(".png"), args.experiment, rows, seeds, found)
    print(f"written: {args.output}.csv, .md and .png")
    return 0


def rule_arguments(snakemake):
    """The command line of the ``convergence`` job."""
    return workflow.wake_table_arguments(snakemake, "--cases", *snakemake.params.cases)


if __name__ == "__main__":      # by hand, or by Snakemake's script: directive
    sys.exit(workflow.run(main, rule_arguments))

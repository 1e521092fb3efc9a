"""Which ingredient moves a street's St (mifluid.study.convergence.change): cases that each
differ from another in one thing (the body, its surface, the resolution, the step, Mach), each
St over its own same box's Navier-Stokes St at its own measured Re, and the change of that
ratio between the two with its error from the seeds.

Writes OUT.csv (a row per case, then one per change), OUT.md and OUT.png.

    python analysis/st_split.py results/fidelity/st_split --results results \\
        --experiment E3_street --seeds 1 2 3 \\
        --change re95_solid_dt100 re95_solid "the step 1/100 s instead of 1/50 s"
"""

import csv
import io
import math
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from mifluid.apps import workflow  # noqa: E402
from mifluid.io.atomic import write_atomically, write_text  # noqa: E402
from mifluid.io.markdown import plus_minus, significant  # noqa: E402
from mifluid.study.convergence import UNMEASURED, change, ratio_error, read_case  # noqa: E402


def signed(value):
    """A change to 3 decimals with its sign; a dash where there is none (NaN)."""
    return f"{value:+.3f}" if math.isfinite(value) else "–"


def markdown(experiment, rows, changes):
    """The cases (their regime and St over the same box), then each change."""
    lines = [f"# {experiment}: which ingredient moves St", "",
             "| case | particles across D | Re | Ma | slip b / D | streets | St (± seeds) | "
             "same box St | St / same box (± error) |",
             "|---|---:|---:|---:|---:|---:|---|---:|---|"]
    for row in rows.values():
        lines.append(
            f"| {row['case']} | {significant(row['resolution'])} | "
            f"{plus_minus(row['reynolds'], row['reynolds_stderr'])}{'' if row['reynolds_resolved'] else '*'} | {significant(row['mach'], 2)} | "
            f"{significant(row['slip_length_d'], 2)} | {row['streets']}/{row['seeds']} | "
            f"{plus_minus(row['strouhal'], row['strouhal_deviation'])} | "
            f"{significant(row['same_box_strouhal'])} | "
            f"{plus_minus(row['strouhal_over_same_box'], ratio_error(row))} |")
    lines += ["", "| ingredient changed | case | against | Δ (St / same box) | ± |",
              "|---|---|---|---:|---:|"]
    for item in changes:
        lines.append(f"| {item['ingredient']} | {item['case']} | {item['against']} | "
                     f"{signed(item['change'])} | {significant(item['error'], 2)} |")
    lines += ["", "Each St is the wake probe's f D / U, each same box its Navier-Stokes answer at "
              "the case's own measured Re (analysis/same_box.py), so a change of Re between two "
              "cases is answered by their boxes. St is read on the seeds judged a street alone; "
              "± over St is their standard deviation, over a ratio or a change their standard "
              "error (deviation / √n), over Re the standard error of the flow curve's fit "
              "at U / D."]
    if not all(row["reynolds_resolved"] for row in rows.values()):
        lines += ["", "\\* " + UNMEASURED]
    return "\n".join(lines) + "\n"


def figure(path, experiment, rows, seeds):
    """St over the same box per case: each seed (open where it is no street, left out of the
    mean) and the mean ± standard error over the streets; a case with none says so."""
    fig, ax = plt.subplots(figsize=(7, 0.5 * len(rows) + 1.8), constrained_layout=True)
    labelled = set()

    def label(text):
        first = text not in labelled
        labelled.add(text)
        return text if first else None

    for y, (case, row) in enumerate(rows.items()):
        box = row["same_box_strouhal"]
        for numbers in seeds[case]:
            street = numbers["street"]
            ax.plot(numbers["strouhal"] / box, y, "o", ms=5, color="0.5",
                    mfc="0.6" if street else "none",
                    label=label("a seed, a street" if street else "a seed with no street"))
        if math.isfinite(row["strouhal_over_same_box"]):
            ax.errorbar(row["strouhal_over_same_box"], y, xerr=ratio_error(row), fmt="s",
                        color="C0", capsize=3, label=label("mean ± standard error"))
        else:
            ax.text(1.01, y, "no street in any seed, or a steady box", va="center", fontsize=8)
    ax.axvline(1, color="C3", ls="--", label="the same box (Navier-Stokes)")
    ax.set_yticks(range(len(rows)), list(rows), fontsize=9)
    ax.set_ylim(len(rows) - 0.5, -0.5)          # the first case on top
    ax.set_xlabel("St / its same box's St (each at its own Re)")
    ax.legend(fontsize=8, loc="upper center", bbox_to_anchor=(0.5, -0.18), ncol=2)
    ax.set_title(f"{experiment}: which ingredient moves St", fontsize=10)
    write_atomically(path, lambda temporary: fig.savefig(temporary, dpi=150, format="png"))
    plt.close(fig)


def main(argv=None):
    parser = workflow.wake_table_parser(__doc__)
    parser.add_argument("--change", nargs=3, action="append", required=True,
                        metavar=("CASE", "AGAINST", "INGREDIENT"),
                        help="a case, the case it differs from in one thing, and that thing "
                             "(repeatable)")
    args = parser.parse_args(argv)
    rows, seeds = {}, {}
    for case in dict.fromkeys(name for case, against, _ in args.change
                              for name in (against, case)):
        rows[case], seeds[case] = read_case(args.results, args.experiment, case, args.seeds)
    changes = []
    for case, against, ingredient in args.change:
        delta, error = change(rows[case], rows[against])
        changes.append({"ingredient": ingredient, "case": case, "against": against,
                        "change": delta, "error": error})
    text = io.StringIO()
    writer = csv.DictWriter(text, fieldnames=list(next(iter(rows.values()))) +
                            ["ingredient", "against", "change", "error"], lineterminator="\n")
    writer.writeheader()
    writer.writerows(rows.values())
    writer.writerows(changes)
    write_text(text.getvalue(), args.output.with_suffix(".csv"))
    write_text(markdown(args.experiment, rows, changes), args.output.with_suffix(".md"))
    figure(args.output.with_suffix(".png"), args.experiment, rows, seeds)
    print(f"written: {args.output}.csv, .md and .png")
    return 0


def rule_arguments(snakemake):
    """The command line of the ``st_split`` job."""
    changes = [word for item in snakemake.params.changes
               for word in ("--change", item["case"], item["against"], item["ingredient"])]
    return workflow.wake_table_arguments(snakemake, *changes)


if __name__ == "__main__":      # by hand, or by Snakemake's script: directive
    sys.exit(workflow.run(main, rule_arguments))

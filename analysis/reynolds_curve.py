"""A wake against Re beside its same box (mifluid.study.convergence): one wake's cases at
several Re (one fluid, body and box; U changed), per case St, C_d and the closed wake L_r over
its seeds beside its same box's Navier-Stokes answer at the case's own measured Re, each judged
by the goals (St within 5 % with a seed spread ≤ 3 % where the box sheds, L_r and C_d within
10 % where it is steady), then the onset of shedding bracketed by the cases against the box's.
The cases share one fluid, so their flow curves are also fitted as one (their points pooled):
each case's Re from that fit stands beside its own, with the pooled fit's χ² per degree of
freedom (how far the cases' curves agree within their errors).

Writes OUT.csv (a row per case, then the onset's), OUT.md and OUT.png.

    python analysis/reynolds_curve.py results/fidelity/reynolds_curve --results results \\
        --experiment E3_street --seeds 1 2 3 \\
        --cases re20_solid re40_solid re60_solid re95_solid re120_solid
"""

import csv
import io
import math
import pathlib
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from mifluid.analysis.criteria.wake import (drag_dennis_chang, strouhal_williamson,  # noqa: E402
                                            wake_length_dennis_chang)
from mifluid.apps import workflow  # noqa: E402
from mifluid.io.atomic import write_atomically, write_text  # noqa: E402
from mifluid.io.markdown import plus_minus, significant  # noqa: E402
from mifluid.study.convergence import (SHEDDING, UNMEASURED, against_same_box,  # noqa: E402
                                       case_records, onset_against_box, onset_bracket,
                                       read_case)
from mifluid.study.regime import pooled_flow_curve, pooled_reynolds  # noqa: E402
from mifluid.study.rheology import apparent_viscosity  # noqa: E402

VERDICT = {True: "yes", False: "no", None: "cannot tell"}


def box_onset(rows):
    """The same box's onset bracket (low, high): the narrowest of the cases' boxes (each its
    own bisection of one geometry); NaN where none is bracketed."""
    brackets = [(row["same_box_onset_low"], row["same_box_onset_high"]) for row in rows
                if np.isfinite(row["same_box_onset_low"])]
    return min(brackets, key=lambda b: b[1] - b[0]) if brackets else (math.nan, math.nan)


def markdown(experiment, rows, judged, onset, pooled):
    """The cases beside their boxes and the goals, then the onset and the pooled flow curve
    (with the onset bracketed on its Re)."""
    onset_pooled = onset_bracket([{**row, "reynolds": row["reynolds_pooled"]} for row in rows])
    lines = [f"# {experiment}: the wake against Re beside its same box", "",
             "| case | Re | Re, one flow curve | Ma | particles across D | streets | "
             "St (± seeds) | box St | C_d (± seeds) | box C_d | L_r / D (± seeds) | "
             "box L_r / D | meets the goal |",
             "|---|---:|---:|---:|---:|---:|---|---:|---|---:|---|---:|---|"]
    for row, found in zip(rows, judged):
        lines.append(
            f"| {row['case']} | {plus_minus(row['reynolds'], row['reynolds_stderr'])}"
            f"{'' if row['reynolds_resolved'] else '*'} | "
            f"{plus_minus(row['reynolds_pooled'], row['reynolds_pooled_stderr'])}"
            f"{'' if row['reynolds_pooled_resolved'] else '*'} | {significant(row['mach'], 2)} | "
            f"{significant(row['resolution'])} | {row['streets']}/{row['seeds']} | "
            f"{plus_minus(row['strouhal'], row['strouhal_deviation'])} | "
            f"{significant(row['same_box_strouhal'])} | "
            f"{plus_minus(row['drag_coefficient'], row['drag_coefficient_deviation'])} | "
            f"{significant(row['same_box_drag_coefficient'])} | "
            f"{plus_minus(row['wake_length_d'], row['wake_length_d_deviation'])} | "
            f"{significant(row['same_box_wake_length_d'])} | "
            f"{VERDICT[found['meets']]}: {found['why']} |")
    (low, high, mixed), (box_low, box_high), (meets, why) = onset
    lines += ["", f"Onset of shedding: the particles between Re {significant(low)} (no street "
              f"in any seed) and {significant(high)} (a street in every seed)"
              + (f" ({mixed})" if mixed else "") + f"; the same box between Re "
              f"{significant(box_low)} and {significant(box_high)}. Within 10 %: "
              f"{VERDICT[meets]} ({why}).", "",
              "Goals (issue 41): where the box sheds, a street in every seed, St within 5 % of "
              "the box's and the seeds' spread (deviation / mean) ≤ 3 %; where it is steady, "
              "no street and L_r and C_d within 10 %. St is the wake probe's f D / U on the "
              "seeds judged a street, Re and Ma the fluid's measured at U / D (Re ± the "
              "standard error of the flow curve's fit at U / D); any other ± is the "
              "standard deviation over the seeds; each box is lattice Boltzmann at the case's "
              "own Re and the body's D as the fluid sees it (analysis/same_box.py)."]
    if pooled is not None:
        lines += ["", f"One flow curve: the {pooled['points']} points of the {len(rows)} cases' "
                  f"flow curves fitted as one (σ = σ_y + K γ̇ⁿ: σ_y "
                  f"{plus_minus(pooled['yield_stress_n_m'], pooled['yield_stress_stderr_n_m'])}"
                  f" N/m, n {plus_minus(pooled['flow_index'], pooled['flow_index_stderr'])}), "
                  f"χ² per degree of freedom {significant(pooled['chi2_dof'])} (near 1 where "
                  "the cases' curves agree within their errors; its Re's errors are widened by "
                  "its square root where above 1); with that fit's Re the "
                  f"particles' onset lies between Re {significant(onset_pooled[0])} and "
                  f"{significant(onset_pooled[1])}"
                  + (f" ({onset_pooled[2]})" if onset_pooled[2] else "")
                  + ". Each case's boxes were run at its own Re."]
    if not all(row["reynolds_resolved"] and row["reynolds_pooled_resolved"] for row in rows):
        lines += ["", "\\* " + UNMEASURED]
    return "\n".join(lines) + "\n"


def flow_curves(ax, rows, regimes, pooled):
    """ν = σ / (ρ γ̇) against the shear rate: each case's points (± δσ / σ) in its colour, its
    U / D dotted, and the fit of all the points as one."""
    ax.set(xscale="log", yscale="log")
    for index, (row, regime) in enumerate(zip(rows, regimes)):
        points = [p for p in regime.get("flow_curve") or [] if "failed" not in p]
        colour = plt.cm.viridis(0.85 * index / max(len(rows) - 1, 1))   # not C0, C3, pale
        ax.errorbar([p["shear_rate_1_s"] for p in points], [p["nu_m2_s"] for p in points],
                    yerr=[abs(p["nu_m2_s"] * p["stress_stderr_n_m"] / p["stress_n_m"])
                          if p["stress_n_m"] else 0.0 for p in points],
                    fmt="o", ms=4, color=colour, capsize=2, label=row["case"])
        if "speed_m_s" in regime:
            ax.axvline(regime["speed_m_s"] / regime["length_m"], color=colour, ls=":", lw=1)
    if pooled is not None:
        rates = np.geomspace(*ax.get_xlim(), 100)
        ax.plot(rates, [apparent_viscosity(pooled, r, pooled["mass_density"]) for r in rates],
                "k-", lw=1, label=f"one fit of all ({pooled['points']} points, "
                                  f"χ²/dof {significant(pooled['chi2_dof'], 2)})")
    ax.set(xlabel="shear rate γ̇ (1/s); dotted: each case's U / D",
           ylabel="ν = σ / (ρ γ̇) (m²/s)", title="the fluid's flow curves")
    ax.legend(fontsize=8)


def figure(path, experiment, rows, seeds, onset, regimes, pooled):
    """St, C_d and L_r against Re: each seed (a St of a seed with no street open), the mean ±
    deviation (Re ± its error), the same box and the unconfined classical answers, the two
    onset brackets; and the cases' flow curves (:func:`flow_curves`)."""
    fig, grid = plt.subplots(2, 2, figsize=(11, 8.5), constrained_layout=True)
    axes = grid.flat[:3]
    reynolds = np.array([row["reynolds"] for row in rows])
    span = np.linspace(max(10.0, 0.8 * reynolds.min()), 1.1 * reynolds.max(), 200)
    panels = (("strouhal", "Strouhal number f D / U", "same_box_strouhal",
               strouhal_williamson, "Williamson (1988), unconfined"),
              ("drag_coefficient", "drag coefficient C_d", "same_box_drag_coefficient",
               drag_dennis_chang, "Dennis & Chang (1970), unconfined"),
              ("wake_length_d", "closed wake L_r / D", "same_box_wake_length_d",
               wake_length_dennis_chang, "Dennis & Chang (1970), unconfined"))
    (low, high, _), (box_low, box_high), _ = onset
    for ax, (quantity, label, box, classical, source) in zip(axes, panels):
        if np.isfinite(box_low):
            ax.axvspan(box_low, box_high, color="C3", alpha=0.15, lw=0,
                       label="the box's onset bracket")
        if np.isfinite(low) and np.isfinite(high):
            ax.axvspan(low, high, color="C0", alpha=0.08, lw=0,
                       label="the particles' onset bracket")
        for row, numbers in zip(rows, seeds):   # a St of no street: open, not in the mean
            for judged in (True, False):
                shown = [n[quantity] for n in numbers
                         if (n["street"] or quantity not in SHEDDING) == judged]
                ax.plot([row["reynolds"]] * len(shown), shown, "o", color="0.55", ms=4,
                        mfc="0.55" if judged else "none",
                        label=("a seed" if judged else "a seed with no street") if shown else None)
        ax.errorbar(reynolds, [row[quantity] for row in rows],
                    xerr=[row["reynolds_stderr"] for row in rows],
                    yerr=[row[f"{quantity}_deviation"] for row in rows], fmt="s", color="C0",
                    capsize=3, label="particles: mean ± deviation over the seeds "
                                     "(Re ± its flow-curve error)")
        ax.plot(reynolds, [row[box] for row in rows], "^--", color="C3",
                label="the same box (Navier-Stokes)")
        ax.plot(span, classical(span), "-" if classical is strouhal_williamson else ":",
                color="0.3", lw=1, label=source)
        ax.set(xlabel="Re = U D / ν (measured)", ylabel=label)
    handles = {}                                 # one legend for the three, each label once
    for ax in axes:
        handles.update(zip(*reversed(ax.get_legend_handles_labels())))
    fig.legend(handles.values(), handles.keys(), fontsize=8, loc="outside lower center", ncol=3)
    flow_curves(grid.flat[3], rows, regimes, pooled)
    fig.suptitle(f"{experiment}: the wake against Re beside its same box", fontsize=10)
    write_atomically(path, lambda temporary: fig.savefig(temporary, dpi=150, format="png"))
    plt.close(fig)


def main(argv=None):
    parser = workflow.wake_table_parser(__doc__)
    parser.add_argument("--cases", nargs="+", required=True,
                        help="the experiment's variants, one wake at several Re")
    args = parser.parse_args(argv)
    regimes = {case: case_records(args.results, args.experiment, case, args.seeds[:1])[0]
               .get("regime") or {} for case in args.cases}   # one per case, as every seed's
    pooled = pooled_flow_curve(regimes.values())
    cases = sorted((read_case(args.results, args.experiment, case, args.seeds)
                    for case in args.cases), key=lambda case: case[0]["reynolds"])
    rows, seeds = [row for row, _ in cases], [numbers for _, numbers in cases]
    for row in rows:
        (row["reynolds_pooled"], row["reynolds_pooled_stderr"],
         row["reynolds_pooled_resolved"]) = pooled_reynolds(regimes[row["case"]], pooled)
    judged = [against_same_box(row) for row in rows]
    particles, box = onset_bracket(rows), box_onset(rows)
    onset = (particles, box, onset_against_box(particles[:2], box))
    text = io.StringIO()
    fields = list(rows[0]) + [key for key in judged[0] if key not in rows[0]]
    writer = csv.DictWriter(text, fieldnames=fields + ["onset_low", "onset_high", "onset_note"],
                            lineterminator="\n")
    writer.writeheader()
    writer.writerows({**row, **found} for row, found in zip(rows, judged))
    writer.writerow({"case": "onset", "onset_low": particles[0], "onset_high": particles[1],
                     "onset_note": particles[2], "same_box_onset_low": box[0],
                     "same_box_onset_high": box[1], "meets": onset[2][0], "why": onset[2][1]})
    write_text(text.getvalue(), args.output.with_suffix(".csv"))
    write_text(markdown(args.experiment, rows, judged, onset, pooled),
               args.output.with_suffix(".md"))
    figure(args.output.with_suffix(".png"), args.experiment, rows, seeds, onset,
           [regimes[row["case"]] for row in rows], pooled)
    print(f"written: {args.output}.csv, .md and .png")
    return 0


def rule_arguments(snakemake):
    """The command line of the ``reynolds_curve`` job."""
    return [str(pathlib.Path(snakemake.output[0]).with_suffix("")), "--results",
            str(snakemake.params.results), "--experiment", snakemake.params.experiment,
            "--cases", *snakemake.params.cases, "--seeds", *map(str, snakemake.params.seeds)]


if __name__ == "__main__":      # by hand, or by Snakemake's script: directive
    sys.exit(workflow.run(main, rule_arguments))

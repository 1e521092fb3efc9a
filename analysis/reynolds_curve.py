"""A wake against Re beside its same box (mifluid.study.convergence): one wake's cases at
several Re (one fluid, body and box; U changed), per case St, C_d and the closed wake L_r over
its seeds beside its same box's Navier-Stokes answer, each judged by the goals (St within 5 %
with a seed spread ≤ 3 % where the box sheds, L_r and C_d within 10 % where it is steady), then
the onset of shedding bracketed by the cases against the box's. Each case is judged twice: at
its own measured Re (its own flow curve), and at the Re of the one flow curve of the cases'
fluid (every case's points fitted as one: RESULTS/fidelity/one_flow_curve.json, from
analysis/one_flow_curve.py), each time against its box run at that Re.

Writes OUT.csv (a row per case, then the onset's; the one curve's columns prefixed
``one_curve_``), OUT.md and OUT.png.

    python analysis/reynolds_curve.py results/fidelity/reynolds_curve --results results \\
        --experiment E3_street --seeds 1 2 3 \\
        --cases re20_solid re40_solid re60_solid re95_solid re120_solid
"""

import csv
import io
import json
import math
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
                                       beside_box, case_records, case_row, onset_against_box,
                                       onset_bracket, same_box_record, street_numbers)
from mifluid.study.rheology import apparent_viscosity  # noqa: E402

VERDICT = {True: "yes", False: "no", None: "cannot tell"}
ONE_CURVE = "one_curve_"     # the prefix of the CSV's columns at the one flow curve's Re
BOX = ("same_box_strouhal", "same_box_drag_coefficient", "same_box_wake_length_d")
AT_ONE_CURVE = ("reynolds", "reynolds_stderr", "reynolds_resolved", *BOX,
                "strouhal_over_same_box")          # a row's columns that move with its Re


def read_curve_case(results, experiment, case, seeds, one_curve):
    """(row at its own Re, row at the one flow curve's Re, per-seed numbers, regime) of one
    case: :func:`case_row` beside its same box ``CASE.json``, and the same row beside
    ``CASE.one_curve.json`` with Re, its error and whether measured from ``one_curve``."""
    records = case_records(results, experiment, case, seeds)
    own = case_row(case, records, same_box_record(results, experiment, case))
    per_seed = [street_numbers(record) for record in records]
    one = beside_box(own, per_seed, same_box_record(results, experiment, f"{case}.one_curve"))
    numbers = one_curve["cases"][case]
    one.update(reynolds=numbers["reynolds"], reynolds_stderr=numbers["reynolds_stderr"],
               reynolds_resolved=numbers["resolved"])
    return own, one, per_seed, records[0].get("regime") or {}


def box_onset(rows):
    """The same box's onset bracket (low, high): the narrowest of the cases' boxes (each its
    own bisection of one geometry); NaN where none is bracketed."""
    brackets = [(row["same_box_onset_low"], row["same_box_onset_high"]) for row in rows
                if np.isfinite(row["same_box_onset_low"])]
    return min(brackets, key=lambda b: b[1] - b[0]) if brackets else (math.nan, math.nan)


def onset_sentence(onset, words):
    """The particles' onset bracket (low, high, note) on one Re and its verdict, in words."""
    (low, high, mixed), (meets, why) = onset
    verdict = f", within 10 % of the box's: {VERDICT[meets]} ({why})"
    if not (np.isfinite(low) or np.isfinite(high)):
        return f"{words} not bracketed ({mixed or 'no case on either side'})" + verdict
    return (f"{words} between Re {significant(low)} (no street in any seed) and "
            f"{significant(high)} (a street in every seed)" + (f" ({mixed})" if mixed else "")
            + verdict)


def markdown(experiment, cases, box, onsets, fit):
    """The cases (own, at one curve, judged at each) beside their boxes and the goals, then
    the onsets against the box's and the one flow curve."""
    lines = [f"# {experiment}: the wake against Re beside its same box", "",
             "| case | Re | Re, one flow curve | Ma | particles across D | streets | "
             "St (± seeds) | box St | C_d (± seeds) | box C_d | L_r / D (± seeds) | "
             "box L_r / D | the goal at its own Re | at the one curve's Re |",
             "|---|---:|---:|---:|---:|---:|---|---:|---|---:|---|---:|---|---|"]
    for own, one, judged_own, judged_one in cases:
        boxes = [f"{significant(own[key])} / {significant(one[key])}" for key in BOX]
        lines.append(
            f"| {own['case']} | {plus_minus(own['reynolds'], own['reynolds_stderr'])}"
            f"{'' if own['reynolds_resolved'] else '*'} | "
            f"{plus_minus(one['reynolds'], one['reynolds_stderr'])}"
            f"{'' if one['reynolds_resolved'] else '*'} | {significant(own['mach'], 2)} | "
            f"{significant(own['resolution'])} | {own['streets']}/{own['seeds']} | "
            f"{plus_minus(own['strouhal'], own['strouhal_deviation'])} | {boxes[0]} | "
            f"{plus_minus(own['drag_coefficient'], own['drag_coefficient_deviation'])} | "
            f"{boxes[1]} | {plus_minus(own['wake_length_d'], own['wake_length_d_deviation'])} | "
            f"{boxes[2]} | {VERDICT[judged_own['meets']]}: {judged_own['why']} | "
            f"{VERDICT[judged_one['meets']]}: {judged_one['why']} |")
    lines += ["", f"Onset of shedding: the same box between Re {significant(box[0])} and "
              f"{significant(box[1])}; " + onset_sentence(onsets[0], "the particles")
              + "; " + onset_sentence(onsets[1], "on the one flow curve's Re") + ".", "",
              "Goals (issue 41): where the box sheds, a street in every seed, St within 5 % of "
              "the box's and the seeds' spread (deviation / mean) ≤ 3 %; where it is steady, "
              "no street and L_r and C_d within 10 %. St is the wake probe's f D / U on the "
              "seeds judged a street, Re and Ma the fluid's measured at the wake's U / D (Re ± "
              "the standard error of the flow curve's fit there); any other ± is the "
              "standard deviation over the seeds. Each box is lattice Boltzmann at the Re "
              "it is judged at and the body's D as the fluid sees it (analysis/same_box.py): "
              "a box column gives the box at the case's own Re / at the one flow curve's."]
    if fit is not None:
        lines += ["", f"One flow curve: the {fit['points']} points of the {len(cases)} cases' "
                  f"flow curves fitted as one (σ = σ_y + K γ̇ⁿ: σ_y "
                  f"{plus_minus(fit['yield_stress_n_m'], fit['yield_stress_stderr_n_m'])}"
                  f" N/m, n {plus_minus(fit['flow_index'], fit['flow_index_stderr'])}), "
                  f"χ² per degree of freedom {significant(fit['chi2_dof'])} (near 1 where "
                  "one law holds every point within its errors; far above where the cases' "
                  "curves disagree or one law does not hold over all their rates: its Re's "
                  "errors are widened by its square root where above 1)."]
    else:
        lines += ["", "One flow curve: none (too few flow-curve points for one fit): the one "
                  "curve's columns cannot be told."]
    if not all(own["reynolds_resolved"] and one["reynolds_resolved"] for own, one, *_ in cases):
        lines += ["", "\\* " + UNMEASURED]
    return "\n".join(lines) + "\n"


def flow_curves(ax, rows, regimes, fit):
    """ν = σ / (ρ γ̇) against the shear rate: each case's points (± δσ / σ) in its colour, its
    U / D dotted, and the one fit of all the points."""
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
    if fit is not None:
        rates = np.geomspace(*ax.get_xlim(), 100)
        ax.plot(rates, [apparent_viscosity(fit, r, fit["mass_density"]) for r in rates],
                "k-", lw=1, label=f"one fit of all ({fit['points']} points, "
                                  f"χ²/dof {significant(fit['chi2_dof'], 2)})")
    ax.set(xlabel="shear rate γ̇ (1/s); dotted: each case's U / D",
           ylabel="ν = σ / (ρ γ̇) (m²/s)", title="the fluid's flow curves")
    ax.legend(fontsize=8)


def figure(path, experiment, cases, seeds, box, onsets, regimes, fit):
    """St, C_d and L_r against Re: each seed (a St of a seed with no street open), the mean ±
    deviation (Re ± its error) at the case's own Re (filled) and at the one flow curve's
    (open), the same box at each, the unconfined classical answers, the onset brackets; and
    the cases' flow curves (:func:`flow_curves`)."""
    fig, grid = plt.subplots(2, 2, figsize=(11, 8.5), constrained_layout=True)
    axes = grid.flat[:3]
    rows, ones = [own for own, _ in cases], [one for _, one in cases]
    reynolds = np.array([row["reynolds"] for row in rows] + [one["reynolds"] for one in ones])
    span = np.linspace(max(10.0, 0.8 * np.nanmin(reynolds)), 1.1 * np.nanmax(reynolds), 200)
    panels = (("strouhal", "Strouhal number f D / U", "same_box_strouhal",
               strouhal_williamson, "Williamson (1988), unconfined"),
              ("drag_coefficient", "drag coefficient C_d", "same_box_drag_coefficient",
               drag_dennis_chang, "Dennis & Chang (1970), unconfined"),
              ("wake_length_d", "closed wake L_r / D", "same_box_wake_length_d",
               wake_length_dennis_chang, "Dennis & Chang (1970), unconfined"))
    for ax, (quantity, label, box_key, classical, source) in zip(axes, panels):
        if np.isfinite(box[0]):
            ax.axvspan(*box, color="C3", alpha=0.15, lw=0, label="the box's onset bracket")
        (low, high, _), _ = onsets[0]
        if np.isfinite(low) and np.isfinite(high):
            ax.axvspan(low, high, color="C0", alpha=0.08, lw=0,
                       label="the particles' onset bracket (their own Re)")
        for row, numbers in zip(rows, seeds):   # a St of no street: open, not in the mean
            for judged in (True, False):
                shown = [n[quantity] for n in numbers
                         if (n["street"] or quantity not in SHEDDING) == judged]
                ax.plot([row["reynolds"]] * len(shown), shown, "o", color="0.55", ms=4,
                        mfc="0.55" if judged else "none",
                        label=("a seed" if judged else "a seed with no street") if shown else None)
        for at, filled, words in ((rows, True, "its own Re"), (ones, False,
                                                                "the one flow curve's Re")):
            ax.errorbar([row["reynolds"] for row in at], [row[quantity] for row in at],
                        xerr=[row["reynolds_stderr"] for row in at],
                        yerr=[row[f"{quantity}_deviation"] for row in at], fmt="s",
                        color="C0", mfc="C0" if filled else "none", capsize=3,
                        label=f"particles at {words}: mean ± deviation over the seeds")
            ax.plot([row["reynolds"] for row in at], [row[box_key] for row in at],
                    "^--" if filled else "^:", color="C3", mfc="C3" if filled else "none",
                    label=f"the same box (Navier-Stokes) at {words}")
        ax.plot(span, classical(span), "-" if classical is strouhal_williamson else ":",
                color="0.3", lw=1, label=source)
        ax.set(xlabel="Re = U D / ν (measured)", ylabel=label)
    handles = {}                                 # one legend for the three, each label once
    for ax in axes:
        handles.update(zip(*reversed(ax.get_legend_handles_labels())))
    fig.legend(handles.values(), handles.keys(), fontsize=8, loc="outside lower center", ncol=3)
    flow_curves(grid.flat[3], rows, regimes, fit)
    fig.suptitle(f"{experiment}: the wake against Re beside its same box", fontsize=10)
    write_atomically(path, lambda temporary: fig.savefig(temporary, dpi=150, format="png"))
    plt.close(fig)


def csv_text(cases, onsets, box):
    """A row per case (its own Re's columns, then the one curve's prefixed), then the onsets'."""
    rows = [{**own, **judged_own, **{ONE_CURVE + key: value for key, value in
                                     [*((key, one[key]) for key in AT_ONE_CURVE),
                                      *judged_one.items()]}}
            for own, one, judged_own, judged_one in cases]
    onset = {"case": "onset", "same_box_onset_low": box[0], "same_box_onset_high": box[1]}
    for prefix, ((low, high, note), (meets, why)) in zip(("", ONE_CURVE), onsets):
        onset.update({f"{prefix}onset_low": low, f"{prefix}onset_high": high,
                      f"{prefix}onset_note": note, f"{prefix}meets": meets,
                      f"{prefix}why": why})
    fields = list(dict.fromkeys(key for row in rows + [onset] for key in row))
    text = io.StringIO()
    writer = csv.DictWriter(text, fieldnames=fields, lineterminator="\n")
    writer.writeheader()
    writer.writerows(rows + [onset])
    return text.getvalue()


def main(argv=None):
    parser = workflow.wake_table_parser(__doc__)
    parser.add_argument("--cases", nargs="+", required=True,
                        help="the experiment's variants, one wake at several Re")
    args = parser.parse_args(argv)
    path = args.results / "fidelity" / "one_flow_curve.json"
    if not path.is_file():
        parser.error(f"{path} not found: analysis/one_flow_curve.py makes it")
    one_curve = json.loads(path.read_text())
    missing = [case for case in args.cases if case not in one_curve["cases"]]
    if missing:
        parser.error(f"{path} has no Re for {', '.join(missing)}: it was fitted for "
                     f"{', '.join(one_curve['cases'])}")
    read = sorted((read_curve_case(args.results, args.experiment, case, args.seeds, one_curve)
                   for case in args.cases), key=lambda case: case[0]["reynolds"])
    cases = [(own, one, against_same_box(own), against_same_box(one))
             for own, one, _, _ in read]
    box = box_onset([own for own, *_ in cases])
    onsets = []
    for index in (0, 1):         # the particles' bracket on their own Re, on the one curve's
        bracket = onset_bracket([case[index] for case in cases])
        onsets.append((bracket, onset_against_box(bracket[:2], box)))
    write_text(csv_text(cases, onsets, box), args.output.with_suffix(".csv"))
    write_text(markdown(args.experiment, cases, box, onsets, one_curve["fit"]),
               args.output.with_suffix(".md"))
    figure(args.output.with_suffix(".png"), args.experiment, [c[:2] for c in cases],
           [numbers for _, _, numbers, _ in read], box, onsets,
           [regime for *_, regime in read], one_curve["fit"])
    print(f"written: {args.output}.csv, .md and .png")
    return 0


def rule_arguments(snakemake):
    """The command line of the ``reynolds_curve`` job."""
    return workflow.wake_table_arguments(snakemake, "--cases", *snakemake.params.cases)


if __name__ == "__main__":      # by hand, or by Snakemake's script: directive
    sys.exit(workflow.run(main, rule_arguments))

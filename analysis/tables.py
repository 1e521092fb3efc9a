"""The workflow's tables, from the criteria of every run.

results/ingredients.csv: the answer of the search, the phenomenon x ingredient grid that
opens results/minimal_models.md (ingredient_grid).

results/minimal_models.{csv,md,nc}: one row per experiment, variant and
claimed phenomenon: what was measured (per seed), whether the criterion passed
in a majority of seeds, the verdict over the seeds (present, absent, in some
seeds, outside regime, run failed), what the paper claims (empty where it says
nothing), and whether the two agree (only where every seed agrees). A run that failed (refused, blown up,
not analysable) is a row with ``passed`` false, ``agrees`` empty and the
failure in ``measured``. Where the experiment states a regime, every row
carries the measured one (Re, Ma, particles across L, flow times, ν, c) and a
phenomenon the regime bounds is judged only inside it: outside, ``judged``
says why and ``agrees`` stays empty (never a failed claim).

results/minimal_search.{csv,md}: for each variant marked ``search`` and each
phenomenon it shows, claims or has its regime bound, every single
simplification, whether it shows the phenomenon and (where the variant shows
it) whether it loses it, with the simplification's own regime: each simplification's z and
k were first re-chosen to keep the variant's ν and c where they can be
(``regime_kept`` says what was kept and how; ``overrides`` has the re-chosen
values). One that still leaves the regime is not judged (``lost`` empty). The
model is minimal for that phenomenon when it shows it and all of them lose it;
a phenomenon the variant does not show but a simplification does is listed
with the simplifications that show it.

results/fidelity.{csv,md}: every case's (variants and simplifications) Von Kármán,
Kelvin-Helmholtz and curls verdicts that it claims or its regime bounds, beside classical fluid dynamics, with the regime they were measured in
(Re, Ma, flow times, the state of the medium and, where measured, its yield stress):
the Strouhal number against Roshko (1954) and Williamson (1988) at the measured Re
(blockage D / H beside: confinement raises St) and, below onset, the closed wake's length
and C_d against Dennis & Chang's (1970) steady solutions (Re 10-40) and, where the regime
names a wall, the fluid's slip at a wall made like the obstacle (slip length b / D and the
share of the speed it slides at, mifluid.study.slip), the fluid inside the body (masses, and
their speed through it over U: a porous ring's bleed) and the Navier-Stokes answer of the same
box (analysis/same_box.py: St, the particle St over it, C_d, C_l, L_r), the D the numbers
use beside the D the fluid's mean density shows (where it reaches half the bulk's), the K-H growth rate against the
inviscid tanh layer 0.190 ΔU / δω (Michalke 1964) with Re_δ and M_c, a tracked
core's life against its viscous time r² / ν.

results/regime_map.csv: the regime map, for every case (variants and
simplifications) whose regime bounds a street, a roll-up or curls: the fluid's
model (its interaction kinds, and temperature where it agitates the medium) and
kT, Re (a lower bound where the shear wave did not decay), Ma, the state of the
medium, the case's target and whether the phenomenon appeared (figure:
results/figures/regime_map.png).
"""

import argparse
import json
import math
import pathlib
import sys

import pandas as pd
import yaml

from mifluid.analysis.criteria.wake import (
    drag_dennis_chang,
    strouhal_roshko,
    strouhal_williamson,
    wake_length_dennis_chang,
)
from mifluid.apps import workflow
from mifluid.io import conventions
from mifluid.io.atomic import write_netcdf, write_text
from mifluid.io.markdown import significant
from mifluid.scene import load_scene
from mifluid.study.phenomena import across_seeds, record_observations
from mifluid.study.regime import BOUNDS, fluid_interactions, fluid_model
from mifluid.study.search import plan, searched

# laminar is the absence of vortices (a control before a perturbation), not a phenomenon to keep
NOT_SEARCHED = ("laminar",)


def load(results, experiment, case, seeds):
    """The criteria records of one case, one per seed."""
    return [json.loads((results / "criteria" / experiment / case / f"seed{s}.json").read_text())
            for s in seeds]


def verdict(record, phenomenon):
    return next((v for v in record["verdicts"] if v["phenomenon"] == phenomenon), None)


def outcome(records, phenomenon):
    """(measured text, passed in a majority of seeds or None if every run failed, k/n text)."""
    texts, passes = [], []
    for record in records:
        found = verdict(record, phenomenon)
        if record["status"] != "complete":
            texts.append(f"run {record['status'].split(':')[0].lower()}: "
                         f"{record['status'].split(':', 1)[-1].strip()[:120]}")
        elif found is None:
            texts.append("not analysed")
        else:
            unit = "" if found["unit"] in ("", "1") else f" {found['unit']}"   # "1": a ratio
            value = "-" if found["value"] is None else f"{found['value']:.3g}{unit}"
            texts.append(f"{value} ({found['reason']})")
            passes.append(found["passed"])
    passed = sum(passes) > len(records) / 2 if passes else None
    texts = list(dict.fromkeys(texts))               # a text every seed gave, once
    return "; ".join(texts), passed, f"{sum(passes)}/{len(records)}"


def seeds_verdict(records, run, phenomenon):
    """The verdict of ``phenomenon`` over the seeds' ``records`` (mifluid.study.phenomena:
    present, absent, in some seeds, outside regime, run failed), the run's target regime
    applied."""
    return across_seeds(record_observations(record, [phenomenon], run["regime"])
                        [phenomenon].verdict for record in records)


def agreement(verdict, claim):
    """Whether a ``verdict`` agrees with the paper's ``claim`` (True, False, None: no claim):
    None unless the seeds all showed it or all did not (present, absent)."""
    if claim is None or verdict not in ("present", "absent"):
        return None
    return (verdict == "present") == claim


REGIME_COLUMNS = {"reynolds": "reynolds", "mach": "mach", "resolution": "resolution",
                  "flow_times": "flow_times", "speed_m_s": "speed_m_s", "length_m": "length_m",
                  "nu_m2_s": "nu_m2_s",
                  "sound_speed_m_s": "sound_speed_m_s", "nu_flow_m2_s": "nu_flow_m2_s",
                  "yield_stress_n_m": "yield_stress_n_m",
                  "yield_stress_stderr_n_m": "yield_stress_stderr_n_m"}
# (the flow curve's columns are empty where the profile measures none: Re is then the wave's)


MEDIUM_COLUMNS = {"medium_state": "state", "bond_order": "bond_order",
                  "crystalline_fraction": "crystalline_fraction", "lindemann": "lindemann",
                  "granular_temperature_m2_s2": "granular_temperature"}


def own_regime(record, phenomenon):
    """A judged run's regime in ``phenomenon``'s own numbers (Re, Ma, resolution, flow times from
    its one speed and length: mifluid.study.regime.DEFINITIONS, with the reasons it is outside
    its bounds) over the fluid's measured ones; the fluid's alone where its regime does not
    bound the phenomenon; None without a regime."""
    regime = (record or {}).get("regime")
    if regime is None:
        return None
    own = regime.get("by_phenomenon", {}).get(phenomenon)
    return regime if own is None else {**regime, **own}


def regime_cells(records, run, phenomenon):
    """The measured regime columns of a case in the phenomenon's own numbers (the first
    seed's: :func:`own_regime`), the state of its medium (the first seed's, over the second
    half of its record: mifluid.analysis.state) and how the phenomenon is judged: "inside
    regime", "outside regime: REASONS", or "" where the regime does not bound it."""
    regime = own_regime(records[0], phenomenon) if records else None
    medium = records[0].get("medium") if records else None
    cells = {column: None if regime is None else regime.get(key)
             for column, key in REGIME_COLUMNS.items()}
    cells.update({column: None if medium is None else medium[key]
                  for column, key in MEDIUM_COLUMNS.items()})
    bounded = run["regime"] is not None and phenomenon in run["regime"].get("phenomena", [])
    if not bounded or regime is None:
        cells["judged"] = "regime not measured" if bounded else ""
    else:
        reasons = regime["outside"]
        cells["judged"] = ("outside regime: " + "; ".join(reasons)) if reasons else "inside regime"
    return cells


def told(cell, empty=""):
    """A text cell of a table, ``empty`` where it has none (None, or NaN once read back)."""
    return cell if isinstance(cell, str) else empty


def readable_models(models):
    """The minimal-model table as Markdown people read: experiment, variant, phenomenon,
    verdict (over the seeds), seeds that showed it, Re, Ma, the state of the medium, whether it
    was judged inside its regime, the paper's claim and the agreement, numbers to 3
    significant figures; what each row measured and why it was outside its regime in numbered
    notes below the table."""
    lines = ["| experiment | variant | phenomenon | verdict | seeds passed | Re | Ma | medium "
             "| judged | paper | agrees | note |", "|" + "---|" * 12]
    notes = []
    for row in models.itertuples():
        notes.append(f"{len(notes) + 1}. {row.experiment} {row.variant}, {row.phenomenon}: "
                     + row.measured.replace("|", "/")
                     + (f". {row.judged}" if row.judged.startswith("outside") else ""))
        judged = ("outside" if row.judged.startswith("outside") else
                  "inside" if row.judged == "inside regime" else
                  "**inside, one seed**" if row.judged.startswith("inside regime, on one")
                  else row.judged or "no regime")
        claim = {True: "yes", False: "no"}.get(row.paper_claim, "–")
        medium = told(row.medium_state, "–")
        agrees = {True: "yes", False: "**no**"}.get(row.agrees, "–")
        lines.append(f"| {row.experiment} | {row.variant} | {row.phenomenon} | {row.verdict} | "
                     f"{row.seeds_passed} | {significant(row.reynolds)} | "
                     f"{significant(row.mach)} | {medium} | {judged} | {claim} "
                     f"| {agrees} | {len(notes)} |")
    return "\n".join(lines) + "\n\nWhat each row measured, per seed:\n\n" + "\n".join(notes) + "\n"


def readable_grid(grid, notes):
    """The ingredient grid as Markdown, with the run behind each cell listed below."""
    cells = grid.astype(object).where(grid.notna(), "–").astype(str)
    lines = ["| " + " | ".join(grid.columns) + " |", "|" + "---|" * len(grid.columns)]
    lines += ["| " + " | ".join(row) + " |" for row in cells.values]
    return "\n".join(lines) + "\n\n" + "\n".join(f"- {note}" for note in notes) + "\n"


def models_table(config, runs, results):
    rows = []
    for (experiment, case), run in runs.items():
        if run["simplification"] is not None:
            continue
        records = load(results, experiment, case, run["seeds"])
        claims = config["experiments"][experiment]["variants"][case].get("claims", {})
        single = config["experiments"][experiment]["variants"][case].get("one_seed")
        for phenomenon, claim in claims.items():
            measured, passed, count = outcome(records, phenomenon)
            regime = regime_cells(records, run, phenomenon)
            found = seeds_verdict(records, run, phenomenon)
            if single and regime["judged"] == "inside regime":     # the config's reason fails
                regime["judged"] = f"inside regime, on one seed (one_seed: {single})"
            rows.append({"experiment": experiment, "variant": case, "phenomenon": phenomenon,
                         "measured": measured, "passed": bool(passed), "seeds_passed": count,
                         "verdict": found, "paper_claim": claim, **regime,
                         "agrees": agreement(found, claim)})
    return pd.DataFrame(rows, columns=MODELS_COLUMNS)


# the long name and units of each column of minimal_models (its NetCDF variables)
MODELS_VARIABLES = {
    "experiment": ("experiment of config/config.yaml", None),
    "variant": ("variant of the experiment", None),
    "phenomenon": ("phenomenon judged (mifluid.analysis.criteria)", None),
    "measured": ("what each seed's criterion measured, and why", None),
    "passed": ("the criterion passed in a majority of the seeds", None),
    "seeds_passed": ("seeds whose criterion passed, of the seeds run", None),
    "verdict": ("verdict over the seeds: present, absent, in some seeds, outside regime, "
                "run failed", None),
    "paper_claim": ("whether the paper says the variant shows the phenomenon", None),
    "reynolds": ("Reynolds number U L / nu, U and L the phenomenon's own (speed_m_s, "
                 "length_m: mifluid.study.regime.DEFINITIONS)", "1"),
    "mach": ("Mach number U / c of the phenomenon's own speed U", "1"),
    "resolution": ("particles across the phenomenon's own length L", "1"),
    "flow_times": ("length of the run in flow times L / U", "1"),
    "speed_m_s": ("the speed U of Re, Ma and the flow times: a wake's measured free stream, a "
                  "shear layer's measured velocity difference, else the target's", "m s-1"),
    "length_m": ("the length L of Re, the resolution and the flow times: a wake's body "
                 "diameter, a shear layer's measured vorticity thickness, else the target's",
                 "m"),
    "nu_m2_s": ("kinematic viscosity of the fluid (shear wave)", "m2 s-1"),
    "sound_speed_m_s": ("speed of sound of the fluid (sound wave)", "m s-1"),
    "nu_flow_m2_s": ("kinematic viscosity at the flow's shear rate U / L (flow curve)",
                     "m2 s-1"),
    "yield_stress_n_m": ("yield stress of the fluid (flow curve)", "N m-1"),
    "yield_stress_stderr_n_m": ("standard error of the yield stress", "N m-1"),
    "medium_state": ("state of the medium: crystal, glass, liquid or gas", None),
    "bond_order": ("bond-orientational order of the medium", "1"),
    "crystalline_fraction": ("fraction of the medium's masses in crystalline order", "1"),
    "lindemann": ("Lindemann parameter of the medium", "1"),
    "granular_temperature_m2_s2": ("granular temperature of the medium", "m2 s-2"),
    "judged": ("inside regime, or outside regime and why", None),
    "agrees": ("whether the verdict agrees with the paper's claim (missing: not judged)",
               None),
}
MODELS_COLUMNS = list(MODELS_VARIABLES)


def search_table(config, runs, results):
    """The simplifications of every searched variant, per phenomenon the variant shows, claims
    or has its regime bound: whether each simplification shows it, loses it (only where the
    variant shows it, inside the regime) and whether the variant is minimal for it."""
    rows = []
    for (experiment, case), run in runs.items():
        variant = config["experiments"][experiment]["variants"].get(case, {})
        if run["simplification"] is not None or not searched(variant, config["profile"]):
            continue
        base = load(results, experiment, case, run["seeds"])
        analysed = {v["phenomenon"] for record in base for v in record["verdicts"]}
        shown = {p for p in analysed if seeds_verdict(base, run, p) == "present"}
        asked = ({p for p, claim in variant.get("claims", {}).items() if claim}
                 | set((run["regime"] or {}).get("phenomena", [])))
        simplified = [(c, r) for (e, c), r in runs.items()
                      if e == experiment and r["variant"] == case and r["simplification"]]
        for phenomenon in sorted((shown | asked) & analysed - set(NOT_SEARCHED)):
            group = []
            for simple_case, simple in simplified:
                records = load(results, experiment, simple_case, simple["seeds"])
                measured, passed, count = outcome(records, phenomenon)
                regime = regime_cells(records, simple, phenomenon)
                found = seeds_verdict(records, simple, phenomenon)
                match = (records[0].get("regime") or {}).get("match") or {}
                changes = simple["overrides"][len(run["overrides"]):] + match.get("overrides", [])
                lost = ({"absent": True, "present": False}.get(found)
                        if phenomenon in shown else None)
                linked = _links_made(records, simple)
                group.append({"experiment": experiment, "variant": case, "phenomenon": phenomenon,
                              "variant_shows": phenomenon in shown,
                              "simplification": simple["simplification"],
                              "overrides": " ".join(changes),
                              "measured": measured, "shown": passed, "seeds_passed": count,
                              "verdict": found, **regime,
                              "regime_kept": "; ".join(match.get("status", {}).values()),
                              "links_made": linked, "lost": lost})
            lost = [row["lost"] for row in group]
            # minimal: it shows it and every simplification loses it; not: one keeps it; else
            # undetermined (also where the variant itself does not show it)
            minimal = (None if phenomenon not in shown else
                       True if all(x is True for x in lost) else
                       False if any(x is False for x in lost) else None)
            for row in group:
                row["minimal"] = minimal
            rows += group
    return pd.DataFrame(rows, columns=["experiment", "variant", "phenomenon", "variant_shows",
                                       "simplification", "overrides", "measured", "shown",
                                       "seeds_passed", "verdict", *REGIME_COLUMNS,
                                       *MEDIUM_COLUMNS, "judged",
                                       "regime_kept",
                                       "links_made", "lost", "minimal"])


GRID_LEGEND = (
    "One row per searched variant and phenomenon (a street, a roll-up, curls); each column "
    "takes one ingredient away (one single simplification of mifluid.study.search, its z and k "
    "re-chosen to keep the variant's ν and c): **needed** where the simpler model loses the "
    "phenomenon the variant shows inside its regime, **not needed** where it keeps it, "
    "**undetermined** where the variant does not show it, the simpler model leaves the regime "
    "(it was not run), its run failed, its seeds disagree, or a linearised interaction made no "
    "link. The paper's rows are its own words (config/config.yaml, paper_ingredients); – it "
    "says nothing.")
PHENOMENON_NAMES = {"von_karman": "street", "kelvin_helmholtz": "roll-up (K-H)",
                    "curls": "curls"}
GRID_WORDS = {True: "needed", False: "not needed"}


def ingredient(simplification):
    """The ingredient a single simplification (mifluid.study.search) takes away, in words."""
    for prefix, words in (("no_", "{}"), ("linear_", "{}: its threshold"),
                          ("athermal_", "{}: its temperature")):
        if simplification.startswith(prefix) and simplification != "no_perturbation":
            return words.format(simplification.removeprefix(prefix))
    return {"half_particles": "all the particles", "no_perturbation": "the perturbation"}.get(
        simplification, simplification)


def ingredient_grid(search, claims):
    """The answer of the search: one row per searched variant and phenomenon (a street, a
    roll-up, curls: :data:`PHENOMENON_NAMES`), one column per
    simplification (its ingredient), each cell ``needed`` (the simplification loses the
    phenomenon in every seed), ``not needed`` (it keeps it), or ``undetermined`` with why
    (outside its regime, the run failed, in some seeds only, the variant does not show it);
    beside each phenomenon's rows a ``paper`` row with ``claims`` (config's paper_ingredients:
    phenomenon -> {simplification: needed / not needed}). Returns (grid, notes): the notes say
    which run shows each cell."""
    rows, notes = [], []
    search = search[search.phenomenon.isin(PHENOMENON_NAMES)]    # the paper's question's three
    columns = list(dict.fromkeys(search.simplification))
    for phenomenon, block in search.groupby("phenomenon", sort=False):
        for (experiment, variant), group in block.groupby(["experiment", "variant"], sort=False):
            row = {"phenomenon": PHENOMENON_NAMES.get(phenomenon, phenomenon),
                   "shown by": f"{experiment} {variant}"}
            shows = bool(group.variant_shows.iloc[0])
            for _, simple in group.iterrows():
                if not shows:
                    word, why = "undetermined", "the variant does not show it"
                elif simple.get("links_made") == 0:        # linear_NAME that linked nothing
                    name = simple.simplification.removeprefix("linear_")
                    word, why = "undetermined", (f"it made no link at t = 0: the model without "
                                                 f"{name}, not {name} without its threshold")
                elif pd.notna(simple.lost):
                    word = GRID_WORDS[bool(simple.lost)]
                    why = f"{simple.verdict}, shown in {simple.seeds_passed} seeds"
                elif simple.verdict == "outside regime":
                    word, why = "undetermined", simple.judged.removeprefix("outside regime: ")
                else:
                    word, why = "undetermined", simple.verdict
                row[simple.simplification] = word
                notes.append(f"{row['phenomenon']}, {experiment} {variant}, "
                             f"{ingredient(simple.simplification)}: {word} "
                             f"({variant}~{simple.simplification}: {why})")
            rows.append(row)
        paper = claims.get(phenomenon)
        if paper:
            rows.append({"phenomenon": PHENOMENON_NAMES.get(phenomenon, phenomenon),
                         "shown by": "the paper", **{k: v for k, v in paper.items()
                                                     if k in columns}})
    grid = pd.DataFrame(rows, columns=["phenomenon", "shown by", *columns])
    return grid.rename(columns={c: ingredient(c) for c in columns}), notes


def _links_made(records, run):
    """The links a ``linear_NAME`` simplification's interaction NAME made at t = 0 (its first
    seed's run), None for another simplification or a run without frames."""
    name = run["simplification"].removeprefix("linear_")
    if name == run["simplification"] or not records:
        return None
    return records[0].get("links_made", {}).get(name)


def search_summary(search):
    lines = []
    for (experiment, variant), group in search.groupby(["experiment", "variant"], sort=False):
        empty = sorted(set(group.simplification[group.links_made == 0]))
        if empty:
            lines.append(f"- {experiment} {variant}: {', '.join(empty)} made no link (no pair "
                         f"closer than the threshold at t = 0): the model without that "
                         f"interaction under another name.")
    for (experiment, variant, phenomenon), group in search.groupby(
            ["experiment", "variant", "phenomenon"], sort=False):
        # outside its regime: judged so, or not run because its model was (every phenomenon)
        outside = group.judged.str.startswith("outside") | (group.verdict == "outside regime")
        if not group.variant_shows.iloc[0]:
            inside = group.simplification[(group.shown == True) & ~outside].tolist()    # noqa: E712
            beyond = group.simplification[(group.shown == True) & outside].tolist()     # noqa: E712
            lines.append(f"- **{experiment} {variant}, {phenomenon}: not shown by the variant.** "
                         f"Shown by its simplifications inside the regime: "
                         f"{', '.join(inside) or 'none'}"
                         + (f"; outside it (not judged): {', '.join(beyond)}" if beyond else "")
                         + ".")
            continue
        needed = group.simplification[group.lost == True].tolist()         # noqa: E712
        kept = group.simplification[group.lost == False].tolist()          # noqa: E712
        unrun = group.verdict == "not run"             # another simplification's model
        failed = group.simplification[group.lost.isna() & ~outside & ~unrun].tolist()
        left = group.simplification[outside].tolist()
        same = group.simplification[unrun].tolist()
        verdict = {True: "minimal", False: "not minimal"}.get(group.minimal.iloc[0],
                                                              "undetermined")
        lines.append(f"- **{experiment} {variant}, {phenomenon}: {verdict}.** Lost by: "
                     f"{', '.join(needed) or 'none'}; kept by: {', '.join(kept) or 'none'}"
                     + (f"; runs failed: {', '.join(failed)}" if failed else "")
                     + (f"; left the regime (not judged): {', '.join(left)}" if left else "")
                     + (f"; not run (the model of another): {', '.join(same)}" if same else "")
                     + ".")
    return "\n".join(lines) + "\n"


def readable_search(search):
    """The search's rows as Markdown people read: per searched variant and phenomenon, each
    simplification's verdict over the seeds, the seeds that showed it, Re, Ma, the medium,
    whether it was judged inside the regime and whether it loses the phenomenon; what changed
    (the overrides, z and k re-chosen), what each measured and why it left the regime in
    numbered notes (every column in minimal_search.csv)."""
    lines = ["| experiment | variant | phenomenon | simplification | verdict | seeds passed | Re "
             "| Ma | medium | judged | loses it | note |", "|" + "---|" * 12]
    notes = []
    for row in search.itertuples():
        judged = told(row.judged)
        kept = told(row.regime_kept)
        text = (f"{row.experiment} {row.variant} {row.simplification}, {row.phenomenon}: "
                f"`{row.overrides}`" + (f"; {kept}" if kept else "") + f". {row.measured}"
                + (f". {judged}" if judged.startswith("outside") else ""))
        notes.append(f"{len(notes) + 1}. " + text.replace("|", "/"))
        medium = told(row.medium_state, "–")
        loses = {True: "**yes**", False: "no"}.get(row.lost, "–")
        inside = "outside" if judged.startswith("outside") else "inside" if judged else "–"
        lines.append(f"| {row.experiment} | {row.variant} | {row.phenomenon} | "
                     f"{row.simplification} | {row.verdict} | {row.seeds_passed} | "
                     f"{significant(row.reynolds)} | {significant(row.mach)} | {medium} | "
                     f"{inside} | "
                     f"{loses} | {len(notes)} |")
    return ("\n".join(lines) + "\n\nWhat each simplification changed and measured, per seed:"
            "\n\n" + "\n".join(notes) + "\n")


FIDELITY_PHENOMENA = ("von_karman", "kelvin_helmholtz", "curls")


# a particle street's St matches its own box's Navier-Stokes answer within 5 % (issue 41's
# goal; SPH reaches it with 50-100 particles across D, DESIGN §8)
SAME_BOX_TOLERANCE = 0.05
SAME_BOX_COLUMNS = ["same_box_strouhal", "same_box_lift_strouhal", "strouhal_over_same_box",
                    "strouhal_matches_same_box",
                    "same_box_drag_coefficient",
                    "same_box_lift_amplitude", "same_box_wake_length_d", "same_box_reynolds",
                    "same_box_cells_per_diameter", "same_box_strouhal_coarser",
                    "same_box_onset_steady_reynolds", "same_box_onset_shedding_reynolds"]


def same_box_row(answer, strouhal):
    """The same-box answer's columns of a street's row (analysis/same_box.py's JSON, or None
    where the workflow made none): St of its probe 2 D behind (the particle judge's) and of its
    lift, the particle St over the probe's (and whether within
    ``SAME_BOX_TOLERANCE``), C_d, the lift's amplitude, the
    closed wake L_r / D of the time-mean flow, the Re it ran at, its resolution and the St of
    the next coarser resolution (its change the resolution error), the onset of shedding
    bracketed where the profile asks (the largest steady and the smallest shedding Re of the
    bisection); ``same_box_note`` why none."""
    if not answer:
        return {"same_box_note": "not computed"}
    if answer["status"] != "complete":
        return {"same_box_note": "none: " + answer["reason"]}
    best = answer["answer"]
    coarser = answer["runs"][-2]["probe_strouhal"] if len(answer["runs"]) > 1 else None
    reference = best["probe_strouhal"]
    ratio = strouhal / reference if strouhal is not None and reference else None
    onset = answer.get("onset") or {}
    steady, shedding = onset.get("bracket") or (None, None)
    return {"same_box_strouhal": reference, "same_box_lift_strouhal": best["strouhal"],
            "strouhal_over_same_box": ratio,
            "strouhal_matches_same_box": None if ratio is None or ratio != ratio
            else bool(abs(ratio - 1) <= SAME_BOX_TOLERANCE),
            "same_box_drag_coefficient": best["drag_coefficient"],
            "same_box_lift_amplitude": best["lift_amplitude"],
            "same_box_wake_length_d": best["wake_length_d"],
            "same_box_reynolds": answer["reynolds"],
            "same_box_cells_per_diameter": best["cells_per_diameter"],
            "same_box_strouhal_coarser": coarser,
            "same_box_onset_steady_reynolds": steady,
            "same_box_onset_shedding_reynolds": shedding,
            "same_box_note": "lattice Boltzmann (lbmpy D2Q9 TRT) of the same box at the "
                             "particle runs' mean Re"
            + (f"; it starts to shed between Re {steady:.3g} and {shedding:.3g}" if steady
               else f"; onset: {onset['reason']}" if onset.get("reason") else "")}


def fidelity_row(experiment, variant, record, verdict, same_box=None):
    """One verdict beside its classical value and, for a street, the Navier-Stokes answer of
    its own box ``same_box`` (see the module docstring); Re, Ma and flow times in the
    phenomenon's own numbers (:func:`own_regime`)."""
    regime = own_regime(record, verdict["phenomenon"]) or {}
    outside = regime.get("outside")
    details = verdict["details"]
    row = {"experiment": experiment, "variant": variant, "phenomenon": verdict["phenomenon"],
           "passed": verdict["passed"],
           "regime": "" if outside is None else "inside" if not outside else
           "outside: " + "; ".join(outside),
           "reynolds": regime.get("reynolds"), "mach": regime.get("mach"),
           "flow_times": regime.get("flow_times"),
           "medium_state": (record.get("medium") or {}).get("state", "unknown"),
           "yield_stress_n_m": regime.get("yield_stress_n_m"), "quantity": "", "measured": None,
           "stderr": None, "classical": None, "classical_source": "", "blockage": None,
           "wake_length_d": None, "wake_length_classical_d": None, "drag_coefficient": None,
           "drag_coefficient_classical": None, "slip_length_d": None, "slip_fraction": None,
           "diameter_m": None, "seen_diameter_m": None, "fluid_inside_body": None,
           "flow_through_body_u": None,
           **{column: None for column in SAME_BOX_COLUMNS}, "same_box_note": ""}
    re = regime.get("reynolds", float("nan"))
    if verdict["phenomenon"] == "von_karman":
        found = bool(details.get("check_frequency"))    # no St where the judge found none
        row.update(quantity="Strouhal number f D / U (wake probe)",
                   measured=details.get("probe_strouhal") if found else None,
                   stderr=details.get("probe_strouhal_stderr") if found else None,
                   classical=float(strouhal_williamson(re)),
                   classical_source="Williamson (1988)" + (
                       f"; Roshko (1954) {float(strouhal_roshko(re)):.3g}"
                       if math.isfinite(float(strouhal_roshko(re))) else ""),
                   blockage=details.get("blockage"),
                   wake_length_d=details.get("recirculation_length_D"),
                   wake_length_classical_d=float(wake_length_dennis_chang(re)),
                   drag_coefficient=next((v["details"].get("drag_coefficient")
                                          for v in record["verdicts"]
                                          if v["phenomenon"] == "two_way_force"), None),
                   drag_coefficient_classical=float(drag_dennis_chang(re)),
                   slip_length_d=(regime["slip_length_m"] / regime["length_m"]
                                  if regime.get("slip_length_m") is not None
                                  and regime.get("length_m") else regime.get("slip_length_l")),
                   slip_fraction=regime.get("slip_fraction"),
                   diameter_m=details.get("diameter_m"),
                   seen_diameter_m=details.get("seen_diameter_m"),
                   fluid_inside_body=details.get("fluid_inside_body"),
                   flow_through_body_u=details.get("flow_through_body_U"))
        row.update(same_box_row(same_box, row["measured"]))
    elif verdict["phenomenon"] == "kelvin_helmholtz":
        row.update(quantity="growth rate of the dominant mode (1/s)",
                   measured=details.get("growth_rate_s-1"),
                   stderr=details.get("growth_rate_stderr_s-1"),
                   classical=details.get("growth_rate_theory_s-1"),
                   classical_source="inviscid tanh layer 0.190 ΔU/δω (Michalke 1964); Re_δ "
                                    f"{details.get('reynolds_delta') or float('nan'):.3g}, M_c "
                                    f"{details.get('convective_mach') or float('nan'):.2g}")
    else:
        radius, nu = details.get("track_radius_m"), regime.get("nu_m2_s")
        row.update(quantity="tracked core's life (s)", measured=details.get("track_duration_s"),
                   classical=radius ** 2 / nu if radius and nu else None,
                   classical_source="viscous time r² / ν of the core")
    return row


def fidelity_table(config, runs, results):
    """The rows of every case's claimed or regime-bounded streets, roll-ups and curls (a
    simplification's claims are its variant's)."""
    rows = []
    for (experiment, case), run in runs.items():
        record = load(results, experiment, case, run["seeds"][:1])[0]
        if record["status"] != "complete":
            continue
        claims = config["experiments"][experiment]["variants"][run["variant"]].get("claims", {})
        wanted = (set(claims) | set((run["regime"] or {}).get("phenomena", []))) \
            & set(FIDELITY_PHENOMENA)
        answer = results / "navier_stokes" / experiment / f"{case}.json"
        same_box = json.loads(answer.read_text()) if answer.exists() else None
        rows += [fidelity_row(experiment, case, record, verdict, same_box)
                 for verdict in record["verdicts"] if verdict["phenomenon"] in wanted]
    return pd.DataFrame(rows, columns=["experiment", "variant", "phenomenon", "passed", "regime",
                                       "reynolds", "mach", "flow_times", "medium_state",
                                       "yield_stress_n_m", "quantity", "measured", "stderr",
                                       "classical", "classical_source", "blockage",
                                       "wake_length_d", "wake_length_classical_d",
                                       "drag_coefficient", "drag_coefficient_classical",
                                       "slip_length_d", "slip_fraction", "diameter_m",
                                       "seen_diameter_m", "fluid_inside_body",
                                       "flow_through_body_u", *SAME_BOX_COLUMNS,
                                       "same_box_note"])


def with_same_box(value, same_box):
    """A particle value and the same box's in parentheses, 3 significant figures."""
    if same_box is None or same_box != same_box:
        return significant(value)
    return f"{significant(value)} ({significant(same_box)})"


def readable_fidelity(fidelity):
    """The fidelity table as Markdown people read: the streets with their St beside
    Williamson's and the same box's, C_d, the closed wake and the bleed through the body; then
    the roll-ups and curls beside their classical values; 3 significant figures, the regime's
    reasons and the sources in numbered notes (every column in fidelity.csv)."""
    notes = []

    def note(row):
        text = f"{row.experiment} {row.variant}, {row.phenomenon}: {told(row.quantity)}"
        text += f"; classical: {row.classical_source}" if told(row.classical_source) else ""
        text += f"; same box: {row.same_box_note}" if told(row.same_box_note) else ""
        text += f". {row.regime}" if told(row.regime).startswith("outside") else ""
        notes.append(f"{len(notes) + 1}. {text.replace('|', '/')}")
        return len(notes)

    def judged(row):
        regime = told(row.regime)
        return "outside" if regime.startswith("outside") else regime or "–"

    def criterion(row):
        return {True: "passed", False: "failed"}.get(row.passed, "–")

    streets = fidelity[fidelity.phenomenon == "von_karman"]
    others = fidelity[fidelity.phenomenon != "von_karman"]
    lines = ["## Streets\n", "St = f D / U on the wake probe (the first seed), beside "
             "Williamson's unconfined curve at the same Re and the Navier-Stokes answer of the "
             "same box (in parentheses: C_d and the closed wake L_r too); the fluid masses "
             "inside the body and their speed through it show a porous body's bleed.\n",
             "| experiment | variant | criterion | regime | Re | Ma | St | Williamson | same box "
             "| St / same box | C_d (same box) | L_r / D (same box) | inside body | through (U) "
             "| note |", "|" + "---|" * 15]
    for row in streets.itertuples():
        lines.append(f"| {row.experiment} | {row.variant} | {criterion(row)} | {judged(row)} | "
                     f"{significant(row.reynolds)} | {significant(row.mach)} | "
                     f"{significant(row.measured)} | {significant(row.classical)} | "
                     f"{significant(row.same_box_strouhal)} | "
                     f"{significant(row.strouhal_over_same_box)} | "
                     f"{with_same_box(row.drag_coefficient, row.same_box_drag_coefficient)} | "
                     f"{with_same_box(row.wake_length_d, row.same_box_wake_length_d)} | "
                     f"{significant(row.fluid_inside_body)} | "
                     f"{significant(row.flow_through_body_u, 2)} | {note(row)} |")
    lines += ["", "## Roll-ups and curls\n",
              "| experiment | variant | phenomenon | criterion | regime | Re | Ma | measured "
              "| classical | note |", "|" + "---|" * 10]
    for row in others.itertuples():
        lines.append(f"| {row.experiment} | {row.variant} | {row.phenomenon} | {criterion(row)} | "
                     f"{judged(row)} | {significant(row.reynolds)} | {significant(row.mach)} | "
                     f"{significant(row.measured)} | {significant(row.classical)} | "
                     f"{note(row)} |")
    return "\n".join(lines) + "\n\nWhat each row measured:\n\n" + "\n".join(notes) + "\n"


def regime_map_table(runs, results):
    """One row per case and phenomenon its regime bounds: the fluid's model (the kinds of its
    interactions, "+ temperature" where they agitate it), its temperature kT (J), Re, Ma, the
    state of its medium, the case's target (the least Re and the largest Ma), shown, judged."""
    rows = []
    for (experiment, case), run in runs.items():
        bounded = [p for p in (run["regime"] or {}).get("phenomena", [])
                   if p in FIDELITY_PHENOMENA]
        records = load(results, experiment, case, run["seeds"]) if bounded else []
        if not records or records[0]["status"] != "complete" or not records[0].get("regime"):
            continue
        scene = load_scene(run["scene"], run["overrides"])
        group = run["regime"]["group"]
        temperature = max([entry.get("temperature", 0.0)
                           for entry in fluid_interactions(scene, group).values()] + [0.0])
        model = fluid_model(scene, group) + (" + temperature" if temperature > 0 else "")
        medium = records[0].get("medium") or {}
        for phenomenon in bounded:
            regime = own_regime(records[0], phenomenon)
            floor = regime.get("reynolds_lower_bound", float("nan"))
            bound = not regime["reynolds"] == regime["reynolds"] and floor == floor  # only Re ≳
            target = BOUNDS[phenomenon]
            _, passed, count = outcome(records, phenomenon)
            rows.append({"experiment": experiment, "case": case, "model": model,
                         "phenomenon": phenomenon, "temperature_j": temperature,
                         "reynolds": floor if bound else regime["reynolds"],
                         "reynolds_is_lower_bound": bound, "mach": regime["mach"],
                         "medium_state": medium.get("state", "unknown"),
                         "target_reynolds_min": (target.get("reynolds") or [None])[0],
                         "target_mach_max": target.get("mach"),
                         "shown": bool(passed), "seeds_shown": count,
                         "inside_regime": not regime["outside"]})
    return pd.DataFrame(rows, columns=REGIME_MAP_COLUMNS)


REGIME_MAP_COLUMNS = ["experiment", "case", "model", "phenomenon", "temperature_j", "reynolds",
                      "reynolds_is_lower_bound", "mach", "medium_state", "target_reynolds_min",
                      "target_mach_max", "shown", "seeds_shown", "inside_regime"]


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--config", type=pathlib.Path, default=pathlib.Path("config/config.yaml"),
                        help="the workflow's configuration (YAML, or the JSON Snakemake holds)")
    parser.add_argument("--config-profile", default=None, help="profile (default: the config's)")
    parser.add_argument("--results", type=pathlib.Path, default=pathlib.Path("results"))
    args = parser.parse_args(argv)
    config = yaml.safe_load(args.config.read_text())          # JSON is YAML too
    if args.config_profile:
        config["profile"] = args.config_profile
    runs = plan(config)
    models = models_table(config, runs, args.results)
    search = search_table(config, runs, args.results)
    out = args.results
    write_text(models.to_csv(index=False), out / "minimal_models.csv")
    disagree = models[models.agrees == False]                                  # noqa: E712
    outside_regime = int(models.judged.str.startswith("outside").sum())
    grid, grid_notes = (ingredient_grid(search, config.get("paper_ingredients", {}))
                        if len(search) else (None, []))
    answer = (readable_grid(grid, grid_notes) if grid is not None else
              "No variant of this profile is searched.\n")
    write_text((grid if grid is not None else pd.DataFrame(columns=["phenomenon", "shown by"]))
               .to_csv(index=False), out / "ingredients.csv")
    write_text(f"# Minimal models ({config['profile']} profile)\n\n"
               f"## Which ingredients each phenomenon needs\n\n{GRID_LEGEND}\n\n{answer}\n"
               f"## Every variant against the paper's claims\n\n{readable_models(models)}\n"
               f"{len(disagree)} of {len(models)} rows disagree with the paper; "
               f"{int(models.agrees.isna().sum())} are not judged (no claim, the run failed, a "
               f"verdict in some seeds only, or outside the phenomenon's regime: "
               f"{outside_regime}).\n", out / "minimal_models.md")
    table = conventions.table(
        models, "minimal-model table: measured phenomena against the claims of Habibi, "
        "Luciani & Vapillon (1996)", "mifluid minimal-model workflow",
        descriptions={name: text for name, (text, _) in MODELS_VARIABLES.items()},
        units={name: unit for name, (_, unit) in MODELS_VARIABLES.items() if unit})
    table.attrs["profile"] = config["profile"]
    write_netcdf(table, out / "minimal_models.nc")
    write_text(search.to_csv(index=False), out / "minimal_search.csv")
    write_text(f"# Minimal-model search ({config['profile']} profile)\n\n"
               + (f"{search_summary(search)}\n{readable_search(search)}" if len(search) else
                  "No variant of this profile is searched.\n")
               + "\nEvery column, unrounded: minimal_search.csv.\n", out / "minimal_search.md")
    fidelity = fidelity_table(config, runs, args.results)
    write_text(fidelity.to_csv(index=False), out / "fidelity.csv")
    write_text(f"# The measured phenomena beside classical fluid dynamics ({config['profile']} "
               f"profile)\n\nEvery column, unrounded: fidelity.csv.\n\n"
               f"{readable_fidelity(fidelity)}", out / "fidelity.md")
    write_text(regime_map_table(runs, args.results).to_csv(index=False), out / "regime_map.csv")
    print(models.to_string())
    return 0


def rule_arguments(snakemake):
    """The command line of the ``tables`` job: the config Snakemake holds (with every
    ``--config`` of its command line), written to the rule's ``config`` log."""
    held = pathlib.Path(snakemake.log.config)
    held.write_text(json.dumps(snakemake.config, indent=1))
    return ["--config", held, "--results", snakemake.params.results]


if __name__ == "__main__":      # by hand, or by Snakemake's script: directive
    sys.exit(workflow.run(main, rule_arguments))

"""A street's numbers against the resolution of its fluid, and their limit.

Each case is one wake at one resolution (particles across D, from its regime); over its seeds:

- St, the wake probe's f D / U (the judge's definition), and the lift's;
- C_d, and the lift's amplitude C_l = √2 × its rms / (½ ρ U² D) = √2 × lift_rms × C_d / drag
  (a sinusoid's amplitude from its rms);
- the closed wake L_r (D); the fluid's Re and Ma (its regime);

each as the mean, the seeds' standard deviation and that deviation over the mean (the spread),
beside its same box's Navier-Stokes St and C_d (analysis/same_box.py).

The limit in resolution: S(h) = S∞ + C h^p with h = 1 / resolution, through the finest three
cases (Richardson's extrapolation with the order p found, not assumed), where their two
differences have one sign (a monotone sequence) and p lies in [0.5, 4]; otherwise none, and why.
St and C_d have a limit only where the cases' Re agree within ``SAME_REYNOLDS`` (else the
sequence mixes resolution and Re); St over its same box's, each at its own Re, has one anyway.

The onset of shedding (:func:`onset_bracket`): over one wake at several Re, the largest Re with
no street and the smallest with a street in every seed.

Which ingredient moves St (:func:`change`): two cases that differ in one thing (the body, the
step, Mach, the resolution), each St over its own same box at its own Re, and the difference of
those ratios with its error from the seeds.
"""

import json
import math

import numpy as np

from mifluid.study.regime import SAME_REYNOLDS, phenomenon_scale

QUANTITIES = ("strouhal", "lift_strouhal", "drag_coefficient", "lift_amplitude",
              "wake_length_d")
ORDERS = (0.5, 4.0)           # the orders p a resolution sequence may show
SHEDDING = ("strouhal", "lift_strouhal")   # a frequency: read only on the seeds that shed
# The goals a wake is judged by against its same box (issue 41): St within 5 % with the seeds'
# spread at most 3 %; a steady wake's closed length L_r and C_d within 10 %; the onset Re
# within 10 %.
GOALS = {"strouhal": 0.05, "strouhal_spread": 0.03, "steady": 0.10, "onset": 0.10}
UNMEASURED = ("Re not measured: ν at U / D lies outside the rates of the flow curve whose "
              "stress is resolved (more than twice its error), so it is the fit's extrapolation "
              "(mifluid.study.regime.resolved_rates), and so is the Re of its same box.")
LIMITS = {"strouhal": True, "drag_coefficient": True, "strouhal_over_same_box": False}
# (quantity: whether its limit needs one Re)


def street_numbers(record):
    """The numbers of one seed's criteria record: {quantity: value (NaN where not found)}, the
    seed's resolution, Re (and its error from the flow curve's fit), Ma, each the wake's own
    (at the U and D its verdict measured, as its same box has them: the regime's
    ``by_phenomenon``, else the target's), and wall slip b / D,
    whether its Re is measured (ν at U / D
    within the flow curve's resolved rates; a record without a flow curve counts as measured),
    whether it was judged a street, whether the lift check alone failed it (``lift_only``) and
    the lift amplitude that check can see in the body's own lift, as a coefficient
    (``lift_detection_coefficient``: the judge's amplitude in N × C_d / drag)."""
    verdicts = {v["phenomenon"]: v for v in record["verdicts"]}
    wake = verdicts.get("von_karman", {}).get("details", {})
    force = verdicts.get("two_way_force", {}).get("details", {})
    drag, cd = force.get("drag_N"), force.get("drag_coefficient")

    def coefficient(newtons):          # a force over ½ ρ U² D = drag / C_d
        return newtons * cd / drag if drag and cd is not None and newtons is not None else math.nan
    rms = force.get("lift_rms_N")
    amplitude = coefficient(None if rms is None else math.sqrt(2) * rms)
    detection = coefficient(wake.get("lift_detection_amplitude_N"))
    checks = {key: value for key, value in wake.items() if key.startswith("check_")}
    regime = record.get("regime") or {}
    own = (regime.get("by_phenomenon") or {}).get("von_karman") or regime

    def number(value):
        return math.nan if value is None else float(value)

    return {"strouhal": number(wake.get("probe_strouhal")),
            "lift_strouhal": number(wake.get("lift_strouhal")),
            "drag_coefficient": number(cd), "lift_amplitude": amplitude,
            "wake_length_d": number(wake.get("recirculation_length_D")),
            "resolution": number(own.get("resolution")),
            "reynolds": number(own.get("reynolds")),
            "reynolds_stderr": number(regime.get("reynolds_stderr"))
            * phenomenon_scale(regime, "von_karman"),
            "mach": number(own.get("mach")),
            "slip_length_d": number(regime.get("slip_length_l")),
            "reynolds_resolved": regime.get("nu_flow_resolved") is not False,
            "street": bool(verdicts.get("von_karman", {}).get("passed")),
            "lift_only": checks.get("check_lift") is False and sum(
                not value for value in checks.values()) == 1,
            "lift_detection_coefficient": detection}


def over_seeds(values):
    """(mean, standard deviation, deviation over |mean|) of the finite ``values``; NaN where
    none (and a deviation NaN for one)."""
    values = np.asarray([v for v in values if np.isfinite(v)], float)
    if len(values) == 0:
        return math.nan, math.nan, math.nan
    mean = float(np.mean(values))
    deviation = float(np.std(values, ddof=1)) if len(values) > 1 else math.nan
    return mean, deviation, deviation / abs(mean) if mean else math.nan


def case_row(case, records, same_box=None):
    """One row of the table: the case, its seeds and streets, resolution, Re, Ma, slip, and each
    quantity's mean, deviation and spread over the seeds (a shedding frequency's over the seeds
    judged a street only); the same box's St and C_d."""
    seeds = [street_numbers(record) for record in records]
    row = {"case": case, "seeds": len(seeds), "streets": sum(s["street"] for s in seeds),
           "reynolds_resolved": all(s["reynolds_resolved"] for s in seeds)}
    for key in ("resolution", "reynolds", "reynolds_stderr", "mach", "slip_length_d",
                "lift_detection_coefficient"):
        row[key] = over_seeds([s[key] for s in seeds])[0]
    for quantity in QUANTITIES:
        judged = [s for s in seeds if s["street"] or quantity not in SHEDDING]
        mean, deviation, spread = over_seeds([s[quantity] for s in judged])
        row.update({quantity: mean, f"{quantity}_deviation": deviation,
                    f"{quantity}_spread": spread})
    return beside_box(row, seeds, same_box)


def beside_box(row, seeds, same_box):
    """A copy of :func:`case_row`'s ``row`` of the ``seeds`` (:func:`street_numbers`) beside
    ``same_box`` (a same box's record, or None): the box's St, C_d, C_l amplitude, L_r / D and
    onset bracket, the row's St over the box's, and ``lift_hidden``: where the box sheds, the
    seeds that fail on the lift alone where the box's C_l lies below what the check can see in
    that seed's lift (its verdict then says nothing of the street)."""
    answer = (same_box or {}).get("answer") or {}
    bracket = ((same_box or {}).get("onset") or {}).get("bracket") or (math.nan, math.nan)
    sheds = math.isfinite(answer.get("probe_strouhal", math.nan))
    lift = answer.get("lift_amplitude", math.nan) if sheds else math.nan
    row = {**row, "same_box_strouhal": answer.get("probe_strouhal", math.nan),
           "same_box_drag_coefficient": answer.get("drag_coefficient", math.nan),
           "same_box_lift_amplitude": lift,
           "same_box_wake_length_d": answer.get("wake_length_d", math.nan),
           "lift_hidden": sum(s["lift_only"] and lift < s["lift_detection_coefficient"]
                              for s in seeds)}
    row["strouhal_over_same_box"] = row["strouhal"] / row["same_box_strouhal"]
    row["same_box_onset_low"], row["same_box_onset_high"] = bracket
    return row


def extrapolated(resolutions, values):
    """(S∞, p, reason) of S(h) = S∞ + C h^p, h = 1 / resolution, through the finest three of
    ``values`` (module docstring); (NaN, NaN, why) where the sequence does not allow it."""
    pairs = sorted((r, v) for r, v in zip(resolutions, values) if np.isfinite(r) and np.isfinite(v))
    if len(pairs) < 3:
        return math.nan, math.nan, (f"{len(pairs)} resolution{'' if len(pairs) == 1 else 's'}"
                                    " with a value; three are needed")
    (r1, s1), (r2, s2), (r3, s3) = pairs[-3:]
    h1, h2, h3 = 1 / r1, 1 / r2, 1 / r3
    coarse, fine = s1 - s2, s2 - s3
    if coarse == 0 or fine == 0 or (coarse > 0) != (fine > 0):
        return math.nan, math.nan, "not monotone in the resolution"

    def mismatch(p):        # the differences' ratio at order p against the measured one
        return (h1 ** p - h2 ** p) / (h2 ** p - h3 ** p) - coarse / fine

    low, high = ORDERS
    if mismatch(low) * mismatch(high) > 0:
        return math.nan, math.nan, (f"the differences' ratio {coarse / fine:.3g} needs an "
                                    f"order outside {low:g}-{high:g}")
    for _ in range(60):
        middle = 0.5 * (low + high)
        low, high = (middle, high) if mismatch(low) * mismatch(middle) > 0 else (low, middle)
    order = 0.5 * (low + high)
    slope = fine / (h2 ** order - h3 ** order)
    return s3 - slope * h3 ** order, order, ""


def limits(rows):
    """{quantity: (S∞, p, reason)} of :data:`LIMITS` over ``rows`` (:func:`case_row`)."""
    reynolds = [row["reynolds"] for row in rows if np.isfinite(row["reynolds"])]
    spread = (max(reynolds) / min(reynolds) - 1) if reynolds else math.nan
    out = {}
    for quantity, one_flow in LIMITS.items():
        if one_flow and not spread <= SAME_REYNOLDS:
            out[quantity] = (math.nan, math.nan, f"Re differs between the resolutions "
                             f"({min(reynolds):.3g}-{max(reynolds):.3g})" if reynolds
                             else "no Re measured")
        else:
            out[quantity] = extrapolated([row["resolution"] for row in rows],
                                         [row[quantity] for row in rows])
    return out


def onset_bracket(rows):
    """(the largest Re, the smallest Re, reason) bracketing the onset of shedding over ``rows``
    (:func:`case_row`, one wake at several Re): below, the largest Re of a case with no seed
    judged a street, under every case that has one; above, the smallest Re of a case whose
    seeds are all streets, over every case with none. A case with streets in some seeds only
    is the onset's own neighbourhood and bounds neither end (the reason names it), and so is
    a case without a street where the lift check alone failed seeds that could not have seen
    the box's lift (``lift_hidden``, :func:`beside_box`); NaN for an end no case gives."""
    def blind(row):
        return row["streets"] == 0 and row["lift_hidden"] > 0

    cases = sorted((row for row in rows if np.isfinite(row["reynolds"])),
                   key=lambda row: row["reynolds"])
    hidden = [row for row in cases if blind(row)]
    steady = [row["reynolds"] for row in cases if row["streets"] == 0 and not blind(row)]
    shedding = [row["reynolds"] for row in cases if row["streets"] == row["seeds"] > 0]
    mixed = [row for row in cases if 0 < row["streets"] < row["seeds"]]
    if steady and shedding and max(steady) > min(shedding):
        return math.nan, math.nan, (f"not monotone in Re: no street at Re {max(steady):.3g}, "
                                    f"a street at {min(shedding):.3g}")
    low = max(steady) if steady else math.nan
    high = min(shedding) if shedding else math.nan
    reason = "; ".join([f"{row['case']} (Re {row['reynolds']:.3g}) a street in "
                        f"{row['streets']} of {row['seeds']} seeds" for row in mixed]
                       + [f"{row['case']} (Re {row['reynolds']:.3g}) no street, the lift check "
                          f"blind to the box's lift in {row['lift_hidden']} of {row['seeds']} "
                          "seeds" for row in hidden])
    return low, high, reason


def against_same_box(row):
    """``row`` (:func:`case_row`) against its same box by :data:`GOALS`: {"kind": "shedding"
    where the box sheds (a finite St), "steady" where it does not, "" without a box; the
    ratios of St, C_d and L_r to the box's; "meets": True, False, or None where it cannot be
    told (no box, or Re not measured); "why" in words}. A shedding box needs a street in every
    seed, St within 5 % and a spread ≤ 3 %; a steady one no street, L_r and C_d within 10 %."""
    out = {"strouhal_ratio": row["strouhal_over_same_box"],
           "drag_ratio": row["drag_coefficient"] / row["same_box_drag_coefficient"],
           "wake_length_ratio": row["wake_length_d"] / row["same_box_wake_length_d"]}
    if not np.isfinite(row["same_box_drag_coefficient"]):
        return {**out, "kind": "", "meets": None, "why": "no same box"}
    if not row["reynolds_resolved"]:
        return {**out, "kind": "", "meets": None, "why": "Re not measured (ν at U / D "
                "outside the flow curve's resolved rates): its box is at an extrapolated Re"}
    if np.isfinite(row["same_box_strouhal"]):
        out["kind"] = "shedding"
        if row["streets"] + row["lift_hidden"] == row["seeds"] > row["streets"]:
            return {**out, "meets": None, "why": f"the lift check alone fails "
                    f"{row['lift_hidden']} of {row['seeds']} seeds, blind to the box's C_l "
                    f"{row['same_box_lift_amplitude']:.2g}: it sees "
                    f"{row['lift_detection_coefficient']:.2g} or more in the body's lift noise"
                    + (f"; a street in the other {row['streets']}" if row["streets"] else "")}
        if row["streets"] < row["seeds"]:
            return {**out, "meets": False, "why": f"a street in {row['streets']} of "
                    f"{row['seeds']} seeds where the box sheds"}
        error, spread = abs(out["strouhal_ratio"] - 1), row["strouhal_spread"]
        misses = ([f"St {error:.1%} from the box's"] if not error <= GOALS["strouhal"] else []) \
            + ([f"the seeds' spread {spread:.1%}" if np.isfinite(spread) else
                "no seeds' spread (one street)"] if not spread <= GOALS["strouhal_spread"]
               else [])
        return {**out, "meets": not misses,
                "why": "; ".join(misses) or f"St {error:.1%} from the box's, spread {spread:.1%}"}
    out["kind"] = "steady"
    if row["streets"]:
        return {**out, "meets": False, "why": f"a street in {row['streets']} of {row['seeds']}"
                " seeds where the box is steady"}
    errors = {"L_r": abs(out["wake_length_ratio"] - 1), "C_d": abs(out["drag_ratio"] - 1)}
    misses = [f"{name} {error:.1%} from the box's" for name, error in errors.items()
              if not error <= GOALS["steady"]]
    return {**out, "meets": not misses, "why": "; ".join(misses) or ", ".join(
        f"{name} {error:.1%} from the box's" for name, error in errors.items())}


def onset_against_box(particles, box):
    """(meets, why) of the particles' onset bracket (low, high) against the box's (low, high)
    by :data:`GOALS`: True where the whole bracket lies within 10 % of the box's onset (the
    middle of its bracket), False where none of it does, None where it straddles the goal (a
    bracket too wide to tell) or an end is missing."""
    low, high = particles
    centre = 0.5 * (box[0] + box[1])
    if not np.isfinite(centre):
        return None, "the box's onset is not bracketed"
    allowed = (centre * (1 - GOALS["onset"]), centre * (1 + GOALS["onset"]))
    if high < allowed[0] or low > allowed[1]:          # False where an end is NaN
        return False, f"Re {low:.3g}-{high:.3g} beyond 10 % of the box's {centre:.3g}"
    if not (np.isfinite(low) and np.isfinite(high)):
        return None, "no case on " + ("either side" if not (np.isfinite(low) or
                                                            np.isfinite(high))
                                      else "the steady side" if not np.isfinite(low)
                                      else "the shedding side") + " of the onset"
    if allowed[0] <= low and high <= allowed[1]:
        return True, f"Re {low:.3g}-{high:.3g} within 10 % of the box's {centre:.3g}"
    return None, (f"the bracket Re {low:.3g}-{high:.3g} is wider than 10 % about the box's "
                  f"{centre:.3g}: cases nearer the onset are needed")


def case_records(results, experiment, case, seeds):
    """The criteria records ``criteria/EXPERIMENT/CASE/seedN.json`` of one case's ``seeds``."""
    return [json.loads((results / "criteria" / experiment / case / f"seed{seed}.json")
                       .read_text()) for seed in seeds]


def same_box_record(results, experiment, name):
    """The same box ``navier_stokes/EXPERIMENT/NAME.json`` of a results folder (analysis/
    same_box.py), or None where there is none."""
    box = results / "navier_stokes" / experiment / f"{name}.json"
    return json.loads(box.read_text()) if box.is_file() else None


def read_case(results, experiment, case, seeds):
    """(row, per-seed numbers) of one case from a results folder: its criteria records
    ``criteria/EXPERIMENT/CASE/seedN.json`` and its same box ``navier_stokes/EXPERIMENT/CASE.json``
    where there is one (:func:`case_row`, :func:`street_numbers`)."""
    records = case_records(results, experiment, case, seeds)
    row = case_row(case, records, same_box_record(results, experiment, case))
    return row, [street_numbers(record) for record in records]


def ratio_error(row):
    """The standard error of ``row``'s St over its same box's: the deviation over its n streets
    / √n over the box's St (the box's own error, a fit's, is far smaller); NaN for one."""
    return (row["strouhal_deviation"] / math.sqrt(row["streets"]) / row["same_box_strouhal"]
            if row["streets"] else math.nan)


def change(row, against):
    """(Δ, its error) of St over the same box between two cases that differ in one thing:
    ``row``'s ratio minus ``against``'s, and the root sum of squares of their standard errors
    (:func:`ratio_error`)."""
    return (row["strouhal_over_same_box"] - against["strouhal_over_same_box"],
            math.hypot(ratio_error(row), ratio_error(against)))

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

Which ingredient moves St (:func:`change`): two cases that differ in one thing (the body, the
step, Mach, the resolution), each St over its own same box at its own Re, and the difference of
those ratios with its error from the seeds.
"""

import json
import math

import numpy as np

QUANTITIES = ("strouhal", "lift_strouhal", "drag_coefficient", "lift_amplitude",
              "wake_length_d")
ORDERS = (0.5, 4.0)           # the orders p a resolution sequence may show
SAME_REYNOLDS = 0.05          # relative spread of Re within which cases are one flow
SHEDDING = ("strouhal", "lift_strouhal")   # a frequency: read only on the seeds that shed
LIMITS = {"strouhal": True, "drag_coefficient": True, "strouhal_over_same_box": False}
# (quantity: whether its limit needs one Re)


def street_numbers(record):
    """The numbers of one seed's criteria record: {quantity: value (NaN where not found)}, the
    seed's resolution, Re, Ma and wall slip b / D, and whether it was judged a street."""
    verdicts = {v["phenomenon"]: v for v in record["verdicts"]}
    wake = verdicts.get("von_karman", {}).get("details", {})
    force = verdicts.get("two_way_force", {}).get("details", {})
    drag, cd = force.get("drag_N"), force.get("drag_coefficient")
    amplitude = (math.sqrt(2) * force["lift_rms_N"] * cd / drag
                 if drag and cd is not None and force.get("lift_rms_N") is not None else math.nan)
    regime = record.get("regime") or {}

    def number(value):
        return math.nan if value is None else float(value)

    return {"strouhal": number(wake.get("probe_strouhal")),
            "lift_strouhal": number(wake.get("lift_strouhal")),
            "drag_coefficient": number(cd), "lift_amplitude": amplitude,
            "wake_length_d": number(wake.get("recirculation_length_D")),
            "resolution": number(regime.get("resolution")),
            "reynolds": number(regime.get("reynolds")), "mach": number(regime.get("mach")),
            "slip_length_d": number(regime.get("slip_length_l")),
            "street": bool(verdicts.get("von_karman", {}).get("passed"))}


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
    row = {"case": case, "seeds": len(seeds), "streets": sum(s["street"] for s in seeds)}
    for key in ("resolution", "reynolds", "mach", "slip_length_d"):
        row[key] = over_seeds([s[key] for s in seeds])[0]
    for quantity in QUANTITIES:
        judged = [s for s in seeds if s["street"] or quantity not in SHEDDING]
        mean, deviation, spread = over_seeds([s[quantity] for s in judged])
        row.update({quantity: mean, f"{quantity}_deviation": deviation,
                    f"{quantity}_spread": spread})
    answer = (same_box or {}).get("answer") or {}
    row["same_box_strouhal"] = answer.get("probe_strouhal", math.nan)
    row["same_box_drag_coefficient"] = answer.get("drag_coefficient", math.nan)
    row["strouhal_over_same_box"] = row["strouhal"] / row["same_box_strouhal"]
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


def read_case(results, experiment, case, seeds):
    """(row, per-seed numbers) of one case from a results folder: its criteria records
    ``criteria/EXPERIMENT/CASE/seedN.json`` and its same box ``navier_stokes/EXPERIMENT/CASE.json``
    where there is one (:func:`case_row`, :func:`street_numbers`)."""
    records = [json.loads((results / "criteria" / experiment / case / f"seed{seed}.json")
                          .read_text()) for seed in seeds]
    box = results / "navier_stokes" / experiment / f"{case}.json"
    row = case_row(case, records, json.loads(box.read_text()) if box.is_file() else None)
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

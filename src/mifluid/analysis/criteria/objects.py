"""Objects in the flow: their paths, and the feedback of the fluid on them."""

import numpy as np

from ...errors import AnalysisError
from ...io import trajectory
from ..thresholds import FEEDBACK_SHARE
from .verdict import Verdict


def feedback(ds, reference, group):
    """Feedback: the object ``group`` moves differently in this fluid than in ``reference``
    (the same scene in another fluid, e.g. without the object-fluid contact).

    Value: the largest distance between the group's centre of mass in the two
    runs (m), at the output times where it exists in both; passes when it reaches
    ``FEEDBACK_SHARE`` of the object's size (its largest extent at t = 0, or
    the distance it travels in the reference if it is a single mass).
    """
    here, there = centre_track(ds, group), centre_track(reference, group)
    times = np.intersect1d(np.round(ds["time"].values, 9), np.round(reference["time"].values, 9))
    if len(times) < 2:
        raise AnalysisError("the run and its reference share fewer than two output times")
    pick = lambda d, track: track[np.searchsorted(np.round(d["time"].values, 9), times)]
    a, b = pick(ds, here), pick(reference, there)
    both = np.all(np.isfinite(a) & np.isfinite(b), axis=1)      # the object exists in both runs
    if both.sum() < 2:
        raise AnalysisError(f"{group} exists in both runs at fewer than two output times")
    times, a, b = times[both], a[both], b[both]
    gap = np.linalg.norm(a - b, axis=1)
    chosen = trajectory.group_mask(ds, [group])
    start = np.stack([ds[axis].values[chosen, 0] for axis in "xy"], axis=1)
    size = float(np.max(np.ptp(start, axis=0)))
    if size == 0:
        size = float(np.max(np.linalg.norm(b - b[0], axis=1)))
    worst = int(np.argmax(gap))
    passed = bool(gap[worst] >= FEEDBACK_SHARE * size)
    reason = (f"{group}'s path {'departs' if passed else 'stays within'} {gap[worst]:.3g} m "
              f"(at t = {times[worst]:.3g} s) from its path in the reference fluid "
              f"({'at least' if passed else 'less than'} {FEEDBACK_SHARE:g} × its size {size:.3g} m)")
    details = {"size_m": size, "time_of_largest_gap_s": float(times[worst]),
               "final_gap_m": float(gap[-1]),
               "centre_final_m": a[-1].tolist(), "reference_centre_final_m": b[-1].tolist()}
    return Verdict("feedback", passed, float(gap[worst]), "m", reason, details)


def centre_track(ds, group):
    """Centre of mass (time, 2) of a group's existing masses (m; NaN when none exists)."""
    chosen = trajectory.group_mask(ds, [group])
    mass = ds["mass"].values[chosen, None]
    xy = np.stack([ds[axis].values[chosen] for axis in "xy"], axis=-1)     # (n, t, 2)
    weight = np.where(np.isfinite(xy[..., 0]), mass, 0.0)
    total = weight.sum(axis=0)[:, None]
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.where(total > 0, np.nansum(xy * weight[..., None], axis=0) / total, np.nan)

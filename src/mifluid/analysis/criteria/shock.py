"""Shocks: a density front that travels."""

import numpy as np

from ...io import trajectory
from ..fields import default_smoothing
from ..signals import line_fit
from ..thresholds import FRONT_SIGMAS
from .verdict import Verdict


def shock(ds, direction=(1.0, 0.0), groups=None, smoothing=None):
    """Shock: a density front that travels along ``direction``, and its speed.

    The free particles are counted in slabs of width 2h across ``direction``
    (h the default smoothing length); the front is the farthest slab along
    ``direction`` whose count exceeds the first frame's median by 5 standard
    deviations (the larger of the Poisson √median and 1.4826 × the median
    absolute deviation). Passes when a front is found in at least 3 frames
    and moves: its fitted speed is at least 3 standard errors from zero and
    it travels at least two slabs.
    """
    groups = trajectory.fluid_groups(ds) if groups is None else groups
    chosen = trajectory.group_mask(ds, groups)
    along = np.asarray(direction, float)[:2]
    along = along / np.hypot(*along)
    x, y = ds["x"].values[chosen], ds["y"].values[chosen]
    times = ds["time"].values
    box = trajectory.box(ds)
    lower, upper = box.lower[:2], box.upper[:2]
    if smoothing is None:
        smoothing = default_smoothing(np.stack([x[:, 0], y[:, 0]], axis=1), lower, upper)
    corners = np.array([[lower[0], lower[1]], [lower[0], upper[1]],
                        [upper[0], lower[1]], [upper[0], upper[1]]]) @ along
    width = 2.0 * smoothing
    edges = np.arange(corners.min(), corners.max() + width, width)
    centres = 0.5 * (edges[1:] + edges[:-1])
    s = x * along[0] + y * along[1]
    counts = np.array([np.histogram(s[:, t][np.isfinite(s[:, t])], edges)[0]
                       for t in range(len(times))])
    ambient = float(np.median(counts[0]))
    spread = 1.4826 * float(np.median(np.abs(counts[0] - ambient)))
    threshold = ambient + FRONT_SIGMAS * max(np.sqrt(ambient), spread)
    front = np.array([centres[row > threshold].max() if np.any(row > threshold) else np.nan
                      for row in counts])
    found = np.isfinite(front)
    details = {"frames_with_front": int(found.sum()), "slab_width_m": width,
               "ambient_count": ambient, "threshold_count": threshold,
               "peak_density_ratio": float(counts.max() / ambient) if ambient > 0 else np.nan}
    if found.sum() < 3:
        reason = f"no travelling density front (a front in {found.sum()} frames, needs 3)"
        return Verdict("shock", False, np.nan, "m s-1", reason, details)
    fit = line_fit(times[found], front[found])
    travelled = abs(fit.slope) * float(np.ptp(times[found]))
    details.update(speed_stderr_m_s=fit.stderr, travelled_m=travelled,
                   front_start_m=float(front[found][0]), front_end_m=float(front[found][-1]))
    moving = abs(fit.slope) >= 3 * fit.stderr and travelled >= 2 * width
    reason = (f"a density front travels at {fit.slope:.3g} ± {fit.stderr:.2g} m/s over "
              f"{travelled:.3g} m" if moving else
              f"a density excess is found but does not travel (speed {fit.slope:.3g} ± "
              f"{fit.stderr:.2g} m/s over {travelled:.3g} m)")
    return Verdict("shock", bool(moving), float(fit.slope), "m s-1", reason, details)

"""Curls and laminar flow: vortex cores in the gridded field, and particles turning in them."""

import numpy as np

from ...geometry import nearest_image
from ...io import trajectory
from ..fields import velocity_field
from ..vortices import field_cores, track_cores, winding_turns
from .verdict import Verdict


def fluid_field_of(ds, field):
    """``field``, or the velocity field of the result's fluid if None."""
    return velocity_field(ds, groups=trajectory.fluid_groups(ds)) if field is None else field


def frame_cores(field, cores):
    """The field's vortex cores per frame (computed unless given)."""
    return [field_cores(field, t) for t in range(field.sizes["time"])] if cores is None else cores


def kernel_support(field):
    """The field's kernel support 2h (m): the smallest structure it resolves."""
    return 2.0 * field.attrs["smoothing_length"]


def field_periodic(field):
    """Whether the field's x and y axes are periodic."""
    return tuple(bool(p) for p in field.attrs.get("periodic", (0, 0)))


def curls(ds, field=None, cores=None):
    """Curls: a vortex core that persists while the particles inside it turn at least once.

    Cores are tracked through the frames (:func:`mifluid.vortices.track_cores`);
    for each track, the free particles within the core's radius at its first
    frame are followed and their median winding (in the core's sense of
    rotation) around the moving centre is measured. Value: the largest
    median number of turns. Needs frames close enough that a particle turns
    less than half a turn between two of them.
    """
    field = fluid_field_of(ds, field)
    cores = frame_cores(field, cores)
    fluid = trajectory.group_mask(ds, trajectory.fluid_groups(ds))
    x, y = ds["x"].values[fluid], ds["y"].values[fluid]
    periods = trajectory.periods(ds)
    best_turns, best_track = 0.0, None
    for track in track_cores(cores, periods=periods):
        if len(track) < 2:
            continue
        frames = [frame for frame, _ in track]
        first = track[0][1]
        px, py = x[:, frames], y[:, frames]
        distance = np.hypot(nearest_image(px[:, 0] - first.x, periods[0]),
                            nearest_image(py[:, 0] - first.y, periods[1]))
        inside = distance < first.radius
        if not inside.any():
            continue
        turns = first.sign * float(np.median(winding_turns(
            px[inside], py[inside], [c.x for _, c in track], [c.y for _, c in track], periods)))
        if turns > best_turns:
            best_turns, best_track = turns, track
    count = sum(len(c) for c in cores)
    details = {"cores_total": count, "frames": len(cores),
               "frames_with_cores": sum(1 for c in cores if c)}
    if best_track is not None:
        t = ds["time"].values
        details.update(track_duration_s=float(t[best_track[-1][0]] - t[best_track[0][0]]),
                       track_x_m=best_track[0][1].x, track_y_m=best_track[0][1].y,
                       track_radius_m=best_track[0][1].radius, track_sign=best_track[0][1].sign)
    passed = best_turns >= 1.0
    if count == 0:
        reason = "no vortex core in any frame"
    elif passed:
        reason = (f"a core persists {details['track_duration_s']:.3g} s while its particles "
                  f"turn {best_turns:.2f} times around it")
    else:
        reason = (f"{count} core detections, but no core's particles turn a full time around it "
                  f"(best {best_turns:.2f} turns)")
    return Verdict("curls", passed, best_turns, "turns", reason, details)


def laminar(ds, until=None, field=None, cores=None):
    """Laminar: no vortex core in the frames before ``until`` (s; default: all frames)."""
    field = fluid_field_of(ds, field)
    times = field["time"].values
    frames = np.flatnonzero(times < until) if until is not None else np.arange(len(times))
    cores = frame_cores(field, cores)
    counts = [len(cores[t]) for t in frames]
    total = int(sum(counts))
    span = f"before t = {until:g} s" if until is not None else "in the whole run"
    reason = (f"no vortex core {span} ({len(frames)} frames)" if total == 0 else
              f"{total} core detections {span}, first at t = "
              f"{times[frames[np.flatnonzero(counts)[0]]]:.3g} s")
    return Verdict("laminar", total == 0 and len(frames) > 0, total, "cores", reason,
                   {"frames": len(frames), "until_s": until})

"""Prescribed motions of driven groups: rigid translation plus rotation in the x-y plane.

A driven group moves rigidly: its masses, at X0 when the path starts, are at

    X(t) = c + R(θ(t)) (X0 − c) + d(t)

with d the translation (m), θ the rotation angle (rad, counter-clockwise,
about the z axis) and c the centre of rotation: a ``swing``'s pivot, or the
group's initial centroid. Paths:

- ``line``: d = v t; ``circle``: d = R (cos(2πft+φ) − cos φ, sin(2πft+φ) − sin φ);
  ``oscillation``: d = A sin(2πft) (no rotation);
- ``swing``: θ = A sin(2πft) about ``pivot`` (no translation);
- ``gesture``: a recorded motion, a CSV file with the header ``t,x,y`` or
  ``t,x,y,angle`` (s, m, m, rad) or a NetCDF file with those variables; the
  samples are joined by a natural cubic spline, or straight lines
  (``interpolation: linear``, what ``mifluid play`` records), held at the end
  values outside the record, and the group follows d = p(t) − p(0),
  θ = a(t) − a(0) about its centroid. The same file gives the same motion bit
  for bit. A live gesture (``mifluid play``) keeps its samples in the path
  (``samples``: dict of arrays t, x, y, angle) and grows them as it goes;
  linear interpolation gives the same bits as the file written from them.
"""

import functools
import pathlib

import numpy as np

from ..scene.gestures import read_gesture


@functools.lru_cache(maxsize=32)
def _samples(path, modified):
    """The gesture's samples, cached per file and modification time (``modified``, ns)."""
    return read_gesture(path)


@functools.lru_cache(maxsize=32)
def _splines(path, modified):
    """The gesture's splines, cached per file and modification time (``modified``, ns)."""
    from scipy.interpolate import CubicSpline    # loaded by gesture scenes only (0.3 s)
    samples = _samples(path, modified)
    t = samples["t"]
    return t[0], t[-1], {name: CubicSpline(t, samples[name], bc_type="natural")
                         for name in ("x", "y", "angle")}


def motion(path, t):
    """Translation d (len(t), 3) m and angle θ (len(t),) rad of a path at times ``t`` (s)."""
    t = np.asarray(t, float)
    d = np.zeros((len(t), 3))
    angle = np.zeros(len(t))
    kind = path["type"]
    if kind == "line":
        d[:, :len(path["velocity"])] = np.asarray(path["velocity"]) * t[:, None]
    elif kind == "oscillation":
        amplitude = np.asarray(path["amplitude"])
        d[:, :len(amplitude)] = amplitude * np.sin(2 * np.pi * path["frequency"] * t)[:, None]
    elif kind == "circle":
        phase = 2 * np.pi * path["frequency"] * t + path["phase"]
        d[:, 0] = path["radius"] * (np.cos(phase) - np.cos(path["phase"]))
        d[:, 1] = path["radius"] * (np.sin(phase) - np.sin(path["phase"]))
    elif kind == "swing":
        angle = path["amplitude"] * np.sin(2 * np.pi * path["frequency"] * t)
    elif path.get("interpolation", "cubic") == "linear":
        samples = path.get("samples") or _samples(path["file"], _modified(path["file"]))
        times = samples["t"]
        for axis, name in enumerate("xy"):
            d[:, axis] = np.interp(t, times, samples[name]) - samples[name][0]
        angle = np.interp(t, times, samples["angle"]) - samples["angle"][0]
    else:                                   # gesture, cubic
        start, end, splines = _splines(path["file"], _modified(path["file"]))
        held = np.clip(t, start, end)
        d[:, 0] = splines["x"](held) - splines["x"](start)
        d[:, 1] = splines["y"](held) - splines["y"](start)
        angle = splines["angle"](held) - splines["angle"](start)
    return d, angle


def _modified(file):
    return pathlib.Path(file).stat().st_mtime_ns


def centre_of_rotation(path, start):
    """c of the module docstring (3,): the swing's pivot, else the centroid of ``start`` (n, D)."""
    centre = np.zeros(3)
    if path["type"] == "swing":
        centre[:len(path["pivot"])] = path["pivot"]
    else:
        centre[:start.shape[1]] = start.mean(axis=0)
    return centre


def rigid(start, centre, d, angle):
    """Positions (len(d), n, D) of masses at ``start`` (n, D) moved by (d, θ) about ``centre``."""
    dim = start.shape[1]
    arm = start[None, :, :] - centre[None, None, :dim]
    cos, sin = np.cos(angle)[:, None], np.sin(angle)[:, None]
    out = arm + centre[:dim] + d[:, None, :dim]
    out[:, :, 0] = centre[0] + cos * arm[:, :, 0] - sin * arm[:, :, 1] + d[:, None, 0]
    out[:, :, 1] = centre[1] + sin * arm[:, :, 0] + cos * arm[:, :, 1] + d[:, None, 1]
    return out


def unmoved(positions, centre, d, angle):
    """The inverse of :func:`rigid` at one time: start positions (n, D) from ``positions``."""
    dim = positions.shape[1]
    shifted = positions - centre[:dim] - d[:dim]
    start = shifted + centre[:dim]
    cos, sin = np.cos(angle), np.sin(angle)
    start[:, 0] = centre[0] + cos * shifted[:, 0] + sin * shifted[:, 1]
    start[:, 1] = centre[1] - sin * shifted[:, 0] + cos * shifted[:, 1]
    return start

"""The wake of an obstacle: the Von Kármán street, its Strouhal number, and the drag."""

from dataclasses import dataclass

import numpy as np

from ...constants import FIXED
from ...errors import AnalysisError, ResultError
from ...io import trajectory
from ..fields import (
    occupied_area,
    sample,
    smoothing_for_noise,
    thermal_vorticity_noise,
    velocity_field,
)
from ..signals import dominant_frequency, line_fit, nanmean
from ..state import fluid_temperature
from ..thresholds import (
    CONVECTION_RANGE,
    FLOW_STEADINESS,
    MIN_CYCLES,
    PEAK_SIGNIFICANCE,
    PHASE_AMPLITUDE,
    PHASE_SPAN,
    PROBE_OFFSET,
    ROW_FRACTION,
    STREET_CORES,
    WAKE_CORE_DOMINANCE,
    WAKE_CORE_RADIUS,
    WAKE_FORMATION,
    WAKE_HALF_WIDTH,
    WAKE_VORTICITY_NOISE,
)
from ..vortices import field_cores, track_cores
from .verdict import Verdict
from .vortex import field_periodic


@dataclass
class Wake:
    """Where an obstacle's wake is: centre (time, 2) m, flow direction ``along`` and its
    normal ``across`` (unit vectors), free-stream speed U (m/s), diameter D (m), the fluid's
    groups, the obstacle's velocity per frame and the diameter the fluid's density shows (m,
    :func:`seen_diameter`)."""
    centre: np.ndarray
    along: np.ndarray
    across: np.ndarray
    speed: float
    diameter: float
    fluid: list
    body_velocity: np.ndarray      # (time, 2) m/s
    seen_diameter: float = np.nan


def wake(ds, obstacle, diameter=None, flow_speed=None):
    """The :class:`Wake` of group ``obstacle`` (see :func:`von_karman` for the definitions)."""
    fluid = [g for g in trajectory.fluid_groups(ds) if g != obstacle]
    body = trajectory.group_mask(ds, [obstacle])
    liquid = trajectory.group_mask(ds, fluid)
    bx, by = ds["x"].values[body], ds["y"].values[body]
    centre = np.stack([nanmean(bx, axis=0), nanmean(by, axis=0)], axis=1)   # (time, 2)
    body_velocity = np.stack([nanmean(ds["vx"].values[body], axis=0),
                              nanmean(ds["vy"].values[body], axis=0)], axis=1)   # (time, 2)
    fx, fy = ds["x"].values[liquid], ds["y"].values[liquid]
    rx = ds["vx"].values[liquid] - body_velocity[:, 0]
    ry = ds["vy"].values[liquid] - body_velocity[:, 1]
    relative = np.array([nanmean(rx), nanmean(ry)])
    if not np.hypot(*relative) > 0:
        raise AnalysisError("the fluid does not move relative to the obstacle")
    along = relative / np.hypot(*relative)
    across = np.array([-along[1], along[0]])
    seen = seen_diameter(fx, fy, bx, by, centre)
    if diameter == "seen":
        if not seen > 0:
            raise AnalysisError(f"diameter: seen: the fluid's density about {obstacle!r} never "
                                "falls to half the bulk's (no body to measure)")
        diameter = seen
    elif diameter is None:
        span = (bx[:, 0] - centre[0, 0]) * across[0] + (by[:, 0] - centre[0, 1]) * across[1]
        diameter = float(np.ptp(span) + 2 * contact_distance(trajectory.scene(ds), obstacle, fluid))
    if flow_speed is not None:
        speed = float(flow_speed)
    elif trajectory.periods(ds)[int(np.argmax(np.abs(along)))] > 0:
        # periodic along the flow: what lies ahead is the wake of the last pass; the bulk speed
        speed = float(np.hypot(*relative))
    else:                        # mean relative speed of the fluid more than D ahead
        ahead = ((fx - centre[:, 0]) * along[0] + (fy - centre[:, 1]) * along[1]) < -diameter
        speed = float(nanmean((rx * along[0] + ry * along[1])[ahead])) if ahead.any() \
            else float(np.hypot(*relative))
    return Wake(centre, along, across, speed, float(diameter), fluid, body_velocity, seen)


def seen_diameter(fx, fy, bx, by, centre, bins_per_radius=40):
    """The body's diameter as the fluid sees it (m): twice the radius where the fluid's mean
    number density about the body's centre, over every frame, last rises through half the
    bulk's (read between 2 and 3 body radii R, the body's masses' farthest from the centre) on
    the way out to 2 R, interpolated between bins of R / ``bins_per_radius``; NaN if it never
    falls below half (a body too small or sparse to keep fluid out)."""
    reach = float(np.nanmax(np.hypot(bx - centre[:, 0], by - centre[:, 1])))
    if not reach > 0:
        return np.nan
    distance = np.hypot(fx - centre[:, 0], fy - centre[:, 1]).ravel()
    edges = np.linspace(0.0, 3 * reach, 3 * bins_per_radius + 1)
    counts = np.histogram(distance[np.isfinite(distance)], edges)[0]
    density = counts / (np.pi * np.diff(edges ** 2))
    middle = 0.5 * (edges[1:] + edges[:-1])
    half = 0.5 * density[middle > 2 * reach].mean()
    low = np.flatnonzero((density < half) & (middle < 2 * reach))
    if low.size == 0 or low[-1] + 1 >= len(middle):
        return np.nan
    k = low[-1]
    radius = middle[k] + (half - density[k]) * (middle[k + 1] - middle[k]) / (
        density[k + 1] - density[k])
    return float(2 * radius)


def blockage(ds, geometry):
    """D / H, H the width of the flow across it: the box's period along the axis nearest the
    cross-flow direction, or else the fluid's extent across the flow at the first frame
    (between walls). Confinement raises the Strouhal number."""
    axis = int(np.argmax(np.abs(geometry.across)))
    period = trajectory.periods(ds)[axis]
    if period > 0 and abs(geometry.across[axis]) > 0.99:
        return geometry.diameter / period
    liquid = trajectory.group_mask(ds, geometry.fluid)
    span = (ds["x"].values[liquid, 0] * geometry.across[0]
            + ds["y"].values[liquid, 0] * geometry.across[1])
    return geometry.diameter / float(np.nanmax(span) - np.nanmin(span))


def strouhal_roshko(reynolds):
    """St of a circular cylinder, Roshko (1954): 0.212 (1 − 21.2 / Re), for 50 < Re < 150
    (NaN outside)."""
    re = np.asarray(reynolds, float)
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.where((re > 50) & (re < 150), 0.212 * (1 - 21.2 / re), np.nan)


def strouhal_williamson(reynolds):
    """St of a circular cylinder, Williamson (1988): −3.3265 / Re + 0.1816 + 1.6·10⁻⁴ Re, for
    49 < Re < 178 (NaN outside)."""
    re = np.asarray(reynolds, float)
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.where((re > 49) & (re < 178), -3.3265 / re + 0.1816 + 1.6e-4 * re, np.nan)


# The steady wake below onset, from the steady Navier-Stokes solutions of Dennis & Chang
# (1970, J. Fluid Mech. 42, 471) for an unconfined cylinder: the closed wake's length L / D
# (0.94 at Re 20, 2.345 at Re 40; Coutanceau & Bouard 1977 measure the same, about 0.05-0.06
# Re) and the drag coefficient (2.846 at Re 10, 2.045 at 20, 1.522 at 40).
DENNIS_CHANG_WAKE = ((20.0, 0.94), (40.0, 2.345))
DENNIS_CHANG_DRAG = ((10.0, 2.846), (20.0, 2.045), (40.0, 1.522))
# How far down the wake axis the closed wake is looked for (D).
WAKE_REACH = 10.0


def wake_length_dennis_chang(reynolds):
    """L / D of the steady closed wake, the line through Dennis & Chang's solutions at Re 20
    and 40 (0.0703 Re − 0.465), for 10 ≤ Re ≤ 40 (NaN outside)."""
    re = np.asarray(reynolds, float)
    (r0, l0), (r1, l1) = DENNIS_CHANG_WAKE
    with np.errstate(invalid="ignore"):
        return np.where((re >= 10) & (re <= 40), l0 + (re - r0) * (l1 - l0) / (r1 - r0), np.nan)


def drag_dennis_chang(reynolds):
    """C_d of a cylinder in steady flow, log-log between Dennis & Chang's solutions, for
    10 ≤ Re ≤ 40 (NaN outside; unconfined: a blockage D / H raises it)."""
    re = np.asarray(reynolds, float)
    known_re, known_cd = np.log(np.array(DENNIS_CHANG_DRAG)).T
    with np.errstate(invalid="ignore", divide="ignore"):
        inside = (re >= 10) & (re <= 40)
        return np.where(inside, np.exp(np.interp(np.log(np.where(inside, re, 10.0)), known_re,
                                                 known_cd)), np.nan)


def axis_velocity(field, geometry, frames):
    """The velocity relative to the obstacle on the wake axis in each of ``frames``, sampled
    once for every reading of the axis: (distances behind the obstacle's centre in D, from 0.5
    D, a quarter of a grid spacing apart, for at most ``WAKE_REACH`` D or half the period along
    the flow (further on is the body's front); its components along the flow and across it
    (m/s), each (frames, distances), NaN off the field)."""
    x, y = field["x"].values, field["y"].values
    periodic = field_periodic(field)
    axis = int(np.argmax(np.abs(geometry.along)))
    reach = WAKE_REACH
    if periodic[axis]:
        period = len((x, y)[axis]) * abs((x, y)[axis][1] - (x, y)[axis][0])
        reach = min(reach, 0.5 * period / geometry.diameter)
    behind = np.arange(0.5, 0.5 + reach, 0.25 * (x[1] - x[0]) / geometry.diameter)
    samples = {"along": [], "across": []}
    for t in np.flatnonzero(frames):
        points = geometry.centre[t] + np.outer(behind * geometry.diameter, geometry.along)
        u = sample(field.u.values[t], x, y, points[:, 0], points[:, 1], periodic)
        v = sample(field.v.values[t], x, y, points[:, 0], points[:, 1], periodic)
        for name, direction in (("along", geometry.along), ("across", geometry.across)):
            samples[name].append(u * direction[0] + v * direction[1]
                                 - geometry.body_velocity[t] @ direction)
    return (behind, *(np.array(samples[name]).reshape(len(samples[name]), len(behind))
                      for name in ("along", "across")))


def recirculation_length(behind, along):
    """The closed wake's length in diameters (Coutanceau & Bouard's L / D): from the obstacle's
    rear, D/2 behind its centre, to where the time mean of the velocity ``along`` the flow on
    the wake axis (:func:`axis_velocity`, at the distances ``behind``) turns positive again
    after it first reversed (:func:`reversed_flow_end`: the flow at the rear itself is nearly
    at rest, its sign the noise's); 0 where it never reverses (no closed wake); NaN where the
    axis leaves the field (or has no data) before it turns."""
    mean = nanmean(along, axis=0) if len(along) else np.full(len(behind), np.nan)
    if not np.isfinite(mean).any():
        return np.nan
    end = reversed_flow_end(behind, mean)
    return 0.0 if end is None else float(end - 0.5)


def reversed_flow_end(distances, velocity):
    """Where the first run of reversed flow along an axis ends (the unit of ``distances``,
    increasing): after the first sample where ``velocity`` (along the flow) is negative, the
    first where it is not, linear between the two; None where it is nowhere negative, NaN
    where the run reaches the last sample or one without data. The lattice Boltzmann box
    reads its closed wake with it too, on its lattice's axis."""
    velocity = np.asarray(velocity, float)
    negative = velocity < 0
    if not negative.any():
        return None
    first = int(np.argmax(negative))
    after = first + np.flatnonzero(~negative[first:])[:1]
    if not len(after) or not np.isfinite(velocity[after[0]]):
        return np.nan
    k = after[0]
    return float(distances[k - 1] + (distances[k] - distances[k - 1]) * velocity[k - 1]
                 / (velocity[k - 1] - velocity[k]))


def street_phase_speed(behind, across, times, frequency, diameter):
    """How fast the street's pattern travels down the wake axis (m/s), and where it starts (D
    behind the obstacle's centre): the component at the shedding frequency f of the velocity
    ``across`` the flow on the wake axis (:func:`axis_velocity`, at the distances ``behind`` D
    and ``times``), A(s) = Σ_t v(s, t) e^(−2πi f t), its time mean removed; its phase φ(s), unwrapped along the axis, falls by 2π f / c per metre
    for a pattern travelling downstream at c, so c = −2π f / (dφ/ds), the slope fitted with
    weights |A|² from where |A| peaks (the end of the vortex formation region: Bloor 1964,
    Gerrard 1966) down to where it has fallen to ``PHASE_AMPLITUDE`` of its peak. Read on
    the velocity field, not on the cores, so a core the detector misses in a frame changes
    nothing. c is NaN without a frequency or where that stretch is shorter than
    ``PHASE_SPAN`` D."""
    if not np.isfinite(frequency) or not len(times):
        return np.nan, np.nan
    known = np.isfinite(across)
    across = np.where(known, across - nanmean(across, axis=0), 0.0)
    component = across.T @ np.exp(-2j * np.pi * frequency * times)
    amplitude = np.where(known.any(axis=0), np.abs(component), np.nan)
    if not np.isfinite(amplitude).any():
        return np.nan, np.nan
    peak = int(np.nanargmax(amplitude))
    weak = np.flatnonzero(~(amplitude[peak:] >= PHASE_AMPLITUDE * amplitude[peak]))
    stretch = slice(peak, peak + weak[0] if len(weak) else len(amplitude))
    distance = behind[stretch] * diameter
    if len(distance) < 2 or distance[-1] - distance[0] < PHASE_SPAN * diameter:
        return np.nan, float(behind[peak])
    phase = np.unwrap(np.angle(component[stretch]))
    weight = amplitude[stretch] ** 2
    slope = np.polyfit(distance, phase, 1, w=np.sqrt(weight))[0]
    return float(-2 * np.pi * frequency / slope), float(behind[peak])


def probe_signal(field, geometry, distance=2.0, offset=0.0):
    """Transverse velocity (m/s) per frame at ``distance`` D behind the obstacle and ``offset``
    D across its centreline (positive: to the left of the flow)."""
    x, y = field["x"].values, field["y"].values
    probe = (geometry.centre + distance * geometry.diameter * geometry.along
             + offset * geometry.diameter * geometry.across)
    periodic = field_periodic(field)
    return np.array([sample(field.u.values[t], x, y, *probe[t], periodic)[0] * geometry.across[0] +
                     sample(field.v.values[t], x, y, *probe[t], periodic)[0] * geometry.across[1]
                     for t in range(field.sizes["time"])])


def incoming_speed(ds, geometry, nearest=1.0, farthest=3.0):
    """The mean velocity along the flow, relative to the obstacle, of the fluid between
    ``nearest`` and ``farthest`` D ahead of it (across the whole box), per frame (m/s): the
    flow the body meets, which a held bulk speed does not show (a wake that comes round a
    periodic box, or a flow that slows, changes it)."""
    liquid = trajectory.group_mask(ds, geometry.fluid)
    x, y = ds["x"].values[liquid], ds["y"].values[liquid]
    ahead = -((x - geometry.centre[:, 0]) * geometry.along[0]
              + (y - geometry.centre[:, 1]) * geometry.along[1])
    periods = trajectory.periods(ds)
    period = float(np.abs(np.asarray(periods) @ geometry.along)) if len(periods) else 0.0
    if period > 0:
        ahead = np.mod(ahead, period)
    inside = (ahead >= nearest * geometry.diameter) & (ahead <= farthest * geometry.diameter)
    return nanmean(np.where(inside, _along_flow(ds, liquid, geometry), np.nan), axis=0)


def _along_flow(ds, masses, geometry):
    """The velocity along the flow relative to the obstacle of ``masses`` (a mask), per mass
    and frame (m/s)."""
    return ((ds["vx"].values[masses] - geometry.body_velocity[:, 0]) * geometry.along[0]
            + (ds["vy"].values[masses] - geometry.body_velocity[:, 1]) * geometry.along[1])


def formation_time(times, geometry):
    """When the fluid has travelled ``WAKE_FORMATION`` diameters past the obstacle,
    t0 + 5 D / U (s): before, the wake's start-up transient dominates its spectrum."""
    return times[0] + WAKE_FORMATION * geometry.diameter / geometry.speed


def wake_formed(times, geometry):
    """The frames once the wake has formed (t ≥ :func:`formation_time`)."""
    return times >= formation_time(times, geometry)


def wake_field(ds, geometry, field=None, cores=None):
    """The field a wake is judged on and its cores, with what chose it (a dict): ``field``
    (default: the fluid's velocity field) if its thermal vorticity noise, from the fluid's
    granular temperature T_g once the wake has formed and its number of masses per m², is
    at most ``WAKE_VORTICITY_NOISE`` U / D; else the fluid's field at the smoothing length
    where it is (:func:`~mifluid.analysis.fields.smoothing_for_noise`), and its cores."""
    field = velocity_field(ds, groups=geometry.fluid) if field is None else field
    times = ds["time"].values
    liquid = trajectory.group_mask(ds, geometry.fluid)
    start = formation_time(times, geometry)
    if not start <= times[-1]:
        start = times[-1]
    temperature = fluid_temperature(ds, geometry.fluid, start)
    box = trajectory.box(ds)
    first = np.stack([ds["x"].values[liquid, 0], ds["y"].values[liquid, 0]], axis=1)
    density = np.count_nonzero(np.all(np.isfinite(first), axis=1)) / occupied_area(
        first, box.lower[:2], box.upper[:2])
    scale = WAKE_VORTICITY_NOISE * geometry.speed / geometry.diameter
    smoothing = float(field.attrs["smoothing_length"])
    if thermal_vorticity_noise(temperature, density, smoothing) > scale:
        smoothing = smoothing_for_noise(temperature, density, scale)
        field, cores = velocity_field(ds, groups=geometry.fluid, smoothing=smoothing), None
    chosen = {"granular_temperature_m2_s2": temperature, "field_smoothing_m": smoothing,
              "vorticity_noise_s-1": float(thermal_vorticity_noise(temperature, density,
                                                                    smoothing)),
              "vorticity_scale_s-1": geometry.speed / geometry.diameter}
    return field, wake_cores(field, geometry) if cores is None else cores, chosen


def fluid_inside(ds, obstacle, geometry, formed):
    """The fluid inside the body after the wake has formed: its mean number of masses within
    the body's masses' mean distance from its centre, and their mean velocity along the flow
    relative to the body over U (the bleed through a porous body; 0 and NaN for a sealed one)."""
    body = trajectory.group_mask(ds, [obstacle])
    liquid = trajectory.group_mask(ds, geometry.fluid)
    reach = nanmean(np.hypot(ds["x"].values[body] - geometry.centre[:, 0],
                             ds["y"].values[body] - geometry.centre[:, 1]), axis=0)
    x, y = ds["x"].values[liquid][:, formed], ds["y"].values[liquid][:, formed]
    inside = np.hypot(x - geometry.centre[formed, 0], y - geometry.centre[formed, 1]) < \
        reach[formed]
    relative = _along_flow(ds, liquid, geometry)[:, formed]
    count = float(np.mean(np.count_nonzero(inside, axis=0))) if formed.any() else np.nan
    through = (float(np.mean(relative[inside]) / geometry.speed) if inside.any() else np.nan)
    return count, through


def wake_cores(field, geometry):
    """The cores of each frame of ``field`` that may be a shed vortex: rotation dominating
    strain by ``WAKE_CORE_DOMINANCE`` (a street's vortices are strained by their neighbours)
    and at least ``WAKE_CORE_RADIUS`` D across."""
    return [field_cores(field, t, dominance=WAKE_CORE_DOMINANCE,
                        min_radius=WAKE_CORE_RADIUS * geometry.diameter)
            for t in range(field.sizes["time"])]


def force_along(ds, obstacle, direction):
    """The obstacle's total force along the unit vector ``direction`` per frame (N), from
    ``group_force_*``: the drag along :func:`wake`'s ``along``, the lift along its ``across``."""
    index = trajectory.group_index(ds, obstacle)
    return (ds["group_force_x"].values[index] * direction[0] +
            ds["group_force_y"].values[index] * direction[1])


def detection_amplitude(times, signal, target, phases=8):
    """The amplitude (the signal's unit) a sinusoid at ``target``'s frequency f needs to be
    found in ``signal``'s noise (injection and recovery): the noise is the signal less its own
    least-squares sinusoid at f, mean and trend; the amplitude the smallest A for which
    noise + A sin(2π f t + φ) has a :func:`dominant_frequency` that is valid and agrees with
    ``target`` (:func:`_agree`) at half or more of ``phases`` evenly spaced φ, bisected on
    ln A to 2 % between 10⁻³ and 10² times the noise's rms. Below it the noise and its peaks
    hide an oscillation at f, whatever part of one the signal carries; 0 where the noise is
    found without one (or the signal is that sinusoid alone), NaN where 10² rms is not."""
    times, signal = np.asarray(times, float), np.asarray(signal, float)
    finite = np.isfinite(signal)
    times, signal = times[finite], signal[finite]
    centred = times - times.mean() if len(times) else times
    phase = 2 * np.pi * target.frequency * centred
    basis = np.stack([np.sin(phase), np.cos(phase), np.ones_like(centred), centred], axis=1)
    noise = signal - basis @ np.linalg.lstsq(basis, signal, rcond=None)[0]
    rms = float(np.std(noise)) if len(noise) else 0.0
    if not rms > 1e-9 * float(np.std(signal)):
        return 0.0

    def found(amplitude):
        hits = 0
        for shift in 2 * np.pi * np.arange(phases) / phases:
            peak = dominant_frequency(times, noise + amplitude * np.sin(
                2 * np.pi * target.frequency * times + shift))
            hits += _found_at(peak, target, times)
        return 2 * hits >= phases

    low, high = 1e-3 * rms, 1e2 * rms
    if found(low):
        return 0.0
    if not found(high):
        return np.nan
    while high / low > 1.02:
        middle = np.sqrt(low * high)
        low, high = (low, middle) if found(middle) else (middle, high)
    return float(high)


def von_karman(ds, obstacle, diameter=None, flow_speed=None, probe_distance=2.0, field=None,
               cores=None, geometry=None):
    """Von Kármán street behind the group ``obstacle``, and its Strouhal number.

    Flow direction e: the mean fluid velocity relative to the obstacle over
    the run; speed U: the mean relative speed along e of the fluid more than D
    ahead of the obstacle, or of all the fluid if the box is periodic along
    the flow (ahead is then the wake of the previous pass); ``flow_speed``
    overrides it. D (``diameter``, m): by default the obstacle's extent across
    the flow plus twice the largest threshold between it and the fluid (the
    band fluid particles are kept out of); "seen" for the diameter the fluid's mean density
    shows (:func:`seen_diameter`, a solid body's), which is reported beside it anyway.

    A street is what a bluff body sheds, so every one of these must hold
    (thresholds and reasons in :mod:`mifluid.analysis.thresholds`):

    - rows: in at least ``ROW_FRACTION`` of the frames after the wake has formed, at least
      ``STREET_CORES`` cores behind the obstacle within ``WAKE_HALF_WIDTH`` D of the axis,
      on both sides of it, one sign per side, in the sense of rotation a body sheds
      (clockwise on the left of the flow: "classical"; the reverse is reported);
    - the street travels downstream at ``CONVECTION_RANGE`` of U: the phase speed of the
      probe's frequency along the wake axis beyond the formation region
      (:func:`street_phase_speed`; the median speed of the wake's core tracks of at least
      three frames is reported beside it);
    - after the wake has formed (t ≥ 5 D / U) the incoming flow (:func:`incoming_speed`,
      1-3 D ahead) is steady to ``FLOW_STEADINESS`` and a transverse-velocity probe
      ``probe_distance`` D
      behind the obstacle on the axis has a dominant frequency f over at least
      ``MIN_CYCLES`` cycles, which two probes mirrored ``PROBE_OFFSET`` D to
      either side of the axis confirm (within their errors or a periodogram bin);
    - the body's lift (its total force across the flow, where recorded) agrees: behind a
      fixed body it has a dominant frequency after formation, the probe's in the same way
      (a fixed body that sheds feels it; no frequency fails); behind a free or driven body
      a lift without one (in its own motion's noise) contradicts nothing. Behind a fixed body
      that sheds at the probe, the lift amplitude this check can see in the body's own lift
      is reported (:func:`detection_amplitude`): a weaker shedding force is hidden in it.

    St = f D / U is reported, not judged here: the tables set it beside the Navier-Stokes
    answer of the same box (analysis/same_box.py) and the classical curves. The St of each
    half of the probe's record after formation is reported beside it (:func:`half_strouhal`).
    The lift's frequency is reported beside the probe's, with its significance, and the
    inflow's disturbance: the rms transverse velocity ``probe_distance`` D ahead of the
    obstacle after formation, over U (a body that sheds induces C_L U / 8π there, 1-4 % for
    a lift coefficient of 0.3-1; in a box periodic along the flow, more is the wake that came
    round); the closed wake's length (:func:`recirculation_length`, after the wake has
    formed) and the fluid inside the body (:func:`fluid_inside`) are reported too.
    Cores (:func:`wake_cores`), probes and wake length are read on :func:`wake_field`:
    ``field`` (and ``cores``, its cores per frame, if given), or a smoother one where the
    fluid's thermal noise would hide the street's vorticity. ``geometry``: the result's
    :func:`wake` of ``obstacle``, if already built (``diameter`` and ``flow_speed`` are then
    its own).
    """
    geometry = geometry if geometry is not None else wake(ds, obstacle, diameter, flow_speed)
    diameter, speed = geometry.diameter, geometry.speed
    along, across = geometry.along, geometry.across
    field, cores, chosen = wake_field(ds, geometry, field, cores)
    times = ds["time"].values

    in_wake, street_frames, reversed_frames = [], [], []
    for t in range(len(times)):
        upper, lower, here = [], [], []
        for core in cores[t]:
            offset = np.array([core.x, core.y]) - geometry.centre[t]
            s, q = offset @ along, offset @ across
            if s > 0.5 * diameter and abs(q) < WAKE_HALF_WIDTH * diameter:
                (upper if q > 0 else lower).append(core.sign)
                here.append(core)
        in_wake.append(here)
        if (len(upper) + len(lower) >= STREET_CORES and upper and lower
                and len(set(upper)) == 1 and len(set(lower)) == 1 and upper[0] != lower[0]):
            (street_frames if upper[0] < 0 else reversed_frames).append(t)
    tracked = _convection(in_wake, times, geometry, trajectory.periods(ds))
    formed = wake_formed(times, geometry)
    incoming = incoming_speed(ds, geometry)[formed]
    incoming = incoming[np.isfinite(incoming)]
    steadiness = (float(np.ptp(incoming) / (2 * abs(np.mean(incoming)))) if len(incoming)
                  else np.nan)
    formed_frames = int(formed.sum())
    street_fraction = (float(np.count_nonzero(formed[street_frames]) / formed_frames)
                       if formed_frames else 0.0)

    def probe(offset):
        return probe_signal(field, geometry, probe_distance, offset)[formed]

    on_axis = probe(0.0)
    shedding = dominant_frequency(times[formed], on_axis)
    mirrored = [dominant_frequency(times[formed], probe(offset))
                for offset in (PROBE_OFFSET, -PROBE_OFFSET)]
    found = shedding is not None and shedding.valid
    behind, along_axis, across_axis = axis_velocity(field, geometry, formed)
    phase_speed, formation_length = street_phase_speed(
        behind, across_axis, times[formed], shedding.frequency if found else np.nan, diameter)
    convection = phase_speed / speed
    details = {"diameter_m": diameter, "seen_diameter_m": geometry.seen_diameter,
               "flow_speed_m_s": speed, "flow_direction": along,
               "blockage": blockage(ds, geometry),
               "street_frames": len(street_frames), "reversed_street_frames": len(reversed_frames),
               "street_frame_fraction": street_fraction, "formed_frames": formed_frames,
               "arrangement": "classical (clockwise row on the left of the flow)" if street_frames
               else "reversed (counter-clockwise row on the left of the flow)"
               if reversed_frames else None,
               "convection_U": convection, "formation_length_D": formation_length,
               "core_track_convection_U": tracked, "flow_steadiness": steadiness,
               "probe_distance_D": probe_distance,
               "spectrum_from_s": float(times[formed][0]) if formed.any() else None,
               "recirculation_length_D": recirculation_length(behind, along_axis),
               **dict(zip(("fluid_inside_body", "flow_through_body_U"),
                          fluid_inside(ds, obstacle, geometry, formed))),
               **chosen}
    ahead = probe_signal(field, geometry, -probe_distance)[formed]
    details["inflow_transverse_rms_U"] = (float(np.nanstd(ahead) / speed)
                                          if np.isfinite(ahead).any() else np.nan)
    _frequency_details(details, "probe", shedding, diameter, speed)
    details.update(half_strouhal(times[formed], on_axis, diameter, speed))
    for name, side in zip(("probe_left", "probe_right"), mirrored):
        _frequency_details(details, name, side, diameter, speed)
    lift_series = (force_along(ds, obstacle, geometry.across)[formed] if "group_force_x" in ds
                   else None)
    lift = dominant_frequency(times[formed], lift_series) if lift_series is not None else None
    _frequency_details(details, "lift", lift, diameter, speed)

    confirmed = found and all(_found_at(m, shedding, times[formed])
                              for m in mirrored)
    fixed = bool(np.all(ds["motion"].values[trajectory.group_mask(ds, [obstacle])] == FIXED)) \
        if "motion" in ds else False
    if lift is None:
        felt = True                                   # no forces recorded: nothing to read
    elif fixed:                                       # a fixed body that sheds feels it
        felt = found and _found_at(lift, shedding, times[formed])
    else:
        felt = not lift.valid or (found and _agree(lift, shedding, times[formed]))
    details["body_fixed"] = fixed
    if lift is not None and fixed and found:
        details["lift_detection_amplitude_N"] = detection_amplitude(times[formed], lift_series,
                                                                    shedding)
    strouhal = details.get("probe_strouhal", np.nan)
    checks = {
        "rows": bool(street_fraction >= ROW_FRACTION),
        "convection": bool(CONVECTION_RANGE[0] <= convection <= CONVECTION_RANGE[1]),
        "steady": bool(steadiness <= FLOW_STEADINESS),
        "frequency": bool(found), "mirrored": bool(confirmed), "lift": bool(felt)}
    details.update({f"check_{name}": value for name, value in checks.items()})
    passed = all(checks.values())
    parts = []
    if street_frames:
        parts.append(f"two rows of opposite-sign cores in {100 * street_fraction:.0f} % of the "
                     f"{formed_frames} frames after formation, classical"
                     + ("" if checks["rows"] else f" (a street's: at least "
                        f"{100 * ROW_FRACTION:g} %)"))
    elif reversed_frames:
        parts.append(f"two rows in {len(reversed_frames)} frames, but reversed (counter-clockwise "
                     "on the left of the flow): not what a body sheds")
    else:
        parts.append(f"no frame with {STREET_CORES} or more cores in two rows of opposite "
                     f"signs within {WAKE_HALF_WIDTH:g} D of the wake axis")
    if np.isfinite(convection):
        parts.append(f"the wake's pattern travels at {convection:.2g} U beyond "
                     f"{formation_length:.2g} D" + ("" if checks["convection"] else
                     f" (a street's: {CONVECTION_RANGE[0]:g}-{CONVECTION_RANGE[1]:g} U)"))
    if not checks["steady"] and np.isfinite(steadiness):
        parts.append(f"the incoming flow is not steady after the wake formed: its speed 1-3 D "
                     f"ahead varies by ±{100 * steadiness:.0f} % (at most "
                     f"±{100 * FLOW_STEADINESS:g} %)")
    if found:
        parts.append(f"shedding at {shedding.frequency:.3g} ± {shedding.stderr:.2g} Hz, "
                     f"St = {strouhal:.3g} ± {details['probe_strouhal_stderr']:.2g}"
                     + ("" if confirmed else "; the mirrored probes do not confirm it")
                     + ("" if felt else "; the obstacle's lift does not oscillate at it"
                        + (f" (one of {details['lift_detection_amplitude_N']:.2g} N there "
                           "would be seen in its noise)"
                           if "lift_detection_amplitude_N" in details else "")))
    elif shedding is None:
        parts.append("too few probe samples after the wake formed (t >= 5 D/U): no frequency")
    elif shedding.significance == 0:
        parts.append("the probe's transverse velocity does not vary: no shedding")
    else:
        parts.append(f"no shedding frequency at the probe (peak {shedding.significance:.1f}× the "
                     f"background, {shedding.cycles:.1f} cycles; needs {PEAK_SIGNIFICANCE:g}× "
                     f"and {MIN_CYCLES})")
    if "lift_frequency_hz" in details:
        parts.append(f"lift at {details['lift_frequency_hz']:.3g} Hz (peak "
                     f"{details['lift_peak_significance']:.1f}× the background)")
    return Verdict("von_karman", passed, strouhal if found else np.nan, "1", "; ".join(parts),
                   details)


def half_strouhal(times, signal, diameter, speed):
    """St = f D / U of the dominant frequency of each half of the probe's record, and their
    drift, second over first − 1 (NaN where a half has none): the fit's standard error is a
    stationary sinusoid's; the halves show whether the shedding was stationary."""
    half = len(times) // 2
    strouhal = []
    for part in (slice(None, half), slice(half, None)):
        peak = dominant_frequency(times[part], signal[part])
        strouhal.append(peak.frequency * diameter / speed
                        if peak is not None and peak.significance > 0 else np.nan)
    return {"probe_first_half_strouhal": strouhal[0], "probe_second_half_strouhal": strouhal[1],
            "probe_half_drift": strouhal[1] / strouhal[0] - 1}


def _convection(cores_per_frame, times, geometry, periods):
    """Median speed along the flow, relative to the obstacle and in units of U, of the tracks
    of wake cores that last at least three frames (NaN if none): a core moves at most about
    U between frames, which bounds the jump of a track."""
    step = float(np.median(np.diff(times))) if len(times) > 1 else 0.0
    speeds = []
    for track in track_cores(cores_per_frame, max_jump=geometry.speed * step, periods=periods):
        if len(track) < 3:
            continue
        frames = np.array([frame for frame, _ in track])
        s = [(np.array([c.x, c.y]) - geometry.centre[f]) @ geometry.along for f, c in track]
        speeds.append(line_fit(times[frames], s).slope / geometry.speed)
    return float(np.median(speeds)) if speeds else np.nan


def _found_at(peak, target, times):
    """Whether a signal's dominant frequency ``peak`` (or None) is valid and agrees with
    ``target``'s (:func:`_agree`)."""
    return bool(peak is not None and peak.valid and _agree(peak, target, times))


def _agree(a, b, times):
    """Two frequencies agree within three combined standard errors or one periodogram bin."""
    return abs(a.frequency - b.frequency) <= max(3 * np.hypot(a.stderr, b.stderr),
                                                 1.0 / float(np.ptp(times)))


def two_way_force(ds, obstacle, diameter=None, blocks=5, geometry=None):
    """Two-way forces: the fluid pushes back on ``obstacle`` (the paper's feedback, §3.1).

    Drag: the mean of the obstacle's total force (``group_force_*``) along
    the relative flow of :func:`wake`, over the frames after the wake has formed
    (:func:`wake_formed`, the frames every other wake number is read on) or over the run's
    second half where that is longer (a body moved for a short run), with
    its standard error from ``blocks`` block means (the force is correlated
    in time); passes when the drag is positive and at least 3 standard errors.
    Also the lift (mean and rms across the flow), the mean torque and the
    drag coefficient C_d = F / (½ ρ U² D), ρ the fluid's mass per area. ``geometry``: the
    result's :func:`wake` of ``obstacle``, if already built.
    """
    if "group_force_x" not in ds:
        raise ResultError("the result has no group forces (it was written before mifluid stored "
                         "them): run the scene again")
    geometry = geometry if geometry is not None else wake(ds, obstacle, diameter)
    index = trajectory.group_index(ds, obstacle)
    times = ds["time"].values
    averaged = wake_formed(times, geometry) | (np.arange(len(times)) >= len(times) // 2)
    drag_series = force_along(ds, obstacle, geometry.along)[averaged]
    lift_series = force_along(ds, obstacle, geometry.across)[averaged]
    means = [chunk.mean() for chunk in np.array_split(drag_series, blocks) if len(chunk)]
    drag = float(drag_series.mean())
    stderr = float(np.std(means, ddof=1) / np.sqrt(len(means))) if len(means) > 1 else np.inf
    liquid = trajectory.group_mask(ds, geometry.fluid)
    area = float(np.prod(trajectory.box(ds).length[:2]))
    density = float(ds["mass"].values[liquid].sum()) / area
    coefficient = drag / (0.5 * density * geometry.speed ** 2 * geometry.diameter)
    details = {"drag_N": drag, "drag_stderr_N": stderr, "lift_mean_N": float(lift_series.mean()),
               "lift_rms_N": float(lift_series.std()), "flow_speed_m_s": geometry.speed,
               "diameter_m": geometry.diameter, "drag_coefficient": coefficient,
               "averaged_from_s": float(times[averaged][0])}
    if "group_torque" in ds:
        details["torque_mean_N_m"] = float(ds["group_torque"].values[index, averaged].mean())
    passed = bool(drag > 0 and drag >= 3 * stderr)
    reason = (f"the fluid pushes back on {obstacle}: drag {drag:.3g} ± {stderr:.2g} N at "
              f"{geometry.speed:.3g} m/s (C_d = {coefficient:.3g})" if passed else
              f"no significant drag on {obstacle}: {drag:.3g} ± {stderr:.2g} N")
    return Verdict("two_way_force", passed, drag, "N", reason, details)


def _frequency_details(details, name, frequency, diameter, speed):
    if frequency is None:
        return
    details.update({f"{name}_frequency_hz": frequency.frequency,
                    f"{name}_frequency_stderr_hz": frequency.stderr,
                    f"{name}_peak_significance": frequency.significance,
                    f"{name}_cycles": frequency.cycles, f"{name}_valid": frequency.valid,
                    f"{name}_strouhal": frequency.frequency * diameter / speed,
                    f"{name}_strouhal_stderr": frequency.stderr * diameter / speed})


def contact_distance(scene, obstacle, fluid):
    """Largest proximity threshold between ``obstacle`` and any group of ``fluid`` (m)."""
    distance = 0.0
    for interaction in scene.get("interactions", {}).values():
        for a, b in interaction.get("between", []):
            if {a, b} & {obstacle} and ({a, b} - {obstacle}) & set(fluid):
                distance = max(distance, interaction.get("de0", 0.0), interaction.get("dv0", 0.0))
    return distance

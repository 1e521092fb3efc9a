"""Signals shared by the criteria and the figures: means that ignore NaN, the least-squares
line, the periodogram, the dominant frequency of a record and the growth rate of an
exponential stretch.

A figure and a table row that show the same record call the same function here, so they show
the same frequency.
"""

import warnings
from dataclasses import dataclass

import numpy as np
from scipy import optimize, special

from .thresholds import GROWTH_WINDOW, MIN_CYCLES, PEAK_SIGNIFICANCE


def nanmean(values, axis=None, keepdims=False):
    """Mean of the finite entries (NaN, without a warning, where there are none)."""
    values = np.asarray(values, float)
    finite = np.isfinite(values)
    total = np.where(finite, values, 0.0).sum(axis, keepdims=keepdims)
    with np.errstate(invalid="ignore", divide="ignore"):
        return total / finite.sum(axis, keepdims=keepdims)


@dataclass
class Line:
    """A least-squares line y = ``intercept`` + ``slope`` x, the slope's standard error
    ``stderr`` and Pearson's ``rvalue``."""
    slope: float
    intercept: float
    stderr: float
    rvalue: float


def line_fit(x, y):
    """The ordinary least-squares line of y on x (at least two distinct x): slope
    b = Σ(x − x̄)(y − ȳ) / Σ(x − x̄)², r = Σ(x − x̄)(y − ȳ) / √(Σ(x − x̄)² Σ(y − ȳ)²) (0 if y is
    constant), standard error √((1 − r²) Σ(y − ȳ)² / Σ(x − x̄)² / (n − 2)) (0 for two points),
    as scipy.stats.linregress gives them."""
    x, y = np.asarray(x, float), np.asarray(y, float)
    dx, dy = x - x.mean(), y - y.mean()
    sxx, syy, sxy = float(dx @ dx), float(dy @ dy), float(dx @ dy)
    slope = sxy / sxx
    r = min(1.0, max(-1.0, sxy / np.sqrt(sxx * syy))) if syy > 0 else 0.0
    stderr = float(np.sqrt((1.0 - r * r) * syy / sxx / (len(x) - 2))) if len(x) > 2 else 0.0
    return Line(slope, float(y.mean() - slope * x.mean()), stderr, r)


def detrended(values):
    """``values`` less their least-squares line over the sample index."""
    index = np.arange(len(values), dtype=float)
    line = line_fit(index, values)
    return values - (line.intercept + line.slope * index)


def periodogram(times, values):
    """(frequencies in Hz, power) of a uniformly sampled signal ``values`` at ``times`` (s):
    NaN samples interpolated, the linear trend removed, a Hann window; None if fewer than 8
    samples are finite."""
    times, values = np.asarray(times, float), np.asarray(values, float)
    finite = np.isfinite(values)
    if finite.sum() < 8:
        return None
    values = np.interp(times, times[finite], values[finite])
    power = np.abs(np.fft.rfft(detrended(values) * np.hanning(len(values)))) ** 2
    return np.fft.rfftfreq(len(values), float(np.median(np.diff(times)))), power


def peak_significance(power, peak):
    """The power of bin ``peak`` over the mean power of the other bins of a periodogram, the
    mean (bin 0) and ±2 bins about the peak excluded (inf where none is left)."""
    others = np.ones(len(power), bool)
    others[0] = False
    others[max(peak - 2, 0):peak + 3] = False
    return power[peak] / power[others].mean() if others.any() else np.inf


@dataclass
class Frequency:
    """A dominant frequency: ``frequency`` ± ``stderr`` (Hz), peak ``significance``, ``cycles``."""
    frequency: float
    stderr: float
    significance: float
    cycles: float

    @property
    def valid(self):
        return self.significance >= PEAK_SIGNIFICANCE and self.cycles >= MIN_CYCLES


def dominant_frequency(times, values):
    """The dominant frequency of a uniformly sampled signal, with its standard error.

    The :func:`periodogram` gives the peak and
    its significance (power over the mean power of the other bins, ±2 bins
    around the peak excluded); a least-squares fit of a sinusoid plus a
    linear trend, started at the peak, gives the frequency and its standard
    error. NaN samples are interpolated; None if fewer than 8 are finite.
    """
    times, values = np.asarray(times, float), np.asarray(values, float)
    finite = np.isfinite(values)
    if finite.sum() < 8:
        return None
    values = np.interp(times, times[finite], values[finite])
    if np.ptp(detrended(values)) <= 1e-12 * max(np.abs(values).max(), 1e-300):
        return Frequency(np.nan, np.nan, 0.0, 0.0)       # no variation: no frequency
    freqs, power = periodogram(times, values)
    peak = 1 + int(np.argmax(power[1:]))
    significance = peak_significance(power, peak)
    guess = freqs[peak]
    if 1 <= peak < len(power) - 1:                       # parabolic refinement on ln P
        a, b, c = np.log(power[peak - 1:peak + 2] + 1e-300)
        if a - 2 * b + c < 0:
            guess += 0.5 * (a - c) / (a - 2 * b + c) * (freqs[1] - freqs[0])
    centred = times - times.mean()

    def model(t, sine, cosine, frequency, offset, slope):
        phase = 2 * np.pi * frequency * t
        return sine * np.sin(phase) + cosine * np.cos(phase) + offset + slope * t

    basis = np.stack([np.sin(2 * np.pi * guess * centred), np.cos(2 * np.pi * guess * centred),
                      np.ones_like(centred), centred], axis=1)
    start = np.linalg.lstsq(basis, values, rcond=None)[0]
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("error", optimize.OptimizeWarning)
            popt, pcov = optimize.curve_fit(model, centred, values,
                                            p0=[start[0], start[1], guess, start[2], start[3]])
        frequency, stderr = abs(popt[2]), float(np.sqrt(pcov[2, 2]))
    except (RuntimeError, optimize.OptimizeWarning):
        frequency, stderr = guess, float(freqs[1] - freqs[0])
    return Frequency(float(frequency), stderr, float(significance),
                     float(frequency * (times[-1] - times[0])))


def exponential_stretch(times, amplitude, noise, window=GROWTH_WINDOW):
    """Growth rate of ``amplitude`` over its clean exponential stretch (see GROWTH_WINDOW).

    ``noise``: the amplitude's noise level per frame, so that ln A has the
    standard deviation noise / A. Every run of at least ``window``
    consecutive resolved frames (A² ≥ PEAK_SIGNIFICANCE noise²) is fitted
    with ln A = a + σ t by weighted least squares; the longest run whose χ²
    is below the 95 % quantile for its degrees of freedom (one exponential
    within the noise) is kept. Returns (σ, its standard error, first frame,
    last frame), or NaNs if no run qualifies.
    """
    times, amplitude = np.asarray(times, float), np.asarray(amplitude, float)
    noise = np.maximum(np.asarray(noise, float), 1e-12 * np.abs(amplitude))
    resolved = (amplitude > 0) & (amplitude ** 2 >= PEAK_SIGNIFICANCE * noise ** 2)
    log = np.log(np.where(resolved, amplitude, 1.0))
    weight = np.where(resolved, (amplitude / np.where(resolved, noise, 1.0)) ** 2, 0.0)
    best, best_key = (np.nan, np.nan, 0, 0), None
    for start in range(len(times)):
        for stop in range(start + window - 1, len(times)):
            if not resolved[start:stop + 1].all():
                break
            w, t, y = weight[start:stop + 1], times[start:stop + 1], log[start:stop + 1]
            t_mean, y_mean = np.average(t, weights=w), np.average(y, weights=w)
            spread = np.sum(w * (t - t_mean) ** 2)
            slope = np.sum(w * (t - t_mean) * (y - y_mean)) / spread
            chi2 = np.sum(w * (y - y_mean - slope * (t - t_mean)) ** 2)
            if chi2 > special.chdtri(len(t) - 2, 0.05):
                continue
            key = (len(t), -1.0 / np.sqrt(spread))
            if best_key is None or key > best_key:
                best_key, best = key, (slope, 1.0 / np.sqrt(spread), start, stop)
    return best

"""Thresholds of the phenomenon criteria, each stated once with its reason (none is tuned per case).

- ``CROSSING_BAND = (1/4, 3/4)``: the colour c (local fraction of one layer)
  counts as one layer below 1/4 and as the other above 3/4; a crossing of the
  interface goes from one to the other, so mixing noise around 1/2 is not a
  crossing.
- An interface *overturns* where a column crosses it more often than a
  column typically did at the first frame (the median over the columns that
  crossed it at all: 1 for two layers, 2 for a jet), over a width of at least
  the kernel support 2h (the same resolution limit as a vortex core,
  :mod:`mifluid.analysis.vortices`).
- ``ROW_CORES = 2``: a *row* has at least two cores.
- ``GROWTH_WINDOW = 5``: a mode's growth rate is the log-linear slope over
  the longest stretch of at least five consecutive frames before its peak
  that one exponential fits within the noise (χ² below its 95 % quantile):
  the exponential phase, ending where saturation bends the curve. The noise
  is the amplitude of the other modes; only frames where the mode stands out
  of it (``PEAK_SIGNIFICANCE``) count.
- ``PEAK_SIGNIFICANCE = 10``: a spectral peak is a frequency if its power is
  10 times the mean power of the rest of the spectrum (for Gaussian noise a
  bin exceeds that with probability e^−10 ≈ 5·10^−5).
- ``MIN_CYCLES = 3``: fewer than three periods in the record is not a
  frequency.
- ``WAKE_HALF_WIDTH = 2``: the wake is the region behind the obstacle within
  two diameters of its centreline (a Kármán street's rows lie near ±0.3 of
  the vortex spacing, about ±0.6 D).
- ``WAKE_FORMATION = 5``: shedding frequencies are measured once the fluid
  has travelled five diameters past the obstacle (t ≥ 5 D / U): before, the
  wake is still forming and its start-up transient dominates the spectrum.
- ``FRONT_SIGMAS = 5``: a density front is a slab 5 standard deviations
  (Poisson or measured, whichever is larger) above the initial median.
- ``MOMENTUM_TOLERANCE = 1e-6``: the free masses' momentum balances what was
  given to them when the residual is below a millionth of the momentum
  exchanged (round-off over 10^5 steps is about 10^−10 of it).
- ``FEEDBACK_SHARE = 0.1``: an object's motion changed with the fluid when
  its centre moved at least a tenth of its own size away from where it went
  in the reference fluid (a change a figure shows).
- ``DISSIPATION_FRACTION = 0.05``: dissipation is present when at least 5 %
  of the energy put in (initial plus work of driven masses) is lost. A run
  without viscosity loses less than 1 % (measured in tests/test_phenomena.py).
"""

CROSSING_BAND = (0.25, 0.75)
ROW_CORES = 2
GROWTH_WINDOW = 5
PEAK_SIGNIFICANCE = 10.0
MIN_CYCLES = 3
WAKE_HALF_WIDTH = 2.0
WAKE_FORMATION = 5.0
FRONT_SIGMAS = 5.0
DISSIPATION_FRACTION = 0.05
MOMENTUM_TOLERANCE = 1e-6
FEEDBACK_SHARE = 0.1

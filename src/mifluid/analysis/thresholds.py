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
- ``STREET_CORES = 3``: a street's two rows show at least three cores in all behind the
  body (each side of one sign, the two opposite). A row's vortices are U_c / f apart, 4.6 D
  for the same-box Navier-Stokes street of E3_street (St 0.18, U_c 0.82 U), so between
  0.5 D and a band 7 D behind one row holds one or two: the Navier-Stokes street sampled
  onto particles had three or more in 87-97 % of its frames, two per side in 52-60 %.
- ``WAKE_CORE_DOMINANCE = 1.3``, ``WAKE_CORE_RADIUS = 0.25``: a shed vortex is a core whose
  rotation dominates its strain by 1.3 (not the 2 of an isolated vortex,
  mifluid.analysis.vortices) and at least a quarter of D across. A street's cores are
  strained by their neighbours: the Navier-Stokes street of E3_street's box at Re 82
  (lattice Boltzmann, 20 cells across D) sampled onto 20,000 particles measures 1.3-1.8
  within 3 D of the body and 1.7-2.3 beyond (10-90 % of its cores), radius 0.5-0.9 D; at
  2 half its cores were lost and no frame had a street. Plain shear measures 0.95-1.15, and
  the small regions sampling noise makes in a weakly sheared channel up to 1.56, at the
  kernel support's radius (0.15 D at E3_street's smoothing): the radius keeps them out.
- ``ROW_FRACTION = 0.5``: a street's rows are a lasting pattern: they are seen in at least
  half the frames after the wake has formed. One frame is a coincidence (the street of
  re60 and re80 without a band passed on 2 frames of about 200, issue 41).
- ``KH_BOX_FRACTION = 0.5``: a roll-up is a row of eddies, so its dominant
  wavelength along the layer is at most half the box (two or more waves fit);
  a dominant mode of the box's own length is the head of a slug or the box's
  shape, not Kelvin-Helmholtz eddies. The wavelength is also reported against
  the most unstable one of the tanh layer, 2π δω / 0.889 ≈ 7.07 δω.
- ``KH_OVERTURN_FRACTION = 0.1``: a billow folds the interface over a part of its
  wavelength that grows with it, so the overturned stretch must be at least a
  tenth of the dominant wavelength. Set between the two cases known: the weakly
  folded interface of the synthetic roll-up (a fold over 22 % of λ analytically,
  17 % on the grid; tests/test_phenomena.py) and a seeded layer in E3's fluid
  whose seed never grew, a flat wave with particles diffusing across it (0.18 m
  of a 2.84 m wave, 6 %, with a row of noise cores along it; docs/criteria.md).
- ``GROWTH_WINDOW = 5``: a mode's growth rate is the log-linear slope over
  the longest stretch of at least five consecutive frames before its peak
  that one exponential fits within the noise (χ² below its 95 % quantile):
  the exponential phase, ending where saturation bends the curve. The noise
  is the amplitude of the other modes; only frames where the mode stands out
  of it (``PEAK_SIGNIFICANCE``) count.
- ``PEAK_SIGNIFICANCE = 10``: a spectral peak is a frequency if its power is
  10 times the mean power of the rest of the spectrum (for Gaussian noise a
  bin exceeds that with probability e^−10 ≈ 5·10^−5).
- ``MIN_CYCLES = 5``: fewer than five periods in the record is not a
  frequency: with three, red noise in an unsteady record passed the
  significance test (E4 small_slow, St 1.16, its frequency wandering by a
  factor two between 5 s windows).
- ``WAKE_HALF_WIDTH = 1``: a Kármán street's rows lie within about one
  diameter of the wake axis (±0.3 of the vortex spacing, about ±0.6 D behind
  a cylinder); cores farther out are the walls' or the far field's (in E3 the
  walls' boundary-layer vorticity sat 1.2 D from the axis).
- ``CONVECTION_RANGE = (0.5, 0.95)``: shed vortices travel downstream at a
  fraction of U (about 0.8-0.9 U behind a cylinder; Williamson 1996); cores
  that stand still or outrun the flow are not a street. The speed is the phase speed of
  the transverse velocity's shedding component along the wake axis, read from where its
  amplitude peaks (the end of the formation region, where the vortices leave) down to
  where it has fallen to ``PHASE_AMPLITUDE = 0.5`` of the peak (the street's own extent,
  before it decays into the far wake), over at least ``PHASE_SPAN = 1`` D (a quarter of a
  street's wavelength, 4.3 D at St 0.2 and 0.85 U: a slope over less is read from a few
  grid points). Not the cores' tracks: a thermal wake's cores are missed in many
  frames downstream (E3_street's Re 84 refreshed run: 79-90 % of the cores 4-9 D behind
  had no core of their sign within U Δt in the frame before), so fast tracks break under
  three frames and the slow tracks of the formation region made the median (0.42 U against
  a phase speed of 0.84 U; docs/criteria.md).
- ``WAKE_VORTICITY_NOISE = 1``: a wake is judged on a field whose thermal vorticity noise
  (:func:`mifluid.analysis.fields.thermal_vorticity_noise`, from the fluid's measured
  granular temperature) is at most the wake's vorticity scale U / D; a noisier field is
  smoothed to that (h grows as the noise's square root). U / D is the street's own scale:
  each separating layer sheds vorticity at about U²/2 per unit time, a vortex per half period
  1 / 2f then carries Γ ≈ U² / 4f = U D / (4 St) ≈ 1.2 U D at St 0.2 (about half survives the
  cancellation between the layers), over a core of 0.25-0.5 D radius: a mean vorticity
  Γ / (π a²) of about 1-6 U / D. At the particles' own smoothing the thermal street of
  E3_street (Re 79) had a noise of 1.85 U / D, and only the near wake's cores were found
  (docs/criteria.md).
- ``FLOW_STEADINESS = 0.1``: a shedding frequency is St U / D only in a
  steady flow: the incoming flow's speed (the fluid 1-3 D ahead of the body) may vary by
  at most ±10 % over the analysis window (an undriven channel flow that slows down fails,
  and so does a wake that comes round a periodic box to the body; a held bulk speed is
  steady by construction, so it is not what is read).
- ``PROBE_OFFSET = 0.5``: two probes half a diameter to either side of the
  axis must find the frequency of the axis probe (within three combined
  standard errors or one periodogram bin): a street passes all three. Where
  the obstacle's lift has a dominant frequency it must be the probes' by the
  same test: a body that sheds alternately feels an alternating lift at f (and
  its drag at 2 f; Williamson 1996). Behind a fixed body the lift must have one: no
  frequency fails; behind a free or driven body a lift without one (the noise of its own
  motion) contradicts nothing. E3_street's second seed at Re 84 had
  probes at St 0.165 and a lift at 0.215: its first half shed at 0.213 (probes
  and lift), its second at 0.161 (probes only), a wake that changed its mode.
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
- ``HEX_ORDER = 0.7``: a particle is locally crystalline when its bond order |ψ6|
  (six nearest neighbours) exceeds 0.7: a triangular lattice vibrating by 10 % of its
  spacing keeps |ψ6| near 0.9, a random arrangement gives 0.3-0.4 (both measured on
  synthetic cases in tests/test_state.py); 0.7 is the value the issue's measurements of
  E3's recrystallising fluid used.
- ``CRYSTAL_FRACTION = 0.5``: a solid is a crystal when at least half its particles are
  locally crystalline, a glass otherwise.
- ``LINDEMANN = 0.033``: the dynamic Lindemann parameter γ_L of a 2D solid stays below
  about 0.033 as the lag grows, and a fluid's passes it and keeps growing (Zahn & Maret,
  PRL 85 3656, 2000, colloidal crystals at melting): above it, neighbours have parted.
- ``GAS_ENERGY_RATIO = 1``: a fluid is a gas when the kinetic energy of its velocity
  fluctuations exceeds the elastic energy of its contacts (per mass): collisions, not a
  contact network, then carry its momentum.
- ``DISSIPATION_FRACTION = 0.05``: dissipation is present when at least 5 %
  of the energy put in (initial plus work of driven masses) is lost. A run
  without viscosity loses less than 1 % (measured in tests/test_phenomena.py).
"""

CROSSING_BAND = (0.25, 0.75)
ROW_CORES = 2
ROW_FRACTION = 0.5
STREET_CORES = 3
WAKE_CORE_DOMINANCE = 1.3
WAKE_CORE_RADIUS = 0.25
KH_BOX_FRACTION = 0.5
KH_OVERTURN_FRACTION = 0.1
GROWTH_WINDOW = 5
PEAK_SIGNIFICANCE = 10.0
MIN_CYCLES = 5
WAKE_HALF_WIDTH = 1.0
CONVECTION_RANGE = (0.5, 0.95)
PHASE_AMPLITUDE = 0.5
PHASE_SPAN = 1.0
WAKE_VORTICITY_NOISE = 1.0
FLOW_STEADINESS = 0.1
PROBE_OFFSET = 0.5
WAKE_FORMATION = 5.0
FRONT_SIGMAS = 5.0
DISSIPATION_FRACTION = 0.05
MOMENTUM_TOLERANCE = 1e-6
FEEDBACK_SHARE = 0.1
HEX_ORDER = 0.7
CRYSTAL_FRACTION = 0.5
LINDEMANN = 0.033
GAS_ENERGY_RATIO = 1.0

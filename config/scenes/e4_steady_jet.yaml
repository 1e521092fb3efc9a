# E4_jet in the regime of a roll-up (docs/model.md, "Regimes"): a plane jet of
# E3's fluid (the paper's buffer pressure and thresholded viscosity between all
# particles) held at a steady speed in a medium of the same fluid that starts,
# and is held on average, at rest.
#
# Choices, each with its reason:
# - a temporal plane jet in a box periodic in x and y: no walls to take its
#   momentum and no open side for the pressurised fluid to drain through (a
#   source with an outflow empties the medium at its sound speed);
# - held steady by three bands of uniform body force (forcing with a region):
#   the masses in the jet's strip are held at mean U along x, those beside it
#   at mean 0, so the jet neither decays by viscosity nor drags the medium
#   along; the force in each band is adjusted every step and booked as work in;
# - width w = 0.8 m and U = 0.11 m/s, from the regime measured in this fluid
#   (`mifluid characterize`: c = 0.19 m/s, nu = 1.4e-3 m²/s at this shear):
#   U / c = 0.58 (the edges' convective Mach 0.29) and U w / nu = 63;
# - tanh edges of vorticity thickness δω = 0.2 m (initial_flow, the medium's
#   -U/2 and the jet's +U/2 shifted by U/2), 1.0 m of medium on each side;
# - the box four most unstable wavelengths of the edges long, 2π δω / 0.889 =
#   1.41 m (Michalke 1964; 4 x 1.42 m, whole lattice rows), seeded there with
#   ε = 5 % of U: the criterion needs a wavelength of at most half the box, and
#   in a box two of them long (2.84 m) the jet's edges rolled up (7 cores, an
#   overturn over 2.5 m) into a flapping at the box's own length;
# - 4 cm lattice: 20 particles across the jet, 5 across an edge;
# - 190 s: 26 flow times w / U, 20 inviscid growth times δω / (0.190 U).
name: e4_steady_jet
description: a plane jet held steady in a medium that starts at rest
dimension: 2
time_step: 1/1050 s
duration: 190 s
output_interval: 1 s
seed: 1
box:
  lower: [0 m, 0 m]
  upper: [5.68 m, 2.8 m]
  periodic: [true, true]
groups:
  jet:
    mass: 0.05 kg
    place: {type: lattice, lower: [0.02 m, 1.02 m], upper: [5.68 m, 1.79 m], spacing: 4 cm,
            jitter: 2 mm}
    velocity: [0.055 m/s, 0 m/s]
  medium:
    mass: 0.05 kg
    place: {type: lattice, lower: [0.02 m, 0.02 m], upper: [5.68 m, 2.8 m], spacing: 4 cm,
            jitter: 2 mm, holes: [{type: box, lower: [0 m, 1.0 m], upper: [5.68 m, 1.8 m]}]}
    velocity: [0.055 m/s, 0 m/s]
initial_flow:
  type: double_shear_layer
  groups: [jet, medium]
  lower: 1.0 m
  upper: 1.8 m
  difference: 0.11 m/s
  thickness: 0.2 m
  seed: 0.05
  wavelength: 1.42 m
forcing:
  jet:                        # the jet's strip, held at U
    groups: [jet, medium]
    axis: x
    velocity: 0.11 m/s
    region: {lower: [0 m, 1.0 m], upper: [5.68 m, 1.8 m]}
  below:                      # the medium beside it, held at rest on average
    groups: [jet, medium]
    axis: x
    velocity: 0 m/s
    region: {lower: [0 m, 0 m], upper: [5.68 m, 1.0 m]}
  above:
    groups: [jet, medium]
    axis: x
    velocity: 0 m/s
    region: {lower: [0 m, 1.8 m], upper: [5.68 m, 2.8 m]}
interactions:
  pressure:                   # A.2 between all fluid particles: the paper's pressure
    type: buffer
    between: [[jet, jet], [jet, medium], [medium, medium]]
    k: 0.15 N/m
    de0: 9 cm
  viscous:                    # A.3 between all fluid particles
    type: viscous
    between: [[jet, jet], [jet, medium], [medium, medium]]
    z: 5.0 N*s/m
    dv0: 3.5 cm

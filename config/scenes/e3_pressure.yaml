# E3 (paper 2.2.2): pressure. Every pair of fluid particles has a broad, soft
# thresholded elastic repulsion (A.2, the paper's de0 = 9 cm, k = 0.15 N/m)
# beside the thresholded viscosity (A.3); the fluid is confined by loose
# visco-elastic buffers (A.4) to rows of fixed wall masses, and flows past a
# fixed obstacle. Variants in config/config.yaml: viscous only (no pressure),
# pressure only (no viscosity). The paper: viscosity alone gives no Von
# Karman street; with pressure, a street, dissipation and shock propagation.
#
# Choices where the paper is silent (each with its reason):
# - a channel 3.0 m x 1.2 m, periodic in x (the flow leaving on the right comes
#   back on the left: no sources needed), walls at y = 0 and y = 1.2 m;
# - fluid on a 4 cm square lattice (about 2,100 masses): about 16 neighbours
#   inside de0, so repulsions superimpose into a pressure, as the paper says;
# - uniform initial flow U = 0.6 m/s: no force drives it, so it slows down as
#   the obstacle takes momentum (a few per cent over the run);
# - obstacle: a ring of 16 fixed masses of radius 10 cm at x = 0.6 m, with an
#   A.4 contact of 5 cm: about 0.3 m across as the fluid sees it; the lattice
#   leaves a hole of 16 cm there so that no particle starts inside;
# - wall buffers k = 0.5 N/m, de0 = 6 cm: loose, as the paper asks, so that the
#   walls do not launch shock waves.
name: e3_pressure
description: a confined fluid with buffer pressure flowing past a fixed obstacle
dimension: 2
time_step: 1/1050 s
duration: 8 s
output_interval: 0.05 s
seed: 1
box:
  lower: [0 m, -0.1 m]
  upper: [3.0 m, 1.3 m]
  periodic: [true, false]
groups:
  fluid:
    mass: 0.05 kg
    place: {type: lattice, lower: [0.02 m, 0.06 m], upper: [3.0 m, 1.14 m], spacing: 4 cm,
            jitter: 2 mm, holes: [{type: disc, center: [0.6 m, 0.6 m], radius: 16 cm}]}
    velocity: [0.6 m/s, 0 m/s]
  floor:
    mass: 1 kg
    motion: fixed
    place: {type: lattice, lower: [0.01 m, 0 m], upper: [3.0 m, 0 m], spacing: 2 cm}
  ceiling:
    mass: 1 kg
    motion: fixed
    place: {type: lattice, lower: [0.01 m, 1.2 m], upper: [3.0 m, 1.2 m], spacing: 2 cm}
  obstacle:
    mass: 1 kg
    motion: fixed
    place: {type: ring, center: [0.6 m, 0.6 m], radius: 10 cm, count: 16}
interactions:
  pressure:                   # A.2 between all fluid particles: the paper's pressure
    type: buffer
    between: [[fluid, fluid]]
    k: 0.15 N/m
    de0: 9 cm
  viscous:                    # A.3 between all fluid particles
    type: viscous
    between: [[fluid, fluid]]
    z: 5.0 N*s/m
    dv0: 3.5 cm
  confinement:                # A.4, loose: the walls
    type: visco_elastic_buffer
    between: [[fluid, floor], [fluid, ceiling]]
    k: 0.5 N/m
    de0: 6 cm
    z: 0.5 N*s/m
    dv0: 6 cm
  obstacle:                   # A.4: the obstacle pushes the fluid and feels it back
    type: visco_elastic_buffer
    between: [[fluid, obstacle]]
    k: 2 N/m
    de0: 5 cm
    z: 1 N*s/m
    dv0: 5 cm

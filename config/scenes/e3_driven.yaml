# E3/E4 in the regime of a Kármán street (docs/model.md, "Regimes"): E3's fluid
# (the paper's buffer pressure and thresholded viscosity between all particles)
# driven past a fixed cylinder, subsonic, with no walls.
#
# Choices, each with its reason:
# - doubly periodic 3.2 m x 1.6 m: no walls to take momentum; the cylinder's
#   periodic images are 4 D apart across the flow (blockage D/H = 1/4, stated in
#   the table: confinement raises St) and the wake has 7 D to decay before it
#   comes back (config/config.yaml's full profile: 4.8 m x 2.4 m, D/H = 1/6);
# - the mean velocity of the fluid held at U along x (forcing): a steady driven
#   flow whose work is booked as energy put in;
# - U = 0.05 m/s: E3's fluid carries sound at about 0.18 m/s (`mifluid
#   characterize`), so Ma is about 0.27 (E3's own 0.6 m/s is Mach 3); 280 s is
#   35 flow times D / U;
# - cylinder D = 0.4 m as the fluid sees it (a ring of 24 fixed masses of radius
#   15 cm with E3's 5 cm contact): 10 particles across at 4 cm spacing;
# - the flow starts uniform; the wake forms within about 10 D / U and then sheds
#   with a period near D / (0.2 U), 40 s;
# - a dye: the particles of a strip upstream of the cylinder (x < 0.4 m, within
#   0.95 D of its axis) are a group of their own, the same fluid in every
#   interaction and held with it, so that the refinement can render them alone
#   (the paper's marking particles).
name: e3_driven
description: E3's fluid driven past a cylinder in a doubly periodic box, subsonic
dimension: 2
time_step: 1/1050 s
duration: 280 s
output_interval: 0.5 s
seed: 1
box:
  lower: [0 m, 0 m]
  upper: [3.2 m, 1.6 m]
  periodic: [true, true]
groups:
  fluid:
    mass: 0.05 kg
    place: {type: lattice, lower: [0.02 m, 0.02 m], upper: [3.2 m, 1.6 m], spacing: 4 cm,
            jitter: 2 mm, holes: [{type: disc, center: [0.8 m, 0.8 m], radius: 21 cm},
                                  {type: box, lower: [0 m, 0.41 m], upper: [0.4 m, 1.19 m]}]}
    velocity: [0.05 m/s, 0 m/s]
  dye:
    mass: 0.05 kg
    place: {type: lattice, lower: [0.02 m, 0.42 m], upper: [0.4 m, 1.19 m], spacing: 4 cm,
            jitter: 2 mm}
    velocity: [0.05 m/s, 0 m/s]
  obstacle:
    mass: 1 kg
    motion: fixed
    place: {type: ring, center: [0.8 m, 0.8 m], radius: 15 cm, count: 24}
interactions:
  pressure:                   # A.2 between all fluid particles: the paper's pressure
    type: buffer
    between: [[fluid, fluid], [fluid, dye], [dye, dye]]
    k: 0.15 N/m
    de0: 9 cm
  viscous:                    # A.3 between all fluid particles
    type: viscous
    between: [[fluid, fluid], [fluid, dye], [dye, dye]]
    z: 5.0 N*s/m
    dv0: 3.5 cm
  obstacle:                   # A.4: the obstacle pushes the fluid and feels it back
    type: visco_elastic_buffer
    between: [[fluid, obstacle], [dye, obstacle]]
    k: 2 N/m
    de0: 5 cm
    z: 1 N*s/m
    dv0: 5 cm
forcing:
  flow:
    groups: [fluid, dye]
    axis: x
    velocity: 0.05 m/s

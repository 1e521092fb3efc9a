# A Kármán street inside its regime (issue 25): E3's fluid made a liquid by a temperature,
# its damping softened, driven past a rough cylinder of 20 particles across.
#
# Choices, each with its reason (measured with `mifluid characterize` at this step):
# - E3's pressure (buffers k 0.15 N/m within 9 cm) and viscous pairs within 3.5 cm, with
#   z 0.2 N*s/m instead of 5 and a temperature kT = 1e-5 J (DPD's random force): at zero
#   temperature E3's fluid is a soft solid (a yield stress, slip at the wall); with the
#   temperature it flows as a liquid with no yield stress within error, and the weaker damping
#   lowers ν to 7.6e-4 m²/s at U / D (the flow curve; the shear wave: 7.9e-4) while c stays
#   0.185 m/s, so Re = U D / ν reaches 80 at Ma 0.41;
# - a cylinder D = 0.8 m as the fluid sees it (a ring of 27 fixed masses of radius 35 cm with
#   a 5 cm contact): 20 particles across at 4 cm spacing; its masses 8 cm apart make a rough
#   surface: a wall made like it slips by 0.05 D (`mifluid characterize --slip`), against
#   1.3 D for E3_driven's smooth ring in its athermal fluid;
# - doubly periodic 9.6 m x 4.8 m (12 D x 6 D): blockage D/H = 1/6, the wake 8.5 D to decay
#   before it comes round;
# - U = 0.075 m/s held by the forcing (variants 0.057 and 0.09 m/s in config/config.yaml);
#   850 s is 80 flow times D / U: the wake forms in about 200 s, then 10 or more cycles of
#   a period near D / (0.2 U) = 53 s;
# - T = 1/100 s: 11x the paper's step and far inside the stable range (`mifluid check`:
#   0.09 s for the cylinder's contact); the regime is measured at this same step, so Re and Ma
#   are those of the fluid this run has (time_step: auto asks for 1/880 s to hold every probe
#   within 2 % of T/4: the thermostat's temperature moves with the step).
name: e3_street
description: E3's fluid with a temperature driven past a rough cylinder, 20 particles across
dimension: 2
time_step: 1/100 s
duration: 850 s
output_interval: 4 s
seed: 1
box:
  lower: [0 m, 0 m]
  upper: [9.6 m, 4.8 m]
  periodic: [true, true]
groups:
  fluid:
    mass: 0.05 kg
    place: {type: lattice, lower: [0.02 m, 0.02 m], upper: [9.6 m, 4.8 m], spacing: 4 cm,
            jitter: 2 mm, holes: [{type: disc, center: [2.4 m, 2.4 m], radius: 41 cm}]}
    velocity: [0.075 m/s, 0 m/s]
  obstacle:
    mass: 1 kg
    motion: fixed
    place: {type: ring, center: [2.4 m, 2.4 m], radius: 35 cm, count: 27}
interactions:
  pressure:                   # A.2 between all fluid particles: the paper's pressure
    type: buffer
    between: [[fluid, fluid]]
    k: 0.15 N/m
    de0: 9 cm
  viscous:                    # A.3 with DPD's random force: the medium's temperature
    type: viscous
    between: [[fluid, fluid]]
    z: 0.2 N*s/m
    dv0: 3.5 cm
    temperature: 1e-5 J
  obstacle:                   # A.4: the obstacle pushes the fluid and feels it back
    type: visco_elastic_buffer
    between: [[fluid, obstacle]]
    k: 2 N/m
    de0: 5 cm
    z: 1 N*s/m
    dv0: 5 cm
forcing:
  flow:
    groups: [fluid]
    axis: x
    velocity: 0.075 m/s

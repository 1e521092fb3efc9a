# The minimal-model search of Habibi, Luciani & Vapillon (1996), sections 2-3,
# as experiments E1-E5 (docs/model.md, "The experiments"). Validated against
# config/config.schema.yaml before anything runs.
#
#   snakemake --cores 2                         # the quick profile (default)
#   snakemake --cores 2 --config profile=full   # paper-scale durations, 3 seeds
#
# An experiment is a base scene, per-profile overrides, and variants (more
# overrides); `claims` are what the paper says each variant shows (true) or
# does not show (false), null for a phenomenon measured where the paper says
# nothing; `search: true` (or a list of profiles) runs every single simplification of
# that variant (mifluid.search) for the minimal-model table, each with its z and k
# re-chosen to keep the variant's viscosity and sound speed (mifluid characterize --match). Overrides use
# the `--set` syntax of `mifluid run`; KEY=null removes an entry.

profile: quick

# What the paper says each phenomenon needs (§2), by the search's simplifications
# (mifluid.study.search): needed or not needed; a simplification it says nothing about is left
# out. The ingredient grid of results/minimal_models.md sets them beside the search's answer.
paper_ingredients:
  curls: {linear_viscous: needed}      # §2.1.3: "If the interaction between the two fluids
                                       # are only linear viscous interactions, no curls"
  kelvin_helmholtz: {no_pressure: not needed}   # §2.1.4: "viscosity is sufficient for the
                                                # achievement of Kelvin-Helmholtz turbulences"
  von_karman: {no_pressure: needed}    # §2.1.4: "for ... Von Karman vortex streets, the viscous
                                       # model is not sufficient"; §2.2 adds pressure

profiles:
  quick:                   # every case once, short runs: the whole workflow in minutes
    seeds: [1]
    regime_seeds: [1, 2]   # a variant whose regime bounds a phenomenon: two realisations
    threads: 1             # numba threads per simulation (jobs run side by side)
    wave_particles: 600    # masses in the wave boxes of mifluid characterize (E3's fluid:
                           # nu 1.4, 1.8, 2.3e-3 m²/s with 300, 600, 1,500: scale-dependent)
    navier_stokes: {resolutions: [20], flow_times: 150}   # each wake's same-box answer
    search_outside_regime: false   # a simplification outside the regime before it runs is
                                   # not run (its row says why): the search judges none there
  full:                    # the paper's durations (fig. 2 spans 30 s), three seeds
    seeds: [1, 2, 3]
    threads: 2
    wave_particles: 600    # the same wave boxes as quick: the same regime numbers
    flow_curve: [0.25, 0.5, 1, 2, 4]   # shear rates x U / L of the flow curve (Re from nu at U / L)
    # Each flow-curve cell 1,600 masses for 640 s (the profile read from 320 s, 6 times the
    # 54 s its 0.64 m gaps take to settle in E3_street's fluid). At 0.025-0.05 /s that fluid's
    # nu is 7.7, 7.6-8.1 and 7.8-7.9e-4 m2/s in cells of 1,600 masses for 320 s and 1,280 s and
    # of 3,600 for 2,400 s (profile r2 0.98-0.999); the 400-mass, 80 s cells gave 4.2-8.4e-4 there
    # at r2 0.68-0.94, and 6,400 masses for 320 s (not settled: 216 s) 9.0e-4 (CHANGELOG).
    flow_curve_cell: {particles: 1600, duration: 640}
    navier_stokes: {resolutions: [20, 40], flow_times: 150, onset: [20, 100]}
    convergence:           # the no-slip street at 20, 30 and 40 particles across D (issue 41)
      experiment: E3_street
      cases: [re95_solid, re95_solid_r30, re95_solid_r40]
    reynolds_curve:        # the no-slip wake against Re beside its same box, and its onset (issue 41)
      experiment: E3_street
      cases: [re20_solid, re40_solid, re60_solid, re80_solid, re95_solid, re120_solid]
    st_split:              # which ingredient moves the street's St over its same box's (issue 41)
      experiment: E3_street
      changes:
        - {case: re95_ring, against: re95_solid, ingredient: "the porous ring (its bleed)"}
        - {case: re95_lattice_body, against: re95_solid,
           ingredient: "the body cut from the lattice (its slip), 450 s"}
        - {case: re95_solid_r30, against: re95_solid, ingredient: "30 particles across D, not 20"}
        - {case: re95_solid_dt100, against: re95_solid, ingredient: "the step 1/100 s, not 1/50 s"}
        - {case: re95_solid_ma25, against: re95_solid_dt100,
           ingredient: "the pressure's k x 4 (Ma 0.23, but the fluid freezes: Re 19)"}
        - {case: re95_solid_d160, against: re95_solid,
           ingredient: "D 1.6 m: Ma 0.25 at 40 particles across D (thermal velocity 0.31 U)"}

experiments:
  E1:
    title: "mixing layer with a constrained fluid (paper 2.1.3)"
    scene: config/scenes/e1_mixing_layer.yaml
    analysis: {layers: [flow, grid]}
    # curls: an eddy of the size the paper draws (L = 0.11 m) turned by the velocity
    # difference 0.4 m/s (each phenomenon's bounds: mifluid.study.regime.BOUNDS)
    regime: {phenomena: [curls], group: flow, length: 0.11, speed: 0.4}
    profiles:
      quick: ["duration=4 s"]
      full: ["duration=30 s"]
    variants:
      thresholded:
        claims: {curls: true, dissipation: true}
        one_seed: "Re 4, a glass: outside the curls' regime"
        search: [full]     # outside its regime: a search would judge nothing in quick
      linear:              # the fluids coupled by dampers made at t = 0 (A.1 with k = 0)
        overrides: ["interactions.mixing.type=linear", "interactions.mixing.within=3.5 cm",
                    "interactions.mixing.k=0", "interactions.mixing.dv0=null"]
        claims: {curls: false}
        one_seed: "Re 4: outside the curls' regime"

  E2:
    title: "two free jets in thresholded viscous interaction, then a shock (paper 2.1.4, fig. 2)"
    scene: config/scenes/e2_jets.yaml
    analysis: {layers: [upper, lower], until: 0.5}     # the colliding mass touches at 0.5 s
    # K-H needs Re_δ = ΔU δω / ν of tens or more, a low convective Mach number ΔU / 2c (here
    # Ma = ΔU / c at most 0.6), 10 particles across δω and 5 growth times δω / (0.19 ΔU):
    # the paper's jets (ΔU 0.4 m/s across a gap of 7.5 cm) in a fluid without pressure
    regime: {phenomena: [kelvin_helmholtz], group: upper, length: 0.075, speed: 0.4}
    perturbation: ["groups.shock.velocity=[0, 0]"]    # the mass stays 0.56 m below the jets
    profiles:
      quick: ["duration=5 s"]
      full: ["duration=30 s"]
    variants:
      shock:
        claims: {kelvin_helmholtz: true, laminar: true}
        one_seed: "Re_δ 2, no sound, a glass: outside the roll-up's regime"
        search: [full]
      no_shock:
        overrides: ["groups.shock.velocity=[0, 0]"]
        claims: {kelvin_helmholtz: false, laminar: true}
        one_seed: "Re_δ 2, no sound, a glass: outside the roll-up's regime"
      linear:              # all viscous pairs replaced by dampers made at t = 0
        overrides: ["interactions.viscous.type=linear", "interactions.viscous.within=3.5 cm",
                    "interactions.viscous.k=0", "interactions.viscous.dv0=null"]
        claims: {kelvin_helmholtz: false}
        one_seed: "Re_δ 0.6, no sound: outside the roll-up's regime"

  E3:
    title: "added pressure: buffers between all particles, loose walls, an obstacle (paper 2.2.2)"
    scene: config/scenes/e3_pressure.yaml
    refine: {variant: pressure_and_viscosity, presets: [smoke, rain]}   # fig. 7
    analysis: {obstacle: obstacle, direction: [-1, 0]}   # a compression travels upstream
    # a street's regime (mifluid.study.regime.BOUNDS): Re = U D / ν above onset (47), Ma up to
    # 0.5, 10 particles across D, 35 D / U; the paper's set-up, undriven, at 0.6 m/s
    regime: {phenomena: [von_karman], group: fluid, length: 0.3, speed: 0.6}
    profiles:
      quick: ["duration=20 s"]   # wake formed by 5 D/U (~3 s), then 3 periods at St ~ 0.2 (~15 D/U)
      full: ["duration=30 s"]
    variants:
      pressure_and_viscosity:
        claims: {von_karman: true, dissipation: true}
        one_seed: "Ma 1.2 on the measured speed, 7.5 particles across D: outside the street's regime"
        search: [full]
      viscous_only:
        overrides: ["interactions.pressure=null"]
        claims: {von_karman: false}
        one_seed: "no sound, 7.5 particles across D: outside the street's regime"
      pressure_only:
        overrides: ["interactions.viscous=null"]
        claims: {von_karman: null, dissipation: null}
        one_seed: "Ma 1.7 on the measured speed, 7.5 particles across D: outside the street's regime"

  E3_shock:
    title: "shock propagation in E3's fluid: a piston driven into it (paper 2.2.2)"
    scene: config/scenes/e3_shock.yaml
    analysis: {direction: [1, 0]}
    # measured, bounding nothing: the piston's Mach number is what makes the front a shock
    regime: {phenomena: [], group: fluid, length: 0.6, speed: 0.3}
    profiles:
      quick: ["duration=4 s"]
      full: ["duration=8 s"]
    variants:
      pressure_and_viscosity:
        claims: {shock: true, dissipation: true}
      viscous_only:
        overrides: ["interactions.pressure=null"]
        claims: {shock: null}
      pressure_only:
        overrides: ["interactions.viscous=null"]
        claims: {shock: null}

  E4:
    title: "an obstacle in a uniform flow (E3's model), sizes and speeds (paper 3, fig. 8)"
    scene: config/scenes/e3_pressure.yaml
    analysis: {obstacle: obstacle}
    regime: {phenomena: [von_karman], group: fluid, length: 0.3, speed: 0.4}
    profiles:
      quick: ["duration=20 s"]   # wake formed by 5 D/U (~3 s), then 3 periods at St ~ 0.2 (~15 D/U)
      full: ["duration=30 s"]
    variants:
      small_slow:
        overrides: ["groups.fluid.velocity=[0.4, 0]"]
        claims: {von_karman: true}
        one_seed: "Ma 0.95 on the measured speed, 7.5 particles across D: outside the street's regime"
      small_fast:
        overrides: ["groups.fluid.velocity=[1.0, 0]"]
        claims: {von_karman: true}
        one_seed: "Ma 1.6 on the measured speed, 7.5 particles across D: outside the street's regime"
        regime: {speed: 1.0}
      large_slow:
        overrides: ["groups.obstacle.place.radius=0.2", "groups.obstacle.place.count=32",
                    "groups.fluid.place.holes=[{type: disc, center: [0.6, 0.6], radius: 0.26}]",
                    "groups.fluid.velocity=[0.4, 0]"]
        claims: {von_karman: true}
        one_seed: "Ma 0.59 on the measured speed, 4 flow times: outside the street's regime"
        regime: {length: 0.5}

  E4_jet:
    title: "a jet shot into a medium of scattered particles (paper 3, fig. 8)"
    scene: config/scenes/e4_jet.yaml
    refine: {variant: jet, groups: [jet], presets: [smoke, rain]}       # fig. 8
    analysis: {layers: [jet, medium]}
    # the jet's shear layers: its width 0.2 m, its speed 0.8 m/s into the medium at rest
    regime: {phenomena: [kelvin_helmholtz, curls], group: jet, length: 0.2, speed: 0.8}
    profiles:
      quick: ["duration=5 s"]
      full: ["duration=30 s"]
    variants:
      jet:
        claims: {kelvin_helmholtz: true, curls: true}
        search: [full]

  E4_steady_jet:
    title: "a plane jet of E3's fluid held steady in a medium at rest (E4_jet in the regime of a roll-up)"
    scene: config/scenes/e4_steady_jet.yaml
    analysis: {layers: [jet, medium]}
    # the jet's edges: its width 0.8 m, its speed 0.11 m/s into the medium at rest
    regime: {phenomena: [kelvin_helmholtz, curls], group: jet, length: 0.8, speed: 0.11}
    profiles:              # the paper's step: at 2.1 T (1/500 s) the jet flapped at the box's
      quick: ["duration=95 s"]   # length and its K-H criterion failed (curls kept): a verdict
      full: []             # that moves with the step is not one to take at a larger step.
    # quick runs half the length: outside both regimes on numbers that do not depend on it
    # (Re_δ and δω of the first frame, Re of the target), 47 flow times δω / ΔU left
    variants:
      held:                # 9,940 masses for 190 s, 2.0e9 particle-steps. Its layers are thin
        # (Re_δ 14 on the measured ΔU and δω 0.22 m, 5.5 particles across δω) and its curls'
        # Re 50 below 100: both outside their regimes, so a search in quick would judge nothing
        claims: {kelvin_helmholtz: true, curls: true}
        one_seed: "Re_δ 14 and 5.5 particles across δω (roll-up), Re 50 (curls): outside both regimes"
        search: [full]
      thermal:             # with a temperature that melts the medium at rest (see E2_layer)
        overrides: ["interactions.viscous.temperature=1e-5 J"]
        claims: {kelvin_helmholtz: null, curls: null}
        only: [full]

  E3_driven:
    title: "E3's fluid driven past a cylinder, subsonic and without walls (E3/E4 in the regime of a street)"
    scene: config/scenes/e3_driven.yaml
    # the smoke of fig. 7 as a smoke wire makes it: the masses that crossed x = 0.4 m (half a
    # diameter ahead of the cylinder's front) within 0.95 D of its axis, until they wrap
    refine: {variant: transonic, smoke_wire: [0.4, 0.41, 1.19], presets: [smoke]}
    analysis: {obstacle: obstacle}
    regime: {phenomena: [von_karman], group: fluid, length: 0.4, speed: 0.05,
             wall: obstacle}     # the slip at a wall made like the cylinder (its b / D)
    profiles:              # 2.1 T (results/speed_error/medium.csv: c, T_g within 0.5 %, nu 3.3 %)
      quick: ["time_step=1/500 s"]
      full: ["time_step=1/500 s", "box.upper=[4.8, 2.4]", "groups.fluid.place.upper=[4.8, 2.4]",
             "groups.fluid.place.holes=[{type: disc, center: [1.2, 1.2], radius: 0.21},
                                        {type: box, lower: [0, 0.81], upper: [0.4, 1.59]}]",
             "groups.dye.place.lower=[0.02, 0.82]", "groups.dye.place.upper=[0.4, 1.59]",
             "groups.obstacle.place.center=[1.2, 1.2]"]       # D/H = 1/6
    variants:
      subsonic:            # U = 0.05 m/s, Ma ~ 0.27
        claims: {von_karman: true, dissipation: true}
        one_seed: "Re 11, below onset: outside the street's regime"
      onset:               # Re above onset at Ma <= 0.3 (an incompressible St) needs D >=
        # 157 nu / c = 1.5 m in this fluid (nu 1.8e-3 m²/s, c 0.19 m/s): D = 1.6 m at 0.055 m/s,
        # 51,000 masses for 1,020 s (35 D / U), about 5.5e10 particle-steps: a cluster's run
        overrides: ["box.upper=[12.8, 6.4]", "groups.fluid.place.upper=[12.8, 6.4]",
                    "groups.fluid.place.holes=[{type: disc, center: [3.2, 3.2], radius: 0.81},
                                               {type: box, lower: [0, 2.41], upper: [1.6, 3.99]}]",
                    "groups.dye.place.lower=[0.02, 2.42]", "groups.dye.place.upper=[1.6, 3.99]",
                    "groups.obstacle.place.center=[3.2, 3.2]", "groups.obstacle.place.radius=0.75",
                    "groups.obstacle.place.count=120", "forcing.flow.velocity=0.055",
                    "groups.fluid.velocity=[0.055, 0]", "groups.dye.velocity=[0.055, 0]",
                    "duration=1020 s", "output_interval=2 s"]
        claims: {von_karman: true}
        regime: {length: 1.6, speed: 0.055}
        only: [full]
      thermal:             # with a temperature that melts the medium at rest (see E2_layer)
        overrides: ["interactions.viscous.temperature=1e-5 J"]
        claims: {von_karman: null, dissipation: null}
        only: [full]
      transonic:           # U = 0.15 m/s, Ma ~ 0.8: the speed at which a street was first seen
        overrides: ["forcing.flow.velocity=0.15", "groups.fluid.velocity=[0.15, 0]",
                    "duration=94 s"]
        claims: {von_karman: true}
        one_seed: "Ma 0.81: outside the street's regime"
        regime: {speed: 0.15}
      viscous_only:        # no pressure: no sound, so no Mach number (outside the regime)
        overrides: ["interactions.pressure=null"]
        claims: {von_karman: false}
        only: [full]       # without pressure the particles crowd: 111 s for 3,100 masses

  E3_street:
    title: "a street inside its regime: E3's fluid with a temperature past a rough cylinder of 20 particles"
    scene: config/scenes/e3_street.yaml
    analysis: {obstacle: obstacle}
    # a street needs Re above onset (47), Ma up to 0.5 (mifluid.study.regime.BOUNDS), here 20
    # particles across D, blockage D/H <= 1/6 (here 1/6), 10 cycles after the
    # wake forms (850 s: 80 D / U), a liquid without a yield stress; measured at the scene's
    # step, 1/100 s. 28,500 masses for 850 s, 2.4e9 particle-steps: 12 min on two threads of
    # the 2-core AMD EPYC, beyond the quick profile's budget (which runs re95_quick)
    regime: {phenomena: [von_karman], group: fluid, length: 0.8, speed: 0.075, wall: obstacle}
    profiles:
      quick: []
      full: []
    variants:
      re80:                # U = 0.075 m/s: Re 84, Ma 0.41, without a band: the wake comes round
        # the periodic box to the cylinder (the control of the _refreshed variants; re60 and re95
        # without a band, absent, are in CHANGELOG.md)
        claims: {von_karman: true}
        only: [full]
      re80_refreshed:      # re80 with its wake erased 7-9 D behind the cylinder, before it comes
        # round the periodic box to the cylinder (re80's second seed had a transverse velocity of
        # 0.3 U rms 2 D ahead of it): a band 1.6 m wide where each velocity relaxes to (U, 0) at
        # the medium's kT in 2 s (the flow crosses it in 21 s)
        overrides: ["forcing.inflow={groups: [fluid], axis: x, velocity: 0.075 m/s,
                     region: {lower: [8.0 m, 0 m], upper: [9.6 m, 4.8 m]},
                     refresh: {time: 2 s, temperature: 1e-5 J}}"]
        claims: {von_karman: true}
        only: [full]
      re60_refreshed:      # U = 0.057 m/s: Re 62, Ma 0.31; re80_refreshed's band at this U
        overrides: ["groups.fluid.velocity=[0.057, 0]", "forcing.flow.velocity=0.057",
                    "forcing.inflow={groups: [fluid], axis: x, velocity: 0.057 m/s,
                     region: {lower: [8.0 m, 0 m], upper: [9.6 m, 4.8 m]},
                     refresh: {time: 2 s, temperature: 1e-5 J}}"]
        claims: {von_karman: true}
        regime: {speed: 0.057}
        only: [full]
      re95_refreshed:      # U = 0.09 m/s: Re 96, Ma 0.49; re80_refreshed's band at this U
        overrides: &held95 ["groups.fluid.velocity=[0.09, 0]", "forcing.flow.velocity=0.09",
                    "forcing.inflow={groups: [fluid], axis: x, velocity: 0.09 m/s,
                     region: {lower: [8.0 m, 0 m], upper: [9.6 m, 4.8 m]},
                     refresh: {time: 2 s, temperature: 1e-5 J}}"]
        claims: {von_karman: true}
        regime: {speed: 0.09}
        only: [full]
      re40_steady:         # below onset: the steady wake's length and C_d against Dennis & Chang
        # (2.35 D and 1.52 at Re 40, unconfined): U = 0.04 m/s, Ma 0.22, the refreshing band of
        # re80_refreshed at this U; 800 s, 40 flow times D / U
        overrides: ["groups.fluid.velocity=[0.04, 0]", "forcing.flow.velocity=0.04",
                    "forcing.inflow={groups: [fluid], axis: x, velocity: 0.04 m/s,
                     region: {lower: [8.0 m, 0 m], upper: [9.6 m, 4.8 m]},
                     refresh: {time: 2 s, temperature: 1e-5 J}}", "duration=800 s"]
        claims: {von_karman: false}
        regime: {speed: 0.04}
        only: [full]
      re20_steady:         # Dennis & Chang: 0.94 D and 2.05 at Re 20; 1,200 s, 30 D / U
        overrides: ["groups.fluid.velocity=[0.02, 0]", "forcing.flow.velocity=0.02",
                    "forcing.inflow={groups: [fluid], axis: x, velocity: 0.02 m/s,
                     region: {lower: [8.0 m, 0 m], upper: [9.6 m, 4.8 m]},
                     refresh: {time: 2 s, temperature: 1e-5 J}}", "duration=1200 s"]
        claims: {von_karman: false}
        regime: {speed: 0.02}
        only: [full]
      re95_quick:          # the quick profile's street: re95_refreshed at T = 1/50 s for 450 s
        # (10 periods of D / (0.23 U) after the 5 D / U of formation; 6.4e8 particle-steps). At
        # 1/25 to 1/200 s the Re 79 wake's St moved by 20 % (docs/speed_error.md): a cheaper
        # realisation of the same wake, with its regime measured at its own step
        overrides: [*held95, "time_step=1/50 s", "duration=450 s"]
        claims: {von_karman: true}
        regime: {speed: 0.09}
        search: [quick]
        only: [quick]
      re95_solid:          # re95_quick past a solid body instead of the porous ring (issue 41:
        # 227 of its fluid masses sat inside the ring, crossing it at 0.04 U): the fluid at rest
        # settled 100 s (its lattice melted: rms displacement 17 cm, 4 spacings; T_g within 2 %
        # of its plateau), then frozen within 39 cm, with the fluid's own pressure and viscous
        # interactions (a frozen-fluid wall, the DPD practice); a wall made like it holds the
        # fluid (characterize --slip: b / D -0.002 ± 0.003, 0.001 ± 0.003 over two seeds in a
        # 1,600-mass cell for 1,200 s); D is where the fluid's mean density reaches half the bulk's
        # 900 s: 21 periods after the 5 D / U of formation
        overrides: &solid [*held95, "time_step=1/50 s", "duration=900 s", "settle=100 s",
                    &cut ["groups.obstacle.place={type: cut, group: fluid, regions: [{type: disc,
                     center: [2.4 m, 2.4 m], radius: 39 cm}]}",
                    "groups.fluid.place.holes=[]",
                    "interactions.obstacle=null",
                    "interactions.pressure.between=[[fluid, fluid], [fluid, obstacle]]",
                    "interactions.viscous.between=[[fluid, fluid], [fluid, obstacle]]"]]
        claims: {von_karman: true}
        regime: {speed: 0.09}
        analysis: {diameter: seen}
        only: [full]       # in quick it doubled the street's cost (issue 42's budget)
      re95_solid_r30:      # re95_solid at 30 particles across D: the fluid's masses 1.5 times
        # closer (mifluid.study.resolution: m, kT and T / 2.25, spacing and thresholds / 1.5),
        # then z and k re-chosen to keep re95_solid's nu and c in wave boxes as large as its
        # (with the refinement alone, measured at 1.5 and 2: c 0.184 m/s as at 1, but nu at
        # U / D 7.4e-4 -> 5.4e-4 and 4.5e-4 m²/s, the flow index 0.80 -> 0.88 and 0.93, the
        # slip b / D -0.005 and -0.0006). z does not bring nu back (the wave's nu grows less
        # than z and saturates: 5.3e-4, 6.7e-4, 8.8e-4, 7.7e-4 at z x 1, 1.84, 5.1, 7.6
        # against the parent's 9.8e-4); the viscous range does, so the match re-chooses dv0
        # on nu at U / D (measured: here dv0 x 1.07 after one noisy step, nu 6.8e-4 against
        # 7.4e-4, Re 107; at 2, dv0 x 1.17, nu 7.8e-4, Re 92.5; c 0.183 and 0.181; b / D
        # -0.004 both). 5.1 times re95_solid's particle-steps (7.3e9 a seed: 13-16 min on
        # two threads of the 2-core znver3, or two seeds side by side in 26 min on one each)
        overrides: *solid
        refine_fluid: {factor: 1.5, regime_of: re95_solid}
        claims: {von_karman: true}
        regime: {speed: 0.09}
        analysis: {diameter: seen}
        only: [full]
      re95_solid_r40:      # at 40 particles across D: 2 times closer, 16 times the particle-steps
        # (2.3e10 a seed: 42 min on two threads of the 2-core znver3 for seed 1, 61 min for
        # seed 2 on a slower day; seeds 1 and 3 side by side in 80 min on one each; or a
        # cluster's)
        overrides: *solid
        refine_fluid: {factor: 2, regime_of: re95_solid}
        claims: {von_karman: true}
        regime: {speed: 0.09}
        analysis: {diameter: seen}
        only: [full]
      re95_lattice_body:   # re95_solid's body cut from the fluid's initial lattice instead
        # (jittered by 2 mm, not settled): its surface keeps the lattice's order, and a wall
        # made like it lets the fluid slip (b / D 0.15, 0.18 over two seeds, same cell); beside
        # re95_solid, what the surface's order does to the wake
        overrides: [*held95, "time_step=1/50 s", "duration=450 s", *cut]
        claims: {von_karman: true}
        regime: {speed: 0.09}
        analysis: {diameter: seen}
        only: [full]
      re95_solid_d160:     # Mach 0.25 at 40 particles across D in re95_solid's own fluid: the
        # body and the box twice as large (D 1.6 m in 19.2 m x 9.6 m, the band at 10-12 D), U
        # halved to 0.045 m/s (the band's refresh 8 s: the same in D / U). In this fluid c over
        # the thermal velocity is fixed by its state (c and sqrt(kT / m) both scale as
        # sqrt(1 / m), k and kT as one), so Ma halved at one state doubles sqrt(kT / m) / U
        # (0.16 -> 0.31). Measured: Re 91.8-94 (nu at U / D 7.7e-4), Ma 0.247, a liquid.
        # 4,000 s: 21.5 periods after 5 D / U (the three seeds' St 0.195, 0.192, 0.190, their
        # halves drifting by +4.8, -0.3, +3.3 %; at 1,800 s, 8.7 periods, 0.186-0.192);
        # 115,000 masses, 2.4e10 particle-steps a seed (about 65 min on two threads of the
        # 2-core EPYC)
        overrides: [*solid, "box.upper=[19.2 m, 9.6 m]", "groups.fluid.place.upper=[19.2 m, 9.6 m]",
                    "groups.fluid.velocity=[0.045, 0]", "forcing.flow.velocity=0.045",
                    "forcing.inflow={groups: [fluid], axis: x, velocity: 0.045 m/s,
                     region: {lower: [16.0 m, 0 m], upper: [19.2 m, 9.6 m]},
                     refresh: {time: 8 s, temperature: 1e-5 J}}",
                    "groups.obstacle.place.regions=[{type: disc, center: [4.8 m, 4.8 m],
                     radius: 78 cm}]", "duration=4000 s"]
        claims: {von_karman: true}
        regime: {length: 1.6, speed: 0.045}
        analysis: {diameter: seen}
        only: [full]
      # Which ingredient moves St (issue 41 item 5; the profile's st_split): re95_solid with one
      # thing changed, each judged against its own same box at its own measured Re
      re95_ring:           # re95_solid's settled fluid, step and length past re95_quick's porous
        # ring (27 masses 8 cm apart, a 5 cm contact) instead of the solid body: the bleed
        overrides: [*held95, "time_step=1/50 s", "duration=900 s", "settle=100 s"]
        claims: {von_karman: true}
        regime: {speed: 0.09}
        only: [full]
      re95_solid_dt100:    # re95_solid at half its step, 1/100 s (the scene's): the thermostat's
        # step dependence (at 1/25 to 1/200 s the Re 79 wake's St moved 20 %, docs/speed_error.md)
        overrides: [*solid, "time_step=1/100 s"]
        claims: {von_karman: true}
        regime: {speed: 0.09}
        analysis: {diameter: seen}
        only: [full]
      re95_solid_ma25:     # re95_solid_dt100 with the pressure's k x 4: c x 2, Ma 0.49 -> 0.23
        # (the buffer's k dt² / m as re95_solid's at 1/50 s). Measured: the fluid freezes at
        # the same kT (crystalline fraction 0.62, a yield stress 0.006 ± 0.002 N/m, nu at U / D
        # x 5.2: Re 18.6), so this is no street and Mach is not isolated. With kT x 4 too (the
        # state kept) nu at U / D is 1.64e-3 (Re 44); dv0 2.7 cm then gives Re 69 with an
        # elastic shear wave: Ma 0.25 at Re 100 in this fluid is not found yet (issue 41)
        overrides: [*solid, "time_step=1/100 s", "interactions.pressure.k=0.6 N/m"]
        claims: {von_karman: true}
        regime: {speed: 0.09}
        analysis: {diameter: seen}
        only: [full]
      # The wake against Re (issue 41 item 4; the profile's reynolds_curve): re95_solid's fluid,
      # body, step and box at other U, the band's refresh at re95_solid's 0.225 D / U; Re from
      # nu at U / D moves as U^1.2 (the fluid thins with the rate: the ring's runs gave Re 18, 38,
      # 62 at 0.02, 0.04, 0.057 m/s), Ma as U
      re20_solid:         # U 0.022 m/s, Ma 0.12: the steady wake (Dennis & Chang: 0.94 D
        # and C_d 2.05 at Re 20, unconfined); 1,300 s, 36 D / U
        overrides: [*solid, "groups.fluid.velocity=[0.022, 0]", "forcing.flow.velocity=0.022",
                    "forcing.inflow={groups: [fluid], axis: x, velocity: 0.022 m/s,
                     region: {lower: [8.0 m, 0 m], upper: [9.6 m, 4.8 m]},
                     refresh: {time: 8.2 s, temperature: 1e-5 J}}", "duration=1300 s"]
        claims: {von_karman: false}
        regime: {speed: 0.022}
        analysis: {diameter: seen}
        only: [full]
      re40_solid:         # U 0.042 m/s, Ma 0.23: the steady wake below onset (Dennis & Chang:
        # 2.35 D and 1.52 at Re 40); 800 s, 42 D / U
        overrides: [*solid, "groups.fluid.velocity=[0.042, 0]", "forcing.flow.velocity=0.042",
                    "forcing.inflow={groups: [fluid], axis: x, velocity: 0.042 m/s,
                     region: {lower: [8.0 m, 0 m], upper: [9.6 m, 4.8 m]},
                     refresh: {time: 4.3 s, temperature: 1e-5 J}}", "duration=800 s"]
        claims: {von_karman: false}
        regime: {speed: 0.042}
        analysis: {diameter: seen}
        only: [full]
      re60_solid:         # U 0.057 m/s, Ma 0.31: above onset; 1,700 s, 21 periods at the
        # measured St (0.013 Hz, St 0.18) after the 5 D / U of formation (1,500 s gave 18.4)
        overrides: [*solid, "groups.fluid.velocity=[0.057, 0]", "forcing.flow.velocity=0.057",
                    "forcing.inflow={groups: [fluid], axis: x, velocity: 0.057 m/s,
                     region: {lower: [8.0 m, 0 m], upper: [9.6 m, 4.8 m]},
                     refresh: {time: 3.2 s, temperature: 1e-5 J}}", "duration=1700 s"]
        claims: {von_karman: true}
        regime: {speed: 0.057}
        analysis: {diameter: seen}
        only: [full]
      re80_solid:         # U 0.075 m/s, Ma 0.41: 1,152 s (a frame's multiple), 21 periods
        # at the measured 0.019 Hz after the 5 D / U of formation (1,050 s gave 18.7)
        overrides: [*solid, "groups.fluid.velocity=[0.075, 0]", "forcing.flow.velocity=0.075",
                    "forcing.inflow={groups: [fluid], axis: x, velocity: 0.075 m/s,
                     region: {lower: [8.0 m, 0 m], upper: [9.6 m, 4.8 m]},
                     refresh: {time: 2.4 s, temperature: 1e-5 J}}", "duration=1152 s"]
        claims: {von_karman: true}
        regime: {speed: 0.075}
        analysis: {diameter: seen}
        only: [full]
      re120_solid:        # U 0.11 m/s, Ma 0.60: above the street's Mach bound of 0.5, run for the
        # trend of St over its same box with Ma (0.31, 0.41, 0.49, 0.60 at one resolution); 900 s
        overrides: [*solid, "groups.fluid.velocity=[0.11, 0]", "forcing.flow.velocity=0.11",
                    "forcing.inflow={groups: [fluid], axis: x, velocity: 0.11 m/s,
                     region: {lower: [8.0 m, 0 m], upper: [9.6 m, 4.8 m]},
                     refresh: {time: 1.6 s, temperature: 1e-5 J}}", "duration=900 s"]
        claims: {von_karman: true}
        regime: {speed: 0.11}
        analysis: {diameter: seen}
        only: [full]

  E2_layer:
    title: "a seeded subsonic double shear layer in E3's fluid (E2 in the regime of a roll-up)"
    scene: config/scenes/e2_layer.yaml
    analysis: {layers: [inner, outer]}
    regime: {phenomena: [kelvin_helmholtz, curls], group: inner, length: 0.4, speed: 0.11}
    profiles:              # 2.1 T (results/speed_error/medium.csv: c, T_g within 0.5 %, nu 3.3 %)
      quick: ["time_step=1/500 s"]
      full: ["time_step=1/500 s", "duration=200 s"]
    variants:
      pressure_and_viscosity:
        claims: {kelvin_helmholtz: true, curls: true}
        search: [full]     # inside its regime: each simplification at the same ν and c
      pressure_only:       # the buffers alone: the search's roll-up (no_viscous), in quick,
        # k raised 5 % to keep the variant's c (0.187 m/s; with k 0.15 N/m the buffers alone
        # give 0.182, Ma 0.603 against the bound 0.6), as the search's --match does
        overrides: ["interactions.viscous=null", "interactions.pressure.k=0.158 N/m"]
        claims: {kelvin_helmholtz: null, curls: null}
        search: [quick, full]
      thermal:             # the paper's interactions and a temperature (DPD): kT = 1e-5 J melts
        # E3's fluid at rest (Lindemann 0.40 against 0.025, a glass, without; T_g 2e-4 m²/s²)
        overrides: ["interactions.viscous.temperature=1e-5 J"]
        claims: {kelvin_helmholtz: null, curls: null}
        search: [full]
        only: [full]
      viscous_only:        # the paper's E2 fluid: no pressure, so no sound and no Mach number
        overrides: ["interactions.pressure=null"]
        claims: {kelvin_helmholtz: true}
        only: [full]
      linear:              # the viscous pairs replaced by dampers made at t = 0
        overrides: ["interactions.viscous.type=linear", "interactions.viscous.within=3.5 cm",
                    "interactions.viscous.k=0", "interactions.viscous.dv0=null"]
        claims: {kelvin_helmholtz: false}
        only: [full]

  E5_obstacle:
    title: "reactivity: an obstacle moved through the fluid, drag against speed (paper 3.1, fig. 3)"
    scene: config/scenes/e5_moved_obstacle.yaml
    object: obstacle
    animation: true
    analysis: {obstacle: obstacle}
    # measured, bounding nothing: the drag coefficient depends on Re and Ma
    regime: {phenomena: [], group: fluid, length: 0.3, speed: 0.4}
    profiles:
      quick: ["duration=4 s"]
      full: ["duration=4 s"]       # the obstacle must not meet its own wake in the channel
    variants:
      slow:
        overrides: ["groups.obstacle.path.velocity=[0.2, 0]"]
        claims: {two_way_force: true}
        regime: {speed: 0.2}
      medium:
        claims: {two_way_force: true}
      fast:
        overrides: ["groups.obstacle.path.velocity=[0.8, 0]"]
        claims: {two_way_force: true}
        regime: {speed: 0.8}

  E5_source:
    title: "reactivity: a source on a moved, fixed or free object; its recoil (paper 3.1, fig. 4)"
    scene: config/scenes/e5_source.yaml
    refine: {variant: moved, groups: [smoke], presets: [smoke, rain]}
    object: nozzle
    animation: true
    profiles:
      quick: ["duration=4 s"]
      full: ["duration=6 s"]
    variants:
      moved:
        claims: {momentum_balance: true}
      fixed:
        overrides: ["groups.nozzle.motion=fixed", "groups.nozzle.path=null"]
        claims: {momentum_balance: true}
      free:                # a heavy free nozzle high in the box, pushed down by its own jet
        overrides: ["groups.nozzle.motion=free", "groups.nozzle.path=null",
                    "groups.nozzle.mass=3 kg", "groups.nozzle.place.center=[1.2, 1.5]",
                    "groups.air.place.holes=[{type: disc, center: [1.2, 1.5], radius: 0.08}]",
                    "sources.blower.position=[1.2, 1.54]"]
        claims: {momentum_balance: true, feedback: true}
        feedback: {object: nozzle, reference: free_in_vacuum}
      free_in_vacuum:      # the reference: the same nozzle where the air does not touch it
        overrides: ["groups.nozzle.motion=free", "groups.nozzle.path=null",
                    "groups.nozzle.mass=3 kg", "groups.nozzle.place.center=[1.2, 1.5]",
                    "groups.air.place.holes=[{type: disc, center: [1.2, 1.5], radius: 0.08}]",
                    "sources.blower.position=[1.2, 1.54]", "interactions.contact=null"]
        claims: {momentum_balance: true}

  E5_thurible:
    title: "reactivity: the thurible, a censer swung on a chain with a smoke source (paper 3.1, fig. 5)"
    scene: config/scenes/e5_thurible.yaml
    refine: {variant: in_medium, groups: [incense], presets: [smoke, rain], rate: 200}   # fig. 6
    # (200 Hz: up to 13 incense particles crowd one phyxel's footprint, too stiff at 100 Hz)
    object: censer
    animation: true
    profiles:
      quick: ["duration=4 s"]
      full: ["duration=6 s"]
    variants:
      in_medium:
        claims: {momentum_balance: true, feedback: true}
        feedback: {object: censer, reference: no_contact}
      no_contact:          # the reference: the medium does not touch the censer and chain
        overrides: ["interactions.contact=null"]
        claims: {momentum_balance: true}
      hand_gesture:        # the pivot follows a recorded hand: a swing that grows, holds, calms
        overrides: ["groups.pivot.path={type: gesture, file: gestures/thurible_hand.csv}"]
        claims: {momentum_balance: true, feedback: true}
        feedback: {object: censer, reference: hand_gesture_no_contact}
      hand_gesture_no_contact:
        overrides: ["groups.pivot.path={type: gesture, file: gestures/thurible_hand.csv}",
                    "interactions.contact=null"]
        claims: {momentum_balance: true}

  E5_leaf:
    title: "reactivity: a light free object in a rising current (paper 3.1)"
    scene: config/scenes/e5_leaf.yaml
    object: leaf
    animation: true
    profiles:
      quick: ["duration=6 s"]
      full: ["duration=8 s"]
    variants:
      rising_current:
        claims: {feedback: true, dissipation: true}
        feedback: {object: leaf, reference: no_contact}
      still_air:           # the same leaf falling through air at rest
        overrides: ["groups.current.velocity=[0, 0]"]
        claims: {feedback: true}
        feedback: {object: leaf, reference: no_contact}
      no_contact:          # the reference: the leaf falls as in a vacuum
        overrides: ["interactions.contact=null"]
        claims: {dissipation: null}

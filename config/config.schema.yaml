# JSON schema of config/config.yaml (checked by the Snakefile with snakemake's validate()).
$schema: "https://json-schema.org/draft/2020-12/schema"
description: the experiments of the minimal-model search and the profiles they run under
type: object
required: [profile, profiles, experiments]
additionalProperties: false
properties:
  profile:
    description: the profile to run (quick by default, full for paper-scale runs)
    type: string
  paper_ingredients:
    description: what the paper says each phenomenon needs, by the search's simplifications
      (phenomenon -> {simplification -> needed or not needed}), set beside the search's answer
    type: object
    additionalProperties:
      type: object
      additionalProperties: {enum: [needed, not needed]}
  only_experiments:
    description: run these experiments of the profile alone (default every one), e.g. the
      full profile's street sweep with only_experiments [E3_street]
    type: array
    minItems: 1
    items: {type: string}
  profiles:
    type: object
    minProperties: 1
    additionalProperties:
      type: object
      required: [seeds, threads]
      additionalProperties: false
      properties:
        seeds:
          description: scene seeds; every case runs once per seed
          type: array
          minItems: 1
          items: {type: integer, minimum: 0}
        regime_seeds:
          description: the seeds of a variant whose regime bounds a phenomenon (default the
            profile's seeds), so that each verdict inside a regime comes from several
            realisations; its simplifications run the profile's seeds
          type: array
          minItems: 1
          items: {type: integer, minimum: 0}
        threads:
          description: numba threads per simulation job (with engine lammps, its MPI ranks)
          type: integer
          minimum: 1
        engine:
          description: what runs the simulations (default mifluid); lammps runs each scene
            as mifluid lammps writes it, on threads MPI ranks, and imports its dump (a variant's
            own engine key chooses for that variant); for the large runs of a cluster
          enum: [mifluid, lammps]
        wave_particles:
          description: masses in the periodic boxes whose waves measure a fluid's viscosity
            and sound speed (mifluid characterize; default 1500)
          type: integer
          minimum: 16
        shear_duration:
          description: seconds of the shear wave that measures a fluid's viscosity (mifluid
            characterize --shear-duration; default 60)
          type: number
          exclusiveMinimum: 0
        flow_curve:
          description: the shear rates, as multiples of U / L, of the flow curve measured for
            every case whose regime bounds a phenomenon (mifluid characterize --flow-curve;
            four or more give the yield stress; default none, the shear wave's nu gives Re)
          type: array
          items: {type: number, exclusiveMinimum: 0}
        flow_curve_cell:
          description: each flow-curve cell, about `particles` masses (times a refined
            fluid's refine_factor^D) forced for `duration` seconds (mifluid characterize
            --flow-curve-cell; default 400 masses, 80 s); its second half must be steady (a gap
            g settles in g² / (π² ν))
          type: object
          properties:
            particles: {type: integer, minimum: 16}
            duration: {type: number, exclusiveMinimum: 0}
          required: [particles, duration]
          additionalProperties: false
        search_outside_regime:
          description: whether a simplification of the search whose re-chosen model is
            outside the variant's regime before it runs (Re, Ma, particles across L, flow times,
            from mifluid characterize --match) is simulated all the same (default true); false
            writes a result that says why it was not run, judged "outside regime"
          type: boolean
        convergence:
          description: a street's numbers against the fluid's resolution
            (results/fidelity/convergence.{csv,md,png}, analysis/convergence.py)
          type: object
          additionalProperties: false
          required: [experiment, cases]
          properties:
            experiment: {type: string}
            cases:
              description: its variants, coarsest first (each a resolution of one wake)
              type: array
              minItems: 2
              items: {type: string}
        reynolds_curve:
          description: a wake against Re beside its same box, and its onset
            (results/fidelity/reynolds_curve.{csv,md,png}, analysis/reynolds_curve.py)
          type: object
          additionalProperties: false
          required: [experiment, cases]
          properties:
            experiment: {type: string}
            cases:
              description: its variants, one wake (fluid, body, box) at several U
              type: array
              minItems: 2
              items: {type: string}
        st_split:
          description: which ingredient moves a street's St over its same box's
            (results/fidelity/st_split.{csv,md,png}, analysis/st_split.py)
          type: object
          additionalProperties: false
          required: [experiment, changes]
          properties:
            experiment: {type: string}
            changes:
              description: cases that each differ from another in one thing
              type: array
              minItems: 1
              items:
                type: object
                additionalProperties: false
                required: [case, against, ingredient]
                properties:
                  case: {type: string, description: "the variant with the thing changed"}
                  against: {type: string, description: "the variant without"}
                  ingredient: {type: string, description: "the thing, in words"}
        navier_stokes:
          description: the same-box Navier-Stokes answer of every judged wake (analysis/same_box.py,
            lattice Boltzmann)
          type: object
          additionalProperties: false
          properties:
            resolutions:
              description: cells across D of its runs, the finest the answer (default [20])
              type: array
              minItems: 1
              items: {enum: [20, 30, 40, 60, 80]}
            flow_times:
              description: each run's length in D / U, the second half sampled (default 150)
              type: number
              exclusiveMinimum: 0
            onset:
              description: also bracket each box's onset of shedding by bisection, to 2 %,
                between these Re [steady, shedding] (the upper end the particle runs' Re where
                the box sheds there); about 7 runs of the coarsest resolution (default none)
              type: array
              minItems: 2
              maxItems: 2
              items: {type: number, exclusiveMinimum: 0}
  experiments:
    type: object
    minProperties: 1
    additionalProperties:
      type: object
      required: [title, scene, variants]
      additionalProperties: false
      properties:
        title: {type: string}
        scene:
          description: base scene, relative to the repository root
          type: string
        analysis:
          $ref: "#/$defs/analysis"
        regime:
          description: the regime in which the experiment's phenomena can exist (docs/model.md,
            "Regimes"); the workflow measures it (mifluid characterize) and judges the listed
            phenomena only inside it
          allOf:
            - $ref: "#/$defs/regime"
            - required: [phenomena, group, length, speed]
        object:
          description: the object (group) whose path and load the objects figure shows (with an
            obstacle in analysis, also the drag against speed)
          type: string
        animation:
          description: make an animated GIF of the variants side by side
          type: boolean
        refine:
          description: the phyxel refinement (paper section 4) of one variant's run, per preset
          type: object
          required: [variant, presets]
          additionalProperties: false
          properties:
            variant: {type: string}
            groups: {type: array, items: {type: string}, minItems: 1,
                     description: "groups that press the surface (default: the free ones)"}
            presets: {type: array, minItems: 1,
                      items: {enum: [smoke, sand, rain, liquid]}}
            resolution: {type: integer, minimum: 2, description: "phyxels along the longer side"}
            rate: {type: number, exclusiveMinimum: 0, description: "surface steps per second (Hz)"}
            smoke_wire:
              description: "[x, y0, y1] (m): only the masses that crossed a smoke wire at x
                from y0 to y1 press the surface, until they leave the box along x (a
                streakline: mifluid refine --smoke-wire)"
              type: array
              items: {type: number}
              minItems: 3
              maxItems: 3
        perturbation:
          description: overrides that remove the experiment's perturbation
          type: array
          items: {type: string}
        profiles:
          description: overrides per profile name
          type: object
          additionalProperties: {type: array, items: {type: string}}
        variants:
          type: object
          minProperties: 1
          additionalProperties:
            type: object
            additionalProperties: false
            properties:
              overrides:
                description: the variant's `--set` overrides, in order (a later one wins); an
                  item may be a list of them, e.g. a YAML alias of another variant's
                $ref: "#/$defs/overrides"
              claims:
                description: what the paper says the variant shows (true) or does not (false);
                  null to measure a phenomenon the paper says nothing of
                type: object
                additionalProperties: {type: [boolean, "null"]}
                propertyNames:
                  enum: [curls, laminar, kelvin_helmholtz, von_karman, shock, dissipation,
                         two_way_force, momentum_balance, feedback]
              feedback:
                description: compare the motion of a free object with its motion in the run of
                  another variant (the reference fluid); gives the feedback criterion
                type: object
                required: [object, reference]
                additionalProperties: false
                properties:
                  object: {type: string, description: "the object's group"}
                  reference: {type: string, description: "the variant run in the reference fluid"}
              search:
                description: run every single simplification of this variant (true), or
                  only under the listed profiles
                oneOf:
                  - {type: boolean}
                  - {type: array, items: {type: string}, minItems: 1}
              refine_fluid:
                description: run the fluid of the experiment's regime group with its masses
                  `factor` times closer (mifluid.study.resolution, after the variant's
                  overrides), its z and k then re-chosen to keep the regime of variant
                  `regime_of` (characterize --match, in wave boxes as large as that variant's)
                type: object
                additionalProperties: false
                required: [factor, regime_of]
                properties:
                  factor: {type: number, exclusiveMinimum: 0}
                  regime_of: {type: string}
              one_seed:
                description: why this variant, whose regime bounds a phenomenon, runs the
                  profile's seeds and not its regime_seeds (measured outside every regime it
                  is judged in, so no verdict inside a regime rests on it); were it judged
                  inside one after all, its row says so
                type: string
              only:
                description: run this variant only under the listed profiles (a long run the
                  quick profile leaves out)
                type: array
                items: {type: string}
                minItems: 1
              regime:
                description: this variant's changes to the experiment's regime (e.g. its speed)
                $ref: "#/$defs/regime"
              analysis:
                description: this variant's changes to the experiment's analysis options
                $ref: "#/$defs/analysis"
              engine:
                description: what runs this variant's simulations (default the profile's);
                  lammps for a scene LAMMPS can run (mifluid lammps names what it cannot, and
                  what it runs by its nearest equivalent)
                enum: [mifluid, lammps]
$defs:
  overrides:
    type: array
    items:
      oneOf:
        - {type: string}
        - {$ref: "#/$defs/overrides"}
  analysis:
    description: options of mifluid.phenomena.analyze
    type: object
    additionalProperties: false
    properties:
      layers: {type: array, items: {type: string}, minItems: 2, maxItems: 2}
      obstacle: {type: string}
      until: {type: number, description: "time of the perturbation (s)"}
      direction: {type: array, items: {type: number}, minItems: 2, maxItems: 2}
      diameter:
        description: the obstacle's diameter D (m), or seen for the diameter the fluid's mean
          density shows (a solid body's; default its extent plus twice its contact threshold)
        oneOf:
          - {type: number, exclusiveMinimum: 0}
          - {enum: [seen]}
  regime:
    type: object
    additionalProperties: false
    properties:
      phenomena:
        description: the claims judged only inside the regime, each on its own bounds (the same
          in every experiment, mifluid.study.regime.BOUNDS) and its own numbers (Re, Ma from the
          one speed and length of mifluid.study.regime.DEFINITIONS)
        type: array
        items: {enum: [curls, kelvin_helmholtz, von_karman, shock]}
      group: {type: string, description: "the fluid's group"}
      length: {type: number, exclusiveMinimum: 0, description: "key length L (m): D, the
        layer's vorticity thickness, the jet's width"}
      speed: {type: number, exclusiveMinimum: 0, description: "key speed U (m/s): the flow
        speed or the velocity difference"}
      wall: {type: string, description: "a fixed group (the obstacle): the regime also measures
        the fluid's slip at a wall made like it (mifluid characterize --slip)"}

$schema: "https://json-schema.org/draft/2020-12/schema"
title: gwpaper workflow configuration
description: >
  config/config.yaml, validated by the Snakefile before any job runs (defaults below
  are filled in). Every key is explained in config/README.md. Case parameters that are
  not given take the solver's defaults, the paper's Chapter 3 values.
type: object
additionalProperties: false
required: [studies]
properties:
  reference_bridge:
    description: the bridge used to print speeds in km/h (V = f_v L omega_1)
    type: object
    additionalProperties: false
    default: {}
    properties:
      span_m: {type: number, exclusiveMinimum: 0, default: 20.0}
      f1_hz: {type: number, exclusiveMinimum: 0, default: 7.0}
  cases_per_job:
    description: >
      about how many of a study's cases one workflow job solves in one process (Python's
      start and the package's imports are paid once per job); a case's job is fixed by its
      name, so an edit reruns the job of the cases it touches
    type: integer
    minimum: 1
    maximum: 1000
    default: 8
  resonance_tolerance:
    description: relative distance of f_a from f_1 or f_2 that flags a resonant cell
    type: number
    exclusiveMinimum: 0
    maximum: 0.5
    default: 0.05
  defaults:
    description: case parameters every study starts from (over the solver's defaults)
    $ref: "#/$defs/case"
    default: {}
  roughness:
    type: object
    additionalProperties: false
    default: {}
    properties:
      case_parameters:
        description: >
          which filter parameters a case with roughness {fit: NAME} uses: "ode" (the
          filter whose spectrum is the fit, the fit's own q0_L3 and dc_L: q0 = S0_cyc,
          Delta_c = dc_cyc / 2 pi) or "paper" (q0 = 2 pi S0_cyc, Delta_c = dc_cyc, eq.
          2.15); both have the fitted variance
        type: string
        enum: [ode, paper]
        default: ode
      fits:
        description: named roughness fits, NAME -> {spectrum, span_m, label}
        type: object
        default: {}
        propertyNames: {$ref: "#/$defs/safe_name"}
        additionalProperties:
          type: object
          additionalProperties: false
          required: [spectrum]
          properties:
            spectrum:
              description: target spectrum as the fit CLI names it (fra:1 .. fra:6, iso:A ..)
              type: string
              pattern: "^[A-Za-z0-9]+:[A-Za-z0-9]+$"
            span_m: {type: number, exclusiveMinimum: 0, default: 20.0}
            label: {type: string}
      table:
        description: >
          table-2-fit: every shaping filter (first order, second order, a cascade of each
          number of `stages`) fitted to each of `spectra` over its standard's band, made
          nondimensional by `span_m` (rule fit_filters, one job)
        type: object
        additionalProperties: false
        default: {}
        properties:
          span_m: {type: number, exclusiveMinimum: 0, default: 20.0}
          spectra:
            description: the table's rows; none (the default) builds no table
            type: array
            uniqueItems: true
            items: {$ref: "#/$defs/track_or_road_spectrum"}
            default: []
          stages:
            description: the cascades fitted, by number of stages (a contact mass needs h'', 3 or more)
            type: array
            uniqueItems: true
            items: {type: integer, minimum: 1, maximum: 6}
            default: [2, 3]
  interfaces:
    description: >
      Chapter 2's interfaces computed (fig-2-interfaces, workflow/rules/roughness.smk,
      gwpaper.studies.interface_sweep): sigma of the contact force and of the deck acceleration
      against f_v for the spring, spring + dashpot and rigid-mass interfaces under the
      second-order and cascade roughness. Present (even empty) = built; the ranges are checked
      by gwpaper.studies.interface_sweep.settings
    type: object
    additionalProperties: false
    properties:
      f_v: {type: array, minItems: 1, items: {type: number, exclusiveMinimum: 0, maximum: 0.5}}
      modes: {type: integer, minimum: 1}
      output_points: {type: integer, minimum: 21}
      exact_lag_rtol: {type: number, minimum: 1.0e-6, maximum: 0.1}
  iri:
    description: >
      the International Roughness Index (Appendix A, workflow/rules/iri.smk): the expected
      IRI of the standard spectra, of every roughness fit and of the filters under `models`
      (table-A-iri), the road paper's Table 1 (table-A1) and a profile's segment IRIs
      (fig-A-iri-profile). Present (even empty) = built by `all` and shown in the report;
      left out = not built.
    type: object
    additionalProperties: false
    properties:
      spectra:
        description: standard spectra rated on their standard's band
        type: array
        uniqueItems: true
        items: {$ref: "#/$defs/standard_spectrum"}
        default: ["iso:A", "iso:B", "iso:C", "iso:D", "iso:E", "iso:F", "iso:G", "iso:H",
                  "fra:1", "fra:2", "fra:3", "fra:4", "fra:5", "fra:6"]
      models:
        description: >
          first-order filters given by case parameters, NAME -> {label, q0_L3 or S0_L3, dc_L,
          span_m}, rated in the paper's reading (q0 = 2 pi S0) and as the solver's filter
        type: object
        default: {}
        propertyNames: {$ref: "#/$defs/safe_name"}
        additionalProperties:
          type: object
          additionalProperties: false
          required: [dc_L, span_m]
          oneOf: [{required: [q0_L3]}, {required: [S0_L3]}]
          properties:
            label: {type: string}
            q0_L3: {type: number, exclusiveMinimum: 0}
            S0_L3: {type: number, exclusiveMinimum: 0}
            dc_L: {type: number, exclusiveMinimum: 0}
            span_m: {type: number, exclusiveMinimum: 0}
      profile:
        description: the profile whose segment IRIs are drawn (distance m, elevation m CSV)
        type: object
        additionalProperties: false
        default: {}
        properties:
          path:
            description: a profile CSV, or "shipped" (the package's synthetic ISO 8608 class C profile)
            type: string
            minLength: 1
            default: shipped
          label: {type: string, minLength: 1, default: "synthetic ISO 8608 class C profile (shipped)"}
          spectrum:
            description: the standard spectrum the profile was drawn from, if any (the figure's reference line)
            $ref: "#/$defs/standard_spectrum"
      segment_m:
        description: reporting segment of the profile (m)
        type: number
        exclusiveMinimum: 0
        default: 100.0
  comfort:
    description: "ISO 2631-1 Annex C comfort bands, for a table's `text: comfort` column"
    type: object
    additionalProperties: false
    default: {}
    properties:
      gravity_m_s2: {type: number, exclusiveMinimum: 0, default: 9.81}
      bands:
        type: array
        minItems: 1
        items:
          type: object
          additionalProperties: false
          required: [reaction]
          properties:
            reaction: {type: string, minLength: 1}
            lower: {type: number, minimum: 0}
            upper: {type: number, exclusiveMinimum: 0}
        default:
          - {reaction: "not uncomfortable", upper: 0.315}
          - {reaction: "a little uncomfortable", lower: 0.315, upper: 0.63}
          - {reaction: "fairly uncomfortable", lower: 0.5, upper: 1.0}
          - {reaction: "uncomfortable", lower: 0.8, upper: 1.6}
          - {reaction: "very uncomfortable", lower: 1.25, upper: 2.5}
          - {reaction: "extremely uncomfortable", lower: 2.0}
  figures:
    type: object
    additionalProperties: false
    default: {}
    properties:
      dpi: {type: integer, minimum: 50, maximum: 600, default: 150}
      chapter2:
        description: draw the roughness-model figures (gwpaper.figures.roughness; fig-2.*, fig-A3)
        type: boolean
        default: true
  report:
    description: options of the report; see config/README.md
    type: object
  verification:
    description: >
      the verification study (Appendix D, workflow/rules/verification.smk): exact-lag Monte
      Carlo, modal convergence, moving-force closed form, filter identities. Present (even
      empty) = built by `all` and shown in the report; left out = not built.
    type: object
    additionalProperties: false
    properties:
      samples:
        description: Monte Carlo samples per lag-model case
        type: integer
        minimum: 2
        default: 4000
      seed:
        description: seed of the first lag-model case (case k uses seed + k)
        type: integer
        minimum: 0
        default: 20261213
  design:
    description: >
      the design check of bridges for real trains (report "Checking a bridge",
      workflow/rules/design.smk, gwpaper.studies.design_settings): present (even {}) = built;
      the types are checked here, the names and ranges by gwpaper.studies.design_settings.settings
    type: object
    additionalProperties: false
    properties:
      trains:
        description: hslm-a (HSLM-A1..A10) or a list of names
        oneOf:
          - {type: string, enum: [hslm-a, HSLM-A]}
          - {type: array, minItems: 1, items: {type: string, pattern: "^HSLM-?A(10|[1-9])$"}}
      speeds_kmh:
        type: object
        additionalProperties: false
        properties:
          start: {type: number, exclusiveMinimum: 0}
      models:
        type: object
        additionalProperties: false
        minProperties: 1
        properties:
          forces:
            type: [object, "null"]
            additionalProperties: false
            properties:
              step_kmh: {type: number, exclusiveMinimum: 0, maximum: 5}
              additional_damping: {type: [string, "null"], enum: [en1991, null]}
              trains: {type: [string, array, "null"]}
          units:
            type: [object, "null"]
            additionalProperties: false
            properties:
              step_kmh: {type: number, exclusiveMinimum: 0, maximum: 10}
              start_kmh: {type: [number, "null"], exclusiveMinimum: 0}
              trains: {type: [string, array, "null"]}
              chunks: {type: integer, minimum: 1}
              resonance_speeds: {type: boolean}
              first_order_comparison: {type: boolean}
              solver:
                type: object
                additionalProperties: false
                properties:
                  max_step: {type: number, exclusiveMinimum: 0, maximum: 1}
                  rtol: {type: number, exclusiveMinimum: 0, maximum: 1.0e-2}
                  exact_lag_rtol: {type: number, minimum: 1.0e-8, maximum: 0.1}
      refine:
        type: object
        additionalProperties: false
        properties:
          half_width_kmh: {type: number, exclusiveMinimum: 0}
          step_kmh: {type: number, exclusiveMinimum: 0}
      k: {type: number, exclusiveMinimum: 0}
      comfort_band: {type: string}
      alpha: {type: number, exclusiveMinimum: 0}
      maintenance: {type: string, enum: [careful, standard]}
      bridges:
        type: object
        minProperties: 1
        propertyNames: {pattern: "^[a-z][a-z0-9]*(-[a-z0-9]+)*$"}
        additionalProperties:
          type: object
          additionalProperties: false
          properties:
            bridge:
              type: object
              additionalProperties: false
              properties:
                spans: {type: integer, enum: [1, 2]}
                span_m: {type: number, exclusiveMinimum: 0}
                f1_hz: {type: number, exclusiveMinimum: 0}
                mass_per_m_kg: {type: number, exclusiveMinimum: 0}
                damping: {type: number, minimum: 0, exclusiveMaximum: 1}
            modes: {type: integer, minimum: 1}
            track: {type: string, enum: [ballasted, direct_fastening]}
            roughness:
              description: the track or road class, as a physical case file gives it
              type: object
              additionalProperties: false
              properties:
                spectrum: {type: string, pattern: "^[A-Za-z0-9]+:[A-Za-z0-9]+$"}
                model: {type: string, enum: [spectrum, first_order, second_order, cascade]}
                stages: {type: integer, minimum: 1}
                band_m: {type: array, items: {type: number, exclusiveMinimum: 0}, minItems: 2, maxItems: 2}
                reading: {type: string, enum: [ode, paper]}
            line_speed_kmh: {type: number, exclusiveMinimum: 0}
            models: {type: array, minItems: 1, items: {type: string}}
  response_surface:
    description: >
      the response-surface sweep (Appendix E, workflow/rules/response_surface.smk); the
      types are checked here, the keys and ranges by gwpaper.studies.surface.settings
    type: object
    additionalProperties: false
    default: {}
    properties:
      enabled: {type: boolean}
      f_v: {$ref: "#/$defs/sweep_axis"}
      l_L: {$ref: "#/$defs/sweep_axis"}
      chunks: {type: integer, minimum: 1}
      base: {$ref: "#/$defs/case"}
      overlay_study: {type: string}
      exact_lag:
        description: the same maps with exact lags, per vehicle (gwpaper.studies.surface_exact)
        type: object
        additionalProperties: false
        properties:
          rtol: {type: number, minimum: 1.0e-8, maximum: 0.1}
          vehicles:
            type: object
            minProperties: 1
            additionalProperties:
              type: object
              additionalProperties: false
              properties:
                f_v: {$ref: "#/$defs/sweep_axis"}
                l_L: {$ref: "#/$defs/sweep_axis"}
                chunks: {type: integer, minimum: 1}
                base: {$ref: "#/$defs/case"}
  forensics:
    description: >
      the forensic study (appendix "What the paper computed", workflow/rules/forensics.smk):
      every reading the paper supports against its published tables. Present (even empty) =
      built by `all`; the keys and ranges are checked by gwpaper.studies.forensics.plan.settings
    type: object
    additionalProperties: false
    properties:
      enabled: {type: boolean, default: true}
      tables:
        description: the published tables compared (ids of study tables with paper values)
        type: array
        minItems: 1
        items: {type: string, pattern: "^table-"}
        default: [table-3.2, table-3.3, table-A-comfort]
      chunks: {type: integer, minimum: 1, default: 2}
      exact_lag_rtol: {type: number, minimum: 1.0e-8, maximum: 0.1, default: 1.0e-3}
      top: {type: integer, minimum: 1, default: 10}
      reproduced:
        description: a cell is reproduced when |reproduced / paper - 1| is at most this, by statistic
        type: object
        additionalProperties: false
        properties:
          E: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 10}
          VAR: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 10}
          RMS: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 10}
  studies:
    description: study name -> study; each study expands into named cases
    type: object
    minProperties: 1
    propertyNames: {$ref: "#/$defs/study_name"}
    additionalProperties: {$ref: "#/$defs/study"}

$defs:
  safe_name: {type: string, pattern: "^[A-Za-z0-9][A-Za-z0-9._-]*$"}
  standard_spectrum: {type: string, pattern: "^(iso:[A-H]|fra:[1-6])$"}
  track_or_road_spectrum: {type: string, pattern: "^(iso:[A-H]|fra:[1-6]|german:(low|high))$"}
  sweep_axis:
    type: object
    additionalProperties: false
    properties:
      start: {type: number, exclusiveMinimum: 0}
      stop: {type: number, exclusiveMinimum: 0}
      num: {type: integer, minimum: 2}
  study_name: {type: string, pattern: "^[A-Za-z][A-Za-z0-9_]*$"}

  # ---- one field each, so that case overrides and axis values share the ranges
  spans: {type: integer, enum: [1, 2]}
  modes: {type: integer, minimum: 1, maximum: 60}
  damping: {type: number, minimum: 0, exclusiveMaximum: 1}
  response_method: {type: string, enum: [modal, mode_acceleration]}
  static_peak:
    description: the DAF denominator, the static peak with the beam's modes or the exact one; null follows response_method
    anyOf:
      - {type: "null"}
      - {type: string, enum: [modes, exact]}
  count: {type: integer, minimum: 1, maximum: 64}
  length: {type: number, minimum: 0, maximum: 10}
  positions:
    anyOf:
      - {type: "null"}
      - {type: array, minItems: 1, items: {type: number, minimum: 0}}
  positive_or_list:
    anyOf:
      - {type: number, exclusiveMinimum: 0}
      - {type: array, minItems: 1, items: {type: number, exclusiveMinimum: 0}}
  nonnegative_or_list:
    anyOf:
      - {type: number, minimum: 0}
      - {type: array, minItems: 1, items: {type: number, minimum: 0}}
  f_v: {type: number, exclusiveMinimum: 0, maximum: 1}
  f_g: {type: number, exclusiveMinimum: 0, maximum: 1}
  q0_L3: {type: number, minimum: 0, maximum: 1.0e-2}
  dc_L: {type: number, exclusiveMinimum: 0, maximum: 1000}
  fit: {$ref: "#/$defs/safe_name"}
  approach: {type: string, enum: [smooth, rough]}
  lag: {type: string, enum: [correlated_noise, exact]}
  tau_end:
    anyOf:
      - {type: "null"}
      - {type: number, exclusiveMinimum: 0, maximum: 1000}
  output_points: {type: integer, minimum: 2, maximum: 1000000}

  physical_overrides:
    description: overrides of a physical study's case (gwpaper.model.physical checks them)
    type: object
    minProperties: 1
    propertyNames: {enum: [bridge, vehicle, speed_kmh, acceleration_m_s2, roughness, modes, solver, response_method,
                           gravity_m_s2]}
  case:
    description: overrides of the solver's case (all keys optional)
    type: object
    additionalProperties: false
    properties:
      beam:
        type: object
        additionalProperties: false
        properties:
          spans: {$ref: "#/$defs/spans"}
          modes: {$ref: "#/$defs/modes"}
          damping: {$ref: "#/$defs/damping"}
          response_method: {$ref: "#/$defs/response_method"}
          static_peak: {$ref: "#/$defs/static_peak"}
      vehicles:
        type: object
        additionalProperties: false
        properties:
          count: {$ref: "#/$defs/count"}
          length: {$ref: "#/$defs/length"}
          positions: {$ref: "#/$defs/positions"}
          mu: {$ref: "#/$defs/positive_or_list"}
          eta: {$ref: "#/$defs/positive_or_list"}
          f_k1: {$ref: "#/$defs/positive_or_list"}
          f_k2: {$ref: "#/$defs/positive_or_list"}
          f_c: {$ref: "#/$defs/nonnegative_or_list"}
      f_v: {$ref: "#/$defs/f_v"}
      f_g: {$ref: "#/$defs/f_g"}
      roughness:
        description: "{q0_L3, dc_L}, {S0_L3, dc_L} (q0 = 2 pi S0) or {fit: NAME}; lag: correlated_noise or exact"
        type: object
        additionalProperties: false
        properties:
          q0_L3: {$ref: "#/$defs/q0_L3"}
          S0_L3: {$ref: "#/$defs/q0_L3"}
          dc_L: {$ref: "#/$defs/dc_L"}
          fit: {$ref: "#/$defs/fit"}
          lag: {$ref: "#/$defs/lag"}
      approach: {$ref: "#/$defs/approach"}
      tau_end: {$ref: "#/$defs/tau_end"}
      output_points: {$ref: "#/$defs/output_points"}
      solver:
        type: object
        additionalProperties: false
        properties:
          integrator: {type: string, enum: [magnus, ode]}
          max_step: {type: number, exclusiveMinimum: 0, maximum: 1}
          rtol: {type: number, exclusiveMinimum: 0, maximum: 0.01}
          exact_lag_rtol: {type: number, minimum: 1.0e-8, maximum: 0.1}

  study:
    type: object
    additionalProperties: false
    required: [label]
    properties:
      label: {type: string, minLength: 1, description: "shown in figures and the report"}
      description: {type: string, description: "a paragraph under the study's report section"}
      paper: {type: string, description: "where the study is in the paper"}
      base: {$ref: "#/$defs/case"}
      physical:
        description: >
          a physical case (README "Checking a bridge": bridge, vehicle, speed_kmh, ...) in place
          of base and defaults; its axes set physical keys (gwpaper.studies.expand.PHYSICAL_KEYS,
          read and checked by gwpaper.model.physical)
        type: object
        required: [bridge, vehicle]
      grid:
        type: array
        default: []
        items: {$ref: "#/$defs/axis"}
      figures:
        description: figure id -> figure; left out = the default figure, {} = none
        type: object
        propertyNames: {$ref: "#/$defs/figure_id"}
        additionalProperties: {$ref: "#/$defs/figure"}
      tables:
        description: table id -> table; left out = the default table, {} = none
        type: object
        propertyNames: {$ref: "#/$defs/table_id"}
        additionalProperties: {$ref: "#/$defs/table"}

  # ---- figures and tables of a study (config/README.md, "Figures and tables"); the
  # references between them (coordinates, studies, columns) are checked by
  # gwpaper.studies.outputs once the studies are expanded
  figure_id: {type: string, pattern: "^fig-([0-9]+[.][0-9]+|[A-Z][0-9]+|([0-9]+|[A-Z])-[a-z][a-z0-9]*(-[a-z0-9]+)*)$"}
  table_id: {type: string, pattern: "^table-([0-9]+[.][0-9]+|[A-Z][0-9]+|([0-9]+|[A-Z])-[a-z][a-z0-9]*(-[a-z0-9]+)*)$"}
  coordinate: {type: string, pattern: "^[A-Za-z0-9_][A-Za-z0-9._-]*$"}
  where:
    description: coordinate -> value, or a list of allowed values
    type: object
    propertyNames: {$ref: "#/$defs/coordinate"}
  response:
    enum: [v_mid, M_mid, M_sup, S_095, a_mid, body_acc, contact_force]
  stat: {enum: [mean, variance, rms]}
  text_template: {type: string, minLength: 1}
  figure:
    type: object
    additionalProperties: false
    required: [title, panels]
    properties:
      title: {type: string, minLength: 1}
      paper: {type: string}
      caption: {type: string}
      panels:
        type: array
        minItems: 1
        items: {$ref: "#/$defs/panel"}
      rows: {$ref: "#/$defs/coordinate"}
      color: {$ref: "#/$defs/coordinate"}
      style: {$ref: "#/$defs/coordinate"}
      where: {$ref: "#/$defs/where"}
      yscale: {enum: [linear, log]}
      wrap: {type: integer, minimum: 1}
      overlay:
        type: array
        items: {$ref: "#/$defs/overlay"}
  panel:
    type: object
    additionalProperties: false
    required: [stat, response]
    properties:
      stat: {$ref: "#/$defs/stat"}
      response: {$ref: "#/$defs/response"}
      kind: {enum: [history, peak]}
      x: {$ref: "#/$defs/coordinate"}
      where: {$ref: "#/$defs/where"}
      x_units: {enum: [km/h]}
      scale: {type: number}
      units: {type: string}
  overlay:
    type: object
    additionalProperties: false
    required: [study, label]
    properties:
      study: {$ref: "#/$defs/study_name"}
      label: {type: string, minLength: 1}
      style: {enum: ["-", "--", ":", "-."]}
      match:
        type: array
        minItems: 1
        items: {$ref: "#/$defs/coordinate"}
  table:
    type: object
    additionalProperties: false
    required: [title]
    properties:
      title: {type: string, minLength: 1}
      caption: {type: string}
      label: {type: string}
      where: {$ref: "#/$defs/where"}
      rows:
        type: array
        minItems: 1
        items: {$ref: "#/$defs/table_line"}
      columns:
        type: array
        minItems: 1
        items: {$ref: "#/$defs/table_line"}
      cell: {$ref: "#/$defs/cell"}
      flag: {enum: [resonance]}
      notes:
        type: array
        items: {type: string}
      arrival_grid:
        description: f_a on a grid of l/L and f_v (rows and columns), no case solved
        type: object
        additionalProperties: false
        required: [l_L, f_v]
        properties:
          l_L: {type: array, minItems: 1, items: {type: number, exclusiveMinimum: 0}}
          f_v: {type: array, minItems: 1, items: {$ref: "#/$defs/f_v"}}
  cell_fields:
    study: {$ref: "#/$defs/study_name"}
    match:
      type: array
      minItems: 1
      items: {$ref: "#/$defs/coordinate"}
    where: {$ref: "#/$defs/where"}
    response: {$ref: "#/$defs/response"}
    stat: {$ref: "#/$defs/stat"}
    attr: {enum: [f_a, f_v, f_g, vehicles_length, vehicles_count, beam_modes, beam_damping, tau_end]}
    reduce: {enum: [max, min, maxabs]}
    after_tau: {type: number, minimum: 0}
    fmt: {type: string, pattern: "^[-+ ]?[0-9]*([.][0-9]+)?[eEfFgG%]$"}
    text: {enum: [speed, comfort]}
    of: {type: string}
    compare: {type: string}
  cell:
    type: object
    additionalProperties: false
    properties:
      study: {$ref: "#/$defs/cell_fields/study"}
      match: {$ref: "#/$defs/cell_fields/match"}
      where: {$ref: "#/$defs/cell_fields/where"}
      response: {$ref: "#/$defs/cell_fields/response"}
      stat: {$ref: "#/$defs/cell_fields/stat"}
      attr: {$ref: "#/$defs/cell_fields/attr"}
      reduce: {$ref: "#/$defs/cell_fields/reduce"}
      after_tau: {$ref: "#/$defs/cell_fields/after_tau"}
      fmt: {$ref: "#/$defs/cell_fields/fmt"}
      text: {$ref: "#/$defs/cell_fields/text"}
      of: {$ref: "#/$defs/cell_fields/of"}
      compare: {$ref: "#/$defs/cell_fields/compare"}
  table_line:
    description: a row or a column; each = case or a coordinate generates one per value
    type: object
    additionalProperties: false
    properties:
      each: {$ref: "#/$defs/coordinate"}
      id: {type: string, pattern: "^[A-Za-z0-9_{}.][A-Za-z0-9_{}./-]*$"}
      label: {type: string}
      cells:
        description: column id -> the name of this row's cell in it; other columns stay blank
        type: object
        additionalProperties: {type: string, pattern: "^[A-Za-z0-9_.][A-Za-z0-9_./-]*$"}
      study: {$ref: "#/$defs/cell_fields/study"}
      match: {$ref: "#/$defs/cell_fields/match"}
      where: {$ref: "#/$defs/cell_fields/where"}
      response: {$ref: "#/$defs/cell_fields/response"}
      stat: {$ref: "#/$defs/cell_fields/stat"}
      attr: {$ref: "#/$defs/cell_fields/attr"}
      reduce: {$ref: "#/$defs/cell_fields/reduce"}
      after_tau: {$ref: "#/$defs/cell_fields/after_tau"}
      fmt: {$ref: "#/$defs/cell_fields/fmt"}
      text: {$ref: "#/$defs/cell_fields/text"}
      of: {$ref: "#/$defs/cell_fields/of"}
      compare: {$ref: "#/$defs/cell_fields/compare"}

  axis:
    description: >
      value axis {key, tag, values}, variant axis {name, tag, variants}, label axis
      {name, values} or {zip: [axis, ...]}
    type: object
    additionalProperties: false
    properties:
      key:
        description: the dotted case key the axis sets
        enum: [beam.spans, beam.modes, beam.damping, beam.response_method, beam.static_peak, vehicles.count,
               vehicles.length,
               vehicles.positions, vehicles.mu, vehicles.eta, vehicles.f_k1, vehicles.f_k2,
               vehicles.f_c, f_v, f_g, roughness.q0_L3, roughness.S0_L3, roughness.dc_L,
               roughness.fit, roughness.lag, approach, tau_end, output_points, solver.exact_lag_rtol,
               speed_kmh, acceleration_m_s2, vehicle.train, vehicle.model, modes, bridge.damping]
      tag: {type: string, pattern: "^[A-Za-z0-9._-]*$"}
      name: {type: string, pattern: "^[A-Za-z_][A-Za-z0-9_]*$"}
      values:
        type: array
        minItems: 1
        items: {type: [number, string, boolean, array, "null"]}
      variants:
        type: object
        minProperties: 1
        propertyNames: {$ref: "#/$defs/safe_name"}
        additionalProperties:
          anyOf:
            - {$ref: "#/$defs/case"}
            - {$ref: "#/$defs/physical_overrides"}
            - {type: "null"}
      zip:
        type: array
        minItems: 2
        items: {$ref: "#/$defs/axis"}
    oneOf:
      - {required: [values]}
      - {required: [variants]}
      - {required: [zip]}
    allOf:
      - if: {required: [key], properties: {key: {const: beam.spans}}}
        then: {properties: {values: {items: {$ref: "#/$defs/spans"}}}}
      - if: {required: [key], properties: {key: {const: beam.modes}}}
        then: {properties: {values: {items: {$ref: "#/$defs/modes"}}}}
      - if: {required: [key], properties: {key: {const: beam.damping}}}
        then: {properties: {values: {items: {$ref: "#/$defs/damping"}}}}
      - if: {required: [key], properties: {key: {const: beam.response_method}}}
        then: {properties: {values: {items: {$ref: "#/$defs/response_method"}}}}
      - if: {required: [key], properties: {key: {const: beam.static_peak}}}
        then: {properties: {values: {items: {$ref: "#/$defs/static_peak"}}}}
      - if: {required: [key], properties: {key: {const: vehicles.count}}}
        then: {properties: {values: {items: {$ref: "#/$defs/count"}}}}
      - if: {required: [key], properties: {key: {const: vehicles.length}}}
        then: {properties: {values: {items: {$ref: "#/$defs/length"}}}}
      - if: {required: [key], properties: {key: {const: vehicles.positions}}}
        then: {properties: {values: {items: {$ref: "#/$defs/positions"}}}}
      - if: {required: [key], properties: {key: {enum: [vehicles.mu, vehicles.eta, vehicles.f_k1, vehicles.f_k2]}}}
        then: {properties: {values: {items: {$ref: "#/$defs/positive_or_list"}}}}
      - if: {required: [key], properties: {key: {const: vehicles.f_c}}}
        then: {properties: {values: {items: {$ref: "#/$defs/nonnegative_or_list"}}}}
      - if: {required: [key], properties: {key: {const: f_v}}}
        then: {properties: {values: {items: {$ref: "#/$defs/f_v"}}}}
      - if: {required: [key], properties: {key: {const: f_g}}}
        then: {properties: {values: {items: {$ref: "#/$defs/f_g"}}}}
      - if: {required: [key], properties: {key: {enum: [roughness.q0_L3, roughness.S0_L3]}}}
        then: {properties: {values: {items: {$ref: "#/$defs/q0_L3"}}}}
      - if: {required: [key], properties: {key: {const: roughness.dc_L}}}
        then: {properties: {values: {items: {$ref: "#/$defs/dc_L"}}}}
      - if: {required: [key], properties: {key: {const: roughness.fit}}}
        then: {properties: {values: {items: {$ref: "#/$defs/fit"}}}}
      - if: {required: [key], properties: {key: {const: roughness.lag}}}
        then: {properties: {values: {items: {$ref: "#/$defs/lag"}}}}
      - if: {required: [key], properties: {key: {const: approach}}}
        then: {properties: {values: {items: {$ref: "#/$defs/approach"}}}}
      - if: {required: [key], properties: {key: {const: tau_end}}}
        then: {properties: {values: {items: {$ref: "#/$defs/tau_end"}}}}
      - if: {required: [key], properties: {key: {const: output_points}}}
        then: {properties: {values: {items: {$ref: "#/$defs/output_points"}}}}

# gwpaper: the studies of "Dynamics of structures due to a group of vehicles moving on
# random surfaces" (report + two conference papers). Every key is explained in
# config/README.md; the schema with the defaults is workflow/schemas/config.schema.yaml.
#
# Where the paper is inconsistent, a comment marked READING says which reading is taken.

# The paper's reference bridge: a 20 m span with a 7 Hz first frequency (Sec. 3.3.1).
# Only used to print speeds in km/h (V = f_v L omega_1, so f_v = 0.06 -> 190 km/h).
reference_bridge:
  span_m: 20.0
  f1_hz: 7.0

# A cell of an arrival-rate table is "resonant" when f_a is within this relative
# distance of f_1 = 1 or f_2 = 1.5622 (two equal spans). READING: the paper underlines
# resonant cells without a rule; 5% reproduces every underline of the normal-speed
# Table 1, but Table 3.1 also underlines 0.94 (5.8% from f_1) and 1.08 (7.7%), while the
# normal-speed table leaves 0.94 plain. The tables show our flag and the paper's
# underline side by side.
resonance_tolerance: 0.05

# About how many of a study's cases one job solves in one process: Python's start and the
# package's imports (about 1 s) would otherwise cost more than most solves. A case's job
# is fixed by its name (gwpaper.studies.expand.case_jobs).
cases_per_job: 8

# Every case starts from these values: the paper's Chapter 3, Sec. 3.3.
defaults:
  beam:
    spans: 2            # two equal spans
    modes: 6            # not stated in the paper: 3 antisymmetric + 3 symmetric modes
    damping: 0.01       # xi
  vehicles:
    count: 2            # two 2DOF units (Fig. 3.1a)
    length: 0.5         # l/L, lead to last unit
    mu: 0.20            # M / (mbar L), per unit
    eta: 0.1            # m / (mbar L), per unit. READING: Chapter 3's 0.1, not the
                        # conference papers' "eta = 0.1 mu" (= 0.02)
    f_k1: 0.05
    f_k2: 0.20
    f_c: 0.02
  f_v: 0.08
  f_g: 0.01
  roughness:
    q0_L3: 0.0625e-6    # rail roughness (Sec. 3.3)
    dc_L: 2.5
  approach: smooth      # the lead unit comes off a smooth rigid approach at tau = 0
  output_points: 1001

# Roughness fits (Chapter 2, Sec. 2.3.5): a first-order filter fitted to a standard
# spectrum, nondimensionalised by span_m. Cases say `roughness: {fit: NAME}` to use one.
# q0_L3 and dc_L of a fit (gwpaper fit --json, results/roughness/NAME.json) are those of the
# filter ODE whose spectrum is the fit (q0 = S0_cyc, Delta_c = dc_cyc / 2 pi of the cycles/m
# fit S0_cyc/(1 + (r dc_cyc)^2)).
roughness:
  # READING: the paper's eq. 2.9 reads r in cycles/m (its figures), but the filter ODE
  # Delta_c h' + h = W with q0 = 2 pi S0 and Delta_c = dc (eq. 2.15) has, in cycles/m, the
  # PSD q0 / (1 + (2 pi r Delta_c)^2): its corner is at 1/(2 pi dc), not 1/dc, so the two
  # do not describe the same process (same variance, different spectrum). The paper's own
  # rail and road cases (q0/L^3, dc/L below) are used as printed, q0 = 2 pi S0 and
  # Delta_c = dc. Cases fitted to the FRA spectra use the filter whose spectrum is the
  # fit ("ode": q0 = S0_cyc, Delta_c = dc_cyc / 2 pi, the fit's own q0_L3 and dc_L);
  # "paper" would keep eq. 2.15 (q0 = 2 pi S0_cyc, Delta_c = dc_cyc).
  case_parameters: ode
  fits:
    fra4:
      spectrum: "fra:4"
      label: "US FRA track class 4"
      span_m: 20.0      # READING: the reference bridge's span (Chapter 2 used L = 30 m)
    fra5:
      spectrum: "fra:5"
      label: "US FRA track class 5"
      span_m: 20.0
    fra6:
      spectrum: "fra:6"
      label: "US FRA track class 6"
      span_m: 20.0
  # table-2-fit: every shaping filter of Chapter 2 (first order, second order, cascades of
  # `stages` first-order stages) fitted to each spectrum over its standard's band, at span_m
  # (one job, a few seconds; gwpaper fit SPECTRUM --filter F prints any one of them)
  table:
    span_m: 20.0
    spectra: ["fra:1", "fra:2", "fra:3", "fra:4", "fra:5", "fra:6",
              "iso:A", "iso:B", "iso:C", "iso:D", "iso:E", "iso:F", "iso:G", "iso:H",
              "german:low", "german:high"]
    stages: [2, 3]      # a contact mass needs h'': at least 3 stages

# Chapter 2's interfaces computed (paper Sec. 2.4, Figs. 2.12-2.14; fig-2-interfaces, one job of
# about 15 s): sigma of the contact force and of the deck acceleration against f_v for the
# spring, spring + dashpot and rigid-mass interfaces under a second-order filter and a
# three-stage cascade. READING: the paper computes none of them; the units are its Chapter 3
# pair, the dashpot f_c2 = 0.01 (a damping ratio of 0.079 of the wheel on its contact spring,
# about an HSLM axle's on ballasted track), the contact mass eta_c = 0.05 = eta/2, the
# roughness the Verification appendix's (gwpaper.studies.interface_sweep).
interfaces:
  f_v: [0.04, 0.06, 0.08, 0.10, 0.12, 0.14]

# The International Roughness Index (Appendix A; gwpaper iri): road agencies, and the road
# paper's Table 1 (table-A1), rate roads by IRI (m/km), the Golden Car's suspension stroke per
# distance at 80 km/h. table-A-iri gives the expected IRI of the ISO 8608 classes A-H and the
# US FRA classes 1-6 (`spectra`, the default), of every fit above and of the filters below,
# each with its Table 1 class; fig-A-iri-profile the segment IRIs of `profile`.
iri:
  models:
    # READING: the road paper's PSD A/B/C, as the study single_span_road solves them: q0/L^3,
    # read as q0 = 2 pi S0 and dc = Delta_c in S0/(1 + (r dc)^2) with r in cycles/m (eq. 2.15).
    # The table gives beside it the IRI of the filter the solver integrates, whose PSD in
    # cycles/m is q0/(1 + (2 pi r Delta_c)^2) (see `roughness` above).
    road_A: {label: "Road paper PSD A (road)", q0_L3: 1.25e-6, dc_L: 2.5, span_m: 20.0}
    road_B: {label: "Road paper PSD B", q0_L3: 0.25e-6, dc_L: 2.5, span_m: 20.0}
    road_C: {label: "Road paper PSD C (rail)", q0_L3: 0.0625e-6, dc_L: 2.5, span_m: 20.0}
    # Chapter 2's PSD A-D (Fig. 2.11), as the study roughness_levels solves them, dimensioned
    # with Chapter 2's L = 30 m (S0 = 8.1e-5 m^3, the S0 = 8e-5 m^3 of Sec. 2.3.1)
    ch2_A: {label: "Chapter 2 PSD A", S0_L3: 3.0e-9, dc_L: 1.67, span_m: 30.0}
    ch2_B: {label: "Chapter 2 PSD B", S0_L3: 3.0e-9, dc_L: 3.33, span_m: 30.0}
    ch2_C: {label: "Chapter 2 PSD C", S0_L3: 3.0e-9, dc_L: 5.33, span_m: 30.0}
    ch2_D: {label: "Chapter 2 PSD D", S0_L3: 3.0e-9, dc_L: 6.67, span_m: 30.0}
  profile:
    path: shipped       # the package's profile_iso_C_synthetic.csv: synthetic, not measured
    label: "synthetic ISO 8608 class C profile (shipped)"
    spectrum: "iso:C"   # what it was drawn from: the figure's reference line
  segment_m: 100.0

# ISO 2631-1 Annex C comfort reactions to the weighted RMS acceleration (m/s^2), for a
# table column `text: comfort` (Table A-comfort); the road-roughness conference paper
# quotes the same bands in g (its Table 2). The bands overlap, as in the standard: a
# value in two bands gets both reactions.
comfort:
  gravity_m_s2: 9.81
  bands:
    - {reaction: "not uncomfortable", upper: 0.315}
    - {reaction: "a little uncomfortable", lower: 0.315, upper: 0.63}
    - {reaction: "fairly uncomfortable", lower: 0.5, upper: 1.0}
    - {reaction: "uncomfortable", lower: 0.8, upper: 1.6}
    - {reaction: "very uncomfortable", lower: 1.25, upper: 2.5}
    - {reaction: "extremely uncomfortable", lower: 2.0}

# Verification beyond the paper (Appendix D): exact-lag Monte Carlo against the lag model,
# modal convergence, the moving-force closed form and the filter identities (report
# chapter "Verification"). Leave the section out to skip it.
verification:
  samples: 4000         # Monte Carlo samples per lag-model case
  seed: 20261213        # case k of the lag study uses seed + k

# Checking a bridge (report "Checking a bridge"): named bridges in SI units, the HSLM-A
# trains of EN 1991-2 Annex E, speeds up to 1.2 x the line speed (EN 1991-2 6.4.6.2), two
# vehicle models (6.4.6): moving forces (every train, seconds per bridge) and 2DOF units on
# a named track class (E, sigma, E + k sigma; tens of seconds per train and bridge). Per
# bridge: the envelope (results/design/{bridge}/envelope.nc), the deck acceleration against
# EN 1990 A2's limit and 6.4.6.5's governing effect against LM71, fig-R-envelope-{bridge},
# table-R-envelope-{bridge}; over the units: fig-R1, fig-R2, table-R1, table-R2 (comfort,
# roughness tolerance). Units of every train at every 10 km/h are a config change
# (models.units.trains: hslm-a, start_kmh: 100; about ten minutes of CPU per train and bridge).
design:
  trains: hslm-a        # EN 1991-2 Annex E: HSLM-A1..A10 (or a list of names)
  speeds_kmh: {start: 100.0}               # to 1.2 x each bridge's line speed (EN 1991-2 6.4.6.2)
  models:
    # the code's standard method: moving axle loads, 5 km/h steps and +-5 km/h at 0.5 km/h
    # around every resonance speed, with EN 1991-2 6.4.6.3.1's Delta zeta (L < 30 m)
    forces: {step_kmh: 5.0, additional_damping: en1991}
    # the paper's model: 2DOF units on the rough track (exact lags, seconds per speed): one
    # train from 200 km/h by 10 km/h and its resonance speeds (20 speeds, 4 jobs)
    units: {step_kmh: 10.0, start_kmh: 200.0, trains: [HSLM-A1], chunks: 4}
  refine: {half_width_kmh: 5.0, step_kmh: 0.5}
  k: 3.0                # design value E + k sigma (units)
  comfort_band: "not uncomfortable"        # the ISO 2631 band the RMS body acceleration must stay in
  alpha: 1.0            # LM71's classification factor (EN 1991-2 6.3.2(3))
  maintenance: careful  # Phi_2 (careful) or Phi_3 (standard), EN 1991-2 6.4.5.2(3)
  bridges:
    paper:              # the paper's two-span bridge
      bridge: {spans: 2, span_m: 20.0, f1_hz: 7.0, mass_per_m_kg: 15000.0, damping: 0.01}
      modes: 3          # EN 1990 A2.4.4.2.1: frequencies up to max(30 Hz, 1.5 f_1, f_3): 7, 10.9, 28 Hz
      track: ballasted  # deck limit 3.5 m/s^2 (direct_fastening: 5 m/s^2)
      roughness: {spectrum: "fra:6"}
      line_speed_kmh: 300.0
    short-span:         # a 15 m simple span, moving forces only
      bridge: {spans: 1, span_m: 15.0, f1_hz: 8.0, mass_per_m_kg: 12000.0, damping: 0.015}
      modes: 3          # 8, 32, 72 Hz
      track: ballasted
      roughness: {spectrum: "fra:6"}
      line_speed_kmh: 250.0
      models: [forces]

# Response surface (Appendix E): peak moments of the beam DAFs over speed and unit spacing,
# two units on `defaults` (rail roughness); the grid holds the paper's Table 3.1 cases.
response_surface:
  enabled: true
  f_v: {start: 0.02, stop: 0.14, num: 49}   # step 0.0025
  l_L: {start: 0.10, stop: 1.00, num: 37}   # step 0.025
  chunks: 4
  base: {}                                  # case overrides over `defaults`
  overlay_study: high_speed_two_span
  # The same maps with exact lags, for the paper's two units and its eight-unit split:
  # every case solved with both lag models (the error map, fig-S3) and the design peak
  # E + 3 sigma with exact lags (fig-S4). Coarser grids than above (they hold the paper's
  # f_v 0.06-0.12 and l/L 0.4-0.7): an exact-lag case costs a few lag-model cases, most at
  # low speed (more steps and frequencies, both as 1/f_v); rtol 1e-3 (the maps show percents).
  exact_lag:
    rtol: 1.0e-3
    vehicles:
      two:
        f_v: {start: 0.02, stop: 0.14, num: 13}   # step 0.01
        l_L: {start: 0.10, stop: 1.00, num: 10}   # step 0.1
        chunks: 1
      eight:
        f_v: {start: 0.02, stop: 0.14, num: 7}    # step 0.02
        l_L: {start: 0.10, stop: 1.00, num: 10}   # step 0.1
        chunks: 2
        base:
          vehicles: {count: 8, mu: 0.05, eta: 0.025, f_k1: 0.025, f_k2: 0.10, f_c: 0.005}


# What the paper computed (an appendix of the report): every reading the paper's text
# supports (eta 0.1 or 0.02, 2-12 beam modes, modal summation or mode acceleration, the DAF
# over the static peak with the same modes or the exact one, smooth or rough approach, lag
# model or exact lags, q0 as printed, / 2 pi or x 2 pi, dc as printed or / 2 pi, three
# eight-unit splits, three output windows) solved on the cases of these tables, and its
# distance from their printed values. Leave the section out to skip it.
forensics:
  tables: [table-3.2, table-3.3, table-A-comfort]
  chunks: 2                 # jobs the models are split into (by estimated cost)
  exact_lag_rtol: 1.0e-3    # exact-lag readings: tolerance of the frequency sum
  top: 10                   # readings ranked per table
  # a cell is reproduced when |reproduced / paper - 1| is at most this
  reproduced: {E: 0.05, VAR: 0.25, RMS: 0.25}

# Each study expands into cases (its grid) and declares what it shows: `figures:` and
# `tables:` by id (README, "Naming"), in the order the report shows them. Left out, a
# study gets a default figure and table of its peaks; `{}` declares none. The
# vocabulary (panels, rows, columns, overlays, cells) is in config/README.md.
studies:
  high_speed_two_span:
    label: "High speed, two units on a two-span beam"
    paper: "Chapter 3, Table 3.1, Figs 3.2-3.6"
    grid:
      - {key: vehicles.length, tag: l, values: [0.40, 0.50, 0.60, 0.70]}
      - {key: f_v, tag: fv, values: [0.06, 0.08, 0.10, 0.12]}
    tables:
      table-3.1:
        title: "Vehicle axle arrival rate $f_a$ and span passage rate for high speed"
        caption: >-
          Nondimensional axle arrival rate $f_a$ of each solved case (two units spaced $\ell/L$),
          with the paper's value and underline beside it.
        label: "$\\ell/L$"
        rows: [{each: l}]                                 # l0.40 .. l0.70
        columns: [{each: fv, label: "$f_v$ = {fv} ({speed})"}]
        cell: {attr: f_a, fmt: ".2f"}
        flag: resonance
        notes:
          - "$f_a = 2 \\pi f_v/(\\ell/L)$, the axle arrival rate per first beam frequency."
    figures:
      fig-3.2:
        title: "Time history of expected values and variances of displacement at midspan"
        paper: "Chapter 3, Figure 3.2"
        caption: >-
          Expected value and variance of the displacement at midspan of the two-span beam
          under two 2DOF units, one row per wheelbase $\ell/L$, one line per span passage
          rate $f_v$.
        panels: [{stat: mean, response: v_mid}, {stat: variance, response: v_mid}]
        rows: l
        color: fv
        overlay: [{study: high_speed_two_span_exact, label: "exact lags", style: "--"}]
      fig-3.3:
        title: "Time history of expected values and variances of moment at midspan"
        paper: "Chapter 3, Figure 3.3"
        caption: >-
          Expected value and variance of the moment at midspan of the two-span beam under
          two 2DOF units, one row per wheelbase $\ell/L$, one line per span passage rate
          $f_v$.
        panels: [{stat: mean, response: M_mid}, {stat: variance, response: M_mid}]
        rows: l
        color: fv
        overlay: [{study: high_speed_two_span_exact, label: "exact lags", style: "--"}]
      fig-3.4:
        title: "Time history of expected values and variances of moment at the interior support"
        paper: "Chapter 3, Figure 3.4"
        caption: >-
          Expected value and variance of the moment at the interior support of the two-span
          beam under two 2DOF units, one row per wheelbase $\ell/L$, one line per span
          passage rate $f_v$.
        panels: [{stat: mean, response: M_sup}, {stat: variance, response: M_sup}]
        rows: l
        color: fv
        overlay: [{study: high_speed_two_span_exact, label: "exact lags", style: "--"}]
      fig-3.5:
        title: "Time history of expected values and variances of shear at 0.95L"
        paper: "Chapter 3, Figure 3.5"
        caption: >-
          Expected value and variance of the shear at 0.95L of the two-span beam under two
          2DOF units, one row per wheelbase $\ell/L$, one line per span passage rate $f_v$.
        panels: [{stat: mean, response: S_095}, {stat: variance, response: S_095}]
        rows: l
        color: fv
        overlay: [{study: high_speed_two_span_exact, label: "exact lags", style: "--"}]
      fig-3.6:
        title: "Time history of expected values and variances of beam acceleration at midspan"
        paper: "Chapter 3, Figure 3.6"
        caption: >-
          Expected value and variance of the beam acceleration at midspan of the two-span
          beam under two 2DOF units, one row per wheelbase $\ell/L$, one line per span
          passage rate $f_v$.
        panels: [{stat: mean, response: a_mid}, {stat: variance, response: a_mid}]
        rows: l
        color: fv
        overlay: [{study: high_speed_two_span_exact, label: "exact lags", style: "--"}]

  high_speed_two_span_exact:
    label: "High speed, two units on a two-span beam, exact lags"
    paper: "Chapter 3, Figs 3.2-3.6: the exact-lag variance drawn over the paper's method"
    description: >-
      The cases of Figs 3.2-3.6 with exact lags: every unit rides the same profile, the
      trailing unit meeting it l/V later (the paper's lag model correlates the units'
      roughness at zero lag only). Solved deterministically by pseudo-excitation; the
      figures of Chapter 3 draw their variances dashed.
    base: {roughness: {lag: exact}}
    grid:
      - {key: vehicles.length, tag: l, values: [0.40, 0.50, 0.60, 0.70]}
      - {key: f_v, tag: fv, values: [0.06, 0.08, 0.10, 0.12]}
    figures: {}
    tables: {}

  axle_count:
    label: "Two vs eight contact points over the same length $\\ell/L$ = 0.5"
    paper: "Chapter 3, Sec. 3.3.3, Figs 3.7-3.11, Tables 3.2 and 3.3"
    grid:
      - name: vehicle
        variants:
          two: {}
          # READING: the paper only says the eight units span "the total length equal to
          # the wheelbase". We keep the vehicle's totals: each unit carries 2/8 of a
          # two-unit vehicle's unit, so the total weight (8 x 0.05 = 2 x 0.2), the total
          # spring and dashpot (f_k scales with sqrt(k): f_k x sqrt(2/8); f_c with c:
          # f_c x 2/8) and every unit's natural frequencies (k/M unchanged) are the
          # two-unit vehicle's. Positions d_j = j (0.5)/7, j = 0..7.
          eight: &eight_units
            vehicles: {count: 8, length: 0.5, mu: 0.05, eta: 0.025, f_k1: 0.025,
                       f_k2: 0.10, f_c: 0.005}
      - {key: f_v, tag: fv, values: [0.06, 0.08, 0.10, 0.12]}
    figures:
      fig-3.7:
        title: "Time history of expected values and variances of displacement at midspan (two and eight contact points)"
        paper: "Chapter 3, Figure 3.7"
        caption: >-
          Expected value and variance of the displacement at midspan: two 2DOF units spaced
          $\ell/L$ = 0.5 (top) and eight units over the same length (bottom), one line per
          $f_v$.
        panels: [{stat: mean, response: v_mid}, {stat: variance, response: v_mid}]
        rows: vehicle
        color: fv
        overlay: [{study: axle_count_exact, label: "exact lags", style: "--"}]
      fig-3.8:
        title: "Time history of expected values and variances of moment at midspan (two and eight contact points)"
        paper: "Chapter 3, Figure 3.8"
        caption: >-
          Expected value and variance of the moment at midspan: two 2DOF units spaced
          $\ell/L$ = 0.5 (top) and eight units over the same length (bottom), one line per
          $f_v$.
        panels: [{stat: mean, response: M_mid}, {stat: variance, response: M_mid}]
        rows: vehicle
        color: fv
        overlay: [{study: axle_count_exact, label: "exact lags", style: "--"}]
      fig-3.9:
        title: "Time history of expected values and variances of moment at the interior support (two and eight contact points)"
        paper: "Chapter 3, Figure 3.9"
        caption: >-
          Expected value and variance of the moment at the interior support: two 2DOF units
          spaced $\ell/L$ = 0.5 (top) and eight units over the same length (bottom), one
          line per $f_v$.
        panels: [{stat: mean, response: M_sup}, {stat: variance, response: M_sup}]
        rows: vehicle
        color: fv
        overlay: [{study: axle_count_exact, label: "exact lags", style: "--"}]
      fig-3.10:
        title: "Time history of expected values and variances of shear at 0.95L (two and eight contact points)"
        paper: "Chapter 3, Figure 3.10"
        caption: >-
          Expected value and variance of the shear at 0.95L: two 2DOF units spaced
          $\ell/L$ = 0.5 (top) and eight units over the same length (bottom), one line per
          $f_v$.
        panels: [{stat: mean, response: S_095}, {stat: variance, response: S_095}]
        rows: vehicle
        color: fv
        overlay: [{study: axle_count_exact, label: "exact lags", style: "--"}]
      fig-3.11:
        title: "Time history of expected values and variances of beam acceleration at midspan (two and eight contact points)"
        paper: "Chapter 3, Figure 3.11"
        caption: >-
          Expected value and variance of the beam acceleration at midspan: two 2DOF units
          spaced $\ell/L$ = 0.5 (top) and eight units over the same length (bottom), one
          line per $f_v$.
        panels: [{stat: mean, response: a_mid}, {stat: variance, response: a_mid}]
        rows: vehicle
        color: fv
        overlay: [{study: axle_count_exact, label: "exact lags", style: "--"}]
    # Tables 3.2 and 3.3: the maxima at the f_v whose f_a = 2 pi f_v / (l/L) is nearest
    # f_1 = 1 (0.08) and f_2 = 1.5622 (0.12). Each row is a response of one vehicle,
    # each column a statistic; the "converged" columns read the same cases (matched by
    # vehicle and fv) from study axle_count_converged.
    tables:
      table-3.2:
        title: "The maximum beam responses when $f_a$ is in resonance with $f_1$ for two different suspension configurations"
        caption: >-
          Maximum over $\tau$ of the expected value and variance of each beam response (DAF;
          acceleration in g), two contact points (rows 'Two') and eight (rows 'Eight'), at
          $f_v$ = 0.08 ($f_a$ = 1.01 for $\ell/L$ = 0.5): the paper's method beside the paper's
          values, converged values (study axle_count_converged), and the variance with
          exact lags, plain and converged (studies axle_count_exact, axle_count_exact_converged).
        label: "Contact points: response"
        where: {fv: 0.08}
        rows: &axle_rows
          - {id: v_mid/two, label: "Two: $v(0.5L)$", response: v_mid, where: {vehicle: two}}
          - {id: M_mid/two, label: "Two: $M(0.5L)$", response: M_mid, where: {vehicle: two}}
          - {id: M_sup/two, label: "Two: $M(L)$", response: M_sup, where: {vehicle: two}}
          - {id: S_095/two, label: "Two: $S(0.95L)$", response: S_095, where: {vehicle: two}}
          - {id: a_mid/two, label: "Two: $\\ddot v(0.5L)/g$", response: a_mid, where: {vehicle: two}}
          - {id: v_mid/eight, label: "Eight: $v(0.5L)$", response: v_mid, where: {vehicle: eight}}
          - {id: M_mid/eight, label: "Eight: $M(0.5L)$", response: M_mid, where: {vehicle: eight}}
          - {id: M_sup/eight, label: "Eight: $M(L)$", response: M_sup, where: {vehicle: eight}}
          - {id: S_095/eight, label: "Eight: $S(0.95L)$", response: S_095, where: {vehicle: eight}}
          - {id: a_mid/eight, label: "Eight: $\\ddot v(0.5L)/g$", response: a_mid, where: {vehicle: eight}}
          # the most negative expected acceleration (the upward peak), in the E columns
          - {id: a_mid/two, label: "Two: $\\ddot v(0.5L)/g$, min $E$ (upward)", response: a_mid,
             where: {vehicle: two}, reduce: min, cells: {E: E_min, E_converged: E_min_converged}}
          - {id: a_mid/eight, label: "Eight: $\\ddot v(0.5L)/g$, min $E$ (upward)", response: a_mid,
             where: {vehicle: eight}, reduce: min, cells: {E: E_min, E_converged: E_min_converged}}
        columns: &axle_columns
          - {id: E, label: "E[Y]", stat: mean, fmt: ".2f"}
          - {id: E_converged, label: "E[Y] converged", stat: mean, fmt: ".2f",
             study: axle_count_converged, compare: E}
          - {id: VAR, label: "VAR[Y]", stat: variance, fmt: ".4f"}
          - {id: VAR_converged, label: "VAR[Y] converged", stat: variance, fmt: ".4f",
             study: axle_count_converged, compare: VAR}
          - {id: VAR_exact, label: "VAR[Y] exact lags", stat: variance, fmt: ".4f",
             study: axle_count_exact, compare: VAR}
          - {id: VAR_exact_converged, label: "VAR[Y] exact lags, converged", stat: variance, fmt: ".4f",
             study: axle_count_exact_converged, compare: VAR}
        notes:
          - &axle_stats "E: maximum over $\\tau$ of the expected DAF; VAR: maximum over $\\tau$ of the variance. The columns compared with the paper use the paper's method (study axle_count)."
          - &axle_acceleration "$\\ddot v(0.5L)/g$ (in g, downward positive): E is the maximum, the paper's word (its Fig. 3.6 text: 'the maximum expected beam acceleration is 0.4g'), read literally. The rows 'min E (upward)' give the most negative expected acceleration, the upward peak, beside it."
          - &axle_eight "Eight units over the same length $\\ell/L$ = 0.5, each with 2/8 of a two-unit vehicle's unit (same total weight, springs and dashpots, same unit frequencies): our reading, the paper does not state the split."
          - "The paper's VAR[M(L)] = 0.2100 (two contact points) is an order of magnitude above its neighbours; it is shown as printed."
          - "The paper does not state the number of beam modes or the output time window; maxima depend on the window (the paper's figures run past the exit of the last axle). Methods lists the choices made here."
          - "The paper's roughness model correlates the units' filters at zero time lag only (paper eqs 2.69-2.72); the exact-lag columns solve the same cases with every unit riding the same profile (pseudo-excitation; Methods, Verification Tables V1 and V5). Expected values are the same for both."
      table-3.3:
        title: "The maximum beam responses when $f_a$ is in resonance with $f_2$ for two different suspension configurations"
        caption: >-
          Maximum over $\tau$ of the expected value and variance of each beam response (DAF;
          acceleration in g), two contact points (rows 'Two') and eight (rows 'Eight'), at
          $f_v$ = 0.12 ($f_a$ = 1.51 for $\ell/L$ = 0.5): the paper's method beside the paper's
          values, converged values (study axle_count_converged), and the variance with
          exact lags, plain and converged (studies axle_count_exact, axle_count_exact_converged).
        label: "Contact points: response"
        where: {fv: 0.12}
        rows: *axle_rows
        columns: *axle_columns
        notes:
          - *axle_stats
          - *axle_acceleration
          - *axle_eight
          - "Same open choices as Table 3.2. The paper prints the two-contact variances with three decimals and the others with four; differences are printed at the paper's precision of each value."

  axle_count_converged:
    label: "Two vs eight contact points, converged beam responses (12 modes, mode acceleration)"
    paper: "Chapter 3, Tables 3.2 and 3.3: the 'converged' columns beside the paper's method"
    description: >-
      The cases of Tables 3.2 and 3.3 solved again with the mode-acceleration method and 12
      modes; they fill the tables' converged columns and draw nothing of their own.
    # READING: the paper's method is plain modal summation and it does not state the
    # number of modes; with the default 6 modes that sum is not converged for M(0.5L),
    # M(L) and S(0.95L) (verification, Table V2). These cases repeat the Table
    # 3.2/3.3 cases of axle_count with the mode-acceleration method and 12 modes, which
    # Table V2 shows converged; the tables print both.
    base:
      beam: {modes: 12, response_method: mode_acceleration}
    grid:
      - name: vehicle
        variants:
          two: {}
          eight: *eight_units      # the same eight-unit split as axle_count
      - {key: f_v, tag: fv, values: [0.08, 0.12]}
    figures: {}
    tables: {}

  axle_count_exact:
    label: "Two vs eight contact points, exact lags"
    paper: "Chapter 3, Figs 3.7-3.11 and Tables 3.2, 3.3: the exact-lag columns and curves"
    description: >-
      The cases of Figs 3.7-3.11 and Tables 3.2, 3.3 with exact lags (pseudo-excitation):
      they fill the tables' exact-lag columns and are drawn dashed in the figures.
    base: {roughness: {lag: exact}}
    grid:
      - name: vehicle
        variants:
          two: {}
          eight: *eight_units
      - {key: f_v, tag: fv, values: [0.06, 0.08, 0.10, 0.12]}
    figures: {}
    tables: {}

  axle_count_exact_converged:
    label: "Two vs eight contact points, exact lags, converged beam responses"
    paper: "Chapter 3, Tables 3.2 and 3.3: the converged exact-lag columns"
    description: >-
      Exact lags with the converged beam responses (12 modes, mode acceleration): the
      tables' last column, the project's best estimate of each variance.
    base:
      beam: {modes: 12, response_method: mode_acceleration}
      roughness: {lag: exact}
    grid:
      - name: vehicle
        variants:
          two: {}
          eight: *eight_units
      - {key: f_v, tag: fv, values: [0.08, 0.12]}
    figures: {}
    tables: {}

  normal_speed_two_span:
    label: "Normal speed, two units, $f_a$ near $f_1$ and $f_2$"
    paper: "Normal-speed conference paper, Table 1, Figs 3-5"
    # READING: the paper uses q0/L^3 = 0.0625e-6 and calls it "a road with RMS
    # roughness = 0.01 m"; that RMS would need 1.25e-6 (L = 20 m). The printed strength
    # is used (the default). eta: Chapter 3's 0.1 (the paper writes 0.1 mu).
    grid:
      - zip:
          # for each f_v, the two l/L of Table 1 that give f_a near 1 and near 1.57
          - {key: vehicles.length, tag: l,
             values: [0.12, 0.08, 0.18, 0.12, 0.24, 0.16, 0.30, 0.20]}
          - {key: f_v, tag: fv,
             values: [0.02, 0.02, 0.03, 0.03, 0.04, 0.04, 0.05, 0.05]}
          - {name: resonance, values: [f1, f2, f1, f2, f1, f2, f1, f2]}
    tables:
      table-B1:
        title: "Vehicle axle arrival rate $f_a$ and span passage rate for normal speed"
        caption: >-
          Nondimensional axle arrival rate $f_a$ on the normal-speed conference paper's grid
          of wheelbases and speeds, with the paper's values and underlines.
        # f_a only, on the paper's whole grid: most of its cells are never solved
        arrival_grid:
          l_L: [0.08, 0.12, 0.16, 0.18, 0.20, 0.24, 0.30]
          f_v: [0.02, 0.03, 0.04, 0.05]
        notes:
          - "$f_a = 2 \\pi f_v/(\\ell/L)$, the axle arrival rate per first beam frequency."
    figures:
      fig-B3:
        title: "Time history of expected values and variances of moment at midspan for $f_a$ = 1 and 1.57"
        paper: "Normal-speed two-span conference paper, Figure 3"
        caption: >-
          Moment at midspan of the two-span beam at normal speed: top, the wheelbase giving
          $f_a$ near $f_1$; bottom, near $f_2$; one line per $f_v$.
        panels: [{stat: mean, response: M_mid}, {stat: variance, response: M_mid}]
        rows: resonance
        color: fv
      fig-B4:
        title: "Time history of expected values and variances of moment at the interior support for $f_a$ = 1 and 1.57"
        paper: "Normal-speed two-span conference paper, Figure 4"
        caption: >-
          Moment at the interior support of the two-span beam at normal speed: top, the
          wheelbase giving $f_a$ near $f_1$; bottom, near $f_2$; one line per $f_v$.
        panels: [{stat: mean, response: M_sup}, {stat: variance, response: M_sup}]
        rows: resonance
        color: fv
      fig-B5:
        title: "Time history of expected values and variances of beam acceleration at midspan for $f_a$ = 1 and 1.57"
        paper: "Normal-speed two-span conference paper, Figure 5"
        caption: >-
          Beam acceleration at midspan of the two-span beam at normal speed: top, the
          wheelbase giving $f_a$ near $f_1$; bottom, near $f_2$; one line per $f_v$.
        panels: [{stat: mean, response: a_mid}, {stat: variance, response: a_mid}]
        rows: resonance
        color: fv

  single_span_road:
    label: "One unit on a single span over road and rail roughness"
    paper: "Road-roughness conference paper, Sec. 5, Figs 5-12"
    base:
      beam: {spans: 1}               # f_1 = 1, f_2 = 4
      vehicles: {count: 1, length: 0.0, eta: 0.02}
    grid:
      - name: psd
        tag: psd
        # READING: the road paper prints these as S0/L^3; the two-span papers print the
        # same numbers as q0/L^3 (1.25e-6 "for road roughness"), which is the reading
        # taken here (as S0 they would be 2 pi times stronger).
        variants:
          A: {roughness: {q0_L3: 1.25e-6, dc_L: 2.5}}     # road (the measured Thai road)
          B: {roughness: {q0_L3: 0.25e-6, dc_L: 2.5}}     # between road and rail
          C: {roughness: {q0_L3: 0.0625e-6, dc_L: 2.5}}   # rail
      - {key: f_v, tag: fv, values: [0.02, 0.03, 0.04, 0.05, 0.06, 0.08, 0.10, 0.12]}
    figures:
      fig-A5:
        title: "Expected value and variance of the vehicle body acceleration, normal speed, PSD A"
        paper: "Road-roughness conference paper, Figure 5"
        # the numbers of the caption are checked against solves of these cases
        # (tests/test_figures.py::test_fig_a5_caption_states_what_the_spike_is)
        caption: >-
          One 2DOF unit on a single span with road roughness PSD A, $f_v$ = 0.02-0.05. The
          spike of VAR just after $\tau$ = 0 is the paper's sudden change of surface, not a
          numerical artefact: the unit leaves the smooth rigid approach at rest, with zero
          variance, and meets the stationary rough surface, a random step under its wheel.
          The variance peaks at about 0.20 for every $f_v$, at the same time
          $\omega_1 t \approx 0.9$ ($\tau \approx 0.9 f_v$), 47 ($f_v$ = 0.02) to 19
          ($f_v$ = 0.05) times the largest variance of the same case with the unit already in
          stationary motion on a rough approach (approach: rough), which has no spike;
          halving the integration step moves the peak by less than 0.1%.
        panels: [{stat: mean, response: body_acc}, {stat: variance, response: body_acc}]
        color: fv
        where: {psd: A, fv: [0.02, 0.03, 0.04, 0.05]}
      fig-A6:
        title: "Expected value and variance of the vehicle body acceleration, high speed, PSD A"
        paper: "Road-roughness conference paper, Figure 6"
        caption: "As Figure A5 for $f_v$ = 0.06-0.12; the spike of VAR after $\\tau$ = 0 is the one Figure A5 explains."
        panels: [{stat: mean, response: body_acc}, {stat: variance, response: body_acc}]
        color: fv
        where: {psd: A, fv: [0.06, 0.08, 0.10, 0.12]}
      fig-A7:
        title: "RMS of the vehicle body acceleration, PSD A"
        paper: "Road-roughness conference paper, Figure 7"
        caption: 'RMS = $\sqrt{E^2 + \mathrm{VAR}}$ of the body acceleration, every $f_v$, PSD A.'
        panels: [{stat: rms, response: body_acc}]
        color: fv
        where: {psd: A}
      fig-A8:
        title: "Variance of the vehicle body acceleration for $f_v$ = 0.05 and 0.12 at the three roughness levels"
        paper: "Road-roughness conference paper, Figure 8"
        caption: "Roughness PSD A (road), B and C (rail)."
        panels: [{stat: variance, response: body_acc}]
        rows: fv
        color: psd
        where: {fv: [0.05, 0.12]}
      fig-A9:
        title: "Expected value and variance of the midspan displacement, $f_v$ = 0.02-0.05"
        paper: "Road-roughness conference paper, Figure 9"
        caption: "Single span, one unit, PSD A; DAF of $v(0.5L)$."
        panels: [{stat: mean, response: v_mid}, {stat: variance, response: v_mid}]
        color: fv
        where: {psd: A, fv: [0.02, 0.03, 0.04, 0.05]}
      fig-A10:
        title: "Expected value and variance of the midspan displacement, $f_v$ = 0.06-0.12"
        paper: "Road-roughness conference paper, Figure 10"
        caption: "As Figure A9 for $f_v$ = 0.06-0.12."
        panels: [{stat: mean, response: v_mid}, {stat: variance, response: v_mid}]
        color: fv
        where: {psd: A, fv: [0.06, 0.08, 0.10, 0.12]}
      fig-A11:
        title: "RMS of the midspan displacement and its maximum"
        paper: "Road-roughness conference paper, Figure 11"
        caption: >-
          Left: RMS of the DAF of $v(0.5L)$ against $\tau$, PSD A, one line per $f_v$.
          Right: its maximum over $\tau$ against $f_v$, one line per PSD.
        panels:
          - {stat: rms, response: v_mid, where: {psd: A}}
          - {stat: rms, response: v_mid, kind: peak, x: fv}
        color: psd
      fig-A12:
        title: "Variance of the midspan acceleration at the three roughness levels"
        paper: "Road-roughness conference paper, Figure 12"
        caption: 'VAR of $\ddot v(0.5L)/g$ for $f_v$ = 0.05 and 0.12, PSD A, B and C.'
        panels: [{stat: variance, response: a_mid}]
        rows: fv
        color: psd
        where: {fv: [0.05, 0.12]}
    tables:
      table-A-comfort:
        title: "Ride comfort (ISO 2631) and beam response of one unit on a single span"
        caption: >-
          Vehicle body acceleration (g): peak over $\tau \geq 0.75$ of E, VAR and RMS =
          $\sqrt{E^2 + \mathrm{VAR}}$, the ISO 2631-1 comfort reaction to that RMS, and the peak RMS
          over the whole passage; the beam's peak midspan DAF and acceleration variance;
          every roughness level and speed.
        label: "Case"
        rows: [{each: case, label: "PSD {psd}, $f_v$ = {fv}"}]
        # READING: the vehicle leaves a smooth rigid approach at tau = 0 and its variances
        # overshoot for a short while (executive summary). The paper's comfort numbers (RMS
        # 0.07-0.11 g at normal speed, PSD A) are the settled values, so the reaction is
        # taken for the peak RMS over tau >= 0.75 (past three quarters of the span); the
        # table also shows the whole-passage peak.
        columns:
          - {label: "V", text: speed}
          - {id: body_acc/E, label: "max $|E[\\ddot z_1]|$ (g), $\\tau \\geq 0.75$", response: body_acc,
             stat: mean, reduce: maxabs, after_tau: 0.75, fmt: ".4f"}
          - {id: body_acc/VAR, label: "max VAR[$\\ddot z_1$] (g$^2$), $\\tau \\geq 0.75$", response: body_acc,
             stat: variance, after_tau: 0.75, fmt: ".4f"}
          - {id: body_acc/RMS, label: "max RMS[$\\ddot z_1$] (g), $\\tau \\geq 0.75$", response: body_acc,
             stat: rms, after_tau: 0.75, fmt: ".3f"}
          - {label: "ISO 2631 reaction", text: comfort, of: body_acc/RMS}
          - {id: body_acc/RMS_all, label: "max RMS[$\\ddot z_1$] (g), whole passage", response: body_acc,
             stat: rms, fmt: ".3f"}
          - {id: v_mid/E, label: "max E[DAF v(0.5L)]", response: v_mid, stat: mean, fmt: ".3f"}
          - {id: v_mid/RMS, label: "max RMS[DAF v(0.5L)]", response: v_mid, stat: rms, fmt: ".3f"}
          - {id: a_mid/VAR, label: "max VAR[$\\ddot v(0.5L)/g$]", response: a_mid, stat: variance,
             fmt: ".4f"}
        notes:
          - "The vehicle comes off a smooth rigid approach at $\\tau$ = 0; its variances overshoot and then settle (executive summary). The comfort reaction uses the peak RMS over $\\tau \\geq 0.75$, past that overshoot, which the whole-passage column shows."
          - "The paper applies the bands to $\\sqrt{E^2 + \\mathrm{VAR}}$ of the unweighted body acceleration; so does this table (no ISO frequency weighting)."
          - "Paper values: the numbers its text quotes for f_v = 0.05 and 0.12 (Figs 8 and 12)."
          - "The conference paper quotes the ISO 2631-1 comfort bands in g; its roughness strength and its stated RMS roughness disagree (see Methods)."

  surface_change:
    label: "Sudden change from a smooth to a rough surface"
    paper: "Executive summary (variance overshoot of vehicle responses)"
    # smooth: vehicles at rest on a smooth rigid approach, then the rough flexible beam;
    # rough: vehicles already in stationary random motion on a rough rigid approach.
    base:
      f_v: 0.08
      vehicles: {length: 0.5}
    grid:
      - {key: approach, name: approach, values: [smooth, rough]}
      - {key: vehicles.f_c, tag: fc, values: [0.01, 0.02, 0.04, 0.08]}
    figures:
      fig-3-surface-change:
        title: "Variance overshoot of vehicle responses after a sudden change of surface"
        paper: "Executive summary (no figure in the paper)"
        caption: >-
          Top: smooth rigid approach, then the rough flexible beam (the paper's sudden
          change); bottom: vehicles already in stationary motion on a rough approach. One
          line per vehicle damping $f_c$; two units, $\ell/L$ = 0.5, $f_v$ = 0.08.
        panels:
          - {stat: variance, response: body_acc}
          - {stat: variance, response: contact_force}
          - {stat: mean, response: v_mid}
        rows: approach
        color: fc
    tables: {}

  roughness_levels:
    label: "Roughness levels: Chapter 2 PSD A-D and fitted FRA classes 4-6"
    paper: "Chapter 2, Sec. 2.3.5 (PSD A-D); executive summary"
    grid:
      - name: roughness
        # READING: Chapter 2's PSD A-D are printed as S0/L^3 = 3e-9 for L = 30 m; they are
        # used as nondimensional values (q0 = 2 pi S0, eq. 2.15) on our beam.
        variants:
          ch2A: {roughness: {S0_L3: 3.0e-9, dc_L: 1.67}}
          ch2B: {roughness: {S0_L3: 3.0e-9, dc_L: 3.33}}
          ch2C: {roughness: {S0_L3: 3.0e-9, dc_L: 5.33}}
          ch2D: {roughness: {S0_L3: 3.0e-9, dc_L: 6.67}}
          fra4: {roughness: {fit: fra4}}
          fra5: {roughness: {fit: fra5}}
          fra6: {roughness: {fit: fra6}}
      - {key: f_v, tag: fv, values: [0.08, 0.12]}
    figures:
      fig-3-roughness-levels:
        title: "Variances of beam and vehicle responses for Chapter 2's PSD A-D and fitted FRA classes"
        paper: "Chapter 2, Sec. 2.3.5; executive summary (no figure in the paper)"
        caption: >-
          Two units, $\ell/L$ = 0.5; one row per $f_v$, one line per roughness level
          (logarithmic axes: the fitted FRA classes are far rougher than PSD A-D).
        panels:
          - {stat: variance, response: v_mid}
          - {stat: variance, response: M_sup}
          - {stat: variance, response: a_mid}
          - {stat: variance, response: body_acc}
        rows: fv
        color: roughness
        yscale: log
    tables: {}

  # Beyond the paper: a braking train (the paper's closing remark: "vehicle model with variable
  # speed"), a physical study (its cases are physical case files, README "Checking a bridge").
  braking_hslm:
    label: "A braking HSLM train on the design bridge"
    paper: "Beyond the paper: its conclusion's vehicle with variable speed (Eq. 2.37's x'' terms)"
    description: >-
      Every HSLM-A train by moving forces (EN 1991-2 6.4.6's method) on the design bridge
      (two spans of 20 m, 7 Hz, 3 modes, xi = 0.01), entering it at 300 km/h and either
      keeping that speed or braking at 1.5 m/s^2 (service braking) from the moment its first
      axle reaches the bridge. A braking train passes the bridge's resonance speeds f_1 D / i
      below 300 km/h while it crosses: the trains whose resonance lies just below (HSLM-A5,
      277 km/h) load the deck harder braking, those in resonance at 300 km/h (HSLM-A7,
      302 km/h) leave it and load it less. The 2DOF units are left out: under a changing speed
      they meet the roughness at rest on the bridge, which is not the constant-speed case's
      stationary arrival, so their random parts do not compare.
    physical:
      bridge: {spans: 2, span_m: 20.0, f1_hz: 7.0, mass_per_m_kg: 15000.0, damping: 0.01}
      vehicle: {train: HSLM-A1, model: forces}
      speed_kmh: 300.0
      roughness: {spectrum: "fra:6"}
      modes: 3
    grid:
      - {key: vehicle.train, name: train, values: [HSLM-A1, HSLM-A2, HSLM-A3, HSLM-A4, HSLM-A5, HSLM-A6,
                                                   HSLM-A7, HSLM-A8, HSLM-A9, HSLM-A10]}
      - name: speed
        variants:
          constant: {}
          braking: {acceleration_m_s2: -1.5}
    figures:
      fig-F-braking-hslm:
        title: "Deck acceleration and deflection at midspan under a braking HSLM train"
        caption: >-
          Moving forces of HSLM-A1, A5 and A7 on the design bridge (two spans of 20 m, 7 Hz),
          entering at 300 km/h at a constant speed or braking at 1.5 m/s$^2$; against
          $\tau = V_0 t / L$, $V_0$ = 300 km/h.
        panels:
          - {stat: mean, response: a_mid, scale: 9.81, units: "m/s^2"}
          - {stat: mean, response: v_mid}
        rows: train
        color: speed
        where: {train: [HSLM-A1, HSLM-A5, HSLM-A7]}
    tables:
      table-F-braking-hslm:
        title: "Peak deck acceleration at midspan: a braking HSLM train against the constant speed"
        caption: >-
          The largest |deck acceleration| / g at midspan while and after each HSLM-A train
          crosses the design bridge (moving forces, 3 modes, xi = 0.01), entering at 300 km/h:
          at a constant speed and braking at 1.5 m/s^2. The deck limit of a ballasted track,
          3.5 m/s^2, is 0.357 g.
        label: "Train"
        rows: [{each: train}]
        columns:
          - {id: constant, label: "constant 300 km/h", where: {speed: constant}}
          - {id: braking, label: "braking 1.5 m/s^2 from 300 km/h", where: {speed: braking}}
        cell: {response: a_mid, stat: mean, reduce: maxabs, fmt: ".3f"}

  # Beyond the paper: a three-span viaduct (continuous beams of any spans), the design
  # bridge's section (EI = 4.766e10 N m^2, 15 t/m) over 20-25-20 m: f_1 = 5.67 Hz, 4 modes
  # (5.7, 8.7, 10.7, 21.7 Hz: EN 1990 A2.4.4.2.1's modes up to 30 Hz).
  viaduct_three_span:
    label: "A three-span viaduct of 20-25-20 m: the HSLM envelope"
    paper: "Beyond the paper: continuous beams of unequal spans"
    description: >-
      The design bridge's cross-section (EI = 4.766e10 N m^2, 15 t/m, xi = 0.01) continued
      over three spans of 20, 25 and 20 m (f_1 = 5.67 Hz; its frequencies are checked against
      finite elements in Table V7), every HSLM-A train by moving forces from 150 to 350 km/h
      in steps of 40 km/h: the peak deck acceleration at the first span's midspan. Its
      largest peaks are resonances of the second mode (8.65 Hz), which the first span's
      midspan sees most: HSLM-A3 (D = 20 m) at f_2 D / 2 = 311 km/h, HSLM-A9 (D = 26 m) at
      f_2 D / 3 = 270 km/h. The 40 km/h grid (it holds 270 and 310 km/h) does not resolve the peaks between its speeds:
      an envelope for design refines around every resonance speed, as the design check does.
    physical:
      bridge: {spans_m: [20.0, 25.0, 20.0], EI_N_m2: 4.766e+10, mass_per_m_kg: 15000.0, damping: 0.01}
      vehicle: {train: HSLM-A1, model: forces}
      speed_kmh: 250.0
      roughness: {spectrum: "fra:6"}
      modes: 4
    grid:
      - {key: vehicle.train, name: train, values: [HSLM-A1, HSLM-A2, HSLM-A3, HSLM-A4, HSLM-A5, HSLM-A6,
                                                   HSLM-A7, HSLM-A8, HSLM-A9, HSLM-A10]}
      - {key: speed_kmh, name: speed, tag: v, values: [150.0, 190.0, 230.0, 270.0, 310.0, 350.0]}
    figures:
      fig-F-viaduct-three-span:
        title: "Peak deck acceleration of the 20-25-20 m viaduct under the HSLM-A trains"
        caption: >-
          Moving forces, the first span's midspan: the peak deck acceleration against the
          speed, one line per HSLM-A train; the 2DOF units of HSLM-A1 (exact lags, E and
          E + 3 sigma) are in Table F-viaduct-three-span-units.
        panels:
          - {kind: peak, x: speed, stat: mean, response: a_mid, scale: 9.81, units: "m/s^2"}
          - {kind: peak, x: speed, stat: mean, response: M_sup}
        color: train
    tables:
      table-F-viaduct-three-span:
        title: "Peak deck acceleration / g of the 20-25-20 m viaduct under the HSLM-A trains (moving forces)"
        caption: >-
          The largest |deck acceleration| / g at the first span's midspan per train and speed
          (moving forces, 4 modes, xi = 0.01); the deck limit of a ballasted track, 3.5 m/s^2,
          is 0.357 g.
        label: "V (km/h)"
        rows: [{each: speed, label: "{speed}"}]
        columns: [{each: train, label: "{train}"}]
        cell: {response: a_mid, stat: mean, reduce: maxabs, fmt: ".3f"}

  viaduct_three_span_units:
    label: "A three-span viaduct of 20-25-20 m: the random part with exact lags"
    paper: "Beyond the paper: continuous beams of unequal spans"
    description: >-
      HSLM-A1 as 2DOF units (one per axle) on the FRA class 6 track of the viaduct of
      study viaduct_three_span, with exact lags (every axle rides the same profile, arriving
      in stationary random motion), at the same speeds: the expected deck acceleration
      and its standard deviation from the roughness, beside the moving forces' peak.
    physical:
      bridge: {spans_m: [20.0, 25.0, 20.0], EI_N_m2: 4.766e+10, mass_per_m_kg: 15000.0, damping: 0.01}
      vehicle: {train: HSLM-A1}
      speed_kmh: 250.0
      roughness: {spectrum: "fra:6"}
      modes: 4
    grid:
      - {key: speed_kmh, name: speed, tag: v, values: [150.0, 190.0, 230.0, 270.0, 310.0, 350.0]}
    figures:
      fig-F-viaduct-three-span-units:
        title: "Deck acceleration of the 20-25-20 m viaduct under HSLM-A1 as 2DOF units, exact lags"
        caption: >-
          The peak over the passage of the expected deck acceleration and of its variance
          (first span's midspan) against the speed.
        panels:
          - {kind: peak, x: speed, stat: mean, response: a_mid, scale: 9.81, units: "m/s^2"}
          - {kind: peak, x: speed, stat: variance, response: a_mid}
    tables:
      table-F-viaduct-three-span-units:
        title: "HSLM-A1 on the 20-25-20 m viaduct: moving forces and 2DOF units with exact lags"
        caption: >-
          Per speed: the moving forces' peak |deck acceleration| / g (study viaduct_three_span),
          the 2DOF units' peak |E| / g and peak VAR / g^2 (the roughness's part; sigma is its
          square root) at the first span's midspan.
        label: "V (km/h)"
        rows: [{each: speed, label: "{speed}"}]
        columns:
          - {id: forces, label: "forces: max |a|/g", study: viaduct_three_span, where: {train: HSLM-A1},
             match: [speed, train]}
          - {id: E, label: "units: max |E[a]|/g"}
          - {id: VAR, label: "units: max VAR[a/g]", stat: variance, reduce: max, fmt: ".4f"}
        cell: {response: a_mid, stat: mean, reduce: maxabs, fmt: ".3f"}

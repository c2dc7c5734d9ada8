# The paper's printed numbers, exactly as printed (strings keep the trailing zeros the
# paper prints, e.g. "0.0200"). The tables rules put each beside the value reproduced
# from the datasets and print the difference at the paper's precision. Nothing here is
# ever used to compute or tune a result.

table-3.1:
  source: >-
    Chapter 3, Table 3.1 "Vehicle axle arrival rate and span passage rate for high
    speed" (also Table 1 of the high-speed conference paper and Table 2 of the
    normal-speed conference paper)
  header: "f_a for L = 20 m and f_beam = 7 Hz"
  l_L: ["0.40", "0.50", "0.60", "0.70"]
  f_v: ["0.06", "0.08", "0.10", "0.12"]
  speed_kmh: ["190", null, null, "380"]
  f_a:
    "0.40": ["0.94", "1.26", "1.57", "1.88"]
    "0.50": ["0.75", "1.01", "1.26", "1.51"]
    "0.60": ["0.63", "0.84", "1.05", "1.26"]
    "0.70": ["0.54", "0.72", "0.90", "1.08"]
  underlined:
    "0.40": [true, false, true, false]
    "0.50": [false, true, false, true]
    "0.60": [false, false, true, false]
    "0.70": [false, false, false, true]

table-B1:
  source: >-
    Normal-speed two-span conference paper, Table 1 "Vehicle axle arrival rate and span
    passage rate for normal speed"
  header: "f_a for L = 20 m and f_beam = (7 Hz)"
  l_L: ["0.08", "0.12", "0.16", "0.18", "0.20", "0.24", "0.30"]
  f_v: ["0.02", "0.03", "0.04", "0.05"]
  speed_kmh: ["60", null, null, "160"]
  f_a:
    "0.08": ["1.57", "2.36", "3.14", "3.93"]
    "0.12": ["1.05", "1.57", "2.09", "2.62"]
    "0.16": ["0.79", "1.18", "1.57", "1.96"]
    "0.18": ["0.70", "1.05", "1.40", "1.75"]
    "0.20": ["0.63", "0.94", "1.26", "1.57"]
    "0.24": ["0.52", "0.79", "1.05", "1.31"]
    "0.30": ["0.42", "0.63", "0.84", "1.05"]
  underlined:
    "0.08": [true, false, false, false]
    "0.12": [true, true, false, false]
    "0.16": [false, false, true, false]
    "0.18": [false, true, false, false]
    "0.20": [false, false, false, true]
    "0.24": [false, false, true, false]
    "0.30": [false, false, false, true]

# Tables 3.2 and 3.3: maximum beam responses, two vs eight contact points.
# VAR[M(L)] = 0.2100 (Table 3.2, two contact points) is an order of magnitude above its
# neighbours; it is kept exactly as printed.
table-3.2:
  source: >-
    Chapter 3, Table 3.2 "The maximum beam responses when f_a is in resonance with f_1
    for two different suspension configurations" (high-speed conference paper Table 2)
  v_mid: {two: {E: "1.32", VAR: "0.0200"}, eight: {E: "1.20", VAR: "0.0105"}}
  M_mid: {two: {E: "1.22", VAR: "0.0125"}, eight: {E: "1.15", VAR: "0.0105"}}
  M_sup: {two: {E: "1.10", VAR: "0.2100"}, eight: {E: "1.10", VAR: "0.0280"}}
  S_095: {two: {E: "1.00", VAR: "0.0090"}, eight: {E: "1.10", VAR: "0.0090"}}
  a_mid: {two: {E: "0.30", VAR: "0.0040"}, eight: {E: "0.14", VAR: "0.0025"}}

table-3.3:
  source: >-
    Chapter 3, Table 3.3 "The maximum beam responses when f_a is in resonance with f_2
    for two different suspension configurations" (high-speed conference paper Table 3)
  v_mid: {two: {E: "1.05", VAR: "0.015"}, eight: {E: "1.25", VAR: "0.0100"}}
  M_mid: {two: {E: "1.20", VAR: "0.019"}, eight: {E: "1.20", VAR: "0.0100"}}
  M_sup: {two: {E: "1.32", VAR: "0.041"}, eight: {E: "1.10", VAR: "0.0260"}}
  S_095: {two: {E: "1.05", VAR: "0.010"}, eight: {E: "1.10", VAR: "0.0085"}}
  a_mid: {two: {E: "0.40", VAR: "0.003"}, eight: {E: "0.16", VAR: "0.0035"}}

# Road-roughness conference paper, Sec. 5.1 and 5.2 (numbers quoted in its text for
# Figs 8 and 12): the maximum RMS body acceleration (g) and the maximum variance of the
# midspan acceleration, f_v = 0.05 and 0.12, PSD A, B, C.
table-A-comfort:
  source: "Road-roughness conference paper, Sec. 5.1 (Fig. 8) and Sec. 5.2 (Fig. 12)"
  body_acc_rms:
    - {psd: A, fv: 0.05, value: "0.11"}
    - {psd: B, fv: 0.05, value: "0.051"}
    - {psd: C, fv: 0.05, value: "0.025"}
    - {psd: A, fv: 0.12, value: "0.16"}
    - {psd: B, fv: 0.12, value: "0.078"}
    - {psd: C, fv: 0.12, value: "0.045"}
  a_mid_variance:
    - {psd: A, fv: 0.05, value: "0.04"}
    - {psd: B, fv: 0.05, value: "0.008"}
    - {psd: C, fv: 0.05, value: "0.002"}
    - {psd: A, fv: 0.12, value: "0.09"}
    - {psd: B, fv: 0.12, value: "0.017"}
    - {psd: C, fv: 0.12, value: "0.005"}
  # the paper's Table 2 (ISO 2631 in g), for reference only
  iso_2631_g:
    - {band: "< 0.032 g", reaction: "comfortable"}
    - {band: "0.032 g to 0.064 g", reaction: "a little uncomfortable"}
    - {band: "0.051 g to 0.102 g", reaction: "fairly uncomfortable"}
    - {band: "0.082 g to 0.160 g", reaction: "uncomfortable"}
    - {band: "0.127 g to 0.255 g", reaction: "very uncomfortable"}
    - {band: "> 0.200 g", reaction: "extremely uncomfortable"}

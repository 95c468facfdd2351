# 1.6 Mach at 30,000 ft: Eslinger (1984) Tables C-10, C-11, 2-1
flight_condition: "1.6M"
description: "supersonic, 1.6 Mach at 30,000 ft"
mach: 1.6
altitude_ft: 30000.0
trim:                       # Table C-10
  qbar_psf: 1129.3126
  vt_fps: 1591.75
  alpha_t_rad: 0.02932
thrust:                     # Table 2-1
  max_lbf: 20500.0
  trim_lbf: 15780.8
  X_dT: 7.230
stability_coefficients:     # Table C-10, stability axis; per: deg | rad | fps | none (the unit printed: 1/deg, 1/radian, 1/(ft/sec), dimensionless)
  CL: {value: 0.060695, per: none}
  CD: {value: 0.046574, per: none}
  CL_u: {value: 0.000027, per: fps}
  CD_u: {value: 0.000002, per: fps}
  CL_alpha: {value: 0.066129, per: deg}
  CD_alpha: {value: 0.001457, per: deg}
  CL_alphadot: {value: -2.974699, per: rad}        # printed as a second "C_L_alpha (1/radian)" (alpha-dot dot lost in OCR)
  CL_q: {value: 3.458724, per: rad}
  CL_de: {value: 0.006180, per: deg}
  CD_de: {value: -0.000135, per: deg}
  CL_df: {value: 0.004004, per: deg}               # note: same printed value as the 0.3M table's CL_df; here it is consistent with X'_df/Z'_df of Table C-11
  CD_df: {value: 0.000565, per: deg}
  Cm: {value: 0.0, per: none}
  Cm_u: {value: -0.000046, per: fps}
  Cm_alpha: {value: -0.010705, per: deg}
  Cm_alphadot: {value: 0.501981, per: rad}         # note: positive (unusual sign) but consistent with M'_theta, M'_alpha, M'_q of Table C-11 (Eqs. B-9..B-12), not flagged
  Cm_q: {value: -1.889366, per: rad}
  Cm_de: {value: -0.008061, per: deg}
  Cm_df: {value: -0.001432, per: deg}
  Cm_dc: {value: 0.000050, per: deg}
  CY_beta: {value: -0.019192, per: deg}
  CY_p: {value: 0.026463, per: rad}
  CY_r: {value: 0.516864, per: rad}
  CY_dDF: {value: 0.000362, per: deg}
  CY_dDT: {value: 0.000281, per: deg}
  CY_dr: {value: 0.000552, per: deg}
  CY_dc: {value: 0.001541, per: deg}
  Cl_beta: {value: -0.001702, per: deg}
  Cl_p: {value: -0.257331, per: rad}
  Cl_r: {value: 0.018261, per: rad}
  Cl_dDF: {value: -0.000250, per: deg}
  Cl_dDT: {value: -0.000811, per: deg}
  Cl_dr: {value: 0.000077, per: deg}
  Cl_dc: {value: 0.000232, per: deg}
  Cn_beta: {value: 0.00088, per: deg}              # note: printed 0.00088 (5 decimals, others 6); consistent with N'_beta=7.42422 in Table C-11, not flagged
  Cn_p: {value: 0.004371, per: rad}
  Cn_r: {value: -0.246367, per: rad}
  Cn_dDF: {value: -0.000236, per: deg}
  Cn_dDT: {value: -0.000317, per: deg}
  Cn_dr: {value: -0.000349, per: deg}
  Cn_dc: {value: 0.000973, per: deg}
primed_derivatives:         # Table C-11, body axis (radians, rad/s, ft/s)
  X_theta: -32.1861
  X_u: -0.030046
  X_alpha: 45.1941
  X_q: -46.5132
  X_de: 9.40431
  X_df: -13.3021
  X_dT: 7.230
  Z_theta: -0.000593
  Z_u: -0.000002
  Z_alpha: -1.25100
  Z_q: 0.995991
  Z_de: -0.115337
  Z_df: -0.075084
  M_theta: -0.000075
  M_u: 0.000802
  M_alpha: -43.8012
  M_q: -0.351737
  M_de: -32.8919
  M_df: -5.85004
  M_dc: 0.2043
  Y_phi: 0.02022
  Y_beta: -0.358564
  Y_p: 0.029374
  Y_r: -0.998410
  Y_dDF: 0.006763
  Y_dDT: 0.005250
  Y_dr: 0.010313
  Y_dc: 0.028790
  L_beta: -100.032
  L_p: -2.46287
  L_r: 0.160287          # consistent with Eq. B-19; note the MULTI file C-13 prints .0160287 instead
  L_dDF: -14.1689
  L_dDT: -46.6078
  L_dr: 4.96942
  L_dc: 12.0662
  N_beta: 7.42422
  N_p: -0.005040
  N_r: -0.383316
  N_dDF: -2.37673
  N_dDT: -3.45190
  N_dr: -3.27086
  N_dc: 9.36290

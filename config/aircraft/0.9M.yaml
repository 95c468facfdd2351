# 0.9 Mach at 20,000 ft: Eslinger (1984) Tables C-2, C-3, 2-1
flight_condition: "0.9M"
description: "transonic, 0.9 Mach at 20,000 ft"
mach: 0.9
altitude_ft: 20000.0
trim:                       # Table C-2
  qbar_psf: 552.11295
  vt_fps: 933.23
  alpha_t_rad: 0.03246
thrust:                     # Table 2-1
  max_lbf: 16500.0
  trim_lbf: 3932.6
  X_dT: 19.254
stability_coefficients:     # Table C-2, stability axis; per: deg | rad | fps | none (the unit printed: 1/deg, 1/radian, 1/(ft/sec), dimensionless)
  CL: {value: 0.126186, per: none}
  CD: {value: 0.023766, per: none}
  CL_u: {value: -0.000442, per: fps}
  CD_u: {value: 0.000160, per: fps}
  CL_alpha: {value: 0.094812, per: deg}
  CD_alpha: {value: 0.002636, per: deg}
  CL_alphadot: {value: -1.357762, per: rad}        # printed as a second "C_L_alpha (1/radian)" (alpha-dot dot lost in OCR)
  CL_q: {value: 3.161717, per: rad}
  CL_de: {value: 0.009578, per: deg}
  CD_de: {value: 0.000173, per: deg}
  CL_df: {value: 0.015718, per: deg}
  CD_df: {value: 0.000351, per: deg}
  Cm: {value: 0.0, per: none}
  Cm_u: {value: -0.000060, per: fps}
  Cm_alpha: {value: 0.001938, per: deg}
  Cm_alphadot: {value: -1.307597, per: rad}        # printed as a second "C_m_alpha (1/radian)" (alpha-dot dot lost in OCR)
  Cm_q: {value: -2.382199, per: rad}
  Cm_de: {value: -0.012086, per: deg}
  Cm_df: {value: -0.003280, per: deg}
  Cm_dc: {value: -0.000495, per: deg}
  CY_beta: {value: -0.022052, per: deg}
  CY_p: {value: 0.057563, per: rad}
  CY_r: {value: 0.557635, per: rad}
  CY_dDF: {value: -0.000088, per: deg}
  CY_dDT: {value: 0.001708, per: deg}
  CY_dr: {value: 0.002377, per: deg}
  CY_dc: {value: 0.001716, per: deg}
  Cl_beta: {value: -0.001901, per: deg}
  Cl_p: {value: -0.351217, per: rad}
  Cl_r: {value: 0.021937, per: rad}
  Cl_dDF: {value: -0.001804, per: deg}
  Cl_dDT: {value: -0.000997, per: deg}             # suspect: Cl_dDT / Cn_dDT look swapped: Table C-3 L'_dDT=-50.7290, N'_dDT=-5.13710 (Eqs. B-33..B-36, B-78/B-82 form) imply Cl_dDT ~ -0.001816, Cn_dDT ~ -0.000997 per deg
  Cl_dr: {value: 0.000331, per: deg}
  Cl_dc: {value: 0.001256, per: deg}               # suspect: Cl_dc / Cn_dc look swapped: Table C-3 L'_dc=5.53185, N'_dc=5.89254 imply Cl_dc ~ 0.000230, Cn_dc ~ 0.001256 per deg
  Cn_beta: {value: 0.001675, per: deg}
  Cn_p: {value: -0.005541, per: rad}
  Cn_r: {value: -0.279120, per: rad}               # printed -0.279120; N'_r in Table C-3 is consistent with this value (the duplicate is Cn_dr)
  Cn_dDF: {value: -0.000160, per: deg}
  Cn_dDT: {value: -0.001816, per: deg}             # suspect: swapped with Cl_dDT (see Cl_dDT); printed value equals the Cl_dDT implied by L'_dDT/N'_dDT
  Cn_dr: {value: -0.279120, per: deg}              # suspect: identical to Cn_r (-0.279120, 1/radian), probable duplication; ~150x larger than any other yaw control derivative; Table C-3 L'_dr=10.3955, N'_dr=-5.80890 imply Cn_dr ~ -0.001272 per deg (Cl_dr=0.000331 is consistent)
  Cn_dc: {value: 0.000230, per: deg}               # suspect: swapped with Cl_dc (see Cl_dc); printed value equals the Cl_dc implied by L'_dc/N'_dc
primed_derivatives:         # Table C-3, body axis (radians, rad/s, ft/s)
  X_theta: -32.1830
  X_u: -0.012075
  X_alpha: 38.2906
  X_q: -30.1376
  X_de: 2.005930
  X_df: 2.31681
  X_dT: 19.254
  Z_theta: -0.001120
  Z_u: -0.000022
  Z_alpha: -1.48446
  Z_q: 0.994789
  Z_de: -0.149227
  Z_df: -0.244924
  M_theta: 0.000309
  M_u: -0.000130
  M_alpha: 4.27171
  M_q: -0.777221
  M_de: -24.0581
  M_df: -6.47269
  M_dc: -0.9864
  Y_phi: 0.034486
  Y_beta: -0.343554
  Y_p: 0.032636
  Y_r: -0.997556
  Y_dDF: -0.001371
  Y_dDT: 0.026609
  Y_dr: 0.037032
  Y_dc: 0.026734
  L_beta: -55.2526
  L_p: -2.80004
  L_r: 0.145674
  L_dDF: -51.0502
  L_dDT: -50.7290
  L_dr: 10.3955
  L_dc: 5.53185
  N_beta: 7.2370
  N_p: -0.023184
  N_r: -0.362530
  N_dDF: -1.25006
  N_dDT: -5.13710
  N_dr: -5.80890         # consistent with a Cn_dr of ~ -0.001272 per deg, not with the printed Cn_dr=-0.279120 of Table C-2
  N_dc: 5.89254

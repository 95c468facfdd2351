# 0.3 Mach at 30 ft: Eslinger (1984) Tables C-14, C-15, 2-1
# Landing approach: 0.3 Mach at 30 feet (Sec. I-3; Table 2-1 prints "0.3 / 30").
flight_condition: "0.3M"
description: "landing approach, 0.3 Mach at 30 ft"
mach: 0.3
altitude_ft: 30.0
trim:                       # Table C-14
  qbar_psf: 133.163
  vt_fps: 334.9
  alpha_t_rad: 0.14484
thrust:                     # Table 2-1
  max_lbf: 19000.0
  trim_lbf: 4449.7
  X_dT: 22.291
stability_coefficients:     # Table C-14, stability axis; per: deg | rad | fps | none (the unit printed: 1/deg, 1/radian, 1/(ft/sec), dimensionless)
  CL: {value: 0.526120, per: none}
  CD: {value: 0.167204, per: none}
  CL_u: {value: -0.000178, per: fps}
  CD_u: {value: 0.000063, per: fps}
  CL_alpha: {value: 0.053031, per: deg}
  CD_alpha: {value: 0.027636, per: deg}
  CL_alphadot: {value: -0.775892, per: rad}        # printed as a second "C_L_alpha (1/radian)" (alpha-dot dot lost in OCR)
  CL_q: {value: 1.428590, per: rad}
  CL_de: {value: 0.010306, per: deg}
  CD_de: {value: 0.002519, per: deg}
  CL_df: {value: 0.004004, per: deg}               # suspect: identical to the 1.6M CL_df (Table C-10); Table C-15 X'_df=-8.00387, Z'_df=-0.090118 imply CL_df ~ 0.008187 per deg
  CD_df: {value: 0.002519, per: deg}               # suspect: identical to CD_de (0.002519) on the same line, probable duplication; X'_df/Z'_df of Table C-15 imply CD_df ~ 0.003501 per deg
  Cm: {value: 0.0, per: none}
  Cm_u: {value: 0.000032, per: fps}
  Cm_alpha: {value: 0.001755, per: deg}
  Cm_alphadot: {value: 0.017115, per: rad}         # note: small positive value, consistent with M'_theta, M'_alpha, M'_q of Table C-15, not flagged
  Cm_q: {value: -6.716320, per: rad}
  Cm_de: {value: -0.010622, per: deg}
  Cm_df: {value: 0.001000, per: deg}
  Cm_dc: {value: -0.0195035, per: deg}             # suspect: 7 decimals, and ~57.3x the per-deg value implied by M'_dc=-0.16371 (Eq. B-29 gives -0.000340 per deg); -0.000340 x 57.2958 = -0.01950, so this looks like a per-radian value mislabelled 1/deg
  CY_beta: {value: -0.020613, per: deg}
  CY_p: {value: 0.214209, per: rad}
  CY_r: {value: 0.640146, per: rad}
  CY_dDF: {value: 0.001493, per: deg}
  CY_dDT: {value: 0.003154, per: deg}
  CY_dr: {value: 0.003103, per: deg}
  CY_dc: {value: 0.000893, per: deg}
  Cl_beta: {value: -0.003015, per: deg}
  Cl_p: {value: -0.201582, per: rad}
  Cl_r: {value: 0.224680, per: rad}
  Cl_dDF: {value: -0.001373, per: deg}
  Cl_dDT: {value: -0.001658, per: deg}
  Cl_dr: {value: 0.000033, per: deg}
  Cl_dc: {value: 0.000074, per: deg}
  Cn_beta: {value: 0.002824, per: deg}
  Cn_p: {value: -0.065499, per: rad}
  Cn_r: {value: -0.509547, per: rad}
  Cn_dDF: {value: -0.000566, per: deg}
  Cn_dDT: {value: -0.000769, per: deg}
  Cn_dr: {value: -0.001716, per: deg}
  Cn_dc: {value: 0.000665, per: deg}
primed_derivatives:         # Table C-15, body axis (radians, rad/s, ft/s)
  X_theta: -31.8627      # = -g cos(alpha_T) (Eq. B-1) = -31.863, consistent; note the MULTI files C-16/C-17 print -32.8627 instead
  X_u: -0.016994
  X_alpha: -36.9184
  X_q: -48.3011
  X_de: -3.52376
  X_df: -8.00387
  X_dT: 22.291
  Z_theta: -0.013880
  Z_u: -0.000326
  Z_alpha: -0.629959
  Z_q: 0.995634
  Z_de: -0.110589
  Z_df: -0.090118
  M_theta: -0.000033
  M_u: -0.000364
  M_alpha: 0.833706
  M_q: -0.950374
  M_de: -5.10864
  M_df: 0.48071
  M_dc: -0.16371
  Y_phi: 0.095141
  Y_beta: -0.215833
  Y_p: 0.145841          # CORRECTED: Table C-15 prints 0.141584, a digit transposition of 0.145841: Eq. B-15 with Table C-14 gives 0.145819, the MULTI files C-16/C-17 (what MULTI flew) use .145841/.14584; their A_yp p-coefficient (-.001706) also comes from a Y'_p near 0.1458, not 0.1416
  Y_r: -0.994562
  Y_dDF: 0.015633
  Y_dDT: 0.033025
  Y_dr: 0.032491
  Y_dc: 0.009350
  L_beta: -23.1367
  L_p: -1.23522
  L_r: 1.40799
  L_dDF: -8.76403
  L_dDT: -10.5014
  L_dr: 1.86570
  L_dc: -0.13479
  N_beta: 2.53712
  N_p: -0.027433
  N_r: -0.414331
  N_dDF: -0.890051
  N_dDT: -1.16925
  N_dr: -1.88884
  N_dc: 0.748726

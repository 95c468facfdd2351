# 0.6 Mach at 30,000 ft: Eslinger (1984) Tables C-6, C-7, 2-1
flight_condition: "0.6M"
description: "subsonic, 0.6 Mach at 30,000 ft"
mach: 0.6
altitude_ft: 30000.0
trim:                       # Table C-6
  qbar_psf: 158.81
  vt_fps: 596.91
  alpha_t_rad: 0.08212
thrust:                     # Table 2-1
  max_lbf: 9000.0
  trim_lbf: 2110.7
  X_dT: 10.555
stability_coefficients:     # Table C-6, stability axis; per: deg | rad | fps | none (the unit printed: 1/deg, 1/radian, 1/(ft/sec), dimensionless)
  CL: {value: 0.439013, per: none}
  CD: {value: 0.044151, per: none}
  CL_u: {value: 0.000158, per: fps}
  CD_u: {value: 0.000050, per: fps}
  CL_alpha: {value: 0.073559, per: deg}
  CD_alpha: {value: 0.008210, per: deg}
  CL_alphadot: {value: -1.029896, per: rad}        # printed as a second "C_L_alpha (1/radian)" (alpha-dot dot lost in OCR)
  CL_q: {value: 2.437286, per: rad}
  CL_de: {value: 0.009473, per: deg}
  CD_de: {value: 0.000019, per: deg}
  CL_df: {value: 0.015850, per: deg}
  CD_df: {value: 0.001808, per: deg}
  Cm: {value: 0.0, per: none}
  Cm_u: {value: -0.000106, per: fps}
  Cm_alpha: {value: 0.004356, per: deg}
  Cm_alphadot: {value: -0.747194, per: rad}        # printed as a second "C_m_alpha (1/radian)" (alpha-dot dot lost in OCR)
  Cm_q: {value: -2.859448, per: rad}
  Cm_de: {value: -0.010229, per: deg}
  Cm_df: {value: -0.000383, per: deg}
  Cm_dc: {value: -0.000463, per: deg}
  CY_beta: {value: -0.021995, per: deg}
  CY_p: {value: 0.132102, per: rad}
  CY_r: {value: 0.536904, per: rad}
  CY_dDF: {value: 0.000051, per: deg}
  CY_dDT: {value: 0.002055, per: deg}
  CY_dr: {value: 0.003021, per: deg}
  CY_dc: {value: 0.001047, per: deg}
  Cl_beta: {value: -0.002209, per: deg}
  Cl_p: {value: -0.243246, per: rad}
  Cl_r: {value: 0.071941, per: rad}
  Cl_dDF: {value: -0.002141, per: deg}
  Cl_dDT: {value: -0.001742, per: deg}
  Cl_dr: {value: 0.000364, per: deg}
  Cl_dc: {value: 0.000138, per: deg}
  Cn_beta: {value: 0.001972, per: deg}
  Cn_p: {value: -0.013813, per: rad}
  Cn_r: {value: -0.484330, per: rad}
  Cn_dDF: {value: 0.000035, per: deg}
  Cn_dDT: {value: -0.000940, per: deg}
  Cn_dr: {value: -0.001520, per: deg}
  Cn_dc: {value: 0.001121, per: deg}
primed_derivatives:         # Table C-7, body axis (radians, rad/s, ft/s)
  X_theta: -32.0915
  X_u: -0.005142
  X_alpha: 23.0402
  X_q: -48.8785
  X_de: 3.17035
  X_df: -2.09855
  X_dT: 10.555
  Z_theta: -0.004425
  Z_u: -0.000109
  Z_alpha: -0.526422
  Z_q: 0.997184
  Z_de: -0.066156
  Z_df: -0.111711
  M_theta: 0.000313
  M_u: -0.000337
  M_alpha: 2.52708
  M_q: -0.341902
  M_de: -5.86214
  M_df: -0.211773
  M_dc: -0.2657
  Y_phi: 0.05376
  Y_beta: -0.154099
  Y_p: 0.082387
  Y_r: -0.998322
  Y_dDF: 0.000357
  Y_dDT: 0.014398
  Y_dr: 0.021165
  Y_dc: 0.007335
  L_beta: -19.2246
  L_p: -0.893601
  L_r: 0.318845
  L_dDF: -17.4468
  L_dDT: -13.5832
  L_dr: 3.92325
  L_dc: 0.414519
  N_beta: 2.29583
  N_p: -0.000888
  N_r: -0.278676
  N_dDF: -0.268403
  N_dDT: -1.50547
  N_dr: -1.96651
  N_dc: 1.51008

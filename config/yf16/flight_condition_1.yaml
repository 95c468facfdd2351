# YF-16 (no canards), flight condition 1: Race (1978), AFIT/GAE/AA/78M-16.
# Every number is copied from the thesis; the source (table / equation / appendix) is on its line.
# OCR notes say how damaged text was read; see also config/yf16/fcs.yaml.
flight_condition: "1"
description: "Mach 0.6 at 10,000 ft, c.g. at 35% MAC"
table_1:                          # Table I, Flight Condition Characteristics
  altitude_ft: 10000.0
  mach: 0.6
  vr_fps: 646.8                   # airspeed V_R
  qbar_psf: 361.31
  rho_slug_ft3: 0.001756
  trim_load_factor_g: 1.0
  trim_flight_path_angle_deg: 0.0
  trim_alpha_deg: 2.7             # alpha_1
table_3:                          # Table III, dimensional derivatives, body axes, per radian
  Z_alpha: -721.8                 # ft/s^2
  Z_q: -1.895                     # ft/s; OCR prints "Z_q-dot", Eq. 4 uses Z_q (no Z_q-dot exists in Eqs. 2-4)
  Z_de: -103.7                    # ft/s^2
  Z_df: -125.3                    # ft/s^2
  M_alpha: 4.02                   # 1/s^2
  M_alphadot: -0.327              # 1/s
  M_q: -0.743                     # 1/s; OCR prints "M_q-dot"
  M_de: -14.23                    # 1/s^2
  M_df: -1.35                     # 1/s^2
# Appendix E, short-period transfer functions of the basic airframe, printed as
# gain * prod(s - zero) / prod(s - pole).  alpha, q per unit surface (deg/deg), a_n in g per deg.
appendix_e:
  poles: [1.0, -3.18]             # (s - 1.0)(s + 3.18)
  alpha_de: {gain: -0.160, zeros: [-89.48]}
  q_de: {gain: -14.228, zeros: [-1.17]}
  an_de: {gain: -0.0424, quadratic: [2.022, 137.53]}   # (s^2 + 2.022 s + 137.53)
  alpha_df: {gain: -0.194, zeros: [-7.68]}
  q_df: {gain: -1.287, zeros: [-1.78]}
  an_df: {gain: 0.059, quadratic: [0.935, -13.58]}     # (s^2 + .935 s - 13.58)
  # OCR/print note: both a_n transfer functions of flight condition 1 print the denominator
  # (s - 1.0)(s + 2.09); (s + 2.09) is the flight-condition-2 pole.  The four alpha and q
  # transfer functions of this page and Eq. 4 with Table III give (s - 1.0)(s + 3.18), and a_n is a
  # combination of alpha and q (Appendix D, Eq. D17), so it must share that denominator: read (s + 3.18).
table_4:                          # Table IV, Transfer Function Gains (Appendix C definitions)
  GK1: 284.56                     # Eq. C13
  GK2: 0.0112                     # Eq. C14
  GK3: 0.265                      # Eq. C15
  K4_basic: -7.46                 # Eq. C16
  K4_ccv: -0.525                  # Eq. C17
  K5: 0.758                       # Eq. C18
  K6: -0.426                      # Eq. C19
  K7: -0.362                      # Eq. C20 (printed "(20)")
  K8: -15.52                      # Eq. C21 (printed "(21)")
  K9: 4.72                        # Eq. C22
  K1: 1.079                       # Eq. C23
  K2: 5.0                         # Eq. C24
  K3: 40.46                       # Eq. C25

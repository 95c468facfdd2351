# YF-16 (no canards), flight condition 2: Race (1978), AFIT/GAE/AA/78M-16.
# Every number is copied from the thesis; the source (table / equation / appendix) is on its line.
flight_condition: "2"
description: "Mach 0.8 at 30,000 ft, c.g. at 35% MAC"
table_1:                          # Table I, Flight Condition Characteristics
  altitude_ft: 30000.0
  mach: 0.8
  vr_fps: 795.88
  qbar_psf: 281.9
  rho_slug_ft3: 0.00089
  trim_load_factor_g: 1.0
  trim_flight_path_angle_deg: 0.0
  trim_alpha_deg: 3.1
table_3:                          # Table III, dimensional derivatives, body axes, per radian
  Z_alpha: -600.5                 # ft/s^2
  Z_q: -3.45                      # ft/s; OCR prints "Z_q-dot" (see flight_condition_1.yaml)
  Z_de: -68.22                    # ft/s^2
  Z_df: -106.03                   # ft/s^2
  M_alpha: 1.70                   # 1/s^2
  M_alphadot: -0.191              # 1/s
  M_q: -0.523                     # 1/s; OCR prints "M_q-dot"
  M_de: -11.18                    # 1/s^2
  M_df: -1.86                     # 1/s^2
appendix_e:                       # Appendix E, flight condition 2 (same conventions as flight condition 1)
  poles: [0.62, -2.09]            # (s - .62)(s + 2.09)
  alpha_de: {gain: -0.085, zeros: [-130.2]}
  q_de: {gain: -11.16, zeros: [-0.769]}
  an_de: {gain: -0.0407, quadratic: [2.42, 91.03]}     # Fig. 17 prints 91.09; Eq. 25 zeros -1.21 +- 9.464j give 91.03
  alpha_df: {gain: -0.133, zeros: [-14.4]}
  q_df: {gain: -1.835, zeros: [-0.888]}
  an_df: {gain: 0.0447, quadratic: [0.566, -15.74]}
table_4:                          # Table IV, Transfer Function Gains
  GK1: 223.2                      # Eq. C13
  GK2: 0.0076                     # Eq. C14
  GK3: 0.479                      # Eq. C15
  K4_basic: -8.54                 # Eq. C16
  K4_ccv: -0.473                  # Eq. C17
  K5: 0.665                       # Eq. C18
  K6: -0.701                      # Eq. C19
  K7: -0.658                      # Eq. C20
  K8: -10.64                      # Eq. C21
  K9: 3.58                        # Eq. C22
  K1: 1.235                       # Eq. C23
  K2: 5.0                         # Eq. C24
  K3: 46.29                       # Eq. C25

# Structure of the simplified YF-16 / CCV pitch loops and of the blended A_N mechanization,
# Race (1978).  Pole/zero locations are those printed in Appendix C; the gains are per flight
# condition (flight_condition_{1,2}.yaml, Table IV).
constants:
  g_fps2: 32.174                  # List of Symbols
  accelerometer_arm_ft: 12.7      # l_z of Eq. D14-D17; Appendix F: AZ = ... - YP(5)*12.7/32.2
appendix_c:
  elevator_actuator_pole: -20.0   # G1 = GK1/(s+20) q/de (Eq. C1); GK1 = 20 C_q/de (Eq. C13)
  g4_zeros: [-5.0, -5.0]          # G4 = K4 (s+5)^2 / (s (s+8.3))  (Eq. C4)
  g4_poles: [0.0, -8.3]
  g5_zeros: [-5.0, -5.0]          # G5 = K5 (s+5)^2 / ((s+1)(s+4)(s+15))  (Eq. C5)
  g5_poles: [-1.0, -4.0, -15.0]
  g6_poles: [-4.0]                # G6 = K6 / (s+4)  (Eq. C6)
  flap_filter_pole: -4.0          # G7..G9: 1/(s+4); K7 = 4 C, K8 = K9 = 80 C (Eqs. C7-C9, C20-C22)
  flap_actuator_pole: -20.0       # G8, G9: 1/(s+20); 80 = 4 * 20
  h1_zeros: [-5.0, -5.0]          # H1 = K1 (s+5)^2 / ((s+1)(s+15))  (Eq. C10)
  h1_poles: [-1.0, -15.0]
  h2_poles: [-10.0]               # H2 = K2 / (s+10)  (Eq. C11)
  h3_zeros: [-5.0, -5.0]          # H3 = K3 (s+5)^2 / (s (s+15)^2)  (Eq. C12)
  h3_poles: [0.0, -15.0, -15.0]
blending:                         # Eq. 9, Figures 4-5, Appendix F
  k10_values: [0.1, 1.0, 10.0, 100.0]            # Section II and Table V
  g_command_per_lbf: 1.0                         # Eq. 9 as printed: K10/(s+K10) * a_n/g_c, no stick gradient on the
                                                 # basic path (the gradient of Figure 33 is not legible); assumed 1
  flap_command_deg_per_lbf: 2.0689655            # Appendix F: DELFC = CCVIN*15./7.25 (15 deg at 7.25 lb)
  flap_command_limit_deg: 15.0                   # Appendix F: IF(DELFC.GT. 15.) DELFC=15. (and -15.)
  flap_position_limit_deg: 20.0                  # Appendix A, flaperons +-20 deg; Appendix F Y(23), Y(24)
  stick_step_lbf: 6.0                            # Section III, Computer Simulation: "positive six (6) pound step"
  stick_step_time_s: 1.0                         # "after one second"

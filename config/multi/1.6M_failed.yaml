# MULTI data file, failed model, 1.6 Mach at 30,000 ft: Eslinger (1984) Table C-13, as resolved from the OCR.
# States: theta, u, alpha, q, phi, beta, p, r, then the 5 actuator states and the thrust state (Eq. 2-40/2-41).
# Inputs: delta_e_l (left elevator), delta_f_r, delta_f_l, delta_r, delta_c, delta_T.  Outputs: u, A_n_p (g), q, A_y_p (g), p, r.
# Aircraft numbers are kept exactly as printed in the data file (leading zeros added, e.g. -.030046 -> -0.030046),
# even where they disagree with the primed table (Table C-11); such rows carry a '# note:' comment.
# The control lines of the file ('N', 'Y', '1 1 1 1 1 1', final 'N') are MULTI Option #9 answers; they are in raw only.
table: "C-13"
flight_condition: "1.6M"
model: failed
raw: |
  1
  14 6 6
  0 0 0 1 0 0 0 0 0 0 0 0 0 0 0
  -32.186 -.030046 45.1941 -46.5132 0 0 0 0 4.7022 -6.6511 -6.6511 0 0 7.230
  -.000593 -.000002 -1.251 .995991 0 0 0 0 -.05767 -.03754 -.03754 0 0 0
  -.000075 .000802 -43.8012 -.3517 0 0 0 0 -16.4460 -2.925 -2.925 0 .2043 0
  0 0 0 0 0 0 1 0 0 0 0 0 0 0
  0 0 0 0 .02022 -.35856 .02937 -.9984 -.000656 .00338 -.00338 .01031 .02879 0
  0 0 0 0 -100.032 -2.4629 .0160287 5.826 -7.0845 7.0845 4.9694 12.0662 0
  0 0 0 0 7.42422 -.00504 -.383316 .4315 -1.1884 1.1884 -3.27086 9.3629 0
  0 0 0 0 0 0 0 0 -20 0 0 0 0 0
  0 0 0 0 0 0 0 0 -20 0 0 0 0 0
  0 0 0 0 0 0 0 0 -20 0 0 0 0 0
  0 0 0 0 0 0 0 0 -20 0 0 0 0 0
  0 0 0 0 0 0 0 0 -20 0 0 0 0 0
  0 0 0 0 0 0 0 0 0 0 0 0 -1
  0 0 0 0 0 0
  0 0 0 0 0 0
  0 0 0 0 0 0
  0 0 0 0 0 0
  0 0 0 0 0 0
  0 0 0 0 0 0
  0 0 0 0 0 0
  0 0 0 0 0 0
  20 0 0 0 0 0
  0 20 0 0 0 0
  0 0 20 0 0 0
  0 0 0 20 0 0
  0 0 0 0 20 0
  0 0 0 0 0 1
  0 1 0 0 0 0 0 0 0 0 0 0 0 0
  -.00003249 .0004463 42.865 .04579 0 0 0 0 -4.2742 .5886 .5886 0 .08851 0
  0 0 0 1 0 0 0 0 0 0 0 0 0 0
  0 0 0 0 0 -14.5086 .0004118 -.08747 .1545 -.3477 .3477 -.90723 5.4795 0
  0 0 0 0 0 0 1 0 0 0 0 0 0 0
  0 0 0 0 0 0 1 0 0 0 0 0 0 0
  N
  Y
  1 1 1 1 1 1
  -72
  72
  1
  -72
  72
  1
  -72
  72
  1
  -72
  72
  1
  -72
  72
  1
  -72
  72
  1
  -1000
  1000
  1
  N
A:
  - [0, 0, 0, 1, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0]                                                                 # A1 theta_dot
  - [-32.186, -0.030046, 45.1941, -46.5132, 0, 0, 0, 0, 4.7022, -6.6511, -6.6511, 0, 0, 7.230]                 # A2 u_dot
  - [-0.000593, -0.000002, -1.251, 0.995991, 0, 0, 0, 0, -0.05767, -0.03754, -0.03754, 0, 0, 0]                # A3 alpha_dot
  - [-0.000075, 0.000802, -43.8012, -0.3517, 0, 0, 0, 0, -16.4460, -2.925, -2.925, 0, 0.2043, 0]               # A4 q_dot
  - [0, 0, 0, 0, 0, 0, 1, 0, 0, 0, 0, 0, 0, 0]                                                                 # A5 phi_dot
  - [0, 0, 0, 0, 0.02022, -0.35856, 0.02937, -0.9984, -0.000656, 0.00338, -0.00338, 0.01031, 0.02879, 0]       # A6 beta_dot
  - [0, 0, 0, 0, 0, -100.032, -2.4629, 0.0160287, 5.826, -7.0845, 7.0845, 4.9694, 12.0662, 0]                  # A7 p_dot; note: L'_r printed .0160287; Table C-11 L'_r = 0.160287 (10x; kept as printed)
  - [0, 0, 0, 0, 0, 7.42422, -0.00504, -0.383316, 0.4315, -1.1884, 1.1884, -3.27086, 9.3629, 0]                # A8 r_dot
  - [0, 0, 0, 0, 0, 0, 0, 0, -20, 0, 0, 0, 0, 0]                                                               # A9 act1
  - [0, 0, 0, 0, 0, 0, 0, 0, 0, -20, 0, 0, 0, 0]                                                               # A10 act2
  - [0, 0, 0, 0, 0, 0, 0, 0, 0, 0, -20, 0, 0, 0]                                                               # A11 act3
  - [0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, -20, 0, 0]                                                               # A12 act4
  - [0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, -20, 0]                                                               # A13 act5
  - [0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, -1]                                                                # A14 thrust
B:
  - [0, 0, 0, 0, 0, 0]                                                                                         # B1
  - [0, 0, 0, 0, 0, 0]                                                                                         # B2
  - [0, 0, 0, 0, 0, 0]                                                                                         # B3
  - [0, 0, 0, 0, 0, 0]                                                                                         # B4
  - [0, 0, 0, 0, 0, 0]                                                                                         # B5
  - [0, 0, 0, 0, 0, 0]                                                                                         # B6
  - [0, 0, 0, 0, 0, 0]                                                                                         # B7
  - [0, 0, 0, 0, 0, 0]                                                                                         # B8
  - [20, 0, 0, 0, 0, 0]                                                                                        # B9
  - [0, 20, 0, 0, 0, 0]                                                                                        # B10
  - [0, 0, 20, 0, 0, 0]                                                                                        # B11
  - [0, 0, 0, 20, 0, 0]                                                                                        # B12
  - [0, 0, 0, 0, 20, 0]                                                                                        # B13
  - [0, 0, 0, 0, 0, 1]                                                                                         # B14
C:
  - [0, 1, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0]                                                                 # C1 u
  - [-0.00003249, 0.0004463, 42.865, 0.04579, 0, 0, 0, 0, -4.2742, 0.5886, 0.5886, 0, 0.08851, 0]              # C2 A_n_p
  - [0, 0, 0, 1, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0]                                                                 # C3 q
  - [0, 0, 0, 0, 0, -14.5086, 0.0004118, -0.08747, 0.1545, -0.3477, 0.3477, -0.90723, 5.4795, 0]               # C4 A_y_p
  - [0, 0, 0, 0, 0, 0, 1, 0, 0, 0, 0, 0, 0, 0]                                                                 # C5 p
  - [0, 0, 0, 0, 0, 0, 0, 1, 0, 0, 0, 0, 0, 0]                                                                 # C6 r
external:                      # one row per input: pole, gain, 1 as printed (72/(s+72) x5, 1000/(s+1000) thrust)
  - [-72, 72, 1]
  - [-72, 72, 1]
  - [-72, 72, 1]
  - [-72, 72, 1]
  - [-72, 72, 1]
  - [-1000, 1000, 1]
resolution:
  - {row: "A1", raw: "0 0 0 1 0 0 0 0 0 0 0 0 0 0 0", resolved: "0 0 0 1 0 0 0 0 0 0 0 0 0 0", reason: "extra zero (15 entries); theta_dot = q puts the 1 in column 4 (as printed), 14 columns"}
  - {row: "A7", raw: "0 0 0 0 -100.032 -2.4629 .0160287 5.826 -7.0845 7.0845 4.9694 12.0662 0", resolved: "0 0 0 0 0 -100.032 -2.4629 .0160287 5.826 -7.0845 7.0845 4.9694 12.0662 0", reason: "missing zero in the phi column (model has no L'_phi/N'_phi term; the printed value in column 5 is L'_beta = -100.032 per Table C-11); entries shifted left by one; with the 0 restored beta/p/r fall in columns 6-8, the five control entries in 9-13 and the thrust 0 in 14"}
  - {row: "A8", raw: "0 0 0 0 7.42422 -.00504 -.383316 .4315 -1.1884 1.1884 -3.27086 9.3629 0", resolved: "0 0 0 0 0 7.42422 -.00504 -.383316 .4315 -1.1884 1.1884 -3.27086 9.3629 0", reason: "missing zero in the phi column (model has no L'_phi/N'_phi term; the printed value in column 5 is N'_beta = 7.42422 per Table C-11); entries shifted left by one; with the 0 restored beta/p/r fall in columns 6-8, the five control entries in 9-13 and the thrust 0 in 14"}
  - {row: "A10", raw: "0 0 0 0 0 0 0 0 -20 0 0 0 0 0", resolved: "0 0 0 0 0 0 0 0 0 -20 0 0 0 0", reason: "actuator diagonal -20 printed in column 9; row 10 is the 20/(s+20) lag of input 2, so -20 belongs on its own diagonal (column 10)"}
  - {row: "A11", raw: "0 0 0 0 0 0 0 0 -20 0 0 0 0 0", resolved: "0 0 0 0 0 0 0 0 0 0 -20 0 0 0", reason: "actuator diagonal -20 printed in column 9; row 11 is the 20/(s+20) lag of input 3, so -20 belongs on its own diagonal (column 11)"}
  - {row: "A12", raw: "0 0 0 0 0 0 0 0 -20 0 0 0 0 0", resolved: "0 0 0 0 0 0 0 0 0 0 0 -20 0 0", reason: "actuator diagonal -20 printed in column 9; row 12 is the 20/(s+20) lag of input 4, so -20 belongs on its own diagonal (column 12)"}
  - {row: "A13", raw: "0 0 0 0 0 0 0 0 -20 0 0 0 0 0", resolved: "0 0 0 0 0 0 0 0 0 0 0 0 -20 0", reason: "actuator diagonal -20 printed in column 9; row 13 is the 20/(s+20) lag of input 5, so -20 belongs on its own diagonal (column 13)"}
  - {row: "A14", raw: "0 0 0 0 0 0 0 0 0 0 0 0 -1", resolved: "0 0 0 0 0 0 0 0 0 0 0 0 0 -1", reason: "missing zero (13 entries, -1 printed in column 13); thrust lag 1/(s+1) puts -1 on the row-14 diagonal"}
  - {row: "C6", raw: "0 0 0 0 0 0 1 0 0 0 0 0 0 0", resolved: "0 0 0 0 0 0 0 1 0 0 0 0 0 0", reason: "duplicate of row C5 (selects p); output 6 is yaw rate r (non-roll form, Eq. 2-37/2-41), so the 1 belongs in column 8"}
  - {row: "external", raw: "6 x (-72, 72, 1) then (-1000, 1000, 1): 7 models", resolved: "5 x (-72, 72, 1) then (-1000, 1000, 1): 6 models", reason: "m = 6 inputs (header '14 6 6', six-entry line '1 1 1 1 1 1' before the models): five surface actuators 72/(s+72) and the thrust 1000/(s+1000); one (-72, 72, 1) block is surplus (same in all three data files)"}

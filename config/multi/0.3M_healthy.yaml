# MULTI data file, healthy model, 0.3 Mach at 30 ft: Eslinger (1984) Table C-16, as resolved from the OCR.
# States: theta, u, alpha, q, phi, beta, p, r, then the 5 actuator states and the thrust state (Eq. 2-40/2-41).
# Inputs: delta_e_t, delta_f_t, delta_a, delta_r, delta_c, delta_T.  Outputs: u, A_n_p (g), q, A_y_p (g), p, r.
# Aircraft numbers are kept exactly as printed in the data file (leading zeros added, e.g. -.030046 -> -0.030046),
# even where they disagree with the primed table (Table C-15); such rows carry a '# note:' comment.
# The control lines of the file ('N', 'Y', '1 1 1 1 1 1', final 'N') are MULTI Option #9 answers; they are in raw only.
table: "C-16"
flight_condition: "0.3M"
model: healthy
raw: |
  1
  14 6 6
  0 0 0 1 0 0 0 0 0 0 0 0 0 0
  -32.8627 -.01699 -36.9184 -48.3011 0 0 0 0 -3.5238 -8.0039 0 0 0 22.291
  -.01388 -.000326 -.62996 .995634 0 0 0 0 -.110589 -.090118 0 0 0 0
  -.0000333 -.000364 .83371 -.950374 0 0 0 0 -5.10864 .480707 0 0 -.1637 0
  0 0 0 0 0 0 1 0 0 0 0 0 0 0
  0 0 0 0 .095141 -.215833 .145841 -.994562 0 0 .023889 .032491 .0093504 0
  0 0 0 0 -23.1367 -1.23522 1.40799 0 0 -11.38938 1.86570 -.13479 0
  0 0 0 0 2.537 -.027433 -.41433 0 0 -1.182364 -1.8888 .748726 0
  0 0 0 0 0 0 0 0 -20 0 0 0 0 0
  0 0 0 0 0 0 0 0 -20 0 0 0 0 0
  0 0 0 0 0 0 0 0 -20 0 0 0 0 0
  0 0 0 0 0 0 0 0 -20 0 0 0 0 0
  0 0 0 0 0 0 0 0 0 0 0 0 -20 0
  0 0 0 0 0 0 0 0 0 0 0 0 0 -1
  0 0 0 0 0 0
  0 0 0 0 0 0
  0 0 0 0 0 0
  0 0 0 0 0 0
  0 0 0 0 0 0
  0 0 0 0 0 0
  0 0 0 0 0 0
  0 0 0 0 0 0
  0 0 0 0 0 0
  0 0 0 0 0 0
  0 0 0 0 0 0
  0 20 0 0 0 0
  0 20 0 0 0 0
  0 0 20 0 0 0
  0 0 0 20 0 0
  0 0 0 0 20 0
  0 0 0 0 0 1
  0 1 0 0 0 0 0 0 0 0 0 0 0 0
  -.000014 .0032362 6.91315 -.3663 0 0 0 0 -1.06302 1.4553 0 0 -.0709 0
  0 0 0 1 0 0 0 0 0 0 0 0 0 0
  0 0 0 0 0 -1.1456 -.001706 -.12294 0 0 -.2638 -.48038 .42162 0
  0 0 0 0 0 0 1 0 0 0 0 0 0 0
  0 0 0 0 0 0 0 1 0 0 0 0 0 0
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
  - [-32.8627, -0.01699, -36.9184, -48.3011, 0, 0, 0, 0, -3.5238, -8.0039, 0, 0, 0, 22.291]                    # A2 u_dot; note: X'_theta printed -32.8627; Table C-15 X'_theta = -31.8627 = -g cos(alpha_T) (kept as printed)
  - [-0.01388, -0.000326, -0.62996, 0.995634, 0, 0, 0, 0, -0.110589, -0.090118, 0, 0, 0, 0]                    # A3 alpha_dot
  - [-0.0000333, -0.000364, 0.83371, -0.950374, 0, 0, 0, 0, -5.10864, 0.480707, 0, 0, -0.1637, 0]              # A4 q_dot
  - [0, 0, 0, 0, 0, 0, 1, 0, 0, 0, 0, 0, 0, 0]                                                                 # A5 phi_dot
  - [0, 0, 0, 0, 0.095141, -0.215833, 0.145841, -0.994562, 0, 0, 0.023889, 0.032491, 0.0093504, 0]             # A6 beta_dot; note: Y'_p printed .145841; Table C-15 prints 0.141584 (Eq. B-15 gives 0.145819, so the table value is the suspect one)
  - [0, 0, 0, 0, 0, -23.1367, -1.23522, 1.40799, 0, 0, -11.38938, 1.86570, -0.13479, 0]                        # A7 p_dot
  - [0, 0, 0, 0, 0, 2.537, -0.027433, -0.41433, 0, 0, -1.182364, -1.8888, 0.748726, 0]                         # A8 r_dot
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
  - [-0.000014, 0.0032362, 6.91315, -0.3663, 0, 0, 0, 0, -1.06302, 1.4553, 0, 0, -0.0709, 0]                   # C2 A_n_p; note: A_n_df printed 1.4553; (l_x M'_df - U Z'_df)/g from Table C-15 = 1.14554 (C-17 prints 2 x .57277 = 1.14554); kept as printed
  - [0, 0, 0, 1, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0]                                                                 # C3 q
  - [0, 0, 0, 0, 0, -1.1456, -0.001706, -0.12294, 0, 0, -0.2638, -0.48038, 0.42162, 0]                         # C4 A_y_p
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
  - {row: "A7", raw: "0 0 0 0 -23.1367 -1.23522 1.40799 0 0 -11.38938 1.86570 -.13479 0", resolved: "0 0 0 0 0 -23.1367 -1.23522 1.40799 0 0 -11.38938 1.86570 -.13479 0", reason: "missing zero in the phi column (model has no L'_phi/N'_phi term; the printed value in column 5 is L'_beta = -23.1367 per Table C-15); entries shifted left by one; with the 0 restored beta/p/r fall in columns 6-8, the healthy-model zeros in 9-10, delta_a/delta_r/delta_c in 11-13 and the thrust 0 in 14"}
  - {row: "A8", raw: "0 0 0 0 2.537 -.027433 -.41433 0 0 -1.182364 -1.8888 .748726 0", resolved: "0 0 0 0 0 2.537 -.027433 -.41433 0 0 -1.182364 -1.8888 .748726 0", reason: "missing zero in the phi column (model has no L'_phi/N'_phi term; the printed value in column 5 is N'_beta = 2.537 per Table C-15); entries shifted left by one; with the 0 restored beta/p/r fall in columns 6-8, the healthy-model zeros in 9-10, delta_a/delta_r/delta_c in 11-13 and the thrust 0 in 14"}
  - {row: "A10", raw: "0 0 0 0 0 0 0 0 -20 0 0 0 0 0", resolved: "0 0 0 0 0 0 0 0 0 -20 0 0 0 0", reason: "actuator diagonal -20 printed in column 9; row 10 is the 20/(s+20) lag of input 2, so -20 belongs on its own diagonal (column 10)"}
  - {row: "A11", raw: "0 0 0 0 0 0 0 0 -20 0 0 0 0 0", resolved: "0 0 0 0 0 0 0 0 0 0 -20 0 0 0", reason: "actuator diagonal -20 printed in column 9; row 11 is the 20/(s+20) lag of input 3, so -20 belongs on its own diagonal (column 11)"}
  - {row: "A12", raw: "0 0 0 0 0 0 0 0 -20 0 0 0 0 0", resolved: "0 0 0 0 0 0 0 0 0 0 0 -20 0 0", reason: "actuator diagonal -20 printed in column 9; row 12 is the 20/(s+20) lag of input 4, so -20 belongs on its own diagonal (column 12)"}
  - {row: "B1-B8", raw: "11 consecutive lines '0 0 0 0 0 0' (17 B lines in all)", resolved: "8 rows '0 0 0 0 0 0'", reason: "3 surplus zero rows (duplicated); B is zero in rows 1-8"}
  - {row: "B9", raw: "0 20 0 0 0 0 (printed twice, B lines 12-13; no '20 0 0 0 0 0' line)", resolved: "20 0 0 0 0 0", reason: "row 9 (first actuator, 20/(s+20)) must have 20 in column 1; the first '0 20 0 0 0 0' is a duplicate of row 10 standing in for it"}
  - {row: "external", raw: "6 x (-72, 72, 1) then (-1000, 1000, 1): 7 models", resolved: "5 x (-72, 72, 1) then (-1000, 1000, 1): 6 models", reason: "m = 6 inputs (header '14 6 6', six-entry line '1 1 1 1 1 1' before the models): five surface actuators 72/(s+72) and the thrust 1000/(s+1000); one (-72, 72, 1) block is surplus (same in all three data files)"}

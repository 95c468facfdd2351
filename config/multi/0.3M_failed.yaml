# MULTI data file, failed model, 0.3 Mach at 30 ft: Eslinger (1984) Table C-17, as resolved from the OCR.
# States: theta, u, alpha, q, phi, beta, p, r, then the 5 actuator states and the thrust state (Eq. 2-40/2-41).
# Inputs: delta_e_l (left elevator), delta_f_r, delta_f_l, delta_r, delta_c, delta_T.  Outputs: u, A_n_p (g), q, A_y_p (g), p, r.
# Aircraft numbers are kept exactly as printed in the data file (leading zeros added, e.g. -.030046 -> -0.030046),
# even where they disagree with the primed table (Table C-15); such rows carry a '# note:' comment.
# The control lines of the file ('N', 'Y', '1 1 1 1 1 1', final 'N') are MULTI Option #9 answers; they are in raw only.
table: "C-17"
flight_condition: "0.3M"
model: failed
raw: |
  1
  14 6 6
  0 0 0 1 0 0 0 0 0 0 0 0 0 0 0
  -32.8627 -.01699 -36.9184 -48.301 0 0 0 0 -1.7619 -4.0019 -4.0019 0 0 22.291
  -.01388 -.000326 -.62996 .99563 0 0 0 0 -.05529 -.045059 -.045059 0 0 0
  -.0000333 -.000364 .83371 -.950374 0 0 0 0 -2.5543 .24035 .24035 0 -.16371 0
  0 0 0 0 0 0 1 0 0 0 0 0 0 0
  0 0 0 0 .09514 -.2158 .14584 -.995 -.004128 .007816 -.007816 .03249 .00935 0
  0 0 0 0 0 -23.1367 -1.23522 1.40799 1.3127 -4.382 4.382 1.866 -.13479 0
  0 0 0 0 0 2.537 -.027433 -.41433 .14616 -.44503 .44503 -1.8888 .748726 0
  0 0 0 0 0 0 0 0 -20 0 0 0 0 0
  0 0 0 0 0 0 0 0 -20 0 0 0 0 0
  0 0 0 0 0 0 0 0 0 -20 0 0 0 0
  0 0 0 0 0 0 0 0 0 0 -20 0 0 0
  0 0 0 0 0 0 0 0 0 0 0 -20 0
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
  20 0 0 0 0 0
  0 20 0 0 0 0
  0 0 20 0 0 0
  0 0 0 20 0 0
  0 0 0 0 20 0
  0 0 0 0 0 1
  0 1 0 0 0 0 0 0 0 0 0 0 0 0
  -.000014 .0032362 6.91315 -.3663 0 0 0 0 -.53151 .57277 .57277 0 -.070922 0
  0 0 0 1 0 0 0 0 0 0 0 0 0 0
  0 0 0 0 0 -1.1456 -.001706 -.12294 .020385 -.111503 .111503 -.48038 .42162 0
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
  - [-32.8627, -0.01699, -36.9184, -48.301, 0, 0, 0, 0, -1.7619, -4.0019, -4.0019, 0, 0, 22.291]               # A2 u_dot; note: X'_theta printed -32.8627; Table C-15 X'_theta = -31.8627 = -g cos(alpha_T) (kept as printed)
  - [-0.01388, -0.000326, -0.62996, 0.99563, 0, 0, 0, 0, -0.05529, -0.045059, -0.045059, 0, 0, 0]              # A3 alpha_dot
  - [-0.0000333, -0.000364, 0.83371, -0.950374, 0, 0, 0, 0, -2.5543, 0.24035, 0.24035, 0, -0.16371, 0]         # A4 q_dot
  - [0, 0, 0, 0, 0, 0, 1, 0, 0, 0, 0, 0, 0, 0]                                                                 # A5 phi_dot
  - [0, 0, 0, 0, 0.09514, -0.2158, 0.14584, -0.995, -0.004128, 0.007816, -0.007816, 0.03249, 0.00935, 0]       # A6 beta_dot; note: Y'_p printed .14584; Table C-15 prints 0.141584 (Eq. B-15 gives 0.145819, so the table value is the suspect one)
  - [0, 0, 0, 0, 0, -23.1367, -1.23522, 1.40799, 1.3127, -4.382, 4.382, 1.866, -0.13479, 0]                    # A7 p_dot
  - [0, 0, 0, 0, 0, 2.537, -0.027433, -0.41433, 0.14616, -0.44503, 0.44503, -1.8888, 0.748726, 0]              # A8 r_dot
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
  - [-0.000014, 0.0032362, 6.91315, -0.3663, 0, 0, 0, 0, -0.53151, 0.57277, 0.57277, 0, -0.070922, 0]          # C2 A_n_p
  - [0, 0, 0, 1, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0]                                                                 # C3 q
  - [0, 0, 0, 0, 0, -1.1456, -0.001706, -0.12294, 0.020385, -0.111503, 0.111503, -0.48038, 0.42162, 0]         # C4 A_y_p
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
  - {row: "A10", raw: "0 0 0 0 0 0 0 0 -20 0 0 0 0 0", resolved: "0 0 0 0 0 0 0 0 0 -20 0 0 0 0", reason: "actuator diagonal -20 printed in column 9; row 10 is the 20/(s+20) lag of input 2, so -20 belongs on its own diagonal (column 10)"}
  - {row: "A11", raw: "0 0 0 0 0 0 0 0 0 -20 0 0 0 0", resolved: "0 0 0 0 0 0 0 0 0 0 -20 0 0 0", reason: "actuator diagonal -20 printed in column 10; row 11 is the 20/(s+20) lag of input 3, so -20 belongs on its own diagonal (column 11)"}
  - {row: "A12", raw: "0 0 0 0 0 0 0 0 0 0 -20 0 0 0", resolved: "0 0 0 0 0 0 0 0 0 0 0 -20 0 0", reason: "actuator diagonal -20 printed in column 11; row 12 is the 20/(s+20) lag of input 4, so -20 belongs on its own diagonal (column 12)"}
  - {row: "A13", raw: "0 0 0 0 0 0 0 0 0 0 0 -20 0", resolved: "0 0 0 0 0 0 0 0 0 0 0 0 -20 0", reason: "actuator diagonal -20 printed in column 12 (13 entries); row 13 is the 20/(s+20) lag of input 5, so -20 belongs on its own diagonal (column 13); rows A10-A13 can also be read as A9 duplicated with A10-A12 pushed down one line and A13 damaged, but either reading gives the same resolved rows 9-13"}
  - {row: "B1-B8", raw: "9 consecutive lines '0 0 0 0 0 0' (15 B lines in all)", resolved: "8 rows '0 0 0 0 0 0'", reason: "1 surplus zero row (duplicated); B is zero in rows 1-8 and the six nonzero rows 20,20,20,20,20,1 follow intact, giving 14 rows"}
  - {row: "external", raw: "6 x (-72, 72, 1) then (-1000, 1000, 1): 7 models", resolved: "5 x (-72, 72, 1) then (-1000, 1000, 1): 6 models", reason: "m = 6 inputs (header '14 6 6', six-entry line '1 1 1 1 1 1' before the models): five surface actuators 72/(s+72) and the thrust 1000/(s+1000); one (-72, 72, 1) block is surplus (same in all three data files)"}

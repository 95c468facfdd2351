# Design cases, 0.6 Mach at 30,000 ft: Eslinger (1984), Tables D-1..D-14 (Appendix D).
flight_condition: "0.6M"
cases:
  g_command:
    healthy:
      table: "D-1"
      figures: "D-1..D-7"
      sampling_time_s: 0.02
      alpha_bar: 1.2
      epsilon: 1.0
      sigma: [2.0, 0.04, 1.0, 1.0, 1.0, 1.0]
      ramp_time_s: 0.4
      shape: step
      pulse_length_s: null
      command: {u: 0.0, A_np: 3.1, q: 0.1672, A_yp: 0.0, p: 0.0, r: 0.0}
      K0_printed:
        - [0.0, -0.3565e-04, -0.8330e-01, -0.5402e-02, 0.5400e-04, 0.5158e-02]
        - [-0.3473e-14, 0.9869e-03, -0.5527e-01, 0.3198e-02, -0.3198e-04, -0.3054e-02]
        - [0.0, 0.0, 0.0, 0.1806e-01, -0.9219e-02, -0.3528e-01]
        - [0.0, 0.0, 0.0, 0.8364e-01, 0.2127e-02, -0.1756e+00]
        - [0.0, 0.0, 0.0, 0.1166e+00, -0.1166e-02, -0.1114e+00]
        - [0.1895e+01, 0.4139e-02, 0.2806e+00, 0.4517e-01, -0.4516e-03, -0.4313e-01]
      K1_printed:
        - [0.0, -0.4278e-04, -0.9996e-01, -0.6482e-02, 0.6480e-04, 0.6189e-02]
        - [-0.4167e-14, 0.1184e-02, -0.6633e-01, 0.3838e-02, -0.3837e-04, -0.3665e-02]
        - [0.0, 0.0, 0.0, 0.2168e-01, -0.1106e-01, -0.4233e-01]
        - [0.0, 0.0, 0.0, 0.1004e+00, 0.2553e-02, -0.2108e+00]
        - [0.0, 0.0, 0.0, 0.1400e+00, -0.1399e-02, -0.1336e+00]
        - [0.2274e+01, 0.4966e-02, 0.3367e+00, 0.5420e-01, -0.5419e-03, -0.5175e-01]
      claims:
        - {kind: other, text: "As shown in the tables, the same design parameters, \\bar{a} , $\\underline{\\Sigma}$, and ϵ , are used for both aircraft models"}
        - {kind: limited_by, surface: flaperon, text: "The maximum normal acceleration command of 3.1g is limited by the flaperon deflection"}
        - {kind: other, text: "the healthy aircraft longitudinal responses change very little when the right horizontal tail fails"}
        - {kind: other, text: "the healthy aircraft lateral responses are zero and are very small with the failed model"}
    failed:
      table: "D-2"
      figures: "D-1..D-7"
      sampling_time_s: 0.02
      alpha_bar: 1.2
      epsilon: 1.0
      sigma: [2.0, 0.04, 1.0, 1.0, 1.0, 1.0]
      ramp_time_s: 0.4
      shape: step
      pulse_length_s: null
      command: {u: 0.0, A_np: 3.1, q: 0.1672, A_yp: 0.0, p: 0.0, r: 0.0}
      K0_printed:
        - [0.4482e-14, -0.7129e-04, -0.1665e+00, -0.1081e-01, 0.1129e-03, 0.1033e-01]
        - [-0.2244e-14, 0.9786e-03, -0.7458e-01, 0.2420e-01, -0.1137e-01, -0.4531e-01]
        - [-0.3025e-14, 0.9952e-03, -0.3599e-01, -0.1779e-01, 0.1131e-01, 0.3920e-01]
        - [-0.7669e-16, -0.5852e-05, -0.1367e-01, 0.8571e-01, 0.6232e-03, -0.1806e+00]
        - [-0.4928e-15, -0.2051e-06, -0.4791e-03, 0.1167e+00, -0.1218e-02, -0.1115e+00]
        - [0.1895e+01, 0.4138e-02, 0.2804e+00, 0.4520e-01, -0.4718e-03, -0.4319e-01]
      K1_printed:
        - [0.5379e-14, -0.8554e-04, -0.1999e+00, -0.1297e-01, 0.1354e-03, 0.1240e-01]
        - [-0.2693e-14, 0.1174e-02, -0.8950e-01, 0.2903e-01, -0.1365e-01, -0.5437e-01]
        - [-0.3630e-14, 0.1194e-02, -0.4319e-01, -0.2135e-01, 0.1357e-01, 0.4703e-01]
        - [-0.9202e-16, -0.7022e-05, -0.1641e-01, 0.1029e+00, 0.7479e-03, -0.2167e+00]
        - [-0.5913e-15, -0.2461e-06, -0.5749e-03, 0.1400e+00, -0.1462e-02, -0.1338e+00]
        - [0.2274e+01, 0.4966e-02, 0.3365e+00, 0.5424e-01, -0.5662e-03, -0.5183e-01]
      claims:
        - {kind: other, text: "As shown in the tables, the same design parameters, \\bar{a} , $\\underline{\\Sigma}$, and ϵ , are used for both aircraft models"}
        - {kind: limited_by, surface: flaperon, text: "The maximum normal acceleration command of 3.1g is limited by the flaperon deflection"}
        - {kind: other, text: "the healthy aircraft longitudinal responses change very little when the right horizontal tail fails"}
        - {kind: other, text: "the healthy aircraft lateral responses are zero and are very small with the failed model"}
        - {kind: left_tail_twice, text: "For the failure case, the left elevator deflects approximately twice the amount required when both tail halves are working"}
        - {kind: other, text: "The flaperon deflection is slightly asymmetric for the failure case in order to compensate for the rolling moment created by the left elevator deflection"}
        - {kind: other, text: "The rudder and canard compensate for the adverse yaw caused by a difference in drag between the left and right halves of the aircraft"}
  pitch_pointing:
    healthy:
      table: "D-3"
      figures: "D-8..D-14"
      sampling_time_s: 0.02
      alpha_bar: 2.0
      epsilon: 1.0
      sigma: [2.0, 1.5, 1.0, 1.0, 1.0, 1.0]
      ramp_time_s: 0.2
      shape: pulse
      pulse_length_s: 1.0
      command: {u: 0.0, A_np: 0.0, q: 0.05934, A_yp: 0.0, p: 0.0, r: 0.0}
      K0_printed:
        - [0.0, -0.1337e-02, -0.8330e-01, -0.5402e-02, 0.5400e-04, 0.5158e-02]
        - [-0.3473e-14, 0.3701e-01, -0.5527e-01, 0.3198e-02, -0.3198e-04, -0.3054e-02]
        - [0.0, 0.0, 0.0, 0.1806e-01, -0.9219e-02, -0.3528e-01]
        - [0.0, 0.0, 0.0, 0.8364e-01, 0.2127e-02, -0.1756e+00]
        - [0.0, 0.0, 0.0, 0.1166e+00, -0.1166e-02, -0.1114e+00]
        - [0.1895e+01, 0.1552e+00, 0.2806e+00, 0.4517e-01, -0.4516e-03, -0.4313e-01]
      K1_printed:
        - [0.0, -0.2674e-02, -0.1666e+00, -0.1080e-01, 0.1080e-03, 0.1032e-01]
        - [-0.6946e-14, 0.7402e-01, -0.1105e+00, 0.6397e-02, -0.6395e-04, -0.6108e-02]
        - [0.0, 0.0, 0.0, 0.3613e-01, -0.1844e-01, -0.7055e-01]
        - [0.0, 0.0, 0.0, 0.1673e+00, 0.4254e-02, -0.3513e+00]
        - [0.0, 0.0, 0.0, 0.2333e+00, -0.2332e-02, -0.2227e+00]
        - [0.3790e+01, 0.3104e+00, 0.5612e+00, 0.9034e-01, -0.9031e-03, -0.8625e-01]
      claims:
        - {kind: other, text: "As with the g-command maneuver the design parameters $\\bar{\\alpha}$, $\\underline{\\Sigma}$, and ϵ are the same for the healthy and failed models"}
        - {kind: limited_by, surface: flaperon, text: "The maximum pointing angle commanded is limited by the flaperon deflection"}
    failed:
      table: "D-4"
      figures: "D-8..D-14"
      sampling_time_s: 0.02
      alpha_bar: 2.0
      epsilon: 1.0
      sigma: [2.0, 1.5, 1.0, 1.0, 1.0, 1.0]
      ramp_time_s: 0.2
      shape: pulse
      pulse_length_s: 1.0
      command: {u: 0.0, A_np: 0.0, q: 0.05934, A_yp: 0.0, p: 0.0, r: 0.0}
      K0_printed:
        - [0.4482e-14, -0.2673e-02, -0.1665e+00, -0.1081e-01, 0.1129e-03, 0.1033e-01]
        - [-0.2244e-14, 0.3670e-01, -0.7458e-01, 0.2420e-01, -0.1137e-01, -0.4531e-01]
        - [-0.3025e-14, 0.3732e-01, -0.3599e-01, -0.1779e-01, 0.1131e-01, 0.3920e-01]
        - [-0.7669e-16, -0.2194e-03, -0.1367e-01, 0.8571e-01, 0.6232e-03, -0.1806e+00]
        - [-0.4928e-15, -0.7690e-05, -0.4791e-03, 0.1167e+00, -0.1218e-02, -0.1115e+00]
        - [0.1895e+01, 0.1552e+00, 0.2804e+00, 0.4520e-01, -0.4718e-03, -0.4319e-01]
      K1_printed:
        - [0.8965e-14, -0.5346e-02, -0.3331e+00, -0.2162e-01, 0.2257e-03, 0.2066e-01]
        - [-0.4488e-14, 0.7340e-01, -0.1492e+00, 0.4839e-01, -0.2275e-01, -0.9062e-01]
        - [-0.6051e-14, 0.7464e-01, -0.7199e-01, -0.3559e-01, 0.2262e-01, 0.7839e-01]
        - [-0.1534e-15, -0.4389e-03, -0.2734e-01, 0.1714e+00, 0.1246e-02, -0.3612e+00]
        - [-0.9855e-15, -0.1538e-04, -0.9582e-03, 0.2334e+00, -0.2437e-02, -0.2231e+00]
        - [0.3790e+01, 0.3104e+00, 0.5608e+00, 0.9039e-01, -0.9436e-03, -0.8639e-01]
      claims:
        - {kind: other, text: "As with the g-command maneuver the design parameters $\\bar{\\alpha}$, $\\underline{\\Sigma}$, and ϵ are the same for the healthy and failed models"}
        - {kind: limited_by, surface: flaperon, text: "The maximum pointing angle commanded is limited by the flaperon deflection"}
        - {kind: left_tail_twice, text: "For the failure case the left elevator must deflect approximately twice the angle of the healthy elevator deflection"}
        - {kind: other, text: "for the failure model, the flaperons deflect asymmetrically to counter the roll induced by the failed right horizontal tail, and the rudder and canard deflect to compensate for adverse yaw"}
  longitudinal_translation:
    healthy:
      table: "D-5"
      figures: "D-15..D-21"
      sampling_time_s: 0.02
      alpha_bar: 3.5
      epsilon: 1.0
      sigma: [0.2, 1.0, 0.8, 1.0, 1.0, 1.0]   # as the thesis used it (see correction)
      sigma_printed: [2.0, 1.0, 0.8, 1.0, 1.0, 1.0]
      correction: "the table prints sigma_1 = 2.0, but its K0 and K1 column 1 is 0.1 x that of Tables D-1/D-2 (sigma_1 = 2.0): sigma_1 = 0.2 was used"
      ramp_time_s: 0.2
      shape: pulse
      pulse_length_s: 1.0
      command: {u: 0.0, A_np: 0.5, q: 0.0, A_yp: 0.0, p: 0.0, r: 0.0}
      K0_printed:
        - [0.0, -0.8913e-03, -0.6664e-01, -0.5402e-02, 0.5400e-04, 0.5158e-02]
        - [-0.3473e-15, 0.2467e-01, -0.4422e-01, 0.3198e-02, -0.3198e-04, -0.3054e-02]
        - [0.0, 0.0, 0.0, 0.1806e-01, -0.9219e-02, -0.3528e-01]
        - [0.0, 0.0, 0.0, 0.8364e-01, 0.2127e-02, -0.1756e+00]
        - [0.0, 0.0, 0.0, 0.1166e+00, -0.1166e-02, -0.1114e+00]
        - [0.1895e+00, 0.1035e+00, 0.2245e+00, 0.4517e-01, -0.4516e-03, -0.4313e-01]
      K1_printed:
        - [0.0, -0.3120e-02, -0.2332e+00, -0.1891e-01, 0.1890e-03, 0.1805e-01]
        - [-0.1215e-14, 0.8635e-01, -0.1548e+00, 0.1119e-01, -0.1119e-03, -0.1069e-01]
        - [0.0, 0.0, 0.0, 0.6322e-01, -0.3226e-01, -0.1235e+00]
        - [0.0, 0.0, 0.0, 0.2927e+00, 0.7445e-02, -0.6148e+00]
        - [0.0, 0.0, 0.0, 0.4082e+00, -0.4081e-02, -0.3898e+00]
        - [0.6632e+00, 0.3621e+00, 0.7857e+00, 0.1581e+00, -0.1580e-02, -0.1509e+00]
      claims:
        - {kind: other, text: "Once again the design parameters \\bar{a} , $\\underline{\\Sigma}$, and ϵ are the same for the healthy and failed models"}
        - {kind: limited_by, surface: flaperon, text: "The maximum longitudinal translation command of 0.5g for one second, which yields a normal velocity of approximately 22.5 feet/second, is limited by the flaperon deflection"}
        - {kind: velocity, value_fps: 22.5, text: "The maximum longitudinal translation command of 0.5g for one second, which yields a normal velocity of approximately 22.5 feet/second"}   # NOTE: 0.5 g x 1 s x 32.2 = 16.1 ft/s, not 22.5
    failed:
      table: "D-6"
      figures: "D-15..D-21"
      sampling_time_s: 0.02
      alpha_bar: 3.5
      epsilon: 1.0
      sigma: [0.2, 1.0, 0.8, 1.0, 1.0, 1.0]   # as the thesis used it (see correction)
      sigma_printed: [2.0, 1.0, 0.8, 1.0, 1.0, 1.0]
      correction: "the table prints sigma_1 = 2.0, but its K0 and K1 column 1 is 0.1 x that of Tables D-1/D-2 (sigma_1 = 2.0): sigma_1 = 0.2 was used"
      ramp_time_s: 0.2
      shape: pulse
      pulse_length_s: 1.0
      command: {u: 0.0, A_np: 0.5, q: 0.0, A_yp: 0.0, p: 0.0, r: 0.0}
      K0_printed:
        - [0.4482e-15, -0.1782e-02, -0.1332e+00, -0.1081e-01, 0.1129e-03, 0.1033e-01]
        - [-0.2244e-15, 0.2447e-01, -0.5967e-01, 0.2420e-01, -0.1137e-01, -0.4531e-01]
        - [-0.3025e-15, 0.2488e-01, -0.2879e-01, -0.1779e-01, 0.1131e-01, 0.3920e-01]
        - [-0.7669e-17, -0.1463e-03, -0.1094e-01, 0.8571e-01, 0.6232e-03, -0.1806e+00]
        - [-0.4928e-16, -0.5127e-05, -0.3833e-03, 0.1167e+00, -0.1218e-02, -0.1115e+00]
        - [0.1895e+00, 0.1035e+00, 0.2243e+00, 0.4520e-01, -0.4718e-03, -0.4319e-01]
      K1_printed:
        - [0.1569e-14, -0.6238e-02, -0.4663e+00, -0.3784e-01, 0.3950e-03, 0.3616e-01]
        - [-0.7854e-15, 0.8563e-01, -0.2088e+00, 0.8468e-01, -0.3981e-01, -0.1586e+00]
        - [-0.1059e-14, 0.8708e-01, -0.1008e+00, -0.6228e-01, 0.3958e-01, 0.1372e+00]
        - [-0.2684e-16, -0.5120e-03, -0.3828e-01, 0.3000e+00, 0.2181e-02, -0.6321e+00]
        - [-0.1725e-15, -0.1794e-04, -0.1342e-02, 0.4085e+00, -0.4264e-02, -0.3904e+00]
        - [0.6632e+00, 0.3621e+00, 0.7851e+00, 0.1582e+00, -0.1651e-02, -0.1512e+00]
      claims:
        - {kind: other, text: "Once again the design parameters \\bar{a} , $\\underline{\\Sigma}$, and ϵ are the same for the healthy and failed models"}
        - {kind: limited_by, surface: flaperon, text: "The maximum longitudinal translation command of 0.5g for one second, which yields a normal velocity of approximately 22.5 feet/second, is limited by the flaperon deflection"}
        - {kind: velocity, value_fps: 22.5, text: "The maximum longitudinal translation command of 0.5g for one second, which yields a normal velocity of approximately 22.5 feet/second"}   # NOTE: 0.5 g x 1 s x 32.2 = 16.1 ft/s, not 22.5
        - {kind: left_tail_twice, text: "the failure model requires that the left elevator must deflect approximately twice the angle of the healthy elevator deflection"}
        - {kind: other, text: "for the failure model, the flaperons deflect asymmetrically to counter the roll induced by the failed right horizontal tail, and the rudder and canard deflect to compensate for adverse yaw"}
  roll:
    healthy:
      table: "D-7"
      figures: "D-22..D-28"
      sampling_time_s: 0.02
      alpha_bar: 2.0
      epsilon: 1.0
      sigma: [2.0, 1.0, 0.8, 0.25, 0.18, 0.3]   # NOTE: sigma_2, sigma_3 = 1.0, 0.8 are the longitudinal-translation values, not the g-command values (0.04, 1.0) that Chapter V says lateral maneuvers use; K0 matches the printed values
      ramp_time_s: 0.3
      shape: pulse
      pulse_length_s: 3.0
      command: {u: 0.0, A_np: 0.0, q: 0.0, A_yp: 0.0, p: 3.491, r: 0.0}   # 6th element printed as "r - \alpha_T" (= r - p*alpha_T, Eq. 4-11)
      K0_printed:
        - [0.0, -0.8913e-03, -0.6664e-01, -0.1350e-02, 0.9721e-05, 0.1547e-02]
        - [-0.3473e-14, 0.2467e-01, -0.4422e-01, 0.7996e-03, -0.5756e-05, -0.9161e-03]
        - [0.0, 0.0, 0.0, 0.4516e-02, -0.1659e-02, -0.1058e-01]
        - [0.0, 0.0, 0.0, 0.2091e-01, 0.3829e-03, -0.5269e-01]
        - [0.0, 0.0, 0.0, 0.2916e-01, -0.2099e-03, -0.3341e-01]
        - [0.1895e+01, 0.1035e+00, 0.2245e+00, 0.1129e-01, -0.8128e-04, -0.1294e-01]
      K1_printed:
        - [0.0, -0.1783e-02, -0.1333e+00, -0.2701e-02, 0.1944e-04, 0.3095e-02]
        - [-0.6946e-14, 0.4935e-01, -0.8844e-01, 0.1599e-02, -0.1151e-04, -0.1832e-02]
        - [0.0, 0.0, 0.0, 0.9031e-02, -0.3319e-02, -0.2117e-01]
        - [0.0, 0.0, 0.0, 0.4182e-01, 0.7658e-03, -0.1054e+00]
        - [0.0, 0.0, 0.0, 0.5831e-01, -0.4198e-03, -0.6681e-01]
        - [0.3790e+01, 0.2069e+00, 0.4489e+00, 0.2258e-01, -0.1626e-03, -0.2588e-01]
      claims:
        - {kind: other, text: "The parameters are the same for the healthy and failed models"}
        - {kind: other, text: "For this maneuver the longitudinal responses are very small for both the healthy and failure models"}
        - {kind: limited_by, surface: sideslip, text: "The roll rate commanded is limited to 200 degrees per second for three seconds in order to avoid generating too large a sideslip angle"}
        - {kind: other, text: "The aileron deflection for the healthy aircraft is less than the flaperon deflections for the failure case"}
    failed:
      table: "D-8"
      figures: "D-22..D-28"
      sampling_time_s: 0.02
      alpha_bar: 2.0
      epsilon: 1.0
      sigma: [2.0, 1.0, 0.8, 0.25, 0.18, 0.3]   # NOTE: sigma_2, sigma_3 = 1.0, 0.8 are the longitudinal-translation values, not the g-command values (0.04, 1.0) that Chapter V says lateral maneuvers use; K0 matches the printed values
      ramp_time_s: 0.3
      shape: pulse
      pulse_length_s: 3.0
      command: {u: 0.0, A_np: 0.0, q: 0.0, A_yp: 0.0, p: 3.491, r: 0.0}   # 6th element printed as "r - \alpha_T" (= r - p*alpha_T, Eq. 4-11)
      K0_printed:
        - [0.4482e-14, -0.1782e-02, -0.1332e+00, -0.2703e-02, 0.2031e-04, 0.3099e-02]
        - [-0.2244e-14, 0.2447e-01, -0.5967e-01, 0.6049e-02, -0.2047e-02, -0.1359e-01]
        - [-0.3025e-14, 0.2488e-01, -0.2879e-01, -0.4449e-02, 0.2035e-02, 0.1176e-01]
        - [-0.7669e-16, -0.1463e-03, -0.1094e-01, 0.2143e-01, 0.1122e-03, -0.5418e-01]
        - [-0.4928e-15, -0.5127e-05, -0.3833e-03, 0.2918e-01, -0.2193e-03, -0.3346e-01]
        - [0.1895e+01, 0.1035e+00, 0.2243e+00, 0.1130e-01, -0.8493e-04, -0.1296e-01]
      K1_printed:
        - [0.8965e-14, -0.3564e-02, -0.2665e+00, -0.5405e-02, 0.4063e-04, 0.6199e-02]
        - [-0.4488e-14, 0.4893e-01, -0.1193e+00, 0.1210e-01, -0.4095e-02, -0.2719e-01]
        - [-0.6051e-14, 0.4976e-01, -0.5759e-01, -0.8897e-02, 0.4071e-02, 0.2352e-01]
        - [-0.1534e-15, -0.2926e-03, -0.2188e-01, 0.4286e-01, 0.2244e-03, -0.1084e+00]
        - [-0.9855e-15, -0.1025e-04, -0.7666e-03, 0.5835e-01, -0.4386e-03, -0.6692e-01]
        - [0.3790e+01, 0.2069e+00, 0.4487e+00, 0.2260e-01, -0.1699e-03, -0.2592e-01]
      claims:
        - {kind: other, text: "The parameters are the same for the healthy and failed models"}
        - {kind: other, text: "For this maneuver the longitudinal responses are very small for both the healthy and failure models"}
        - {kind: limited_by, surface: sideslip, text: "The roll rate commanded is limited to 200 degrees per second for three seconds in order to avoid generating too large a sideslip angle"}
        - {kind: other, text: "The aileron deflection for the healthy aircraft is less than the flaperon deflections for the failure case"}
        - {kind: other, text: "When the right horizontal tail fails the flaperons must deflect more to achieve the commanded roll rate"}
        - {kind: other, text: "The rudder and canard deflections are unaffected by the failure of the right horizontal tail"}
  sideforce:
    healthy:
      table: "D-9"
      figures: "D-29..D-35"
      sampling_time_s: 0.02
      alpha_bar: 1.2
      epsilon: 1.0
      sigma: [2.0, 0.04, 1.0, 1.0, 1.0, 1.0]
      ramp_time_s: 0.5
      shape: step
      pulse_length_s: null
      command: {u: 0.0, A_np: 0.0, q: 0.0, A_yp: 0.2, p: 0.0, r: 0.01079}
      K0_printed:
        - [0.0, -0.3565e-04, -0.8330e-01, -0.5402e-02, 0.5400e-04, 0.5158e-02]
        - [-0.3473e-14, 0.9869e-03, -0.5527e-01, 0.3198e-02, -0.3198e-04, -0.3054e-02]
        - [0.0, 0.0, 0.0, 0.1806e-01, -0.9219e-02, -0.3528e-01]
        - [0.0, 0.0, 0.0, 0.8364e-01, 0.2127e-02, -0.1756e+00]
        - [0.0, 0.0, 0.0, 0.1166e+00, -0.1166e-02, -0.1114e+00]
        - [0.1895e+01, 0.4139e-02, 0.2806e+00, 0.4517e-01, -0.4516e-03, -0.4313e-01]
      K1_printed:
        - [0.0, -0.4278e-04, -0.9996e-01, -0.6482e-02, 0.6480e-04, 0.6189e-02]
        - [-0.4167e-14, 0.1184e-02, -0.6633e-01, 0.3838e-02, -0.3837e-04, -0.3665e-02]
        - [0.0, 0.0, 0.0, 0.2168e-01, -0.1106e-01, -0.4233e-01]
        - [0.0, 0.0, 0.0, 0.1004e+00, 0.2553e-02, -0.2108e+00]
        - [0.0, 0.0, 0.0, 0.1400e+00, -0.1399e-02, -0.1336e+00]
        - [0.2274e+01, 0.4966e-02, 0.3367e+00, 0.5420e-01, -0.5419e-03, -0.5175e-01]
      claims:
        - {kind: other, text: "The same parameters are used for both cases"}
        - {kind: other, text: "Figures D-29 through D-35 present the simulation responses for a 0.2g sideforce command"}
        - {kind: limited_by, surface: canard, text: "The maximum value commanded is limited by the canard deflection"}
    failed:
      table: "D-10"
      figures: "D-29..D-35"
      sampling_time_s: 0.02
      alpha_bar: 1.2
      epsilon: 1.0
      sigma: [2.0, 0.04, 1.0, 1.0, 1.0, 1.0]
      ramp_time_s: 0.5
      shape: step
      pulse_length_s: null
      command: {u: 0.0, A_np: 0.0, q: 0.0, A_yp: 0.2, p: 0.0, r: 0.01079}
      K0_printed:
        - [0.4482e-14, -0.7129e-04, -0.1665e+00, -0.1081e-01, 0.1129e-03, 0.1033e-01]
        - [-0.2244e-14, 0.9786e-03, -0.7458e-01, 0.2420e-01, -0.1137e-01, -0.4531e-01]
        - [-0.3025e-14, 0.9952e-03, -0.3599e-01, -0.1779e-01, 0.1131e-01, 0.3920e-01]
        - [-0.7669e-16, -0.5852e-05, -0.1367e-01, 0.8571e-01, 0.6232e-03, -0.1806e+00]
        - [-0.4928e-15, -0.2051e-06, -0.4791e-03, 0.1167e+00, -0.1218e-02, -0.1115e+00]
        - [0.1895e+01, 0.4138e-02, 0.2804e+00, 0.4520e-01, -0.4718e-03, -0.4319e-01]
      K1_printed:
        - [0.5379e-14, -0.8554e-04, -0.1999e+00, -0.1297e-01, 0.1354e-03, 0.1240e-01]
        - [-0.2693e-14, 0.1174e-02, -0.8950e-01, 0.2903e-01, -0.1365e-01, -0.5437e-01]
        - [-0.3630e-14, 0.1194e-02, -0.4319e-01, -0.2135e-01, 0.1357e-01, 0.4703e-01]
        - [-0.9202e-16, -0.7022e-05, -0.1641e-01, 0.1029e+00, 0.7479e-03, -0.2167e+00]
        - [-0.5913e-15, -0.2461e-06, -0.5749e-03, 0.1400e+00, -0.1462e-02, -0.1338e+00]
        - [0.2274e+01, 0.4966e-02, 0.3365e+00, 0.5424e-01, -0.5662e-03, -0.5183e-01]
      claims:
        - {kind: other, text: "The same parameters are used for both cases"}
        - {kind: other, text: "Figures D-29 through D-35 present the simulation responses for a 0.2g sideforce command"}
        - {kind: limited_by, surface: canard, text: "The maximum value commanded is limited by the canard deflection"}
        - {kind: left_tail_twice, text: "When the right horizontal tail fails the left horizontal tail deflects approximately twice the deflection of the healthy elevators"}
        - {kind: other, text: "The flap-erons deflect slightly asymmetrically to compensate for the roll created by the failed right horizontal tail"}
        - {kind: other, text: "The rudder and canard deflections change only slightly for the failure case"}
  yaw_pointing:
    healthy:
      table: "D-11"
      figures: "D-36..D-42"
      sampling_time_s: 0.02
      alpha_bar: 4.0
      epsilon: 1.0
      sigma: [2.0, 0.04, 1.0, 0.7, 2.5, 1.5]   # Sigma symbol printed as \underline{\xi} (OCR); values as printed
      ramp_time_s: 0.2
      shape: pulse
      pulse_length_s: 1.0
      command: {u: 0.0, A_np: 0.0, q: 0.0, A_yp: 0.0, p: 0.0, r: -0.06981}
      K0_printed:
        - [0.0, -0.3565e-04, -0.8330e-01, -0.3781e-02, 0.1350e-03, 0.7736e-02]
        - [-0.3473e-14, 0.9869e-03, -0.5527e-01, 0.2239e-02, -0.7994e-04, -0.4581e-02]
        - [0.0, 0.0, 0.0, 0.1264e-01, -0.2305e-01, -0.5292e-01]
        - [0.0, 0.0, 0.0, 0.5855e-01, 0.5318e-02, -0.2635e+00]
        - [0.0, 0.0, 0.0, 0.8164e-01, -0.2915e-02, -0.1670e+00]
        - [0.1895e+01, 0.4139e-02, 0.2806e+00, 0.3162e-01, -0.1129e-02, -0.6469e-01]
      K1_printed:
        - [0.0, -0.1426e-03, -0.3332e+00, -0.1512e-01, 0.5400e-03, 0.3095e-01]
        - [-0.1389e-13, 0.3948e-02, -0.2211e+00, 0.8956e-02, -0.3198e-03, -0.1832e-01]
        - [0.0, 0.0, 0.0, 0.5058e-01, -0.9219e-01, -0.2117e+00]
        - [0.0, 0.0, 0.0, 0.2342e+00, 0.2127e-01, -0.1054e+01]
        - [0.0, 0.0, 0.0, 0.3266e+00, -0.1166e-01, -0.6681e+00]
        - [0.7579e+01, 0.1655e-01, 0.1122e+01, 0.1265e+00, -0.4516e-02, -0.2588e+00]
      claims:
        - {kind: other, text: "The parameters are the same for both cases"}
        - {kind: pointing_angle, value_deg: 4.0, text: "Figures D-36 through D-42 present the simulation responses for a four degree yaw pointing command"}
        - {kind: limited_by, surface: roll_angle, text: "The maximum angle commanded for this maneuver is limited by the ability to hold the roll angle to a small value"}
    failed:
      table: "D-12"
      figures: "D-36..D-42"
      sampling_time_s: 0.02
      alpha_bar: 4.0
      epsilon: 1.0
      sigma: [2.0, 0.04, 1.0, 0.7, 2.5, 1.5]
      ramp_time_s: 0.2
      shape: pulse
      pulse_length_s: 1.0
      command: {u: 0.0, A_np: 0.0, q: 0.0, A_yp: 0.0, p: 0.0, r: -0.06981}
      K0_printed:
        - [0.4482e-14, -0.7129e-04, -0.1665e+00, -0.7567e-02, 0.2821e-03, 0.1550e-01]
        - [-0.2244e-14, 0.9786e-03, -0.7458e-01, 0.1694e-01, -0.2844e-01, -0.6797e-01]
        - [-0.3025e-14, 0.9952e-03, -0.3599e-01, -0.1246e-01, 0.2827e-01, 0.5879e-01]
        - [-0.7669e-16, -0.5852e-05, -0.1367e-01, 0.6000e-01, 0.1558e-02, -0.2709e+00]
        - [-0.4928e-15, -0.2051e-06, -0.4791e-03, 0.8169e-01, -0.3046e-02, -0.1673e+00]   # OCR: printed "-0.1673\text{E-}00"; exponent sign garbled, E-00 read as E+00 (same value, -0.1673)
        - [0.1895e+01, 0.4138e-02, 0.2804e+00, 0.3164e-01, -0.1180e-02, -0.6479e-01]
      K1_printed:
        - [0.1793e-13, -0.2851e-03, -0.6662e+00, -0.3027e-01, 0.1129e-02, 0.6199e-01]
        - [-0.8976e-14, 0.3915e-02, -0.2983e+00, 0.6775e-01, -0.1137e+00, -0.2719e+00]
        - [-0.1210e-13, 0.3981e-02, -0.1440e+00, -0.4983e-01, 0.1131e+00, 0.2342e+00]   # NOTE: K1[3][6] printed 0.2342E+00, but alpha_bar*K0[3][6] = 4 x 0.5879E-01 = 0.2352E+00; transcribed as printed
        - [-0.3067e-15, -0.2341e-04, -0.5469e-01, 0.2400e+00, 0.6232e-02, -0.1084e+01]
        - [-0.1971e-14, -0.8203e-06, -0.1916e-02, 0.3268e+00, -0.1218e-01, -0.6692e+00]
        - [0.7579e+01, 0.1655e-01, 0.1122e+01, 0.1265e+00, -0.4718e-02, -0.2592e+00]
      claims:
        - {kind: other, text: "The parameters are the same for both cases"}
        - {kind: pointing_angle, value_deg: 4.0, text: "Figures D-36 through D-42 present the simulation responses for a four degree yaw pointing command"}
        - {kind: limited_by, surface: roll_angle, text: "The maximum angle commanded for this maneuver is limited by the ability to hold the roll angle to a small value"}
        - {kind: other, text: "When the right horizontal tail fails the flaperons take over the roll control and deflect asymmetrically to counter the rolling moment of the left horizontal tail, which deflects for pitch control"}
        - {kind: other, text: "The rudder and canard responses are not affected much by the failure for this maneuver"}
  lateral_translation:
    healthy:
      table: "D-13"
      figures: "D-43..D-49"
      sampling_time_s: 0.02
      alpha_bar: 2.0
      epsilon: 1.0
      sigma: [2.0, 0.04, 1.0, 3.0, 0.7, 0.7]
      ramp_time_s: 0.5
      shape: pulse
      pulse_length_s: 1.0
      command: {u: 0.0, A_np: 0.0, q: 0.0, A_yp: 0.17, p: 0.0, r: 0.0}
      K0_printed:
        - [0.0, -0.3565e-04, -0.8330e-01, -0.1621e-01, 0.3780e-04, 0.3610e-02]
        - [-0.3473e-14, 0.9869e-03, -0.5527e-01, 0.9595e-02, -0.2238e-04, -0.2138e-02]
        - [0.0, 0.0, 0.0, 0.5419e-01, -0.6453e-02, -0.2469e-01]
        - [0.0, 0.0, 0.0, 0.2509e+00, 0.1489e-02, -0.1230e+00]
        - [0.0, 0.0, 0.0, 0.3499e+00, -0.8162e-03, -0.7795e-01]
        - [0.1895e+01, 0.4139e-02, 0.2806e+00, 0.1355e+00, -0.3161e-03, -0.3019e-01]
      K1_printed:
        - [0.0, -0.7130e-04, -0.1666e+00, -0.3241e-01, 0.7561e-04, 0.7221e-02]
        - [-0.6946e-14, 0.1974e-02, -0.1105e+00, 0.1919e-01, -0.4477e-04, -0.4275e-02]
        - [0.0, 0.0, 0.0, 0.1084e+00, -0.1291e-01, -0.4939e-01]
        - [0.0, 0.0, 0.0, 0.5018e+00, 0.2978e-02, -0.2459e+00]
        - [0.0, 0.0, 0.0, 0.6998e+00, -0.1632e-02, -0.1559e+00]
        - [0.3790e+01, 0.8277e-02, 0.5612e+00, 0.2710e+00, -0.6322e-03, -0.6038e-01]
      claims:
        - {kind: other, text: "As indicated in the tables the same design parameters are used for both the healthy and failed aircraft models"}
        - {kind: velocity, value_fps: 8.2, text: "a 0.17g lateral acceleration command, which corresponds to a steady-state lateral velocity value of 8.2 feet/second"}   # NOTE: 0.17 g x 1 s x 32.2 = 5.47 ft/s, not 8.2
        - {kind: limited_by, surface: canard, text: "The maximum lateral acceleration commanded for this maneuver is limited by the canard deflection"}
    failed:
      table: "D-14"
      figures: "D-43..D-49"
      sampling_time_s: 0.02
      alpha_bar: 2.0
      epsilon: 1.0
      sigma: [2.0, 0.04, 1.0, 3.0, 0.7, 0.7]
      ramp_time_s: 0.5
      shape: pulse
      pulse_length_s: 1.0
      command: {u: 0.0, A_np: 0.0, q: 0.0, A_yp: 0.17, p: 0.0, r: 0.0}
      K0_printed:
        - [0.4482e-14, -0.7129e-04, -0.1665e+00, -0.3243e-01, 0.7900e-04, 0.7232e-02]
        - [-0.2244e-14, 0.9786e-03, -0.7458e-01, 0.7259e-01, -0.7962e-02, -0.3172e-01]
        - [-0.3025e-14, 0.9952e-03, -0.3599e-01, -0.5338e-01, 0.7915e-02, 0.2744e-01]
        - [-0.7669e-16, -0.5852e-05, -0.1367e-01, 0.2571e+00, 0.4363e-03, -0.1264e+00]
        - [-0.4928e-15, -0.2051e-06, -0.4791e-03, 0.3501e+00, -0.8528e-03, -0.7807e-01]
        - [0.1895e+01, 0.4138e-02, 0.2804e+00, 0.1356e+00, -0.3303e-03, -0.3023e-01]
      K1_printed:
        - [0.8965e-14, -0.1426e-03, -0.3331e+00, -0.6486e-01, 0.1580e-03, 0.1446e-01]
        - [-0.4488e-14, 0.1957e-02, -0.1492e+00, 0.1452e+00, -0.1592e-01, -0.6344e-01]
        - [-0.6051e-14, 0.1990e-02, -0.7199e-01, -0.1068e+00, 0.1583e-01, 0.5487e-01]
        - [-0.1534e-15, -0.1170e-04, -0.2734e-01, 0.5143e+00, 0.8725e-03, -0.2528e+00]
        - [-0.9855e-15, -0.4101e-06, -0.9582e-03, 0.7002e+00, -0.1706e-02, -0.1561e+00]
        - [0.3790e+01, 0.8277e-02, 0.5608e+00, 0.2712e+00, -0.6605e-03, -0.6047e-01]
      claims:
        - {kind: other, text: "As indicated in the tables the same design parameters are used for both the healthy and failed aircraft models"}
        - {kind: velocity, value_fps: 8.2, text: "a 0.17g lateral acceleration command, which corresponds to a steady-state lateral velocity value of 8.2 feet/second"}   # NOTE: 0.17 g x 1 s x 32.2 = 5.47 ft/s, not 8.2
        - {kind: limited_by, surface: canard, text: "The maximum lateral acceleration commanded for this maneuver is limited by the canard deflection"}
        - {kind: left_tail_twice, text: "When the right horizontal tail fails the left horizontal tail deflects to approximately twice the elevator deflection of the healthy aircraft simulation"}
        - {kind: other, text: "the flaperons deflect asymmetrically to counter the rolling moment of the left horizontal tail"}
        - {kind: other, text: "The rudder and canard responses are not affected much by the failure for this maneuver"}

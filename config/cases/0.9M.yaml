# Design cases, 0.9 Mach at 20,000 ft: Eslinger (1984), Tables 5-1..5-14 (Chapter V).
flight_condition: "0.9M"
cases:
  g_command:
    healthy:
      table: "5-1"
      figures: "5-1..5-7"
      sampling_time_s: 0.02
      alpha_bar: 1.0
      epsilon: 1.0
      sigma: [2.0, 0.1, 2.35, 1.0, 2.3, 1.0]
      ramp_time_s: 0.4
      shape: step
      pulse_length_s: null
      command: {u: 0.0, A_np: 9.0, q: 0.3105, A_yp: 0.0, p: 0.0, r: 0.0}
      K0_printed:
        - [0.0, -0.2267e-03, -0.3534e-01, -0.1370e-02, 0.5821e-04, 0.1407e-02]
        - [0.0, 0.8425e-03, -0.5018e-01, 0.8348e-03, -0.3546e-04, -0.8572e-03]
        - [0.0, 0.0, 0.0, 0.6581e-02, -0.7018e-02, -0.1200e-01]
        - [0.0, 0.0, 0.0, 0.2548e-01, 0.1858e-02, -0.5830e-01]
        - [0.0, 0.0, 0.0, 0.2794e-01, -0.1187e-02, -0.2870e-01]
        - [0.1039e+01, -0.1555e-02, 0.1944e+00, 0.8464e-03, -0.3595e-04, -0.8691e-03]
      K1_printed: K0   # table prints "K1 = K0"
      claims:
        - {kind: other, text: "the same design parameters, $\\bar{\\alpha}$, Σ , and ϵ , are used for both aircraft models"}
        - {kind: limited_by, surface: flaperon, text: "The maximum normal acceleration commanded (9g) is limited by the flaperon deflection"}
        - {kind: other, text: "the healthy aircraft longitudinal responses change very little when the right horizontal tail fails"}
        - {kind: other, text: "the healthy aircraft lateral responses are zero and are very small with the failed model"}
    failed:
      table: "5-2"
      figures: "5-1..5-7"
      sampling_time_s: 0.02
      alpha_bar: 1.0
      epsilon: 1.0
      sigma: [2.0, 0.1, 2.35, 1.0, 2.3, 1.0]
      ramp_time_s: 0.4
      shape: step
      pulse_length_s: null
      command: {u: 0.0, A_np: 9.0, q: 0.3105, A_yp: 0.0, p: 0.0, r: 0.0}
      K0_printed:
        - [0.0, -0.4529e-03, -0.7062e-01, -0.2750e-02, 0.1285e-03, 0.2833e-02]
        - [0.0, 0.7775e-03, -0.6031e-01, 0.8910e-02, -0.9049e-02, -0.1590e-01]
        - [0.0, 0.9072e-03, -0.4008e-01, -0.7235e-02, 0.8970e-02, 0.1417e-01]
        - [0.0, -0.4018e-04, -0.6264e-02, 0.2640e-01, 0.6243e-03, -0.6018e-01]
        - [0.0, -0.4012e-05, -0.6256e-03, 0.2804e-01, -0.1310e-02, -0.2888e-01]
        - [0.1039e+01, -0.1554e-02, 0.1946e+00, 0.8576e-03, -0.4007e-04, -0.8835e-03]
      K1_printed: K0   # table prints "K1 = K0"
      claims:
        - {kind: other, text: "the same design parameters, $\\bar{\\alpha}$, Σ , and ϵ , are used for both aircraft models"}
        - {kind: limited_by, surface: flaperon, text: "The maximum normal acceleration commanded (9g) is limited by the flaperon deflection"}
        - {kind: other, text: "the healthy aircraft longitudinal responses change very little when the right horizontal tail fails"}
        - {kind: other, text: "the healthy aircraft lateral responses are zero and are very small with the failed model"}
        - {kind: left_tail_twice, text: "for the failure case, the left elevator deflects approximately twice the amount required when both tail halves are working"}
        - {kind: other, text: "Figure 5-5 indicates that the flaperon deflection is slightly asymmetric for the failure case"}
        - {kind: other, text: "Figure 5-7 shows that the rudder and canard compensate for the adverse yaw caused by a difference in drag between the left and right halves of the aircraft"}
  pitch_pointing:
    healthy:
      table: "5-3"
      figures: "5-8..5-14"
      sampling_time_s: 0.02
      alpha_bar: 2.0
      epsilon: 1.0
      sigma: [2.0, 3.0, 2.35, 1.0, 2.3, 1.0]
      ramp_time_s: 0.2
      shape: pulse
      pulse_length_s: 1.0
      command: {u: 0.0, A_np: 0.0, q: 0.03491, A_yp: 0.0, p: 0.0, r: 0.0}
      K0_printed:
        - [0.0, -0.6800e-02, -0.3534e-01, -0.1370e-02, 0.5821e-04, 0.1407e-02]
        - [0.0, 0.2527e-01, -0.5018e-01, 0.8348e-03, -0.3546e-04, -0.8572e-03]
        - [0.0, 0.0, 0.0, 0.6581e-02, -0.7018e-02, -0.1200e-01]
        - [0.0, 0.0, 0.0, 0.2548e-01, 0.1858e-02, -0.5830e-01]
        - [0.0, 0.0, 0.0, 0.2794e-01, -0.1187e-02, -0.2870e-01]
        - [0.1039e+01, -0.4666e-01, 0.1944e+00, 0.8464e-03, -0.3595e-04, -0.8691e-03]
      K1_printed:
        - [0.0, -0.1360e-01, -0.7068e-01, -0.2741e-02, 0.1164e-03, 0.2814e-02]
        - [0.0, 0.5055e-01, -0.1004e+00, 0.1670e-02, -0.7092e-04, -0.1714e-02]
        - [0.0, 0.0, 0.0, 0.1316e-01, -0.1404e-01, -0.2400e-01]
        - [0.0, 0.0, 0.0, 0.5095e-01, 0.3715e-02, -0.1166e+00]
        - [0.0, 0.0, 0.0, 0.5589e-01, -0.2374e-02, -0.5739e-01]
        - [0.2077e+01, -0.9331e-01, 0.3888e+00, 0.1693e-02, -0.7190e-04, -0.1738e-02]
      claims:
        - {kind: other, text: "As with the g-command maneuver the design parameters $\\bar{\\alpha}$, $\\underline{\\Sigma}$, and ϵ are the same for the healthy and failed models"}
    failed:
      table: "5-4"
      figures: "5-8..5-14"
      sampling_time_s: 0.02
      alpha_bar: 2.0
      epsilon: 1.0
      sigma: [2.0, 3.0, 2.35, 1.0, 2.3, 1.0]
      ramp_time_s: 0.2
      shape: pulse
      pulse_length_s: 1.0
      command: {u: 0.0, A_np: 0.0, q: 0.03491, A_yp: 0.0, p: 0.0, r: 0.0}
      K0_printed:
        - [0.0, -0.1359e-02, -0.7062e-01, -0.2750e-02, 0.1285e-03, 0.2833e-02]   # NOTE: K0[1][2] printed -0.1359E-02, but K1[1][2] = -0.2718E-01 = alpha_bar*K0 and 30x Table 5-2 (-0.4529E-03) both imply -0.1359E-01; transcribed as printed
        - [0.0, 0.2332e-01, -0.6031e-01, 0.8910e-02, -0.9049e-02, -0.1590e-01]
        - [0.0, 0.2722e-01, -0.4008e-01, -0.7235e-02, 0.8970e-02, 0.1417e-01]
        - [0.0, -0.1205e-02, -0.6264e-02, 0.2640e-01, 0.6243e-03, -0.6018e-01]
        - [0.0, -0.1204e-03, -0.6256e-03, 0.2804e-01, -0.1310e-02, -0.2888e-01]
        - [0.1039e+01, -0.4662e-01, 0.1946e+00, 0.8576e-03, -0.4007e-04, -0.8835e-03]
      K1_printed:
        - [0.0, -0.2718e-01, -0.1412e+00, -0.5499e-02, 0.2569e-03, 0.5665e-02]
        - [0.0, 0.4665e-01, -0.1206e+00, 0.1782e-01, -0.1810e-01, -0.3179e-01]
        - [0.0, 0.5443e-01, -0.8017e-01, -0.1447e-01, 0.1794e-01, 0.2834e-01]
        - [0.0, -0.2411e-02, -0.1253e-01, 0.5280e-01, 0.1249e-02, -0.1204e+00]
        - [0.0, -0.2407e-03, -0.1251e-02, 0.5607e-01, -0.2620e-02, -0.5777e-01]
        - [0.2077e+01, -0.9324e-01, 0.3892e+00, 0.1715e-02, -0.8013e-04, -0.1767e-02]
      claims:
        - {kind: other, text: "As with the g-command maneuver the design parameters $\\bar{\\alpha}$, $\\underline{\\Sigma}$, and ϵ are the same for the healthy and failed models"}
        - {kind: left_tail_twice, text: "The failure model requires that the left elevator must deflect approximately twice the angle of the healthy elevator deflection"}
        - {kind: other, text: "for the failure model, the flaperons deflect asymmetrically to counter the roll induced by the failed right horizontal tail, and the rudder and canard deflect to compensate for adverse yaw"}
  longitudinal_translation:
    healthy:
      table: "5-5"
      figures: "5-15..5-21"
      sampling_time_s: 0.02
      alpha_bar: 1.0
      epsilon: 1.0
      sigma: [2.0, 2.0, 2.35, 1.0, 2.3, 1.0]
      ramp_time_s: 0.2
      shape: pulse
      pulse_length_s: 1.0
      command: {u: 0.0, A_np: 0.9, q: 0.0, A_yp: 0.0, p: 0.0, r: 0.0}
      K0_printed:
        - [0.0, -0.4533e-02, -0.3534e-01, -0.1370e-02, 0.5821e-04, 0.1407e-02]
        - [0.0, 0.1685e-01, -0.5018e-01, 0.8348e-03, -0.3546e-04, -0.8572e-03]
        - [0.0, 0.0, 0.0, 0.6581e-02, -0.7018e-02, -0.1200e-01]
        - [0.0, 0.0, 0.0, 0.2548e-01, 0.1858e-02, -0.5830e-01]
        - [0.0, 0.0, 0.0, 0.2794e-01, -0.1187e-02, -0.2870e-01]
        - [0.1039e+01, -0.3110e-01, 0.1944e+00, 0.8464e-03, -0.3595e-04, -0.8691e-03]
      K1_printed: K0   # table prints "K1 = K0"
      claims:
        - {kind: other, text: "Once again the design parameters $\\bar{\\alpha}$, $\\underline{\\Sigma}$, and ϵ are the same for the healthy and failed models"}
        - {kind: limited_by, surface: flaperon, text: "The maximum longitudinal translation command of 0.9g for one second, which yields a normal velocity of approximately 29 feet/second, is limited by the flaperon deflection"}
        - {kind: velocity, value_fps: 29.0, text: "The maximum longitudinal translation command of 0.9g for one second, which yields a normal velocity of approximately 29 feet/second"}   # check: 0.9 g x 1 s x 32.2 = 28.98 ft/s
    failed:
      table: "5-6"
      figures: "5-15..5-21"
      sampling_time_s: 0.02
      alpha_bar: 1.0
      epsilon: 1.0
      sigma: [2.0, 2.0, 2.35, 1.0, 2.3, 1.0]
      ramp_time_s: 0.2
      shape: pulse
      pulse_length_s: 1.0
      command: {u: 0.0, A_np: 0.9, q: 0.0, A_yp: 0.0, p: 0.0, r: 0.0}
      K0_printed:
        - [0.0, -0.9059e-02, -0.7062e-01, -0.2750e-02, 0.1285e-03, 0.2833e-02]
        - [0.0, 0.1555e-01, -0.6031e-01, 0.8910e-02, -0.9049e-02, -0.1590e-01]
        - [0.0, 0.1814e-01, -0.4008e-01, -0.7235e-02, 0.8970e-02, 0.1417e-01]
        - [0.0, -0.8036e-03, -0.6264e-02, 0.2640e-01, 0.6243e-03, -0.6018e-01]
        - [0.0, -0.8025e-04, -0.6256e-03, 0.2804e-01, -0.1310e-02, -0.2888e-01]
        - [0.1039e+01, -0.3108e-01, 0.1946e+00, 0.8576e-03, -0.4007e-04, -0.8835e-03]
      K1_printed: K0   # table prints "K1 = K0"
      claims:
        - {kind: other, text: "Once again the design parameters $\\bar{\\alpha}$, $\\underline{\\Sigma}$, and ϵ are the same for the healthy and failed models"}
        - {kind: limited_by, surface: flaperon, text: "The maximum longitudinal translation command of 0.9g for one second, which yields a normal velocity of approximately 29 feet/second, is limited by the flaperon deflection"}
        - {kind: velocity, value_fps: 29.0, text: "The maximum longitudinal translation command of 0.9g for one second, which yields a normal velocity of approximately 29 feet/second"}   # check: 0.9 g x 1 s x 32.2 = 28.98 ft/s
        - {kind: left_tail_twice, text: "the failure model requires that the left elevator must deflect approximately twice the angle of the healthy elevator deflection"}
        - {kind: other, text: "for the failure model, the flaperons deflect asymmetrically to counter the roll induced by the failed right horizontal tail, and the rudder and canard deflect to compensate for adverse yaw"}
  roll:
    healthy:
      table: "5-7"
      figures: "5-22..5-28"
      sampling_time_s: 0.02
      alpha_bar: 1.0
      epsilon: 1.0
      sigma: [2.0, 0.1, 2.35, 1.0, 1.0, 1.0]   # as the thesis used it (see correction)
      sigma_printed: [2.0, 1.0, 2.35, 1.0, 1.0, 1.0]
      correction: "the table prints sigma_2 = 1.0, but its K0 column 2 equals that of Tables 5-1/5-2 (sigma_2 = 0.1): the g-command value, which Ch. V says lateral maneuvers use"
      ramp_time_s: 0.4
      shape: pulse
      pulse_length_s: 3.0
      command: {u: 0.0, A_np: 0.0, q: 0.0, A_yp: 0.0, p: 5.376, r: 0.0}   # 6th element printed as "r-\alpha_T" (= r - p*alpha_T, Eq. 4-11)
      K0_printed:
        - [0.0, -0.2267e-03, -0.3534e-01, -0.1370e-02, 0.2531e-04, 0.1407e-02]
        - [0.0, 0.8425e-03, -0.5018e-01, 0.8348e-03, -0.1542e-04, -0.8572e-03]
        - [0.0, 0.0, 0.0, 0.6581e-02, -0.3051e-02, -0.1200e-01]
        - [0.0, 0.0, 0.0, 0.2548e-01, 0.8077e-03, -0.5830e-01]
        - [0.0, 0.0, 0.0, 0.2794e-01, -0.5161e-03, -0.2870e-01]
        - [0.1039e+01, -0.1555e-02, 0.1944e+00, 0.8464e-03, -0.1563e-04, -0.8691e-03]
      K1_printed: K0   # table prints "K1 = K0"
      claims:
        - {kind: other, text: "The parameters are the same for the healthy and failed models"}
        - {kind: other, text: "For this maneuver the longitudinal responses are very small for both the healthy and failure models"}
        - {kind: limited_by, surface: sideslip, text: "The roll rate commanded is limited to 308 degrees per second for three seconds in order to avoid generating too large a sideslip angle"}
        - {kind: roll_angle, value_deg: 1000.0, text: "The large roll rate command creates a steady-state roll angle of approximately 1000 degrees which corresponds to rolling the aircraft 2.8 times"}   # NOTE: p = 5.376 rad/s (308 deg/s) for 3 s integrates to ~924 deg (2.57 rolls), not ~1000 deg / 2.8 rolls
        - {kind: other, text: "The aileron deflection for the healthy aircraft (Figure 5-27) is less than the flaperon deflections for the failure case (Figure 5-26)"}
    failed:
      table: "5-8"
      figures: "5-22..5-28"
      sampling_time_s: 0.02
      alpha_bar: 1.0
      epsilon: 1.0
      sigma: [2.0, 0.1, 2.35, 1.0, 1.0, 1.0]   # as the thesis used it (see correction)
      sigma_printed: [2.0, 1.0, 2.35, 1.0, 1.0, 1.0]
      correction: "the table prints sigma_2 = 1.0, but its K0 column 2 equals that of Tables 5-1/5-2 (sigma_2 = 0.1): the g-command value, which Ch. V says lateral maneuvers use"
      ramp_time_s: 0.4
      shape: pulse
      pulse_length_s: 3.0
      command: {u: 0.0, A_np: 0.0, q: 0.0, A_yp: 0.0, p: 5.376, r: 0.0}   # 6th element printed as "r-\alpha_T" (= r - p*alpha_T, Eq. 4-11)
      K0_printed:
        - [0.0, -0.4529e-03, -0.7062e-01, -0.2750e-02, 0.5585e-04, 0.2833e-02]
        - [0.0, 0.7775e-03, -0.6031e-01, 0.8910e-02, -0.3934e-02, -0.1590e-01]
        - [0.0, 0.9072e-03, -0.4008e-01, -0.7235e-02, 0.3900e-02, 0.1417e-01]
        - [0.0, -0.4018e-04, -0.6264e-02, 0.2640e-01, 0.2715e-03, -0.6018e-01]
        - [0.0, -0.4012e-05, -0.6256e-03, 0.2804e-01, -0.5695e-03, -0.2888e-01]
        - [0.1039e+01, -0.1554e-02, 0.1946e+00, 0.8576e-03, -0.1742e-04, -0.8835e-03]
      K1_printed: K0   # table prints "K1 = K0"
      claims:
        - {kind: other, text: "The parameters are the same for the healthy and failed models"}
        - {kind: other, text: "For this maneuver the longitudinal responses are very small for both the healthy and failure models"}
        - {kind: limited_by, surface: sideslip, text: "The roll rate commanded is limited to 308 degrees per second for three seconds in order to avoid generating too large a sideslip angle"}
        - {kind: roll_angle, value_deg: 1000.0, text: "The large roll rate command creates a steady-state roll angle of approximately 1000 degrees which corresponds to rolling the aircraft 2.8 times"}   # NOTE: p = 5.376 rad/s (308 deg/s) for 3 s integrates to ~924 deg (2.57 rolls), not ~1000 deg / 2.8 rolls
        - {kind: other, text: "The aileron deflection for the healthy aircraft (Figure 5-27) is less than the flaperon deflections for the failure case (Figure 5-26)"}
        - {kind: other, text: "When the right horizontal tail fails the flaperons must deflect more to achieve the commanded roll rate"}
        - {kind: other, text: "The rudder and canard deflections are unaffected by the failure of the right horizontal tail"}
  sideforce:
    healthy:
      table: "5-9"
      figures: "5-29..5-35"
      sampling_time_s: 0.02
      alpha_bar: 1.0
      epsilon: 1.0
      sigma: [2.0, 0.1, 2.35, 1.0, 2.3, 1.0]   # as the thesis used it (see correction)
      sigma_printed: [2.0, 1.0, 2.35, 1.0, 2.3, 1.0]
      correction: "the table prints sigma_2 = 1.0, but its K0 column 2 equals that of Tables 5-1/5-2 (sigma_2 = 0.1): the g-command value, which Ch. V says lateral maneuvers use"
      ramp_time_s: 0.5
      shape: step
      pulse_length_s: null
      command: {u: 0.0, A_np: 0.0, q: 0.0, A_yp: 0.8, p: 0.0, r: 0.02760}
      K0_printed:
        - [0.0, -0.2267e-03, -0.3534e-01, -0.1370e-02, 0.5821e-04, 0.1407e-02]
        - [0.0, 0.8425e-03, -0.5018e-01, 0.8348e-03, -0.3546e-04, -0.8572e-03]
        - [0.0, 0.0, 0.0, 0.6581e-02, -0.7018e-02, -0.1200e-01]
        - [0.0, 0.0, 0.0, 0.2548e-01, 0.1858e-02, -0.5830e-01]
        - [0.0, 0.0, 0.0, 0.2794e-01, -0.1187e-02, -0.2870e-01]
        - [0.1039e+01, -0.1555e-02, 0.1944e+00, 0.8464e-03, -0.3595e-04, -0.8691e-03]
      K1_printed: K0   # table prints "K1 = K0"
      claims:
        - {kind: other, text: "The same parameters are used for both cases"}
        - {kind: other, text: "Figures 5-29 through 5-35 present the simulation responses for a 0.8g sideforce command"}
        - {kind: limited_by, surface: canard, text: "The maximum value commanded is limited by the canard deflection"}
    failed:
      table: "5-10"
      figures: "5-29..5-35"
      sampling_time_s: 0.02
      alpha_bar: 1.0
      epsilon: 1.0
      sigma: [2.0, 0.1, 2.35, 1.0, 2.3, 1.0]   # as the thesis used it (see correction)
      sigma_printed: [2.0, 1.0, 2.35, 1.0, 2.3, 1.0]
      correction: "the table prints sigma_2 = 1.0, but its K0 column 2 equals that of Tables 5-1/5-2 (sigma_2 = 0.1): the g-command value, which Ch. V says lateral maneuvers use"
      ramp_time_s: 0.5
      shape: step
      pulse_length_s: null
      command: {u: 0.0, A_np: 0.0, q: 0.0, A_yp: 0.8, p: 0.0, r: 0.02760}
      K0_printed:
        - [0.0, -0.4529e-03, -0.7062e-01, -0.2750e-02, 0.1285e-03, 0.2833e-02]
        - [0.0, 0.7775e-03, -0.6031e-01, 0.8910e-02, -0.9049e-02, -0.1590e-01]
        - [0.0, 0.9072e-03, -0.4008e-01, -0.7235e-02, 0.8970e-02, 0.1417e-01]
        - [0.0, -0.4018e-04, -0.6264e-02, 0.2640e-01, 0.6243e-03, -0.6018e-01]
        - [0.0, -0.4012e-05, -0.6256e-03, 0.2804e-01, -0.1310e-02, -0.2888e-01]
        - [0.1039e+01, -0.1554e-02, 0.1946e+00, 0.8576e-03, -0.4007e-04, -0.8835e-03]
      K1_printed: K0   # table prints "K1 = K0"
      claims:
        - {kind: other, text: "The same parameters are used for both cases"}
        - {kind: other, text: "Figures 5-29 through 5-35 present the simulation responses for a 0.8g sideforce command"}
        - {kind: limited_by, surface: canard, text: "The maximum value commanded is limited by the canard deflection"}
        - {kind: left_tail_twice, text: "When the right horizontal tail fails the left horizontal tail deflects approximately twice the deflection of the healthy elevators"}
        - {kind: other, text: "The flap-erons deflect slightly asymmetrically to compensate for the roll created by the failed right horizontal tail"}
        - {kind: other, text: "The rudder and canard deflections change only slightly for the failure case"}
  yaw_pointing:
    healthy:
      table: "5-11"
      figures: "5-36..5-42"
      sampling_time_s: 0.02
      alpha_bar: 6.0
      epsilon: 1.0
      sigma: [2.0, 0.1, 2.35, 3.0, 3.25, 3.0]   # as the thesis used it (see correction)
      sigma_printed: [2.0, 1.0, 2.35, 3.0, 3.25, 3.0]
      correction: "the table prints sigma_2 = 1.0, but its K0 column 2 equals that of Tables 5-1/5-2 (sigma_2 = 0.1): the g-command value, which Ch. V says lateral maneuvers use"
      ramp_time_s: 0.2
      shape: pulse
      pulse_length_s: 1.0
      command: {u: 0.0, A_np: 0.0, q: 0.0, A_yp: 0.0, p: 0.0, r: -0.05818}   # NOTE: -0.05818 rad/s x 1 s = 3.33 deg, but the text says a four degree yaw pointing command
      K0_printed:
        - [0.0, -0.2267e-03, -0.3534e-01, -0.4111e-02, 0.8225e-04, 0.4222e-02]
        - [0.0, 0.8425e-03, -0.5018e-01, 0.2504e-02, -0.5011e-04, -0.2572e-02]
        - [0.0, 0.0, 0.0, 0.1974e-01, -0.9916e-02, -0.3600e-01]
        - [0.0, 0.0, 0.0, 0.7643e-01, 0.2625e-02, -0.1749e+00]
        - [0.0, 0.0, 0.0, 0.8383e-01, -0.1677e-02, -0.8609e-01]
        - [0.1039e+01, -0.1555e-02, 0.1944e+00, 0.2539e-02, -0.5080e-04, -0.2607e-02]
      K1_printed:
        - [0.0, -0.1360e-02, -0.2120e+00, -0.2467e-01, 0.4935e-01, 0.2533e-01]   # NOTE: K1[1][5] printed 0.4935E-01, but alpha_bar*K0[1][5] = 6 x 0.8225E-04 = 0.4935E-03; transcribed as printed
        - [0.0, 0.5055e-02, -0.3011e+00, 0.1503e-01, -0.3006e-03, -0.1543e-01]
        - [0.0, 0.0, 0.0, 0.1185e+00, -0.5950e-01, -0.2160e+00]
        - [0.0, 0.0, 0.0, 0.4586e+00, 0.1575e-01, -0.1049e+01]
        - [0.0, 0.0, 0.0, 0.5030e+00, -0.1006e-01, -0.5165e+00]
        - [0.6232e+01, -0.9331e-02, 0.1166e+01, 0.1523e-01, -0.3048e-03, -0.1564e-01]
      claims:
        - {kind: other, text: "The parameters are the same for both cases"}
        - {kind: pointing_angle, value_deg: 4.0, text: "Figures 5-36 through 5-42 present the simulation responses for a four degree yaw pointing command"}   # NOTE: Tables 5-11/5-12 command r = -0.05818 rad/s for 1 s = 3.33 deg, not 4 deg
        - {kind: limited_by, surface: roll_angle, text: "The maximum angle commanded for this maneuver is limited by the ability to hold the roll angle to a small value"}
    failed:
      table: "5-12"
      figures: "5-36..5-42"
      sampling_time_s: 0.02
      alpha_bar: 6.0
      epsilon: 1.0
      sigma: [2.0, 0.1, 2.35, 3.0, 3.25, 3.0]   # as the thesis used it (see correction)
      sigma_printed: [2.0, 1.0, 2.35, 3.0, 3.25, 3.0]
      correction: "the table prints sigma_2 = 1.0, but its K0 column 2 equals that of Tables 5-1/5-2 (sigma_2 = 0.1): the g-command value, which Ch. V says lateral maneuvers use"
      ramp_time_s: 0.2
      shape: pulse
      pulse_length_s: 1.0
      command: {u: 0.0, A_np: 0.0, q: 0.0, A_yp: 0.0, p: 0.0, r: -0.05818}   # NOTE: -0.05818 rad/s x 1 s = 3.33 deg, but the text says a four degree yaw pointing command
      K0_printed:
        - [0.0, -0.4529e-03, -0.7062e-01, -0.8249e-02, 0.1815e-03, 0.8498e-02]
        - [0.0, 0.7775e-03, -0.6031e-01, 0.2673e-01, -0.1279e-01, -0.4769e-01]
        - [0.0, 0.9072e-03, -0.4008e-01, -0.2170e-01, 0.1268e-01, 0.4251e-01]
        - [0.0, -0.4018e-04, -0.6264e-02, 0.7920e-01, 0.8822e-03, -0.1805e+00]
        - [0.0, -0.4012e-05, -0.6256e-03, 0.8411e-01, -0.1851e-02, -0.8665e-01]
        - [0.1039e+01, -0.1554e-02, 0.1946e+00, 0.2573e-02, -0.5662e-04, -0.2651e-02]
      K1_printed:
        - [0.0, -0.2718e-02, -0.4237e+00, -0.4949e-01, 0.1089e-02, 0.5099e-01]
        - [0.0, 0.4665e-02, -0.3619e+00, 0.1604e+00, -0.7672e-01, -0.2861e+00]
        - [0.0, 0.5443e-02, -0.2405e+00, -0.1302e+00, 0.7605e-01, 0.2551e+00]
        - [0.0, -0.2411e-03, -0.3759e-01, 0.4752e+00, 0.5293e-02, -0.1083e+01]
        - [0.0, -0.2407e-04, -0.3754e-02, 0.5046e+00, -0.1111e-01, -0.5199e+00]
        - [0.6232e+01, -0.9324e-02, 0.1168e+01, 0.1544e-01, -0.3397e-03, -0.1590e-01]
      claims:
        - {kind: other, text: "The parameters are the same for both cases"}
        - {kind: pointing_angle, value_deg: 4.0, text: "Figures 5-36 through 5-42 present the simulation responses for a four degree yaw pointing command"}   # NOTE: Tables 5-11/5-12 command r = -0.05818 rad/s for 1 s = 3.33 deg, not 4 deg
        - {kind: limited_by, surface: roll_angle, text: "The maximum angle commanded for this maneuver is limited by the ability to hold the roll angle to a small value"}
        - {kind: other, text: "When the right horizontal tail fails the flaperons take over the roll control and deflect asymmetrically to counter the rolling moment of the left horizontal tail, which deflects for pitch control"}
        - {kind: other, text: "The rudder and canard responses are not affected much by the failure for this maneuver"}
  lateral_translation:
    healthy:
      table: "5-13"
      figures: "5-43..5-49"
      sampling_time_s: 0.02
      alpha_bar: 3.0
      epsilon: 1.0
      sigma: [2.0, 0.1, 2.35, 2.5, 3.0, 3.25]   # as the thesis used it (see correction)
      sigma_printed: [2.0, 1.0, 2.35, 2.5, 3.0, 3.25]
      correction: "the table prints sigma_2 = 1.0, but its K0 column 2 equals that of Tables 5-1/5-2 (sigma_2 = 0.1): the g-command value, which Ch. V says lateral maneuvers use"
      ramp_time_s: 0.3
      shape: pulse
      pulse_length_s: 1.0
      command: {u: 0.0, A_np: 0.0, q: 0.0, A_yp: 0.6, p: 0.0, r: 0.0}
      K0_printed:
        - [0.0, -0.2267e-03, -0.3534e-01, -0.3426e-02, 0.7593e-04, 0.4573e-02]
        - [0.0, 0.8425e-03, -0.5018e-01, 0.2087e-02, -0.4625e-04, -0.2786e-02]
        - [0.0, 0.0, 0.0, 0.1645e-01, -0.9154e-02, -0.3900e-01]
        - [0.0, 0.0, 0.0, 0.6369e-01, 0.2423e-02, -0.1895e+00]
        - [0.0, 0.0, 0.0, 0.6986e-01, -0.1548e-02, -0.9326e-01]
        - [0.1039e+01, -0.1555e-02, 0.1944e+00, 0.2116e-02, -0.4689e-04, -0.2825e-02]
      K1_printed:
        - [0.0, -0.6800e-03, -0.1060e+00, -0.1028e-01, 0.2278e-03, 0.1372e-01]
        - [0.0, 0.2527e-02, -0.1505e+00, 0.6261e-02, -0.1388e-03, -0.8358e-02]
        - [0.0, 0.0, 0.0, 0.4936e-01, -0.2746e-01, -0.1170e+00]
        - [0.0, 0.0, 0.0, 0.1911e+00, 0.7269e-02, -0.5685e+00]
        - [0.0, 0.0, 0.0, 0.2096e+00, -0.4645e-02, -0.2798e+00]
        - [0.3116e+01, -0.4666e-02, 0.5832e+00, 0.6348e-02, -0.1407e-03, -0.8474e-02]
      claims:
        - {kind: other, text: "As indicated in the tables the same design parameters are used for both the healthy and failed aircraft models"}
        - {kind: velocity, value_fps: 25.0, text: "a 0.6g lateral acceleration command, which corresponds to a steady-state lateral velocity value of 25 feet/second"}   # NOTE: 0.6 g x 1 s x 32.2 = 19.3 ft/s, not 25
        - {kind: limited_by, surface: roll_angle, text: "The maximum lateral acceleration commanded for this maneuver is limited by the ability to hold the roll angle to a small value"}
    failed:
      table: "5-14"
      figures: "5-43..5-49"
      sampling_time_s: 0.02
      alpha_bar: 3.0
      epsilon: 1.0
      sigma: [2.0, 0.1, 2.35, 2.5, 3.0, 3.25]   # as the thesis used it (see correction)
      sigma_printed: [2.0, 1.0, 2.35, 2.5, 3.0, 3.25]
      correction: "the table prints sigma_2 = 1.0, but its K0 column 2 equals that of Tables 5-1/5-2 (sigma_2 = 0.1): the g-command value, which Ch. V says lateral maneuvers use"
      ramp_time_s: 0.3
      shape: pulse
      pulse_length_s: 1.0
      command: {u: 0.0, A_np: 0.0, q: 0.0, A_yp: 0.6, p: 0.0, r: 0.0}
      K0_printed:
        - [0.0, -0.4529e-03, -0.7062e-01, -0.6874e-02, 0.1676e-03, 0.9206e-02]
        - [0.0, 0.7775e-03, -0.6031e-01, 0.2227e-01, -0.1180e-01, -0.5166e-01]
        - [0.0, 0.9072e-03, -0.4008e-01, -0.1809e-01, 0.1170e-01, 0.4605e-01]
        - [0.0, -0.4018e-04, -0.6264e-02, 0.6600e-01, 0.8144e-03, -0.1956e+00]
        - [0.0, -0.4012e-05, -0.6256e-03, 0.7009e-01, -0.1708e-02, -0.9387e-01]
        - [0.1039e+01, -0.1554e-02, 0.1946e+00, 0.2144e-02, -0.5226e-04, -0.2871e-02]
      K1_printed:
        - [0.0, -0.1359e-02, -0.2119e+00, -0.2062e-01, 0.5027e-03, 0.2762e-01]
        - [0.0, 0.2332e-02, -0.1809e+00, 0.6682e-01, -0.3541e-01, -0.1550e+00]
        - [0.0, 0.2722e-02, -0.1203e+00, -0.5426e-01, 0.3510e-01, 0.1382e+00]
        - [0.0, -0.1205e-03, -0.1879e-01, 0.1980e+00, 0.2443e-02, -0.5868e+00]
        - [0.0, -0.1204e-04, -0.1877e-02, 0.2103e+00, -0.5125e-02, -0.2816e+00]
        - [0.3116e+01, -0.4662e-02, 0.5838e+01, 0.6432e-02, -0.1568e-03, -0.8614e-02]   # NOTE: K1[6][3] printed 0.5838E+01, but alpha_bar*K0[6][3] = 3 x 0.1946E+00 = 0.5838E+00 (cf. Table 5-13: 0.5832E+00); transcribed as printed
      claims:
        - {kind: other, text: "As indicated in the tables the same design parameters are used for both the healthy and failed aircraft models"}
        - {kind: velocity, value_fps: 25.0, text: "a 0.6g lateral acceleration command, which corresponds to a steady-state lateral velocity value of 25 feet/second"}   # NOTE: 0.6 g x 1 s x 32.2 = 19.3 ft/s, not 25
        - {kind: limited_by, surface: roll_angle, text: "The maximum lateral acceleration commanded for this maneuver is limited by the ability to hold the roll angle to a small value"}
        - {kind: left_tail_twice, text: "When the right horizontal tail fails the left horizontal tail deflects to approximately twice the elevator deflection of the healthy aircraft simulation"}
        - {kind: other, text: "the flaperons deflect asymmetrically to counter the rolling moment of the left horizontal tail"}
        - {kind: other, text: "The rudder and canard responses are not affected much by the failure for this maneuver"}

# Design cases, 0.3 Mach at 30 ft: Eslinger (1984), Tables D-29..D-42 (Appendix D).
# K0/K1 matrices are not printed in this copy of the source ("[gain matrix withheld ...]"): written as null.
# Where the table prints "K1 = K0" but K0 itself is absent, K0_printed is null and K1_printed is the string K0.
flight_condition: "0.3M"
cases:
  g_command:
    healthy:
      table: "D-29"
      figures: "D-108..D-114"
      sampling_time_s: 0.02
      alpha_bar: 1.0
      epsilon: 1.0
      sigma: [2.0, 1.0, 1.0, 1.0, 1.0, 1.0]
      ramp_time_s: 0.4
      shape: step
      pulse_length_s: null
      command: {u: 0.0, A_np: 0.3, q: 0.02884, A_yp: 0.0, p: 0.0, r: 0.0}
      K0_printed: null   # not printed in this copy (gain matrix withheld)
      K1_printed: K0   # table prints "K1 = K0"
      claims:
        - {kind: other, text: "As shown in the tables, the same design parameters are used for both aircraft models"}
        - {kind: limited_by, surface: flaperon, text: "The maximum normal acceleration command of 0.3 g is limited by the flaperon deflection"}
        - {kind: other, text: "the healthy aircraft longitudinal responses change very little when the right horizontal tail fails"}
        - {kind: other, text: "the healthy aircraft lateral responses are zero and are very small with the failed model"}
    failed:
      table: "D-30"
      figures: "D-108..D-114"
      sampling_time_s: 0.02
      alpha_bar: 1.0
      epsilon: 1.0
      sigma: [2.0, 1.0, 1.0, 1.0, 1.0, 1.0]
      ramp_time_s: 0.4
      shape: step
      pulse_length_s: null
      command: {u: 0.0, A_np: 0.3, q: 0.02884, A_yp: 0.0, p: 0.0, r: 0.0}
      K0_printed: null   # not printed in this copy (gain matrix withheld)
      K1_printed: K0   # table prints "K1 = K0"
      claims:
        - {kind: other, text: "As shown in the tables, the same design parameters are used for both aircraft models"}
        - {kind: limited_by, surface: flaperon, text: "The maximum normal acceleration command of 0.3 g is limited by the flaperon deflection"}
        - {kind: other, text: "the healthy aircraft longitudinal responses change very little when the right horizontal tail fails"}
        - {kind: other, text: "the healthy aircraft lateral responses are zero and are very small with the failed model"}
        - {kind: left_tail_twice, text: "For the failure case, the left elevator deflects approximately twice the amount required when both tail halves are working"}
        - {kind: other, text: "The flaperon deflection is slightly asymmetric for the failure case in order to compensate for the rolling moment created by the left elevator deflection"}
        - {kind: other, text: "The rudder and canard compensate for the adverse yaw caused by a difference in drag between the left and right halves of the aircraft"}
  pitch_pointing:
    healthy:
      table: "D-31"
      figures: "D-115..D-121"
      sampling_time_s: 0.02
      alpha_bar: 2.0
      epsilon: 1.0
      sigma: [2.0, 2.0, 1.2, 1.0, 1.0, 1.0]
      ramp_time_s: 0.3
      shape: pulse
      pulse_length_s: 1.0
      command: {u: 0.0, A_np: 0.0, q: 0.04363, A_yp: 0.0, p: 0.0, r: 0.0}   # NOTE: 0.04363 rad/s x 1 s = 2.5 deg, but the text says 3.5 degrees
      K0_printed: null   # not printed in this copy (gain matrix withheld)
      K1_printed: null   # not printed in this copy (gain matrix withheld)
      claims:
        - {kind: other, text: "As with the g-command maneuver the design parameters are the same for the healthy and failed models"}
        - {kind: pointing_angle, value_deg: 3.5, text: "The maximum pointing angle commanded (3.5 degrees) is limited by the flaperon deflection"}   # NOTE: Tables D-31/D-32 command q = 0.04363 rad/s for 1 s = 2.5 deg, not 3.5 deg
        - {kind: limited_by, surface: flaperon, text: "The maximum pointing angle commanded (3.5 degrees) is limited by the flaperon deflection"}
    failed:
      table: "D-32"
      figures: "D-115..D-121"
      sampling_time_s: 0.02
      alpha_bar: 2.0
      epsilon: 1.0
      sigma: [2.0, 2.0, 1.2, 1.0, 1.0, 1.0]
      ramp_time_s: 0.3
      shape: pulse
      pulse_length_s: 1.0
      command: {u: 0.0, A_np: 0.0, q: 0.04363, A_yp: 0.0, p: 0.0, r: 0.0}   # NOTE: 0.04363 rad/s x 1 s = 2.5 deg, but the text says 3.5 degrees
      K0_printed: null   # not printed in this copy (gain matrix withheld)
      K1_printed: null   # not printed in this copy (gain matrix withheld)
      claims:
        - {kind: other, text: "As with the g-command maneuver the design parameters are the same for the healthy and failed models"}
        - {kind: pointing_angle, value_deg: 3.5, text: "The maximum pointing angle commanded (3.5 degrees) is limited by the flaperon deflection"}   # NOTE: Tables D-31/D-32 command q = 0.04363 rad/s for 1 s = 2.5 deg, not 3.5 deg
        - {kind: limited_by, surface: flaperon, text: "The maximum pointing angle commanded (3.5 degrees) is limited by the flaperon deflection"}
        - {kind: left_tail_twice, text: "For the failure case the left elevator must deflect approximately twice the angle of the healthy elevator deflection"}
        - {kind: other, text: "for the failure model, the flaperons deflect asymmetrically to counter the roll induced by the failed right horizontal tail, and the rudder and canard deflect to compensate for adverse yaw"}
  longitudinal_translation:
    healthy:
      table: "D-33"
      figures: "D-122..D-128"
      sampling_time_s: 0.02
      alpha_bar: 2.0
      epsilon: 1.0
      sigma: [2.0, 3.0, 1.0, 1.0, 1.0, 1.0]
      ramp_time_s: 0.4
      shape: pulse
      pulse_length_s: 1.0
      command: {u: 0.0, A_np: 0.2, q: 0.0, A_yp: 0.0, p: 0.0, r: 0.0}
      K0_printed: null   # not printed in this copy (gain matrix withheld)
      K1_printed: null   # not printed in this copy (gain matrix withheld)
      claims:
        - {kind: other, text: "Once again the design parameters are the same for the healthy and failed models"}
        - {kind: limited_by, surface: flaperon, text: "The maximum longitudinal translation command of 0.2 g for one second, which yields a normal velocity of approximately 9.0 feet/second, is limited by the flaperon deflection"}
        - {kind: velocity, value_fps: 9.0, text: "The maximum longitudinal translation command of 0.2 g for one second, which yields a normal velocity of approximately 9.0 feet/second"}   # NOTE: 0.2 g x 1 s x 32.2 = 6.44 ft/s, not 9.0
    failed:
      table: "D-34"
      figures: "D-122..D-128"
      sampling_time_s: 0.02
      alpha_bar: 2.0
      epsilon: 1.0
      sigma: [2.0, 3.0, 1.0, 1.0, 1.0, 1.0]
      ramp_time_s: 0.4
      shape: pulse
      pulse_length_s: 1.0
      command: {u: 0.0, A_np: 0.2, q: 0.0, A_yp: 0.0, p: 0.0, r: 0.0}
      K0_printed: null   # not printed in this copy (gain matrix withheld)
      K1_printed: null   # not printed in this copy (gain matrix withheld)
      claims:
        - {kind: other, text: "Once again the design parameters are the same for the healthy and failed models"}
        - {kind: limited_by, surface: flaperon, text: "The maximum longitudinal translation command of 0.2 g for one second, which yields a normal velocity of approximately 9.0 feet/second, is limited by the flaperon deflection"}
        - {kind: velocity, value_fps: 9.0, text: "The maximum longitudinal translation command of 0.2 g for one second, which yields a normal velocity of approximately 9.0 feet/second"}   # NOTE: 0.2 g x 1 s x 32.2 = 6.44 ft/s, not 9.0
        - {kind: left_tail_twice, text: "the failure model requires that the left elevator must deflect approximately twice the angle of the healthy elevator deflection"}
        - {kind: other, text: "for the failure model, the flaperons deflect asymmetrically to counter the roll induced by the failed right horizontal tail, and the rudder and canard deflect to compensate for adverse yaw"}
  roll:
    healthy:
      table: "D-35"
      figures: "D-129..D-133"
      sampling_time_s: 0.02
      alpha_bar: 2.5
      epsilon: 1.0
      sigma: [2.0, 1.0, 1.0, 1.7, 2.0, 3.3]
      ramp_time_s: 0.3
      shape: pulse
      pulse_length_s: 3.0
      command: {u: 0.0, A_np: 0.0, q: 0.0, A_yp: 0.0, p: 1.222, r: 0.0}   # 6th element printed as "r - \alpha_T" (= r - p*alpha_T, Eq. 4-11)
      K0_printed: null   # not printed in this copy (gain matrix withheld)
      K1_printed: null   # not printed in this copy (gain matrix withheld)
      claims:
        - {kind: other, text: "The parameters are the same for the healthy and failed models"}
    failed:
      table: "D-36"
      figures: "D-134..D-138"
      sampling_time_s: 0.02
      alpha_bar: 2.5
      epsilon: 1.0
      sigma: [2.0, 1.0, 1.0, 1.7, 2.0, 3.3]
      ramp_time_s: 0.3
      shape: pulse
      pulse_length_s: 3.0
      command: {u: 0.0, A_np: 0.0, q: 0.0, A_yp: 0.0, p: 1.047, r: 0.0}   # 6th element printed as "r - \alpha_T" (= r - p*alpha_T, Eq. 4-11)
      K0_printed: null   # not printed in this copy (gain matrix withheld)
      K1_printed: null   # not printed in this copy (gain matrix withheld)
      claims:
        - {kind: other, text: "The parameters are the same for the healthy and failed models"}
        - {kind: redesign, text: "the roll rate commanded for the failure case is lowered from that of the healthy model in order not to overshoot the flaperon deflection limit"}
        - {kind: limited_by, surface: flaperon, text: "the roll rate commanded for the failure case is lowered from that of the healthy model in order not to overshoot the flaperon deflection limit"}
        - {kind: other, text: "For the right horizontal tail case the flap-erons deflect to achieve the commanded roll rate"}
  sideforce:
    healthy:
      table: "D-37"
      figures: "D-139..D-145"
      sampling_time_s: 0.02
      alpha_bar: 1.0
      epsilon: 1.0
      sigma: [2.0, 1.0, 1.0, 1.0, 1.0, 1.0]
      ramp_time_s: 0.5
      shape: step
      pulse_length_s: null
      command: {u: 0.0, A_np: 0.0, q: 0.0, A_yp: 0.1, p: 0.0, r: 0.009641}   # NOTE: Eq. (4-13) with V_T = 334.9 ft/s gives r = 32.2 x 0.1/334.9 = 0.009615 (printed 0.009641, digits transposed?); transcribed as printed
      K0_printed: null   # not printed in this copy (gain matrix withheld)
      K1_printed: K0   # table prints "K1 = K0"
      claims:
        - {kind: other, text: "The same parameters are used for both cases"}
        - {kind: other, text: "Figures D-139 through D-145 present the simulation responses for a 0.1 g sidforce command"}
        - {kind: limited_by, surface: canard, text: "The maximum value commanded is limited by the canard deflection"}
        - {kind: other, text: "For this maneuver the longitudinal responses are very small for both the healthy and failure models"}
    failed:
      table: "D-38"
      figures: "D-139..D-145"
      sampling_time_s: 0.02
      alpha_bar: 1.0
      epsilon: 1.0
      sigma: [2.0, 1.0, 1.0, 1.0, 1.0, 1.0]
      ramp_time_s: 0.5
      shape: step
      pulse_length_s: null
      command: {u: 0.0, A_np: 0.0, q: 0.0, A_yp: 0.1, p: 0.0, r: 0.009641}   # NOTE: Eq. (4-13) with V_T = 334.9 ft/s gives r = 32.2 x 0.1/334.9 = 0.009615 (printed 0.009641, digits transposed?); transcribed as printed
      K0_printed: null   # not printed in this copy (gain matrix withheld)
      K1_printed: K0   # table prints "K1 = K0"
      claims:
        - {kind: other, text: "The same parameters are used for both cases"}
        - {kind: other, text: "Figures D-139 through D-145 present the simulation responses for a 0.1 g sidforce command"}
        - {kind: limited_by, surface: canard, text: "The maximum value commanded is limited by the canard deflection"}
        - {kind: other, text: "For this maneuver the longitudinal responses are very small for both the healthy and failure models"}
        - {kind: left_tail_twice, text: "When the right horizontal tail fails the left horizontal tail deflects approximately twice the deflection of the healthy elevators"}
        - {kind: other, text: "The flap-erons deflect asymmetrically to compensate for the roll created by the failed right horizontal tail"}
        - {kind: other, text: "The rudder and canard deflections change only slightly for the failure case"}
  yaw_pointing:
    healthy:
      table: "D-39"
      figures: "D-146..D-152"
      sampling_time_s: 0.02
      alpha_bar: 3.0
      epsilon: 1.0
      sigma: [2.0, 1.0, 1.0, 1.0, 3.0, 2.0]
      ramp_time_s: 0.2
      shape: pulse
      pulse_length_s: 1.0
      command: {u: 0.0, A_np: 0.0, q: 0.0, A_yp: 0.0, p: 0.0, r: -0.05236}
      K0_printed: null   # not printed in this copy (gain matrix withheld)
      K1_printed: null   # not printed in this copy (gain matrix withheld)
      claims:
        - {kind: other, text: "The parameters are the same for both cases"}
        - {kind: pointing_angle, value_deg: 3.0, text: "Figures D-146 through D-152 present the simulation responses for a three degree yaw pointing command"}
        - {kind: limited_by, surface: roll_angle, text: "The maximum angle commanded for this maneuver is limited by the ability to hold the roll angle to a small value"}
    failed:
      table: "D-40"
      figures: "D-146..D-152"
      sampling_time_s: 0.02
      alpha_bar: 3.0
      epsilon: 1.0
      sigma: [2.0, 1.0, 1.0, 1.0, 3.0, 2.0]
      ramp_time_s: 0.2
      shape: pulse
      pulse_length_s: 1.0
      command: {u: 0.0, A_np: 0.0, q: 0.0, A_yp: 0.0, p: 0.0, r: -0.05236}
      K0_printed: null   # not printed in this copy (gain matrix withheld)
      K1_printed: null   # not printed in this copy (gain matrix withheld)
      claims:
        - {kind: other, text: "The parameters are the same for both cases"}
        - {kind: pointing_angle, value_deg: 3.0, text: "Figures D-146 through D-152 present the simulation responses for a three degree yaw pointing command"}
        - {kind: limited_by, surface: roll_angle, text: "The maximum angle commanded for this maneuver is limited by the ability to hold the roll angle to a small value"}
        - {kind: other, text: "When the right horizontal tail fails the flaperons take over the roll control and deflect slightly asymmetrically to counter the rolling moment of the left horizontal tail, which deflects for pitch control"}
        - {kind: other, text: "The rudder and canard responses are not affected much by the failure for this maneuver"}
  lateral_translation:
    healthy:
      table: "D-41"
      figures: "D-153..D-159"
      sampling_time_s: 0.02
      alpha_bar: 1.0
      epsilon: 1.0
      sigma: [2.0, 1.0, 1.0, 2.5, 1.5, 1.0]
      ramp_time_s: 0.4
      shape: pulse
      pulse_length_s: 1.0
      command: {u: 0.0, A_np: 0.0, q: 0.0, A_yp: 0.1, p: 0.0, r: 0.0}
      K0_printed: null   # not printed in this copy (gain matrix withheld)
      K1_printed: K0   # table prints "K1 = K0"
      claims:
        - {kind: other, text: "As indicated in the tables the same design parameters are used for both the healthy and failed aircraft models"}
        - {kind: velocity, value_fps: 4.5, text: "a 0.1 g lateral acceleration command, which corresponds to a steady-state lateral velocity value of 4.5 feet/second"}   # NOTE: 0.1 g x 1 s x 32.2 = 3.22 ft/s, not 4.5
        - {kind: limited_by, surface: canard, text: "The maximum lateral acceleration commanded for this maneuver is limited by the canard deflection"}
    failed:
      table: "D-42"
      figures: "D-153..D-159"
      sampling_time_s: 0.02
      alpha_bar: 1.0
      epsilon: 1.0
      sigma: [2.0, 1.0, 1.0, 2.5, 1.5, 1.0]
      ramp_time_s: 0.4
      shape: pulse
      pulse_length_s: 1.0
      command: {u: 0.0, A_np: 0.0, q: 0.0, A_yp: 0.1, p: 0.0, r: 0.0}
      K0_printed: null   # not printed in this copy (gain matrix withheld)
      K1_printed: K0   # table prints "K1 = K0"
      claims:
        - {kind: other, text: "As indicated in the tables the same design parameters are used for both the healthy and failed aircraft models"}
        - {kind: velocity, value_fps: 4.5, text: "a 0.1 g lateral acceleration command, which corresponds to a steady-state lateral velocity value of 4.5 feet/second"}   # NOTE: 0.1 g x 1 s x 32.2 = 3.22 ft/s, not 4.5
        - {kind: limited_by, surface: canard, text: "The maximum lateral acceleration commanded for this maneuver is limited by the canard deflection"}
        - {kind: left_tail_twice, text: "When the right horizontal tail fails the left horizontal tail deflects to approximately twice the elevator deflection of the healthy aircraft simulation"}
        - {kind: other, text: "the flaperons deflect asymmetrically to counter the rolling moment of the left horizontal tail"}
        - {kind: other, text: "The rudder and canard responses are not affected much by the failure for this maneuver"}

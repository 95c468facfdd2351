# Design cases, 1.6 Mach at 30,000 ft: Eslinger (1984), Tables D-15..D-28 (Appendix D).
# K0/K1 matrices are not printed in this copy of the source ("[gain matrix withheld ...]"): written as null.
# Where the table prints "K1 = K0" but K0 itself is absent, K0_printed is null and K1_printed is the string K0.
flight_condition: "1.6M"
cases:
  g_command:
    healthy:
      table: "D-15"
      figures: "D-50..D-56"
      sampling_time_s: 0.02
      alpha_bar: 3.5
      epsilon: 1.0
      sigma: [2.0, 0.021, 1.8, 1.0, 1.0, 1.0]
      ramp_time_s: 0.4
      shape: step
      pulse_length_s: null
      command: {u: 0.0, A_np: 8.5, q: 0.1719, A_yp: 0.0, p: 0.0, r: 0.0}
      K0_printed: null   # not printed in this copy (gain matrix withheld)
      K1_printed: null   # not printed in this copy (gain matrix withheld)
      claims:
        - {kind: other, text: "As shown in the tables, the same design parameters are used for both aircraft models"}
        - {kind: limited_by, surface: angle_of_attack, text: "The maximum normal acceleration command of 8.5 g is limited by the ability to hold the angle of attack to a relatively low value"}
    failed:
      table: "D-16"
      figures: "D-50..D-56"
      sampling_time_s: 0.02
      alpha_bar: 3.5
      epsilon: 1.0
      sigma: [2.0, 0.021, 1.8, 1.0, 1.0, 1.0]
      ramp_time_s: 0.4
      shape: step
      pulse_length_s: null
      command: {u: 0.0, A_np: 8.5, q: 0.1719, A_yp: 0.0, p: 0.0, r: 0.0}
      K0_printed: null   # not printed in this copy (gain matrix withheld)
      K1_printed: null   # not printed in this copy (gain matrix withheld)
      claims:
        - {kind: other, text: "As shown in the tables, the same design parameters are used for both aircraft models"}
        - {kind: limited_by, surface: angle_of_attack, text: "The maximum normal acceleration command of 8.5 g is limited by the ability to hold the angle of attack to a relatively low value"}
        - {kind: left_tail_twice, text: "For the failure case, the left elevator deflects approximately twice the amount required when both tail halves are operational"}
        - {kind: other, text: "The flaperon deflection is asymmetric for the failure case in order to compensate for the rolling moment created by the left elevator deflection"}
        - {kind: other, text: "The rudder and canard compensate for the adverse yaw caused by a difference in drag between the left and right halves of the aircraft"}
  pitch_pointing:
    healthy:
      table: "D-17"
      figures: "D-57..D-61"
      sampling_time_s: 0.02
      alpha_bar: 4.5
      epsilon: 1.0
      sigma: [2.0, 1.5, 2.5, 1.0, 1.0, 1.0]
      ramp_time_s: 0.2
      shape: pulse
      pulse_length_s: 1.0
      command: {u: 0.0, A_np: 0.0, q: 0.01745, A_yp: 0.0, p: 0.0, r: 0.0}
      K0_printed: null   # not printed in this copy (gain matrix withheld)
      K1_printed: null   # not printed in this copy (gain matrix withheld)
      claims:
        - {kind: other, text: "Unlike the designs presented up to this point, the design parameters are not the same for the healthy and failed models"}
        - {kind: limited_by, surface: flaperon, text: "The maximum pointing angle commanded is limited by the flaperon deflection in both cases"}
        - {kind: other, text: "As shown in Figures D-61 and D-66 the thrust response is negative"}
    failed:
      table: "D-18"
      figures: "D-62..D-66"
      sampling_time_s: 0.02
      alpha_bar: 3.5
      epsilon: 1.0
      sigma: [2.0, 1.5, 1.9, 1.0, 1.0, 1.0]
      ramp_time_s: 0.2
      shape: pulse
      pulse_length_s: 1.0
      command: {u: 0.0, A_np: 0.0, q: 0.01745, A_yp: 0.0, p: 0.0, r: 0.0}
      K0_printed: null   # not printed in this copy (gain matrix withheld)
      K1_printed: null   # not printed in this copy (gain matrix withheld)
      claims:
        - {kind: other, text: "Unlike the designs presented up to this point, the design parameters are not the same for the healthy and failed models"}
        - {kind: limited_by, surface: flaperon, text: "The maximum pointing angle commanded is limited by the flaperon deflection in both cases"}
        - {kind: other, text: "As shown in Figures D-61 and D-66 the thrust response is negative"}
        - {kind: redesign, text: "The parameters are changed for the failure case in order to avoid overshooting the maximum flaperon deflection"}
        - {kind: other, text: "Acceptable responses for the failure case are achieved without lowering the commanded pitch pointing angle"}
        - {kind: other, text: "For the failure model, the flaperons deflect asymmetrically to counter the roll induced by the left horizontal tail deflection, and the rudder and canard deflect to compensate for adverse yaw"}
  longitudinal_translation:
    healthy:
      table: "D-19"
      figures: "D-67..D-71"
      sampling_time_s: 0.02
      alpha_bar: 3.5
      epsilon: 1.0
      sigma: [2.0, 1.0, 3.0, 1.0, 1.0, 1.0]
      ramp_time_s: 0.3
      shape: pulse
      pulse_length_s: 1.0
      command: {u: 0.0, A_np: 0.5, q: 0.0, A_yp: 0.0, p: 0.0, r: 0.0}
      K0_printed: null   # not printed in this copy (gain matrix withheld)
      K1_printed: null   # not printed in this copy (gain matrix withheld)
      claims:
        - {kind: other, text: "Although the design parameters are the same for the healthy and failed models"}
    failed:
      table: "D-20"
      figures: "D-72..D-76"
      sampling_time_s: 0.02
      alpha_bar: 3.5
      epsilon: 1.0
      sigma: [2.0, 1.0, 3.0, 1.0, 1.0, 1.0]
      ramp_time_s: 0.3
      shape: pulse
      pulse_length_s: 1.0
      command: {u: 0.0, A_np: 0.45, q: 0.0, A_yp: 0.0, p: 0.0, r: 0.0}
      K0_printed: null   # not printed in this copy (gain matrix withheld)
      K1_printed: null   # not printed in this copy (gain matrix withheld)
      claims:
        - {kind: other, text: "Although the design parameters are the same for the healthy and failed models"}
        - {kind: redesign, text: "the commanded normal acceleration is reduced for the failed case in order not to overshoot the maximum flaperon deflection"}
        - {kind: limited_by, surface: flaperon, text: "the commanded normal acceleration is reduced for the failed case in order not to overshoot the maximum flaperon deflection"}
        - {kind: other, text: "A change in the design parameters for the failure case leads to unacceptable simulation responses"}
        - {kind: other, text: "For the failure model, the flaperons deflect asymmetrically to counter the roll induced by the failed right horizontal tail, and the rudder and canard deflect to compensate for adverse yaw"}
  roll:
    healthy:
      table: "D-21"
      figures: "D-77..D-81"
      sampling_time_s: 0.02
      alpha_bar: 1.0
      epsilon: 1.0
      sigma: [2.0, 0.021, 1.8, 1.0, 1.0, 1.0]
      ramp_time_s: 0.3
      shape: pulse
      pulse_length_s: 3.0
      command: {u: 0.0, A_np: 0.0, q: 0.0, A_yp: 0.0, p: 3.491, r: 0.0}   # 6th element printed as "r-\alpha_T" (= r - p*alpha_T, Eq. 4-11)
      K0_printed: null   # not printed in this copy (gain matrix withheld)
      K1_printed: K0   # table prints "K1 = K0"
      claims:
        - {kind: other, text: "The parameters are the same for the healthy and failed models"}
    failed:
      table: "D-22"
      figures: "D-82..D-86"
      sampling_time_s: 0.02
      alpha_bar: 1.0
      epsilon: 1.0
      sigma: [2.0, 0.021, 1.8, 1.0, 1.0, 1.0]
      ramp_time_s: 0.3
      shape: pulse
      pulse_length_s: 3.0
      command: {u: 0.0, A_np: 0.0, q: 0.0, A_yp: 0.0, p: 2.182, r: 0.0}   # 6th element printed as "r - \alpha_T" (= r - p*alpha_T, Eq. 4-11)
      K0_printed: null   # not printed in this copy (gain matrix withheld)
      K1_printed: K0   # table prints "K1 = K0"
      claims:
        - {kind: other, text: "The parameters are the same for the healthy and failed models"}
        - {kind: redesign, text: "the roll rate commanded for the failure case is lowered from that of the healthy model in order not to overshoot the flaperon deflection limit"}
        - {kind: limited_by, surface: flaperon, text: "the roll rate commanded for the failure case is lowered from that of the healthy model in order not to overshoot the flaperon deflection limit"}
        - {kind: other, text: "For the right horizontal tail case the flap-erons deflect to achieve the commanded roll rate"}
  sideforce:
    healthy:
      table: "D-23"
      figures: "D-87..D-93"
      sampling_time_s: 0.02
      alpha_bar: 3.5
      epsilon: 1.0
      sigma: [2.0, 0.021, 1.8, 1.0, 1.0, 1.0]
      ramp_time_s: 0.5
      shape: step
      pulse_length_s: null
      command: {u: 0.0, A_np: 0.0, q: 0.0, A_yp: 0.6, p: 0.0, r: 0.01214}
      K0_printed: null   # not printed in this copy (gain matrix withheld)
      K1_printed: null   # not printed in this copy (gain matrix withheld)
      claims:
        - {kind: other, text: "The same parameters are used for both cases"}
        - {kind: other, text: "Figures D-87 through D-93 present the simulation responses for a 0.6 g sidelforce command"}
        - {kind: limited_by, surface: rudder, text: "The maximum value commanded is limited by the rudder deflection"}
        - {kind: other, text: "For this maneuver the longitudinal responses are very small for both the healthy and failure models"}
        - {kind: other, text: "For the same reasons given in the discussion of the supersonic pitch pointing maneuver, a negative thrust is generated"}
    failed:
      table: "D-24"
      figures: "D-87..D-93"
      sampling_time_s: 0.02
      alpha_bar: 3.5
      epsilon: 1.0
      sigma: [2.0, 0.021, 1.8, 1.0, 1.0, 1.0]
      ramp_time_s: 0.5
      shape: step
      pulse_length_s: null
      command: {u: 0.0, A_np: 0.0, q: 0.0, A_yp: 0.6, p: 0.0, r: 0.01214}
      K0_printed: null   # not printed in this copy (gain matrix withheld)
      K1_printed: null   # not printed in this copy (gain matrix withheld)
      claims:
        - {kind: other, text: "The same parameters are used for both cases"}
        - {kind: other, text: "Figures D-87 through D-93 present the simulation responses for a 0.6 g sidelforce command"}
        - {kind: limited_by, surface: rudder, text: "The maximum value commanded is limited by the rudder deflection"}
        - {kind: other, text: "For this maneuver the longitudinal responses are very small for both the healthy and failure models"}
        - {kind: other, text: "For the same reasons given in the discussion of the supersonic pitch pointing maneuver, a negative thrust is generated"}
        - {kind: left_tail_twice, text: "When the right horizontal tail fails the left horizontal tail deflects approximately twice the deflection of the healthy elevators"}
        - {kind: other, text: "The flap-erons deflect slightly asymmetrically to compensate for the roll created by the failed right horizontal tail"}
        - {kind: other, text: "The rudder and canard deflections change only slightly for the failure case"}
  yaw_pointing:
    healthy:
      table: "D-25"
      figures: "D-94..D-100"
      sampling_time_s: 0.02
      alpha_bar: 5.5
      epsilon: 1.0
      sigma: [2.0, 0.021, 1.8, 1.0, 2.0, 3.1]
      ramp_time_s: 0.2
      shape: pulse
      pulse_length_s: 1.0
      command: {u: 0.0, A_np: 0.0, q: 0.0, A_yp: 0.0, p: 0.0, r: -0.01745}
      K0_printed: null   # not printed in this copy (gain matrix withheld)
      K1_printed: null   # not printed in this copy (gain matrix withheld)
      claims:
        - {kind: other, text: "The parameters are the same for both cases"}
        - {kind: pointing_angle, value_deg: 1.0, text: "Figures D-94 through D-100 present the simulation responses for a one degree yaw pointing command"}
        - {kind: limited_by, surface: roll_angle, text: "The maximum angle commanded for this maneuver is limited by the ability to hold the roll angle to a small value"}
        - {kind: other, text: "As explained in the discussion of the supersonic pitch pointing maneuver, the negative thrust does not affect the simulation responses of interest"}
    failed:
      table: "D-26"
      figures: "D-94..D-100"
      sampling_time_s: 0.02
      alpha_bar: 5.5
      epsilon: 1.0
      sigma: [2.0, 0.021, 1.8, 1.0, 2.0, 3.1]
      ramp_time_s: 0.2
      shape: pulse
      pulse_length_s: 1.0
      command: {u: 0.0, A_np: 0.0, q: 0.0, A_yp: 0.0, p: 0.0, r: -0.01745}
      K0_printed: null   # not printed in this copy (gain matrix withheld)
      K1_printed: null   # not printed in this copy (gain matrix withheld)
      claims:
        - {kind: other, text: "The parameters are the same for both cases"}
        - {kind: pointing_angle, value_deg: 1.0, text: "Figures D-94 through D-100 present the simulation responses for a one degree yaw pointing command"}
        - {kind: limited_by, surface: roll_angle, text: "The maximum angle commanded for this maneuver is limited by the ability to hold the roll angle to a small value"}
        - {kind: other, text: "As explained in the discussion of the supersonic pitch pointing maneuver, the negative thrust does not affect the simulation responses of interest"}
        - {kind: other, text: "When the right horizontal tail fails the flaperons take over the roll control"}
        - {kind: other, text: "The rudder and canard responses are not affected much by the failure for this maneuver"}
  lateral_translation:
    healthy:
      table: "D-27"
      figures: "D-101..D-107"
      sampling_time_s: 0.02
      alpha_bar: 3.5
      epsilon: 1.0
      sigma: [2.0, 0.021, 1.8, 0.9, 1.8, 2.9]
      ramp_time_s: 0.5
      shape: pulse
      pulse_length_s: 1.0
      command: {u: 0.0, A_np: 0.0, q: 0.0, A_yp: 0.45, p: 0.0, r: 0.0}
      K0_printed: null   # not printed in this copy (gain matrix withheld)
      K1_printed: null   # not printed in this copy (gain matrix withheld)
      claims:
        - {kind: other, text: "As indicated in the tables the same design parameters are used for both the healthy and failed aircraft models"}
        - {kind: velocity, value_fps: 21.7, text: "a 0.45 g lateral acceleration command, which corresponds to a steady-state lateral velocity value of 21.7 feet/second"}   # NOTE: 0.45 g x 1 s x 32.2 = 14.5 ft/s, not 21.7
        - {kind: limited_by, surface: rudder, text: "The maximum lateral acceleration commanded for this maneuver is limited by the rudder deflection"}
    failed:
      table: "D-28"
      figures: "D-101..D-107"
      sampling_time_s: 0.02
      alpha_bar: 3.5
      epsilon: 1.0
      sigma: [2.0, 0.021, 1.8, 0.9, 1.8, 2.9]
      ramp_time_s: 0.5
      shape: pulse
      pulse_length_s: 1.0
      command: {u: 0.0, A_np: 0.0, q: 0.0, A_yp: 0.45, p: 0.0, r: 0.0}
      K0_printed: null   # not printed in this copy (gain matrix withheld)
      K1_printed: null   # not printed in this copy (gain matrix withheld)
      claims:
        - {kind: other, text: "As indicated in the tables the same design parameters are used for both the healthy and failed aircraft models"}
        - {kind: velocity, value_fps: 21.7, text: "a 0.45 g lateral acceleration command, which corresponds to a steady-state lateral velocity value of 21.7 feet/second"}   # NOTE: 0.45 g x 1 s x 32.2 = 14.5 ft/s, not 21.7
        - {kind: limited_by, surface: rudder, text: "The maximum lateral acceleration commanded for this maneuver is limited by the rudder deflection"}
        - {kind: other, text: "When the right horizontal tail fails the flaperons take over complete roll control"}
        - {kind: other, text: "The rudder and canard responses are not affected much by the failure for this maneuver"}

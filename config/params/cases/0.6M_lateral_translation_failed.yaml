# 0.6M_lateral_translation_failed: Eslinger (1984) Table D-14 (figures D-43..D-49).
# Generated from config/cases/0.6M.yaml by `afti-fcs params`; do not edit by hand.
# Thesis comparison: lockstep, no surface limits, the table's command and design parameters.
# Fly it: <node> --ros-args --params-file <this file>, for each of the four nodes.
plant_node:
  ros__parameters:
    use_sim_time: true
    mode: lockstep
    sampling_time_s: 0.02
    flight_condition: 0.6M
    maneuver: lateral_translation
    initial_model: failed
    duration_s: 6.0
    limits: false
    actuator_order: second
    command_timeout_s: 0.2
    timeout_action: neutral
controller_node:
  ros__parameters:
    use_sim_time: true
    mode: lockstep
    sampling_time_s: 0.02
    flight_condition: 0.6M
    maneuver: lateral_translation
    initial_model: failed
    healthy:
      alpha_bar: 2.0
      epsilon: 1.0
      sigma: [2.0, 0.04, 1.0, 3.0, 0.7, 0.7]
    failed:
      alpha_bar: 2.0
      epsilon: 1.0
      sigma: [2.0, 0.04, 1.0, 3.0, 0.7, 0.7]
    reconfigure: true
    detection_delay_s: 0.0
    integrator_policy: keep
command_node:
  ros__parameters:
    use_sim_time: true
    mode: lockstep
    sampling_time_s: 0.02
    flight_condition: 0.6M
    maneuver: lateral_translation
    segments:
      maneuvers: [lateral_translation]
failure_injector_node:
  ros__parameters:
    use_sim_time: true
    mode: lockstep
    sampling_time_s: 0.02
    failure_type: right_tail_floating
    failure_time_s: -1.0

# 1.6M_lateral_translation_healthy: Eslinger (1984) Table D-27 (figures D-101..D-107).
# Generated from config/cases/1.6M.yaml by `afti-fcs params`; do not edit by hand.
# Thesis comparison: lockstep, no surface limits, the table's command and design parameters.
# Fly it: <node> --ros-args --params-file <this file>, for each of the four nodes.
plant_node:
  ros__parameters:
    use_sim_time: true
    mode: lockstep
    sampling_time_s: 0.02
    flight_condition: 1.6M
    maneuver: lateral_translation
    initial_model: healthy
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
    flight_condition: 1.6M
    maneuver: lateral_translation
    initial_model: healthy
    healthy:
      alpha_bar: 3.5
      epsilon: 1.0
      sigma: [2.0, 0.021, 1.8, 0.9, 1.8, 2.9]
    failed:
      alpha_bar: 3.5
      epsilon: 1.0
      sigma: [2.0, 0.021, 1.8, 0.9, 1.8, 2.9]
    reconfigure: true
    detection_delay_s: 0.0
    integrator_policy: keep
command_node:
  ros__parameters:
    use_sim_time: true
    mode: lockstep
    sampling_time_s: 0.02
    flight_condition: 1.6M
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

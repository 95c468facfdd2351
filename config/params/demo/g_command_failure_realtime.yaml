# Failure-reconfiguration demo (real time): 0.6M/30,000 ft g command (Tables D-1/D-2), surface
# limits on (Table 3-1); right tail floats free at t = 2 s, gain swap 0.1 s later. 0.6M rather than
# 0.9M because the 0.9M design is unstable with more than 3.0 ms sensor-to-surface delay, which a
# Python DDS round trip approaches (afti_fcs.core.simulation.critical_delay_s). `afti-fcs demo --realtime`.
plant_node:
  ros__parameters:
    use_sim_time: false
    mode: realtime
    sampling_time_s: 0.02
    flight_condition: 0.6M
    maneuver: g_command
    initial_model: healthy
    duration_s: 6.0
    limits: true
    actuator_order: second
    command_timeout_s: 0.2
    timeout_action: neutral
controller_node:
  ros__parameters:
    use_sim_time: false
    mode: realtime
    sampling_time_s: 0.02
    flight_condition: 0.6M
    maneuver: g_command
    initial_model: healthy
    healthy:
      alpha_bar: 1.2
      epsilon: 1.0
      sigma: [2.0, 0.04, 1.0, 1.0, 1.0, 1.0]
    failed:
      alpha_bar: 1.2
      epsilon: 1.0
      sigma: [2.0, 0.04, 1.0, 1.0, 1.0, 1.0]
    reconfigure: true
    detection_delay_s: 0.1
    integrator_policy: keep
command_node:
  ros__parameters:
    use_sim_time: false
    mode: realtime
    sampling_time_s: 0.02
    flight_condition: 0.6M
    maneuver: g_command
    segments:
      maneuvers: [g_command]
failure_injector_node:
  ros__parameters:
    use_sim_time: false
    mode: realtime
    sampling_time_s: 0.02
    failure_type: right_tail_floating
    failure_time_s: 2.0

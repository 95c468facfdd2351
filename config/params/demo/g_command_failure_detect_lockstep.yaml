# Failure-detection demo (lockstep): the failure-reconfiguration demo (0.9M/20,000 ft, 9 g, Table 5-1;
# limits on; right tail floats free at t = 2 s) with moderate Dryden turbulence and tactical-IMU sensor noise
# (config/disturbances.yaml, seed 1). The injector tells only the plant: fdi_node finds the failure from the
# measurement and the controller's commands, and the controller (reconfigure_on: detector) swaps to gains
# redesigned for the failure it names, from the sample after the detection. `afti-fcs demo --detect` flies it.
/**/plant_node:
  ros__parameters:
    use_sim_time: true
    mode: lockstep
    executor: events
    sampling_time_s: 0.02
    realtime_priority: 0
    flight_condition: 0.9M
    maneuver: g_command
    initial_model: healthy
    failure_type: right_tail_floating
    failure_effectiveness: 0.5
    cpu_wakeup_latency_us: -1
    duration_s: 6.0
    limits: true
    actuator_order: second
    integration: auto
    realtime_sample_s: 0.02
    realtime_wake_lead_s: 0.0005
    command_timeout_s: 0.2
    timeout_action: neutral
    lockstep_wait_s: 5.0
    lockstep_tick_samples: 10
    lockstep_clock_samples: 5
    startup_timeout_s: 60.0
    wait_for_nodes: [controller_node, command_node, failure_injector_node, fdi_node]
    lockstep_ack_every: 0
    lockstep_recorder_lead_samples: 500
    lockstep_recorder_wait_s: 30.0
    use_failure_injector: true
    computation_delay_s: 0.0
    turbulence: moderate
    sensor_noise: default
    disturbance_seed: 1
    surface_sensors: false
/**/controller_node:
  ros__parameters:
    use_sim_time: true
    mode: lockstep
    executor: events
    sampling_time_s: 0.02
    realtime_priority: 0
    flight_condition: 0.9M
    maneuver: g_command
    initial_model: healthy
    failure_type: right_tail_floating
    failure_effectiveness: 0.5
    reconfigure: true
    reconfigure_on: detector
    detection_delay_s: 0.1
    integrator_policy: keep
    use_failure_injector: true
    realtime_trigger: measurement
    computation_delay_s: 0.0
    delay_design: auto
    healthy:
      alpha_bar: 1.0
      epsilon: 1.0
      sigma: [2.0, 0.1, 2.35, 1.0, 2.3, 1.0]
    failed:
      alpha_bar: 1.0
      epsilon: 1.0
      sigma: [2.0, 0.1, 2.35, 1.0, 2.3, 1.0]
    role: primary
    takeover_after_s: 1.0
    unheard_primary_grace_s: 5.0
    crash_at_s: -1.0
/**/command_node:
  ros__parameters:
    use_sim_time: true
    mode: lockstep
    executor: events
    sampling_time_s: 0.02
    realtime_priority: 0
    flight_condition: 0.9M
    maneuver: g_command
    segments:
      maneuvers: [g_command]
      start_times_s: [0.0]
      magnitudes: [0.0]
      durations_s: [0.0]
    pulse_convention: hold_between_ramps
/**/failure_injector_node:
  ros__parameters:
    use_sim_time: true
    mode: lockstep
    executor: events
    sampling_time_s: 0.02
    realtime_priority: 0
    failure_type: right_tail_floating
    failure_effectiveness: 0.5
    failure_time_s: 2.0
    lockstep_lead_samples: 50
/**/fdi_node:
  ros__parameters:
    use_sim_time: true
    mode: lockstep
    executor: events
    sampling_time_s: 0.02
    realtime_priority: 0
    flight_condition: 0.9M
    maneuver: g_command
    method: default
    sensor_noise: default
    turbulence: moderate
    limits: true
    actuator_order: second
    computation_delay_s: 0.0
    surface_sensors: false

# 0.6M_roll_healthy: Eslinger (1984) Table D-7 (figures D-22..D-28).
# Generated from config/cases/0.6M.yaml by `afti-fcs params`; do not edit by hand.
# Thesis comparison: lockstep, no surface limits, the table's command and design parameters.
# Fly it: <node> --ros-args --params-file <this file>, for each of the four nodes.
# Every parameter of each node is listed (README "Parameters" says what each does).
/**/plant_node:
  ros__parameters:
    use_sim_time: true
    mode: lockstep
    executor: events
    sampling_time_s: 0.02
    realtime_priority: 0
    flight_condition: 0.6M
    maneuver: roll
    initial_model: healthy
    failure_type: right_tail_floating
    failure_effectiveness: 0.5
    cpu_wakeup_latency_us: -1
    duration_s: 7.6
    limits: false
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
    wait_for_nodes: [controller_node, command_node, failure_injector_node]
    lockstep_ack_every: 0
    lockstep_recorder_lead_samples: 500
    lockstep_recorder_wait_s: 30.0
    use_failure_injector: true
    computation_delay_s: 0.0
    turbulence: none
    sensor_noise: none
    disturbance_seed: 0
    surface_sensors: false
/**/controller_node:
  ros__parameters:
    use_sim_time: true
    mode: lockstep
    executor: events
    sampling_time_s: 0.02
    realtime_priority: 0
    flight_condition: 0.6M
    maneuver: roll
    initial_model: healthy
    failure_type: right_tail_floating
    failure_effectiveness: 0.5
    reconfigure: true
    reconfigure_on: injector
    detection_delay_s: 0.0
    integrator_policy: keep
    use_failure_injector: true
    realtime_trigger: measurement
    computation_delay_s: 0.0
    delay_design: auto
    healthy:
      alpha_bar: 2.0
      epsilon: 1.0
      sigma: [2.0, 1.0, 0.8, 0.25, 0.18, 0.3]
    failed:
      alpha_bar: 2.0
      epsilon: 1.0
      sigma: [2.0, 1.0, 0.8, 0.25, 0.18, 0.3]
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
    flight_condition: 0.6M
    maneuver: roll
    segments:
      maneuvers: [roll]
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
    failure_time_s: -1.0
    lockstep_lead_samples: 50

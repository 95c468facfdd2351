# Failure-reconfiguration demo (real time): 0.9M/20,000 ft, 9 g command (Table 5-1), surface
# limits on (Table 3-1); the right tail floats free at t = 2 s, gain swap (Table 5-2) 0.1 s later.
# Frame-synchronous timing: computation_delay_s = T = 0.02 s on the plant and the controller (the
# command of sample k acts at t_k + T; one arriving later is an overrun), flown by the delay-tolerant
# design (delay_design: auto, the output predictor of afti_fcs.core.delay_design, stable for 7.3-30 ms
# of delay; the thesis' design is unstable beyond 3.0 ms). The plant and the controller run on SCHED_FIFO
# (realtime_priority: 50; without root or CAP_SYS_NICE a warning and the normal scheduler), and the plant
# keeps idle CPUs quick to wake (cpu_wakeup_latency_us: 0, Linux PM QoS; without root a warning).
# `afti-fcs demo --realtime` flies it once per executor (-p executor:=single_threaded on the four control
# nodes and the recorder for the first run, events for the second).
/**/plant_node:
  ros__parameters:
    use_sim_time: false
    mode: realtime
    executor: events
    sampling_time_s: 0.02
    realtime_priority: 50
    flight_condition: 0.9M
    maneuver: g_command
    initial_model: healthy
    failure_type: right_tail_floating
    failure_effectiveness: 0.5
    cpu_wakeup_latency_us: 0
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
    wait_for_nodes: [controller_node, command_node, failure_injector_node]
    lockstep_ack_every: 0
    lockstep_recorder_lead_samples: 500
    lockstep_recorder_wait_s: 30.0
    use_failure_injector: true
    computation_delay_s: 0.02
    turbulence: none
    sensor_noise: none
    disturbance_seed: 0
    surface_sensors: false
/**/controller_node:
  ros__parameters:
    use_sim_time: false
    mode: realtime
    executor: events
    sampling_time_s: 0.02
    realtime_priority: 50
    flight_condition: 0.9M
    maneuver: g_command
    initial_model: healthy
    failure_type: right_tail_floating
    failure_effectiveness: 0.5
    reconfigure: true
    reconfigure_on: injector
    detection_delay_s: 0.1
    integrator_policy: keep
    use_failure_injector: true
    realtime_trigger: measurement
    computation_delay_s: 0.02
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
    takeover_after_s: 0.01
    unheard_primary_grace_s: 5.0
    crash_at_s: -1.0
/**/command_node:
  ros__parameters:
    use_sim_time: false
    mode: realtime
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
    use_sim_time: false
    mode: realtime
    executor: events
    sampling_time_s: 0.02
    realtime_priority: 0
    failure_type: right_tail_floating
    failure_effectiveness: 0.5
    failure_time_s: 2.0
    lockstep_lead_samples: 50

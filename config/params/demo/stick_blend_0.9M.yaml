# Blended-stick demo (lockstep): Race's (1978) blending applied to the AFTI/F-16 at 0.9M/20,000 ft.
# stick_node runs instead of command_node: a 0.7 g stick step at t = 1 s (0.2 s ramp) is split by
# K10 = 1/s into a washed-out direct-lift command (A_np, q = 0) and a low-passed g command
# (A_np, q = 32.2/U A_np), so A_np answers at once and q builds up with time constant 1/K10 = 1 s.
# Surface limits on (Table 3-1); 0.7 g keeps the flaperons inside +-20 deg during the direct lift.
# Healthy as written; the failed tail: failure_injector_node -p failure_time_s:=0.5 (the right tail
# floats free 0.5 s before the stick step, gains swap 0.1 s later).
# Fly it: plant_node / controller_node / stick_node / failure_injector_node --ros-args --params-file <this>
# (the plant waits for stick_node instead of command_node).
#
# Controller design: Tables 5-5/5-6 (0.9M longitudinal translation), not the g command's Tables
# 5-1/5-2. The designs differ only in sigma_2, the A_np weight of Sigma: 2.0 here, 0.1 for the
# g command. The blended command asks A_np to follow the stick with q = 0 first (direct lift);
# with sigma_2 = 0.1 the A_np loop is too slow for that: the batch simulator gives A_np 0.22 g at
# 0.5 s after a 1 g blended step (the g command's own response, no direct lift), against 0.82 g
# with sigma_2 = 2.0. Both designs track the steady pull-up the blend ends in (integral action).
/**/plant_node:
  ros__parameters:
    use_sim_time: true
    mode: lockstep
    executor: events
    sampling_time_s: 0.02
    realtime_priority: 0
    flight_condition: 0.9M
    maneuver: longitudinal_translation
    initial_model: healthy
    failure_type: right_tail_floating
    failure_effectiveness: 0.5
    cpu_wakeup_latency_us: -1
    duration_s: 8.0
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
    wait_for_nodes: [controller_node, stick_node, failure_injector_node]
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
    flight_condition: 0.9M
    maneuver: longitudinal_translation
    initial_model: healthy
    failure_type: right_tail_floating
    failure_effectiveness: 0.5
    reconfigure: true
    reconfigure_on: injector
    detection_delay_s: 0.1
    integrator_policy: keep
    use_failure_injector: true
    realtime_trigger: measurement
    computation_delay_s: 0.0
    delay_design: auto
    healthy:
      alpha_bar: 1.0
      epsilon: 1.0
      sigma: [2.0, 2.0, 2.35, 1.0, 2.3, 1.0]
    failed:
      alpha_bar: 1.0
      epsilon: 1.0
      sigma: [2.0, 2.0, 2.35, 1.0, 2.3, 1.0]
    role: primary
    takeover_after_s: 1.0
    unheard_primary_grace_s: 5.0
    crash_at_s: -1.0
/**/stick_node:
  ros__parameters:
    use_sim_time: true
    mode: lockstep
    executor: events
    sampling_time_s: 0.02
    realtime_priority: 0
    flight_condition: 0.9M
    k10: 1.0
    stick_gradient_g: 1.0
    stick_axis: 0
    stick_source: script
    script:
      step_g: 0.7
      step_time_s: 1.0
      ramp_time_s: 0.2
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

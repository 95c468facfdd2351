# A small sweep (afti-fcs sweep --spec config/sweeps/quick.yaml --out out/sweep_quick): 2 cases x 2 failure
# times x 2 detection delays x 3 integrator policies = 24 runs of the right tail floating, a few seconds.
# Keys: afti_fcs/sweep/spec.py (SPEC_KEYS); lists are axes, every combination is one run.
cases: ["0.9M/g_command", "0.3M/roll"]   # or: all (the 28 healthy cases)
failure_times_s: [1.0, 2.5]              # s of run time
detection_delays_s: [0.0, 0.1]           # s from the failure to the gain swap
policies: [keep, reset, bumpless]        # the integrator at the swap
failure_kinds: [floating]                # floating, stuck, partial
failed_surface: right_tail
seeds: [0]                               # more than one needs turbulence or sensor_noise
turbulence: null                         # light, moderate, severe; null: still air
sensor_noise: null                       # a profile of config/disturbances.yaml; null: perfect sensors
computation_delays_s: [0.0]              # s from the sample to the surface command
limits: false                            # Table 3-1 position and rate limits
duration_s: null                         # s; null: each case's default

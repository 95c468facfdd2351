# The reconfiguration envelope (issue 12, item 4):
#   afti-fcs sweep --spec config/sweeps/envelope.yaml --out out/envelope
#   afti-fcs envelope-report out/envelope --latencies out/fdi_study/fdi_study.json
# 28 cases x 4 failure instants x 14 detection delays x 3 policies = 4,704 runs of the thesis' failure.
# What a run is judged by: afti_fcs/core/reconfiguration_envelope.py. Keys: afti_fcs/sweep/spec.py.

# Every healthy thesis case (4 flight conditions x 7 maneuvers, Tables 5-1..5-14 and D).
cases: all

# Failure instants during the maneuver, where a late swap costs most (the surfaces are away from trim):
# 0.2 s is inside every command's first ramp (ramps 0.2-0.5 s, Table 4-1); 0.6 s just past the step
# commands' ramps (g-command 0.4 s, sideforce 0.5 s), the pulses on their plateau; 1.0 s the failure
# survey's instant (afti_fcs/core/failure_survey.py); 1.4 s where the 1 s pulses end their plateau or
# ramp back (pitch pointing, translations, yaw pointing) and mid-roll (3 s pulse). Latest swap:
# 1.4 + 1.0 = 2.4 s, at least 3.6 s before a record ends (6 s, or the command's end + 4 s), so criterion
# (c)'s 3 s settling window is always inside the record.
failure_times_s: [0.2, 0.6, 1.0, 1.4]

# 0 to 1 s: every 20 ms (one sample, T = 0.02 s) up to 120 ms, where the detection study's latencies
# lie (p50-p95 20-120 ms over its failure modes; the thesis' failure at 0.9M, p50 / p95 / max:
# GLR 20 / 20 / 140 ms, MMAE 60 / 60 / 420 ms, config/detection.yaml), then coarser to 1 s. Every value
# is a whole number of samples, so each delay is a distinct swap instant. The study's slowest detections
# (up to 1.7 s, other failure modes) lie beyond: there the report says "unknown" when d* is the lower
# bound 1000 ms, and "no" when a shorter delay already fails.
detection_delays_s: [0.0, 0.02, 0.04, 0.06, 0.08, 0.1, 0.12, 0.16, 0.2, 0.3, 0.4, 0.5, 0.7, 1.0]

# All three integrator policies at the swap (afti_fcs/core/controller.py IntegratorPolicy): keep (z carries
# over, u jumps), reset (z = 0) and bumpless (the integral command continuous).
policies: [keep, reset, bumpless]

# The thesis' failure: the right horizontal tail floating free (Eq. 2-41, Ch. II-2).
failure_kinds: [floating]
failed_surface: right_tail

# The thesis' runs: still air, perfect sensors (Eslinger's runs are noise-free), one seed suffices.
seeds: [0]
turbulence: null
sensor_noise: null

# The thesis' assumption: the command acts at the sample it is computed from (Appendix A).
computation_delays_s: [0.0]

# The thesis' linear loop, no Table 3-1 limits: criterion (a) then asks whether the surfaces would have
# needed more than Table 3-1 gives them, rather than letting saturation hide it.
limits: false

# Each case's default record: the command's end + 4 s, at least 6 s (afti_fcs/core/runs.py).
duration_s: null

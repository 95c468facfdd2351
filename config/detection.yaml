# Failure detection and isolation (FDI): tunables of afti_fcs/core/detection (read by detector.py).
# Eslinger (1984) has no detector (its failure is announced); every number below carries its reasoning.
#
# Both methods run on the same exact models (hypotheses.py): the sampled aircraft, the discrete Dryden
# shaping filter as states, R from the sensor profile, the deflections known from the commands through
# the detector's own actuator model (surface position sensors only where the user says the aircraft
# has them: make_detector(surface_sensors=True), six more rows of the measurement). On healthy data
# the healthy filter's normalised innovation squared averages 14.2 for 14 measurements (8 runs, 0.9M,
# moderate turbulence, tactical IMU), so the likelihoods below are the data's, not a guess.
#
# Default: glr, chosen by the study (/tmp script, not in the repo): the seven thesis maneuvers, moderate
# turbulence, tactical IMU, no reconfiguration before the declaration. At 0.9M: 350 healthy runs, 210 with
# the right tail floating at 2 s, 280 with each of the 20 modes at a random time in 0.5..4 s; 0.3M, 0.6M,
# 1.6M: 70 + 70 + 140 each. Neither method false-alarmed (560 healthy runs; 70 more with Table 3-1
# limits). Floating right tail at 0.9M, latency p50 / p95 / max: GLR 0.02 / 0.02 / 0.14 s (declared at the
# first sample after the failure acts), MMAE 0.06 / 0.06 / 0.42 s. Isolation: GLR 489/490 at 0.9M, every
# miss a look-alike (a tail floating as it crossed within 0.4 deg of trim taken for stuck there); MMAE
# 488/490 and, at 0.6M, 9 of 140 wrong including wrong surfaces (a left tail stuck at -4.9 deg isolated as
# the right). GLR's threshold also has a false-alarm bound (below). MMAE's one advantage: it shrugs off a
# turbulence model that is too mild (severe turbulence, moderate model: MMAE 0/70 false alarms, GLR 13/70),
# so build the detector for the severest turbulence expected (a severe-tuned GLR in moderate turbulence:
# 0/21 false alarms, latency p95 0.04 s).
default_method: glr

glr:
  # h: log-likelihood ratio against healthy to declare. Under healthy data exp(statistic) of one
  # (failure, onset) is a martingale, so P(it ever reaches h) <= e^-h (Ville); a run of n samples tests
  # at most 41 tests x n onsets (the 20 failures, a partial one once per grid loss: partial_losses
  # below): P(false alarm per run) <= 41 n e^-h = 2.8e-7 for a 10 s run (n = 500) at h = 25, 1.0e-4
  # per flight hour (n = 180,000). The bound is loose (the tests are
  # correlated): the healthy maximum over a whole run has median 4.4, p95 6.8, max 8.7 in 350 runs at
  # 0.9M (0.3M..1.6M alike), a tail ~ 40 e^-x, i.e. ~1e-9 per run at 25. The margin of ~16 over the
  # worst healthy run is kept for what the exact-model bound does not cover (model error). Cost: a
  # floating surface is declared at the first sample when |delta| >= sqrt(2 h / [D_j;B_j]' S^-1 [D_j;B_j]),
  # 0.12 deg for the right tail at 0.9M (0.45 deg at 0.3M, 0.46 at 0.6M, 0.07 at 1.6M).
  threshold: 25.0
  # Lead of the declared failure over every other: their own log-likelihood ratio, so a wrong
  # isolation at the declaration has probability <= e^-7 ~ 1e-3 per competitor test (Ville again; a
  # partial competitor is one test per grid loss).
  isolation_margin: 7.0
  # Onsets tested: the last 50 periods (1 s). A floating surface at trim shows nothing until it is
  # commanded away; the onset that matters is then the latest one before it moves, within the window.
  # Above the threshold the window stops sliding until the failure is isolated.
  window_samples: 50
  # Once the surface is isolated but its kinds are not, two cases. Floating, and stuck within the trim
  # resolution of trim (the jam whose one-sample signature reaches the isolation margin: 0.04-0.25 deg for
  # the tails, 0.21-0.95 deg for the flaperons without surface sensors), are one aircraft in the thesis'
  # model (Eq. 2-41: floating is held at trim): declared floating at once, with both kinds' posterior.
  # Surface sensors separate the two, slowly (a stuck surface reads its jam, a floating one its trim):
  # with them the resolution is what the 26 samples of the wait below tell together, 1 / sqrt(26) of the
  # one-sample one (0.007-0.03 deg for the tails, 0.03-0.04 deg for the flaperons). With the one-sample
  # resolution there, the full study named 8 of its 1512 failed runs floating that this names stuck, in
  # 0.06-0.16 s.
  # Other kinds (a flaperon at 25 % against floating, a tail stuck at 2.2 deg against partial) separate
  # as the surface is commanded: wait up to 25 samples (0.5 s) for the margin, then declare the leading
  # kind with its lower confidence. 5 samples (the first choice) named 3 of 1512 such runs the wrong kind
  # in the full study (a flaperon at 25 % floating, twice; a tail stuck at 2.2 deg partial); 15 named them
  # right, one with posterior 0.70; 25 all with posterior >= 0.99. The thesis failure's worst latency fell
  # (260 -> 160 ms: a tail floating near trim no longer waits out the 5 samples). Floating and stuck both
  # mean the controller must drop the surface.
  kind_wait_samples: 25
  # Losses of effectiveness nu = 1 - e a partial failure is tested at: its statistic is the largest of
  # these simple likelihood ratios, so each counts in the bound above (20 failures + 3 more grid losses
  # for each of the 7 partial ones = 41 tests: 41 n e^-h = 2.8e-7 per 10 s run at h = 25). One loss
  # (0.5, the first choice) isolates a partial failure only near it: at 80 % effectiveness (nu = 0.2)
  # its own statistic is negative, and at 0.9M g-command a tail was taken for a flaperon stuck, a
  # flaperon for a tail, the rudder for the canard. Between neighbouring losses g1 < g2 a true loss keeps
  # at least 4 g1 g2 / (g1 + g2)^2 of its best statistic: 82 % from 0.1 to 0.25, 89 % to 0.5, 96 % to
  # 0.75, and 94 % at nu = 1 (where the floating test, a kind of its own, fits fully). A loss below
  # 0.1 (a surface at 90 % or more) is seen late or not at all. At the declaration the loss is
  # estimated (a / b) and the detection names that effectiveness (GLR; MMAE names its hypothesis').
  partial_losses: [0.1, 0.25, 0.5, 0.75]

mmae:
  # Lower bound of every probability (so a ruled-out hypothesis can come back). With restarts from the
  # healthy estimate, a failure's log-odds climbs from log(floor) by one-step log-likelihood ratios, a
  # martingale under healthy data: each climb to declare_probability has probability <= floor / 0.99,
  # one climb per sample per hypothesis: <= 20 x 500 x 1e-10 = 1e-6 per 10 s run. Healthy runs reach
  # a failure probability of 10^-5.8 at most (350 runs at 0.9M).
  probability_floor: 1.0e-10
  declare_probability: 0.99
  # Consecutive samples at declare_probability: 3 (0.06 s). Longer (10) fixes some stuck-surface
  # mis-isolations but costs 0.2 s on every declaration.
  confirm_samples: 3
  # Random walk of a jammed deflection in its filter, rad/sqrt(s): 1e-3 moves it 0.006 deg per sample,
  # enough to settle a jam the restarts handed over a few samples late; 1e-4 and 1e-2 were no better.
  stuck_walk_rad_per_sqrt_s: 1.0e-3

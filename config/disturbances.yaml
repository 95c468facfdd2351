# Atmospheric turbulence (Dryden, MIL-F-8785C) and sensor noise for the AFTI/F-16 loop.
# Read by afti_fcs/core/turbulence.py (section "dryden") and afti_fcs/core/sensors.py
# (section "sensors"). Eslinger (1984) has neither: every number below carries its own source,
# or the reasoning where no source was found.
dryden:
  source: "MIL-F-8785C, Military Specification: Flying Qualities of Piloted Airplanes, 5 Nov 1980, Sec. 3.7.2 (Dryden form), Fig. 7 (medium/high-altitude intensity vs altitude and probability of exceedance), Figs. 10-11 (low altitude)"
  # Medium/high altitude (h >= 2000 ft): L_u = L_v = L_w = 1750 ft in MIL-F-8785C's Dryden form
  # (sigma^2 L/pi (1 + 3 (L Omega)^2)/(1 + (L Omega)^2)^2 for v and w). MIL-HDBK-1797 writes the
  # same spectra with L_v = L_w = 875 ft and 2L in the formulas: L_u = 2 L_v = 2 L_w = 1750 ft.
  # Cited in JSBSim FGWinds.cpp ("MIL-F-8785c, Sec. 3.7.2.1, p. 48") and MathWorks' Dryden block doc.
  high_altitude_scale_length_ft: 1750.0
  low_altitude_max_ft: 1000.0     # MIL-F-8785C low-altitude model below 1000 ft (Figs. 10, 11)
  high_altitude_min_ft: 2000.0    # table model above 2000 ft; linear interpolation in between (JSBSim FGWinds.cpp does the same)
  min_altitude_ft: 10.0           # the low-altitude formulas are clipped at 10 ft (JSBSim FGWinds.cpp "clip height functions at 10 ft")
  # Low altitude: sigma_w = 0.1 W_20, with W_20 the wind speed at 20 ft: 15 kt light, 30 kt moderate,
  # 45 kt severe (MIL-F-8785C Sec. 3.7.2.2 as quoted by MathWorks' Dryden block documentation;
  # the Modelica DrydenContinuousTurbulence example quotes the 30 kt of "medium" turbulence).
  wind_at_20ft_kt: {light: 15.0, moderate: 30.0, severe: 45.0}
  # Probability of exceedance of the high-altitude intensity for each severity: light 1e-2,
  # moderate 1e-3, severe 1e-5 (MathWorks' Dryden block doc; JSBSim FGWinds.h "3=light,
  # 4=moderate, 6=severe" on the rows below, which are POE 2e-1, 1e-1, 1e-2, 1e-3, 1e-4, 1e-5, 1e-6).
  severity_poe: {light: 1.0e-2, moderate: 1.0e-3, severe: 1.0e-5}
  # Default severity: moderate. The intensity it gives is exceeded only 0.1 % of the flight time
  # at that altitude, so a failure detector that does not false-alarm in it holds in 99.9 % of
  # flight; light (1 %) would flatter the detector, severe (1e-5) is a structural-loads and
  # controllability case to run on purpose.
  default_severity: moderate
  # MIL-F-8785C Fig. 7: sigma_u = sigma_v = sigma_w (ft/s, rms) vs altitude (ft), one row per
  # probability of exceedance. Digitised values as carried by JSBSim src/models/atmosphere/FGWinds.cpp
  # (POE_Table, "this is Figure 7 from p. 49 of MIL-F-8785C") and, identically, by code generated
  # from MathWorks' Aerospace Blockset Dryden block ("Medium/High Altitude Intensity" lookup,
  # h_vec / sigma_vec). Interpolated linearly in altitude, as both do.
  intensity_table:
    altitude_ft: [500.0, 1750.0, 3750.0, 7500.0, 15000.0, 25000.0, 35000.0, 45000.0, 55000.0, 65000.0, 75000.0, 80000.0]
    sigma_fps:
      - {poe: 2.0e-1, values: [3.2, 2.2, 1.5, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]}
      - {poe: 1.0e-1, values: [4.2, 3.6, 3.3, 1.6, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]}
      - {poe: 1.0e-2, values: [6.6, 6.9, 7.4, 6.7, 4.6, 2.7, 0.4, 0.0, 0.0, 0.0, 0.0, 0.0]}
      - {poe: 1.0e-3, values: [8.6, 9.6, 10.6, 10.1, 8.0, 6.6, 5.0, 4.2, 2.7, 0.0, 0.0, 0.0]}
      - {poe: 1.0e-4, values: [11.8, 13.0, 16.0, 15.1, 11.6, 9.7, 8.1, 8.2, 7.9, 4.9, 3.2, 2.1]}
      - {poe: 1.0e-5, values: [15.6, 17.6, 23.0, 23.6, 22.1, 20.0, 16.0, 15.1, 12.1, 7.9, 6.2, 5.1]}
      - {poe: 1.0e-6, values: [18.7, 21.5, 28.4, 30.2, 30.7, 31.0, 25.2, 23.1, 17.5, 10.7, 8.4, 7.2]}

sensors:
  # Per-sensor white Gaussian noise (std), constant bias and quantisation step (0 = none), in the
  # thesis' units: y = (u ft/s, A_np g, q rad/s, A_yp g, p rad/s, r rad/s); x1dot = the state
  # rates (theta_dot rad/s, u_dot ft/s^2, alpha_dot rad/s, q_dot rad/s^2, phi_dot rad/s,
  # beta_dot rad/s, p_dot rad/s^2, r_dot rad/s^2).
  #
  # Sources and reasoning. No published AFTI/F-16 or VISTA F-16 noise figures were found (the
  # AFIT MMAE papers, Menke & Maybeck 1995 and Eide & Maybeck 1996, were reachable only as
  # abstracts). The rate-gyro and accelerometer levels are those of "Designing Stipulated Gains of
  # Aircraft Stability and Control Augmentation Systems for Semiglobal Trajectories Tracking",
  # ISRN (Hindawi) 2014, article 409408, Table 3 "Magnitude of sensor noise standard deviations":
  # rate gyros 0.14 deg/s, accelerometers 0.98 ft/s^2. The same table gives 11 ft/s for an
  # airspeed indicator; that is a gauge's total error, not sample-to-sample scatter of a digital
  # air-data computer, and as white noise at 50 Hz it would drive thrust (K0 gain ~1 on u) far
  # beyond its range, so u uses a reasoned 1 ft/s (about 0.6 kt) instead.
  # Quantisation (reasoning, not sourced): a 14-bit A/D over each sensor's full scale: rate gyros
  # +/-400 deg/s (the roll command reaches 308 deg/s, Table 5-7) -> 2*6.981/2^14 = 8.52e-4 rad/s;
  # accelerometers +/-10 g (9 g is commanded, Table 5-1) -> 20/2^14 = 1.22e-3 g; u as the
  # 0.0625 kt LSB of an ARINC 429 true-airspeed word (label 210, 15 bits over 2048 kt; quoted from
  # memory of the standard, not checked here) = 0.1055 ft/s. Biases are zero (calibrated sensors);
  # set them per profile to study bias.
  # The state rates are not sensed directly: theta_dot ~ q and phi_dot ~ p (level flight) carry the
  # gyro noise; u_dot the longitudinal accelerometer's 0.98 ft/s^2; alpha_dot ~ q - A_z/V and
  # beta_dot ~ A_y/V - r combine a gyro and an accelerometer divided by V_T, taken at 0.3M
  # (334.9 ft/s, the worst case): sqrt(2.443e-3^2 + (0.98/334.9)^2) = 3.81e-3 rad/s. The angular
  # accelerations q_dot, p_dot, r_dot (fed back through M, Eq. 3-3) would be derived by
  # differencing a gyro over a 0.1 s baseline (5 samples at 50 Hz, a smoothed derivative well
  # above the 3 rad/s short period): sqrt(2) * 2.443e-3 / 0.1 = 3.455e-2 rad/s^2 (1.98 deg/s^2),
  # modelled as white. The x1dot values are computed in software: no quantisation.
  # That is the profile "mems": consumer-grade MEMS levels, a stress case. Through Porter's
  # high-gain law (u = K0 e / T: 52 dT per ft/s of u error at 0.9M, Table 5-1) its u and u_dot
  # noise drives thrust far past its range, so it is not the default.
  #
  # "default": a tactical-grade strapdown IMU, the Honeywell HG1700 (spec sheet as quoted by the
  # NavToolkit ImuModel hg1700_model, is4s.github.io/NavToolkit: gyro angle random walk
  # 0.125 deg/sqrt(hr), accelerometer velocity random walk 0.065 ft/s/sqrt(hr), 1 sigma). A rate
  # averaged over one frame T = 0.02 s has std ARW/sqrt(T) = (0.125/60)/sqrt(0.02) = 0.01473 deg/s
  # = 2.571e-4 rad/s; an acceleration VRW/sqrt(T) = (0.065/60)/sqrt(0.02) = 7.660e-3 ft/s^2
  # = 2.379e-4 g. The state rates are formed as above: alpha_dot, beta_dot
  # sqrt(2.571e-4^2 + (7.660e-3/334.9)^2) = 2.581e-4 rad/s; q_dot, p_dot, r_dot
  # sqrt(2) * 2.571e-4 / 0.1 = 3.636e-3 rad/s^2. u (reasoning): the flight computer's u is the
  # INS velocity blended with air data; the INS part scatters by only VRW sqrt(T) = 1.5e-4 ft/s
  # from sample to sample, so 0.01 ft/s leaves room for the air-data blend. No quantisation (the
  # IMU's digital words resolve far below these levels). Biases zero.
  #
  # Surface position sensors ("surfaces", rad; read only where the aircraft is said to have them:
  # the detector's surface_sensors option). Reasoning, no source found: each surface's position
  # transducer (an LVDT/RVDT at the hinge) is digitised by a 12-bit converter over the surface's
  # full travel of Table 3-1: tails +/-25 deg -> 50/4096 deg = 2.131e-4 rad; flaperons +/-20 deg ->
  # 1.704e-4 rad; rudder +/-30 deg -> 2.557e-4 rad; canards +/-27 deg -> 2.301e-4 rad. The white
  # noise std 0.05 deg = 8.727e-4 rad (about four steps) allows for demodulator noise and linkage
  # play. The same in every profile but "off": the sensor is the surface's, not the IMU's.
  # A surface sensor reads the surface: a stuck one its frozen deflection, a floating one 0, its trim
  # (the thesis' floating tail makes no force perturbation: afti_fcs/core/plant.py sensed_surfaces).
  default:
    y:
      u: {std: 0.01, bias: 0.0, quantum: 0.0}
      A_np: {std: 2.379e-4, bias: 0.0, quantum: 0.0}
      q: {std: 2.571e-4, bias: 0.0, quantum: 0.0}
      A_yp: {std: 2.379e-4, bias: 0.0, quantum: 0.0}
      p: {std: 2.571e-4, bias: 0.0, quantum: 0.0}
      r: {std: 2.571e-4, bias: 0.0, quantum: 0.0}
    x1dot:
      theta_dot: {std: 2.571e-4, bias: 0.0, quantum: 0.0}
      u_dot: {std: 7.660e-3, bias: 0.0, quantum: 0.0}
      alpha_dot: {std: 2.581e-4, bias: 0.0, quantum: 0.0}
      q_dot: {std: 3.636e-3, bias: 0.0, quantum: 0.0}
      phi_dot: {std: 2.571e-4, bias: 0.0, quantum: 0.0}
      beta_dot: {std: 2.581e-4, bias: 0.0, quantum: 0.0}
      p_dot: {std: 3.636e-3, bias: 0.0, quantum: 0.0}
      r_dot: {std: 3.636e-3, bias: 0.0, quantum: 0.0}
    surfaces:
      left_tail: {std: 8.727e-4, bias: 0.0, quantum: 2.131e-4}
      right_tail: {std: 8.727e-4, bias: 0.0, quantum: 2.131e-4}
      left_flaperon: {std: 8.727e-4, bias: 0.0, quantum: 1.704e-4}
      right_flaperon: {std: 8.727e-4, bias: 0.0, quantum: 1.704e-4}
      rudder: {std: 8.727e-4, bias: 0.0, quantum: 2.557e-4}
      canard: {std: 8.727e-4, bias: 0.0, quantum: 2.301e-4}
  mems:
    y:
      u: {std: 1.0, bias: 0.0, quantum: 0.1055}
      A_np: {std: 0.03043, bias: 0.0, quantum: 0.00122}   # 0.98 ft/s^2 / 32.2
      q: {std: 2.443e-3, bias: 0.0, quantum: 8.52e-4}     # 0.14 deg/s
      A_yp: {std: 0.03043, bias: 0.0, quantum: 0.00122}
      p: {std: 2.443e-3, bias: 0.0, quantum: 8.52e-4}
      r: {std: 2.443e-3, bias: 0.0, quantum: 8.52e-4}
    x1dot:
      theta_dot: {std: 2.443e-3, bias: 0.0, quantum: 0.0}
      u_dot: {std: 0.98, bias: 0.0, quantum: 0.0}
      alpha_dot: {std: 3.81e-3, bias: 0.0, quantum: 0.0}
      q_dot: {std: 3.455e-2, bias: 0.0, quantum: 0.0}
      phi_dot: {std: 2.443e-3, bias: 0.0, quantum: 0.0}
      beta_dot: {std: 3.81e-3, bias: 0.0, quantum: 0.0}
      p_dot: {std: 3.455e-2, bias: 0.0, quantum: 0.0}
      r_dot: {std: 3.455e-2, bias: 0.0, quantum: 0.0}
    surfaces:
      left_tail: {std: 8.727e-4, bias: 0.0, quantum: 2.131e-4}
      right_tail: {std: 8.727e-4, bias: 0.0, quantum: 2.131e-4}
      left_flaperon: {std: 8.727e-4, bias: 0.0, quantum: 1.704e-4}
      right_flaperon: {std: 8.727e-4, bias: 0.0, quantum: 1.704e-4}
      rudder: {std: 8.727e-4, bias: 0.0, quantum: 2.557e-4}
      canard: {std: 8.727e-4, bias: 0.0, quantum: 2.301e-4}
  "off":   # quoted: a bare off is the boolean false in YAML 1.1
    y:
      u: {std: 0.0, bias: 0.0, quantum: 0.0}
      A_np: {std: 0.0, bias: 0.0, quantum: 0.0}
      q: {std: 0.0, bias: 0.0, quantum: 0.0}
      A_yp: {std: 0.0, bias: 0.0, quantum: 0.0}
      p: {std: 0.0, bias: 0.0, quantum: 0.0}
      r: {std: 0.0, bias: 0.0, quantum: 0.0}
    x1dot:
      theta_dot: {std: 0.0, bias: 0.0, quantum: 0.0}
      u_dot: {std: 0.0, bias: 0.0, quantum: 0.0}
      alpha_dot: {std: 0.0, bias: 0.0, quantum: 0.0}
      q_dot: {std: 0.0, bias: 0.0, quantum: 0.0}
      phi_dot: {std: 0.0, bias: 0.0, quantum: 0.0}
      beta_dot: {std: 0.0, bias: 0.0, quantum: 0.0}
      p_dot: {std: 0.0, bias: 0.0, quantum: 0.0}
      r_dot: {std: 0.0, bias: 0.0, quantum: 0.0}
    surfaces:
      left_tail: {std: 0.0, bias: 0.0, quantum: 0.0}
      right_tail: {std: 0.0, bias: 0.0, quantum: 0.0}
      left_flaperon: {std: 0.0, bias: 0.0, quantum: 0.0}
      right_flaperon: {std: 0.0, bias: 0.0, quantum: 0.0}
      rudder: {std: 0.0, bias: 0.0, quantum: 0.0}
      canard: {std: 0.0, bias: 0.0, quantum: 0.0}

# AFTI/F-16 data common to all flight conditions: Eslinger (1984) Table C-1,
# List of Symbols (g), Eq. 2-21 text (l_x), Eqs. 2-38/2-39 and Secs. II-2 / III-3 (actuators,
# thrust lag), Table 3-1 (surface limits).
source: "Eslinger, R. A., Multivariable Control Law Design for the AFTI/F-16 with a Failed Control Surface, M.S. thesis AFIT/GE/ENG/84D-28, Air Force Institute of Technology, December 1984"
geometry:            # Table C-1
  S_ft2: 300.0       # wing reference area
  c_ft: 11.32        # wing mean aerodynamic chord (printed "cord")
  b_ft: 30.0         # wing span
  W_lbf: 21018.0     # printed 21,018.0 lbs
  m_slug: 652.73     # = W/g = 21018/32.2
  Ix_slugft2: 10033.4   # printed 10,033.4 "ft^2": unit is an OCR/typo for slug ft^2 (moment of inertia)
  Iy_slugft2: 53876.3   # printed 53,876.3 "ft^2": unit is an OCR/typo for slug ft^2
  Iz_slugft2: 61278.4   # printed 61,278.4 "ft^2": unit is an OCR/typo for slug ft^2
  Ixz_slugft2: 282.132  # printed 282.132 "ft^2": unit is an OCR/typo for slug ft^2 (product of inertia)
  g_fps2: 32.2        # List of Symbols: "Gravity constant (32.2 ft/sec^2)"
  lx_ft: 13.95        # Eq. 2-21 text: CG to pilot station along x-axis
actuators:
  fourth_order: {gain_poles: [20.2, 144.8], omega_n: 71.4, zeta: 0.736}   # Eq. 2-38: (20.2)(144.8)(71.4)^2 / ((s+20.2)(s+144.8)[s^2 + 2(0.736)(71.4)s + 71.4^2])
  second_order: {plant_pole: 20.0, external_pole: 72.0}                     # Eq. 2-39 (20)(72)/((s+20)(s+72)): 20/(s+20) in the plant (Ch. II), 72/(s+72) external in MULTI (III-3)
  thrust: {plant_pole: 1.0, external_pole: 1000.0}                          # Ch. II engine lag 1/(s+1) in the plant; III-3 external 1000/(s+1000) (approximates unity)
limits:              # Table 3-1 (degrees, degrees/second); position limits printed as +/-; rate = "No Load Rate Limit"; Source (4:93)
  elevator: {position_deg: 25.0, rate_deg_s: 60.0}
  flaperon: {position_deg: 20.0, rate_deg_s: 52.0}
  rudder: {position_deg: 30.0, rate_deg_s: 120.0}
  canard: {position_deg: 27.0, rate_deg_s: 100.0}

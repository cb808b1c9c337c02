# GARBI (paper section 3.1): the vehicle file read by the dynamics model (dynamics:, thrusters:),
# the state sensors (hull:, bottle:) and the sonar. Keys and units: components/dynamics/dynamics/
# vehicle_params.h.
#
# Frames: {G} origin at the centre of the envelope box, x forward, y starboard, z down; {E} NED.
# Known data (paper): 150 kg, 1.3 m long, 0.9 m high, 0.7 m wide, 3 knots = 1.543 m/s top speed,
# 2 horizontal thrusters (x), 2 vertical (z), an optional lateral one (y), passively stable in roll
# and pitch. Everything else below is derived here, each number with its source; rho = 1025 kg/m^3
# (sea water) and g = 9.81 m/s^2 throughout. The dynamics treat the mass as constant (the air the
# servo-pressurisation moves from the bottle into the hull, ~1 kg at 100 m, is neglected).
name: garbi
description: GARBI underwater robot (paper section 3.1), 4 thrusters, passively stable in roll and pitch
# Maximum operating depth: "an ROV for exploration in waters up to a depth of 200 meters" (paper).
# A mission or a set-point schedule deeper than this fails `devre check` at its line.
max_depth_m: 200
dynamics:
  dimensions_m: [1.3, 0.7, 0.9]          # L, W, H (paper)
  mass_kg: 150                           # paper
  # Homogeneous box about its centre: Ixx = m/12 (W^2 + H^2) = 12.5 * 1.30 = 16.25,
  # Iyy = m/12 (L^2 + H^2) = 12.5 * 2.50 = 31.25, Izz = m/12 (L^2 + W^2) = 12.5 * 2.18 = 27.25.
  # Symmetric about xz and (nearly) yz, so the products of inertia are taken as zero.
  inertia_kgm2: [16.25, 31.25, 27.25]
  # Centre of buoyancy at the centre of the envelope (displaced volume symmetric about the origin),
  # centre of gravity BG = 0.10 m below it (bottle, batteries and thrusters low in the frame, the
  # air-filled hull high): the passive roll/pitch stability of the paper. BG is set by pitch at
  # speed: the Munk moment of the added mass (C_A) turns the nose away from the flow with a
  # stiffness (Z_wdot - X_udot) U^2 = (76.8 - 40.6) * 1.543^2 = 86 N m/rad at 3 knots, which the
  # righting moment W BG must exceed. BG = 0.06 m (88 N m/rad) would leave no margin; 0.10 m gives
  # W BG = 1471.5 * 0.10 = 147 N m/rad, 1.7 times the Munk stiffness at top speed. Roll period
  # 2 pi sqrt((Ixx + K_pdot) / (W BG)) = 2.1 s, pitch period (Iyy + M_qdot) 2.9 s.
  cog_m: [0.0, 0.0, 0.10]
  cob_m: [0.0, 0.0, 0.0]
  # Slightly positive: B = rho g V = 1025 * 9.81 * 0.1468 = 1476.1 N vs W = 150 * 9.81 = 1471.5 N,
  # net +4.6 N, so the vehicle surfaces with the thrusters off; its rise speed, from
  # Z_w w + Z_ww w^2 = 4.6, is 0.056 m/s.
  displaced_volume_m3: 0.1468
  water_density_kgm3: 1025
  gravity_mps2: 9.81
  # Added mass of an equivalent ellipsoid: the envelope's proportions (semi-axes in the ratio
  # 0.65 : 0.35 : 0.45) scaled to the displaced volume 0.1468 m^3, i.e. the closed, air-filled
  # body the flow goes round (the frame, thrusters and arms around it add drag, little added
  # mass): semi-axes a, b, c = 0.455, 0.245, 0.315 m, fluid mass m_f = rho V = 150.5 kg
  # (Lamb, Hydrodynamics, 1932, sec. 114-115; Imlay, DTMB report 1528, 1961). With the shape
  # integrals
  #   alpha0 = a b c Int_0^inf dl / ((a^2 + l) Delta), Delta = sqrt((a^2 + l)(b^2 + l)(c^2 + l)),
  # and beta0, gamma0 likewise with b^2, c^2 (numerically 0.4250, 0.8992, 0.6758; sum 2):
  #   -X_udot = alpha0 / (2 - alpha0) m_f = 0.270 m_f = 40.6 kg
  #   -Y_vdot = beta0 / (2 - beta0) m_f   = 0.817 m_f = 122.9 kg
  #   -Z_wdot = gamma0 / (2 - gamma0) m_f = 0.510 m_f = 76.8 kg
  #   -K_pdot = m_f/5 (b^2 - c^2)^2 (gamma0 - beta0) / (2 (b^2 - c^2) + (b^2 + c^2)(beta0 - gamma0))
  #           = 0.24 kg m^2
  #   -M_qdot, -N_rdot: the same with (a, b, c) and (alpha0, beta0, gamma0) exchanged cyclically:
  #           0.63, 1.84 kg m^2
  added_mass: [40.6, 122.9, 76.8, 0.24, 0.63, 1.84]
  # Damping, Fossen's form per axis: linear + quadratic + lift, D(nu_r) diagonal with
  #   D_ii = damping_linear_i + damping_quadratic_i |nu_r,i| + damping_lift_i |u_r|.
  #
  # Quadratic terms from drag coefficients, 0.5 rho C_d A (Hoerner, Fluid-Dynamic Drag, 1965):
  #   sway, heave: rounded box section in cross flow, C_d = 0.6 on L H = 1.17 and L W = 0.91 m^2
  #          -> Y_vv = 359.8, Z_ww = 279.8
  #   roll, pitch, yaw: strip theory, the same C_d = 0.6 on each face, 0.5 rho C_d h Int |s|^3 ds:
  #          K_pp = 0.5 rho C_d L (W^4 + H^4)/32 = 11.2, M_qq = 0.5 rho C_d W (L^4 + H^4)/32 = 23.6,
  #          N_rr = 0.5 rho C_d H (L^4 + W^4)/32 = 26.8
  #   surge: from the top speed, below.
  # Linear terms: the ratio linear / quadratic of each axis is a crossover speed U_c (below it
  # the linear term dominates). U_c is taken from a published open-frame vehicle of the same
  # kind, the BlueROV2 Heavy (von Benzon, Sorensen, Uth, Ouerdane, Zimmermann, "An open-source
  # benchmark simulator: control of a BlueROV2 underwater robot", J. Mar. Sci. Eng. 10, 1898,
  # 2022): X_u 4.03, Y_v 6.22, Z_w 5.18, K_p = M_q = N_r 0.07; X_uu 18.18, Y_vv 21.66, Z_ww 36.99,
  # K_pp = M_qq = N_rr 1.55, so U_c = 0.222, 0.287, 0.140 m/s and 0.0452 rad/s. It is 0.457 m
  # long, GARBI 1.3 m: geometric scale lambda = 2.845. Drag regimes are kept under Froude
  # similarity, where speeds scale with sqrt(lambda) and rates with 1/sqrt(lambda):
  #   U_c = 0.374 (surge), 0.484 (sway), 0.236 m/s (heave), 0.0268 rad/s (rotations)
  #   Y_v = 359.8 * 0.484 = 174.3, Z_w = 279.8 * 0.236 = 66.1, N_r = 26.8 * 0.0268 = 0.718
  # Surge: both horizontal thrusters at full speed give 2 * 81 = 162 N (thrusters below) and the
  # top speed is U = 1.543 m/s (3 knots, paper): X_uu (U^2 + U_c U) = 162 gives X_uu = 54.77 and
  # X_u = 54.77 * 0.374 = 20.48 (check: 20.48 U + 54.77 U^2 = 162.0 at U = 1.543). X_uu is C_d =
  # 0.17 on the frontal area W H = 0.63 m^2, a faired bow past the drag crisis (Hoerner: 0.1-0.3;
  # Re = U W / nu = 9e5).
  # Roll and pitch keep a small-amplitude damping ratio zeta = 0.25, typical of free-decay tests of
  # ROVs with thrusters and appendages (the crossover rule would give zeta ~ 0.003):
  # K_p = 2 zeta sqrt(W BG (Ixx + K_pdot)) = 0.5 sqrt(147.15 * 16.49) = 24.6,
  # M_q = 0.5 sqrt(147.15 * 31.88) = 34.2 N m s/rad.
  # Lift (damping that grows with the surge speed and vanishes at rest): slender-body theory of
  # the cross-flow lift, C_L_beta = pi/2 * aspect ratio per rad, on the side area L H = 1.17 m^2
  # (aspect ratio H^2 / (L H) = 0.69, C_L_beta = 1.087) and the plan area L W = 0.91 m^2 (0.54,
  # 0.846), with strip theory for the moments of a rotating hull (the lift of each strip at its
  # lever arm):
  #   Y_uv = 0.5 rho C_L_beta L H = 652.1 kg/m        N_ur = 0.5 rho C_L_beta H L^3 / 12 = 91.8 kg m
  #   Z_uw = 0.5 rho C_L_alpha L W = 394.5 kg/m       M_uq = 0.5 rho C_L_alpha W L^3 / 12 = 55.6 kg m
  # The box is fore-aft symmetric, so the lift acts at mid length: no N_uv or M_uw moment, and the
  # same lift opposes the cross flow when backing (hence |u_r|).
  # Directional stability: the yaw Munk moment (Y_vdot - X_udot) u v (in C_A), with no fins and no
  # restoring force in yaw, makes straight flight unstable unless, at speed U (linearised sway-yaw
  # equations),  (Y_v + Y_uv U)(N_r + N_ur U) > (m - X_udot)(Y_vdot - X_udot) U^2 = 15,686 U^2.
  # Both sides grow as U^2, so the margin is the same at every speed, 652.1 * 91.8 / 15,686 = 3.8,
  # plus the linear terms: 4.5 at 3 knots, 4.7 at 1.2 m/s, 15 at 0.1 m/s.
  # Turning (full differential thrust, 2 * 0.30 m * 81 N = 48.6 N m) with the speed U held: the
  # coupled sway-yaw steady state, the sideslip v of the turn from the sway balance
  #   (Y_v + Y_uv U) v + Y_vv v |v| = -(m - X_udot) U r
  # and its Munk moment (X_udot - Y_vdot) U v helping the turn in the yaw balance
  #   (N_r + N_ur U) r + N_rr r^2 = 48.6 + (Y_vdot - X_udot)(-v) U  (Y_vdot - X_udot = -82.3 kg):
  # 76.4 deg/s hovering; 27.5 deg/s at 1.2 m/s (v = -0.110 m/s, sideslip 5.3 deg); 22.8 deg/s at
  # 3 knots (v = -0.096 m/s, 3.6 deg). The yaw balance alone would give 22.9 and 18.4 deg/s: the
  # sideslip's Munk moment takes about a fifth off the yaw damping. Left out: the turn's heel (roll
  # couples through the CG's offset and C_RB), which adds 0.02 deg/s in the full model
  # (dynamics_test: VehicleModel.TurningRatesAtSpeedAreTheCoupledSwayYawFigures).
  damping_linear: [20.48, 174.3, 66.1, 24.6, 34.2, 0.718]
  damping_quadratic: [54.77, 359.8, 279.8, 11.2, 23.6, 26.8]
  damping_lift: [0, 652.1, 394.5, 0, 55.6, 91.8]
  current_E_mps: [0.0, 0.0, 0.0]        # still water; a scenario may set a current
  # RK4 step: the fastest modes are the sway damping at 3 knots, (m + Y_vdot) / (Y_v + Y_uv U) = 0.23 s, and the roll
  # oscillation, omega_n = 3.0 rad/s: |lambda| dt <= 0.04, far inside RK4's stability limit (2.8),
  # with a relative error ~1e-7 per period.
  dt_s: 0.01

# Thrusters: a 0.13 m ducted propeller, bollard thrust coefficient K_T = 0.35:
# k = K_T rho D^4 / (2 pi)^2 = 0.35 * 1025 * 0.13^4 / 39.5 = 2.6e-3 -> 2.5e-3 N/(rad/s)^2;
# max 180 rad/s (1719 rpm) gives k omega_max^2 = 81 N per thruster; 0 to full speed in 0.3 s
# (600 rad/s^2). Positive omega pushes the vehicle along `direction`.
# Horizontal pair aft, 0.30 m either side of the centre line, at the height of the centre of
# buoyancy: together surge, in opposition yaw (+/-0.30 m * 81 N each: 76 deg/s hovering, 22.8 deg/s at 3 knots).
# The vertical pair is fore/aft (heave and pitch) rather than port/starboard (heave and roll): the
# 0.9 m lever along the 1.3 m length gives more authority, and pitch is the axis forward motion
# disturbs (surge thrust 0.10 m above the CG, the Munk moment of the hull), while roll of this
# port/starboard symmetric vehicle is excited by nothing but sway and is passively damped.
# The optional lateral thruster (paper) is described but disabled: set enabled: true to fit it;
# it then becomes command index 4.
thrusters:
  - name: port_horizontal
    position_m: [-0.45, -0.30, 0.0]
    direction: [1.0, 0.0, 0.0]
    gain_n_per_radps2: 2.5e-3
    max_omega_radps: 180
    max_slew_radps2: 600
  - name: starboard_horizontal
    position_m: [-0.45, 0.30, 0.0]
    direction: [1.0, 0.0, 0.0]
    gain_n_per_radps2: 2.5e-3
    max_omega_radps: 180
    max_slew_radps2: 600
  - name: fore_vertical
    position_m: [0.45, 0.0, 0.0]
    direction: [0.0, 0.0, 1.0]
    gain_n_per_radps2: 2.5e-3
    max_omega_radps: 180
    max_slew_radps2: 600
  - name: aft_vertical
    position_m: [-0.45, 0.0, 0.0]
    direction: [0.0, 0.0, 1.0]
    gain_n_per_radps2: 2.5e-3
    max_omega_radps: 180
    max_slew_radps2: 600
  - name: lateral
    position_m: [0.0, 0.0, 0.10]           # through the centre of gravity: sway without roll
    direction: [0.0, 1.0, 0.0]
    gain_n_per_radps2: 2.5e-3
    max_omega_radps: 180
    max_slew_radps2: 600
    enabled: false

# Read by the state sensors (bottle pressure, paper table 1), not by the dynamics.
hull:
  volume_m3: 0.06                        # air space kept at ambient pressure by the servo system
bottle:
  volume_m3: 0.012                       # 12 l scuba bottle
  initial_pressure_bar: 200

# Read by the sonar (world service, components/world/node/sonar_component.h): the transducers, in
# the order of SonarRange.transducer. Mounts on the envelope box (1.3 x 0.7 x 0.9 m about the {G}
# origin): the bow, both sides at mid length and the belly. Cones of 15 deg full aperture (a typical
# narrow-beam echo sounder; the paper gives no figure), blanked below 0.3 m. The lateral pair is the
# one that sees a dock while circumnavigating it (paper experiment 2); the down-looking one is an
# altimeter. Error: Table 1 (sonar: mean 0, sigma 0.057 m), set in the sonar's scenario section.
sonar:
  transducers:
    - name: forward
      mount_G_m: [0.65, 0.0, 0.0]
      axis_G: [1.0, 0.0, 0.0]
      aperture_deg: 15
      min_range_m: 0.3
      max_range_m: 30
    - name: port
      mount_G_m: [0.0, -0.35, 0.0]
      axis_G: [0.0, -1.0, 0.0]
      aperture_deg: 15
      min_range_m: 0.3
      max_range_m: 30
    - name: starboard
      mount_G_m: [0.0, 0.35, 0.0]
      axis_G: [0.0, 1.0, 0.0]
      aperture_deg: 15
      min_range_m: 0.3
      max_range_m: 30
    - name: down
      mount_G_m: [0.0, 0.0, 0.45]
      axis_G: [0.0, 0.0, 1.0]
      aperture_deg: 20
      min_range_m: 0.3
      max_range_m: 30

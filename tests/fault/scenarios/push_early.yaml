# Fault-suite scenario: the push_short world with the board 0.12 m (instead of 0.25 m) in
# front of the tool tip, so one short run has free flight (the handle held 10 cm forward:
# ~9 cm/s towards the board, for link faults while moving) and, from ~3 s after arming,
# a steady 6 N push on the board (for faults while the interaction feedback is non-zero).
name: push_early
duration_s: 40
intents:
  - {start_s: 0.5, end_s: 3.5, kind: hold_displacement, axis: 0, value: 0.1, ramp_s: 0.5}
  - {start_s: 3.5, end_s: 40, kind: push, axis: 0, value: 6, ramp_s: 0.5}
world:
  wall:
    normal_W: [-1, 0, 0]
    point_W: [0.87, 0, 1.5]
    stiffness_N_per_m: 2000
    damping_Ns_per_m: 30
    mu_coulomb: 0.3
    viscous_Ns_per_m: 5
  tool:
    r_ST_S: [0.6, 0, 0]
    r_SF_S: [0.15, 0, 0]
vehicle:
  p_W: [0, 0, 1.5]
  q_WS: [1, 0, 0, 0]

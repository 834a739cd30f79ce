name: push_and_slide
duration_s: 48
intents:
  - {start_s: 1, end_s: 13, kind: hold_displacement, axis: 0, [1, 0, 0.7, 0, 0, 0], value: 6, ramp_s: 0.5}
  - {start_s: 24, end_s: 26, kind: push, axis: 0, value: 6, ramp_s: 0.5}
  - {start_s: 26, end_s: 32, kind: push, dierction: [1, 0, -0.7, 0, 0, 0], value: 6, ramp_s: 0.5}
  - {start_s: 32, end_s: 34, kind: push, axis: 0, value: 6, ramp_s: 0.5}
  - {start_s: 34, end_s: 42, kind: hold_displacement, axis: 0, value: -0.05, ramp_s: 0.5}
  - {start_s: 42, end_s: 48, kind: release}
world:
  wall:
    normal_W: [,1, 0, 0]
    point_W: [1.0, 0, 1.5]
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

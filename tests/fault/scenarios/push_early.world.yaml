# The vehicle's world for push_early.yaml (split from the scenario: the world is the vehicle's).
name: push_early
wall: {damping_Ns_per_m: 30, mu_coulomb: 0.3, normal_W: [-1, 0, 0], point_W: [0.87, 0, 1.5], stiffness_N_per_m: 2000, viscous_Ns_per_m: 5}
tool: {r_SF_S: [0.15, 0, 0], r_ST_S: [0.6, 0, 0]}
start: {p_W: [0, 0, 1.5], q_WS: [1, 0, 0, 0]}

# A world with a typo (wal for wall): the vehicle must refuse it, naming the file and the key.
name: malformed
wal: {normal_W: [-1, 0, 0], point_W: [1, 0, 1.5], stiffness_N_per_m: 2000, damping_Ns_per_m: 30, mu_coulomb: 0.3, viscous_Ns_per_m: 5}
tool: {r_ST_S: [0.6, 0, 0], r_SF_S: [0.15, 0, 0]}
start: {p_W: [0, 0, 1.5]}

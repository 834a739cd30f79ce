# The paper's push-and-slide setup (Fig. 5, 6): a whiteboard 1 m ahead of the vehicle, the
# 0.6 m felt-tipped rod along x_S, the tip 0.4 m in front of the board at the start.
name: whiteboard
wall:
  normal_W: [-1, 0, 0]         # the board faces the vehicle
  point_W: [1.0, 0, 1.5]       # [m]
  stiffness_N_per_m: 2000      # board plus compliant tool tip
  damping_Ns_per_m: 30
  mu_coulomb: 0.3              # felt tip on a whiteboard
  viscous_Ns_per_m: 5
tool:
  r_ST_S: [0.6, 0, 0]          # [m], paper: ~0.6 m rod along x_S
  r_SF_S: [0.15, 0, 0]         # F/T sensor at the rod mount [m]
start:
  p_W: [0, 0, 1.5]             # [m]
  q_WS: [1, 0, 0, 0]           # [w, x, y, z]

# The identification setup (deploy/scenarios/identification.yaml): a rough board just ahead
# of a bent tool, so every axis of the vehicle sees a measured external wrench.
name: identification_board
wall:
  normal_W: [-1, 0, 0]       # faces the vehicle
  point_W: [0.605, 0, 1.5]   # [m]: 5 mm in front of the tip (0.6 m ahead of the CoM)
  stiffness_N_per_m: 2000    # board plus compliant tip
  damping_Ns_per_m: 30
  mu_coulomb: 0.5            # rough board: more sideways friction, more roll/yaw moment
  viscous_Ns_per_m: 5
tool:
  r_ST_S: [0.6, 0, -0.12]    # [m] bent rod: tip 0.12 m below x_S (moments about all axes)
  r_SF_S: [0.15, 0, 0]       # F/T sensor at the rod mount [m]
start:
  p_W: [0, 0, 1.5]           # [m]
  q_WS: [1, 0, 0, 0]         # [w, x, y, z]

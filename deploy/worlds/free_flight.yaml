# No structure: the vehicle flies free (the omnidirectional test of the paper, Fig. 4).
name: free_flight
tool:
  r_ST_S: [0.6, 0, 0]          # [m]
  r_SF_S: [0.15, 0, 0]         # [m]
start:
  p_W: [0, 0, 1.5]             # [m]
  q_WS: [1, 0, 0, 0]
